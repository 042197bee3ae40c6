"""From steps to an initial motion: key states, walks, transitions and cycles laid end to end,
with what the trajectory optimiser must hold (feet targets, planted flags, pinned frames).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from interact import tolerances
from interact.motion import gait, path
from interact.motion.keystates import (POSE_KEYS, J, Kinematics, Optimised, State, anchor, both_sides, check_pose,
                                       feet_xy, heading, moved, table_pose)

FEET = (("left", "left_ankle", "left_foot"), ("right", "right_ankle", "right_foot"))
ROOM = 0.5            # metres of free floor around where a motion starts standing (arms and lunges need it)
# a step's `direction` -> the way its path goes, from the body's facing (radians, + to the left)
DIRECTION_ANGLE = {"forward": 0.0, "backward": math.pi, "left": math.pi / 2, "right": -math.pi / 2}


@dataclass
class Segment:
    step: int
    verb: str
    kind: str
    start: int
    end: int                     # exclusive
    label: str
    keys: list = field(default_factory=list)      # (frame, checks rows | None, state | None)
    path: np.ndarray | None = None
    info: dict = field(default_factory=dict)


class Timeline:
    """Frames appended segment by segment. Feet targets are NaN where the optimiser should hold
    a planted foot where it first lands (filled from the initial motion)."""

    def __init__(self, k: Kinematics, fm: path.FloorMap, fps: int):
        self.k, self.fm, self.fps = k, fm, fps
        self.parts: list[dict] = []
        self.segments: list[Segment] = []
        self.pairs: list[tuple[int, str, str, float]] = []
        self.reach: list[tuple[int, str, float]] = []     # (frame, joint, highest z it may be at)

    @property
    def n(self) -> int:
        return sum(len(p["transl"]) for p in self.parts)

    def last(self) -> dict:
        p = self.parts[-1]
        return {key: p[key][-1].copy() for key in POSE_KEYS if key in p}

    def add(self, frames: dict, planted: np.ndarray, ankle=None, toe=None, pin=None) -> tuple[int, int]:
        n = len(frames["transl"])
        part = {key: np.asarray(frames[key], np.float32) for key in POSE_KEYS if key in frames}
        part["planted"] = planted.astype(bool)
        part["ankle"] = np.full((n, 2, 3), np.nan) if ankle is None else ankle
        part["toe"] = np.full((n, 2, 3), np.nan) if toe is None else toe
        part["pin"] = np.zeros(n) if pin is None else pin
        start = self.n
        self.parts.append(part)
        return start, start + n

    def arrays(self) -> dict:
        out = {key: np.concatenate([p[key] for p in self.parts]) for key in self.parts[0]}
        return out

    # -- segment builders ------------------------------------------------------------------

    def hold(self, state: State, seconds: float, pin: float = 1.0) -> tuple[int, int]:
        n = max(1, int(round(seconds * self.fps)))
        frames = {key: np.repeat(state.params[key][None], n, 0) for key in POSE_KEYS if key in state.params}
        planted = np.repeat(self.grounded(state.params)[None], n, 0)
        return self.add(frames, planted, pin=np.full(n, pin))

    def last_feet(self) -> tuple[np.ndarray, np.ndarray]:
        """(2,) planted flags and (2, 2) ankle xy at the last frame: the planned footsteps where a
        walk ends (its legs reach them only once optimised), else the body's own feet."""
        part = self.parts[-1]
        ankle = part["ankle"][-1]
        j = self.k.joints(self.last())
        xy = np.stack([j[J["left_ankle"], :2], j[J["right_ankle"], :2]])
        planted = part["planted"][-1].copy()
        given = ~np.isnan(ankle[:, 0])
        xy[given] = ankle[given, :2]
        return planted, xy

    def grounded(self, params: dict) -> np.ndarray:
        """(2,) which feet rest on a support (within `tolerances.NEAR` of the floor map's height)."""
        j, v = self.k.forward(params, vertices=True)
        out = np.zeros(2, bool)
        for i, (side, ankle, _) in enumerate(FEET):
            sole = v[self.k.body.parts[f"{side}_sole"]]
            support = self.fm.height_at(sole[:, :2]).max()
            out[i] = abs(sole[:, 2].min() - support) < tolerances.NEAR
        return out

    def transition(self, a: dict, b: dict, seconds: float, planted: np.ndarray, lift: float = 0.0,
                   pin_end: float = 0.0) -> tuple[int, int]:
        """Frames from a to b (b included, a not): joint rotations slerped, the pelvis eased along
        a line (raised by `lift` in the middle)."""
        n = max(2, int(round(seconds * self.fps)))
        u = np.arange(1, n + 1) / n
        w = u * u * (3 - 2 * u)
        frames = {}
        for key in POSE_KEYS:
            if key not in a:
                continue
            if key == "transl":
                pa, pb = self.k.rest[0] + a[key], self.k.rest[0] + b[key]
                pel = pa + w[:, None] * (pb - pa)
                pel[:, 2] += lift * np.sin(math.pi * u)
                frames[key] = pel - self.k.rest[0]
            else:
                ra = a[key].reshape(-1, 3)
                rb = b[key].reshape(-1, 3)
                frames[key] = slerp_rotvecs(ra, rb, w).reshape(n, -1)
        if planted.any():    # keep the planted feet where they stand: move the root to them
            _, feet = self.last_feet()
            ids = [J[FEET[f][1]] for f in range(2) if planted[f]]
            j = self.k.joints_batch(frames)
            ja = self.k.joints(a)
            want = ja[ids].mean(0)
            want[:2] = feet[planted].mean(0)
            shift = want[None] - j[:, ids].mean(1)
            wb = np.clip((u - 0.85) / 0.15, 0, 1)[:, None]      # and land exactly on b at the end
            frames["transl"] = frames["transl"] + (1 - wb) * shift
        self._above_floor(frames)
        pin = np.zeros(n)
        pin[-1] = pin_end
        return self.add(frames, np.repeat(planted[None], n, 0), pin=pin)

    def _above_floor(self, frames: dict) -> None:
        """Raise frames whose lowest vertex dips below the floor (an interpolated bend can)."""
        floor = self.k.floor_z
        if floor is None:
            return
        import torch

        ids = self.k.body.even_subset(500)
        batch = {k: torch.as_tensor(np.asarray(frames[k]), dtype=torch.float32) for k in frames if k in self.k.dims}
        with torch.no_grad():
            low = self.k.body.shaped(vertex_ids=ids)(**batch).vertices[..., 2].min(1).values.numpy()
        frames["transl"] = frames["transl"].copy()
        frames["transl"][:, 2] += np.maximum(floor - low, 0.0)


def slerp_rotvecs(ra: np.ndarray, rb: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(K,3) and (K,3) axis-angles, weights (n,) -> (n, K, 3)."""
    out = np.zeros((len(w), len(ra), 3))
    for j in range(len(ra)):
        s = Slerp([0, 1], Rotation.from_rotvec(np.stack([ra[j], rb[j]])))
        out[:, j] = s(np.clip(w, 0, 1)).as_rotvec()
    return out


class Planner:
    """Turns steps into a Timeline."""

    def __init__(self, scene, body, fps: int, config=None, seed: int = 0):
        self.scene, self.body, self.fps = scene, body, fps
        self.k = Kinematics(body)
        self.k.floor_z = scene.floor_height
        self.fm = path.floor_map(scene)
        self.opt = Optimised(scene, body, config, seed)
        self.tl = Timeline(self.k, self.fm, fps)
        self.state: State | None = None

    # -- key states ------------------------------------------------------------------------

    def prompt(self, step, verb: str | None = None) -> tuple[str, str | None]:
        entry = step.entry if verb is None else _table()[verb]
        text = entry.get("prompt", "standing")
        obj = step.object
        if "{object}" in text:
            if obj is None or not self._affords(obj, entry):
                obj = self._default_object(entry) or obj
            name = "floor" if obj is None else obj.replace("_", " ")
            if obj is not None and self.scene.object(obj).type == "floor":
                name = "floor"
            text = text.replace("{object}", name)
        return text, obj

    def _affords(self, obj: str, entry: dict) -> bool:
        wanted = set(entry.get("default_object", []))
        return not wanted or any(a.action in wanted or a.posture in wanted for a in self.scene.object(obj).affordances)

    def _default_object(self, entry: dict) -> str | None:
        wanted = entry.get("default_object", [])
        for o in self.scene.objects:
            if o.type != "floor" and any(a.action in wanted for a in o.affordances):
                return o.name
        return None

    def key_state(self, step, verb: str | None = None) -> State:
        text, obj = self.prompt(step, verb)
        return self.opt.state(text, obj)

    def start_state(self, first, steps=()) -> State:
        """Where the motion begins: the state the first step starts from, else standing (in the
        open when no step names an object)."""
        steps = list(steps) or [first]
        verb = first.start
        if verb is None and first.verb == "stand_up" and first.object is not None:
            for cand in ("ride", "sit_down", "lie_down"):
                if self._affords(first.object, _table()[cand]) and _table()[cand].get("default_object"):
                    entry = _table()[cand]
                    if any(a.action in entry["default_object"] for a in self.scene.object(first.object).affordances):
                        verb = cand
                        break
        if verb is not None and _table()[verb]["kind"] == "state":
            return self.key_state(first, verb)
        s = self.opt.state("standing", None)
        xy = feet_xy(self.k, s.params)
        if all(st.object is None for st in steps) and self.fm.main.any():
            xy, h = self._open_start(steps, xy, heading(self.k.joints(s.params)))
            s = anchor(self.k, s, xy, h)
            return self.place_upright(s, s.params)
        if not self.fm.in_main(xy) or self.fm.clearance_at(xy)[0] < ROOM:
            # behind a wall (walks could not leave), or too near one to wave an arm: the nearest roomy spot
            ij = np.argwhere(self.fm.main & (self.fm.clearance >= ROOM))
            if len(ij) == 0:
                ij = np.argwhere(self.fm.main)
            pts = self.fm.point(ij)
            s = anchor(self.k, s, pts[np.argmin(np.linalg.norm(pts - xy, axis=1))], heading(self.k.joints(s.params)))
        return self.place_upright(s, s.params)    # and clear of walls and objects

    def _open_start(self, steps, xy, h) -> tuple[np.ndarray, float]:
        """Where a motion about the body alone starts: the floor's most open spot, facing the way
        the first straight walk has the longest run (walking back from there first); a circle
        starts in the middle."""
        ij = np.argwhere(self.fm.main)
        clear = self.fm.clearance[ij[:, 0], ij[:, 1]]
        best = self.fm.point(ij[clear >= clear.max() - 1e-6])
        centre = best[np.argmin(np.linalg.norm(best - xy, axis=1))]
        walk = next((st for st in steps if st.entry["kind"] == "locomotion"), None)
        if walk is not None and walk.shape == "circle":     # a circle round the open spot
            sign = -1.0 if walk.clockwise else 1.0
            r = min(walk.distance or 1.25, max(float(clear.max()) - 0.1, 0.5))
            start = centre - sign * r * np.array([-math.sin(h), math.cos(h)])
            return (start, h) if self.fm.is_free(start[None])[0] else (centre, h)
        if walk is None or walk.goal:
            return centre, h
        offset = DIRECTION_ANGLE.get(walk.direction, 0.0)
        ts = np.arange(0.0, 12.0, self.fm.cell)
        runs = []
        for k in range(8):
            hd = h + k * math.pi / 4
            f = np.array([math.cos(hd), math.sin(hd)])
            behind = centre[None] - ts[:, None] * f
            ok = self.fm.is_free(behind) & (self.fm.clearance_at(behind) >= ROOM)
            back = ts[int(np.argmin(ok)) - 1] if not ok.all() else ts[-1]
            start = centre - back * f
            ahead = self.fm.is_free(start[None] + ts[:, None] * f)
            run = ts[int(np.argmin(ahead)) - 1] if not ahead.all() else ts[-1]
            runs.append((round(run, 2), -k, start, hd))
        run, _, start, hd = max(runs, key=lambda r: (r[0], r[1]))
        return start, hd - offset

    # -- building ----------------------------------------------------------------------------

    def build(self, steps) -> Timeline:
        self.state = self.start_state(steps[0], steps)
        self.origin = feet_xy(self.k, self.state.params)     # where "goes back to the start" goes
        start, end = self.tl.hold(self.state, 0.5, pin=4.0)
        self.tl.segments.append(Segment(-1, "start", "hold", start, end, self.state.label,
                                        keys=[(end - 1, None, self.state)]))
        for i, step in enumerate(steps):
            kind = step.entry["kind"]
            nxt = steps[i + 1] if i + 1 < len(steps) else None
            if kind == "locomotion":
                self.locomotion(i, step, nxt)
            elif kind == "state":
                self.to_state(i, step)
            elif kind == "cycle":
                self.cycle(i, step)
            elif kind == "turn":
                self.turn(i, step)
        start, end = self.tl.hold(self.state, 0.4, pin=2.0)
        self.tl.segments.append(Segment(len(steps), "end", "hold", start, end, self.state.label))
        return self.tl

    def standing_here(self) -> State:
        """The optimiser's standing state moved to where the body's feet are now."""
        cur = self.tl.last()
        s = self.opt.state("standing", None)
        return self.place_upright(s, cur)

    def place_upright(self, state: State, params: dict) -> State:
        """A floor state moved to where the body in `params` would stand up (its feet; a lying
        body just behind them), facing its way; the nearest spot where the state touches nothing
        but its support (searched on rings up to 0.8 m)."""
        j = self.k.joints(params)
        h = heading(j)
        xy = feet_xy(self.k, params)
        if self._lying(params):
            xy = xy - 0.3 * np.array([math.cos(h), math.sin(h)])
        placed = anchor(self.k, state, xy, h)
        _, v = self.k.forward(placed.params, vertices=True)
        v = v[self.k.body.even_subset(600)]
        offsets = [np.zeros(2)] + [r * np.array([math.cos(a), math.sin(a)]) for r in np.arange(0.1, 0.81, 0.1)
                                   for a in np.linspace(0, 2 * math.pi, 16, endpoint=False)]
        offsets = np.array(offsets)
        import torch

        grid = self.scene.sdf_grid()
        pts = v[None] + np.column_stack([offsets, np.zeros(len(offsets))])[:, None]
        with torch.no_grad():
            d = grid(torch.as_tensor(pts, dtype=torch.float32)).numpy().min(1)
        ok = d > -0.002
        best = int(np.argmax(ok)) if ok.any() else int(np.argmax(d))
        return moved(self.k, placed, 0.0, np.array([*offsets[best], 0.0]))

    def locomotion(self, i: int, step, nxt) -> None:
        cur = self.tl.last()
        if not self._upright(cur):
            self.to_state(i, step, target=self.standing_here(), label="stand up to walk")
            cur = self.tl.last()
        j = self.k.joints(cur)
        h0 = heading(j)
        xy0 = feet_xy(self.k, cur)
        final_feet, final_h = None, None
        shape = step.shape
        # "walks backwards", "a step to the left": the path goes that way, the body keeps its facing
        offset = DIRECTION_ANGLE.get(step.direction, 0.0)
        entry = dict(step.entry)
        if step.direction in ("left", "right"):      # side steps: short, so the feet never cross
            entry["step"] = min(float(entry.get("step", 0.72)), 0.3)
        strides = step.strides or entry.get("strides")
        distance = step.distance
        if distance is None and strides and (step.strides or (shape is None and step.object is None)):
            distance = strides * float(entry.get("step", 0.72)) * self.k.leg_length
        if step.goal == "start":
            away = self.origin - xy0
            if np.linalg.norm(away) < 0.3:       # already there
                return
            back = math.atan2(away[1], away[0])
            dh = (back - h0 + math.pi) % (2 * math.pi) - math.pi
            if abs(dh) > math.radians(100):   # turn round first
                self.turn(i, step, math.degrees(dh))
                cur = self.tl.last()
                h0, xy0 = heading(self.k.joints(cur)), feet_xy(self.k, cur)
            route = path.plan(self.fm, xy0, self.origin)
        elif shape == "circle":
            sweep = step.sweep
            radius = step.distance
            if radius is None and step.strides and sweep < 1:   # "a quarter circle with 4 steps"
                radius = float(np.clip(distance / (2 * math.pi * sweep), 0.5, 3.0))
            route = path.circle(self.fm, xy0, h0, step.clockwise, radius, sweep=sweep)
            shape = "circle" if sweep >= 1 else "arc"
        elif shape == "line" or (step.object is None and shape is None):
            route = path.line(self.fm, xy0, h0 + offset, distance)
        else:
            goal = None
            if nxt is not None and nxt.entry["kind"] == "state" and nxt.object == step.object:
                target = self.key_state(nxt)
                tj = self.k.joints(target.params)
                tf = np.stack([tj[J["left_ankle"], :2], tj[J["right_ankle"], :2]])
                if self.tl.grounded(target.params).all() and self._level(xy0, tf):
                    final_feet, final_h = tf, heading(tj)
                    goal = tf.mean(0)
                else:
                    goal = self.fm.nearest_main(tf.mean(0))
            elif step.entry.get("climb"):
                goal = self._top_of(step.object)
            if goal is None:
                goal = self._front_of(step.object)
            route = path.plan(self.fm, xy0, goal)
        if _length(route) < 0.15:          # already there
            return
        hands = {key: cur[key] for key in ("left_hand_pose", "right_hand_pose") if key in cur}
        w = gait.walk(self.k, self.fm, route, entry, self.fps, h0, final_feet, final_h, hands,
                      start_feet=self.tl.last_feet()[1], facing=-offset)
        # begin from the current body exactly: blend the first frames from it
        start, end = self.tl.add(w.frames, w.planted, w.ankle, w.toe)
        seg = Segment(i, step.verb, "locomotion", start, end, step.text, path=route,
                      info={"cadence_steps_per_min": round(w.cadence, 1), "speed_m_s": round(w.speed, 3),
                            "step_length_m": round(w.step_length, 3), "path_length_m": round(_length(route), 3),
                            "shape": shape, "clockwise": step.clockwise if shape == "circle" else None,
                            "goal_object": step.object, "direction": step.direction or "forward",
                            "goal": step.goal})
        self.tl.segments.append(seg)
        self._blend_in(start, cur)
        last = self.tl.last()
        self.state = State(last, "standing", label=f"after {step.text}")

    def _blend_in(self, start: int, cur: dict, n: int = 8) -> None:
        """Ease the first frames of a generated segment from the body as it was."""
        part = self.tl.parts[-1]
        n = min(n, len(part["transl"]))
        w = (np.arange(1, n + 1) / (n + 1))
        w = w * w * (3 - 2 * w)
        for key in ("global_orient", "body_pose", "left_hand_pose", "right_hand_pose"):
            if key in part:
                a = cur[key].reshape(-1, 3)
                for t in range(n):
                    part[key][t] = slerp_rotvecs(a, part[key][t].reshape(-1, 3), np.array([w[t]]))[0].reshape(-1)
        part["transl"][:n] = cur["transl"] + w[:, None] * (part["transl"][:n] - cur["transl"])

    def _level(self, xy, feet: np.ndarray) -> bool:
        """The feet `feet` (2, 2) stand at the height of the floor at `xy` (a walk can end on them)."""
        return bool(np.abs(self.fm.height_at(feet) - self.fm.height_at(np.asarray(xy))[0]).max() < tolerances.SAME_PLACE)

    def _upright(self, params: dict) -> bool:
        j = self.k.joints(params)
        up = j[J["neck"]] - j[J["pelvis"]]
        support = self.fm.height_at(j[None, J["pelvis"], :2])[0]
        return up[2] > 0.8 * np.linalg.norm(up) and j[J["pelvis"], 2] - support > 0.75 * self.k.leg_length

    def _front_of(self, obj: str | None) -> np.ndarray:
        o = self.scene.object(obj)
        mesh = o.mesh()
        f = np.asarray(o.front, float)[:2]
        f = f / max(np.linalg.norm(f), 1e-6)
        half = 0.5 * (mesh.bounds[1, :2] - mesh.bounds[0, :2])
        return self.fm.nearest_main(mesh.centroid[:2] + f * (abs(f @ half) + 0.45))

    def _top_of(self, obj: str | None) -> np.ndarray | None:
        """The highest free floor cell on an object (the top of the stairs)."""
        if obj is None:
            return None
        b = self.scene.object(obj).mesh().bounds
        ij = np.argwhere(self.fm.free)
        pts = self.fm.point(ij)
        inside = np.all((pts >= b[0, :2]) & (pts <= b[1, :2]), axis=1)
        if not inside.any():
            return None
        h = self.fm.height[ij[inside, 0], ij[inside, 1]]
        top = pts[inside][h >= h.max() - 1e-3]
        return top[np.argmin(np.linalg.norm(top - top.mean(0), axis=1))]

    def to_state(self, i: int, step, target: State | None = None, label: str | None = None) -> None:
        cur = self.tl.last()
        if target is None:
            target = self.key_state(step)
            bed = self.state.object if self.state is not None and self._lying(cur) else None
            if bed and self._lying(cur) and not self._lying(target.params):     # off a bed: sit up on its edge first
                self.to_state(i, step, target=self._sitting_on(bed), label=f"sit up on the {bed}")
                cur = self.tl.last()
            if step.verb == "stand_up" or target.object is None:   # a floor state: where the body is
                target = self.place_upright(target, cur)
            else:
                if self._lying(target.params) and self._upright(cur):        # onto a bed: sit on its edge first
                    self.to_state(i, step, target=self._sitting_on(target.object), label=f"sit on the {target.object}")
                    cur = self.tl.last()
                self._approach(i, step, target)
                cur = self.tl.last()
        seconds = float(step.entry.get("seconds", 1.5))
        vias = self._vias(cur, target.params)
        start = self.tl.n
        if vias:          # lying <-> upright: by sitting up and pulling the feet in (a squat)
            seconds = max(seconds, 2.4)
            prev = cur
            for v in vias:
                self.tl.transition(prev, v, seconds / (len(vias) + 1), self._stays(v), pin_end=1.0)
                prev = v
            cur = prev
            seconds = seconds / (len(vias) + 1)
        planted = self._stays(target.params)
        _, end = self.tl.transition(cur, target.params, seconds, planted, pin_end=6.0)
        h0, h1 = self.tl.hold(target, 0.3, pin=6.0)
        self.tl.segments.append(Segment(i, step.verb, "state", start, h1, label or step.text,
                                        keys=[(end - 1, None, target)], info={"prompt": target.label}))
        self.state = target

    def _stays(self, params: dict) -> np.ndarray:
        """(2,) feet that bear weight now and in `params` at the same place (`tolerances.SAME_PLACE`): they
        stay planted on the way there (a foot that must move further steps)."""
        planted, xy = self.tl.last_feet()
        planted = planted & self.tl.grounded(params)
        j = self.k.joints(params)
        for f, (_, ankle, _) in enumerate(FEET):
            if np.linalg.norm(xy[f] - j[J[ankle], :2]) > tolerances.SAME_PLACE:
                planted[f] = False
        return planted

    def _sitting_on(self, obj: str) -> State:
        return self.opt.state(f"sitting on the {obj.replace('_', ' ')}", obj)

    def _approach(self, i: int, step, target: State) -> None:
        """Walk to where `target` (a state on an object) is reached from, if the body is upright
        and more than half a metre away; the last footsteps on its feet when they stand on the floor."""
        cur = self.tl.last()
        tj = self.k.joints(target.params)
        approach = self.fm.nearest_main(feet_xy(self.k, target.params))
        if np.linalg.norm(approach - feet_xy(self.k, cur)) <= 0.5 or not self._upright(cur):
            return
        route = path.plan(self.fm, feet_xy(self.k, cur), approach)
        if _length(route) < 0.15:
            return
        hands = {key: cur[key] for key in ("left_hand_pose", "right_hand_pose") if key in cur}
        final = None
        tf = np.stack([tj[J["left_ankle"], :2], tj[J["right_ankle"], :2]])
        if self.tl.grounded(target.params).all() and self._level(feet_xy(self.k, cur), tf):
            final = tf
        w = gait.walk(self.k, self.fm, route, _table()["walk"], self.fps, heading(self.k.joints(cur)),
                      final, heading(tj) if final is not None else None, hands, start_feet=self.tl.last_feet()[1])
        start, end = self.tl.add(w.frames, w.planted, w.ankle, w.toe)
        self._blend_in(start, cur)
        self.tl.segments.append(Segment(i, "walk", "locomotion", start, end, f"walk to {step.object}",
                                        path=route, info={"implied": True}))

    def _vias(self, a: dict, b: dict) -> list[dict]:
        """Poses between a lying and an upright state: sitting on the floor, then squatting on the
        upright state's feet (reversed when lying down). Empty for other pairs."""
        from interact.body.prior import seed_pose

        lying_a, lying_b = (self._lying(a), self._lying(b))
        if lying_a == lying_b or not (self._upright(a) or self._upright(b)):
            return []
        lie = a if lying_a else b
        if self.fm.height_at(self.k.joints(lie)[None, 0, :2])[0] > (self.scene.floor_height or 0.0) + 0.1:
            return []                   # lying on furniture: the body sits on its edge instead
        lie, up = (a, b) if lying_a else (b, a)
        h = heading(self.k.joints(up))
        ju, jl = self.k.joints(up), self.k.joints(lie)
        out = []
        for name, anchor_xy in (("sitting_floor", jl[0, :2]), ("squatting", 0.5 * (ju[J["left_ankle"], :2] + ju[J["right_ankle"], :2]))):
            p = {k: v.copy() for k, v in up.items()}
            p["global_orient"] = gait.upright_orient(np.array([h]))[0]
            p["body_pose"][:63] = seed_pose(name).numpy()
            j = self.k.joints(p)
            ref = j[0, :2] if name == "sitting_floor" else 0.5 * (j[J["left_ankle"], :2] + j[J["right_ankle"], :2])
            p["transl"][:2] += anchor_xy - ref
            _, v = self.k.forward(p, vertices=True)
            p["transl"][2] += self.fm.height_at(v[:, :2]).max() - v[:, 2].min() + 0.003
            out.append(p)
        return out if lying_a else out[::-1]

    def _lying(self, params: dict) -> bool:
        j = self.k.joints(params)
        up = j[J["neck"]] - j[J["pelvis"]]
        return abs(up[2]) < 0.5 * np.linalg.norm(up)

    def cycle(self, i: int, step) -> None:
        cur = self.tl.last()
        base = State(cur, "standing")
        keys = step.entry["keys"]
        per = float(step.entry.get("seconds", 1.0)) / len(keys)
        key_params = [self._key_params(base, key, step.side) for key in keys]
        travel = self._travel(step)
        if travel is not None:        # "jumps forward": from the first airborne key on, further on
            first = next((k for k, key in enumerate(keys) if key.get("lift")), len(keys))
            for params in key_params[first:]:
                params["transl"][:2] += travel
        seg_start = self.tl.n
        marks = []
        prev, prev_planted = cur, self.tl.grounded(cur)
        names = {"left": 0, "right": 1}
        for rep in range(step.count):
            for key, params in zip(keys, key_params):
                want = np.zeros(2, bool)
                for s in key.get("planted", []):
                    want[names[s if step.side != "right" else ("right" if s == "left" else "left")]] = True
                lift = float(key.get("lift", 0.0))
                planted = want & prev_planted & (lift == 0.0)
                _, end = self.tl.transition(prev, params, per, planted, lift=lift, pin_end=1.0)
                if key.get("hold"):
                    self.tl.hold(State(params), float(key["hold"]), pin=1.0)
                frame = end - 1
                rows = check_pose(self.k.joints(params), key.get("checks", []), step.side)
                marks.append((frame, rows or None, None))
                if key.get("together"):
                    a, b = key["together"]
                    self.tl.pairs.append((frame, a, b, 0.1))
                if key.get("reach"):             # a joint down to this height over the floor (picking up)
                    joint, height = key["reach"]
                    joint = joint if step.side != "right" else joint.replace("left_", "right_")
                    floor = float(self.fm.height_at(self.k.joints(params)[None, J[joint], :2])[0])
                    for f in range(max(0, frame - 3), frame + 1 + int(float(key.get("hold", 0)) * self.fps)):
                        self.tl.reach.append((f, joint, floor + float(height)))
                prev, prev_planted = params, want
        if travel is not None:
            cur = {k: v.copy() for k, v in cur.items()}
            cur["transl"][:2] += travel
        self.tl.transition(prev, cur, per, prev_planted & self.tl.grounded(cur), pin_end=2.0)
        self.tl.segments.append(Segment(i, step.verb, "cycle", seg_start, self.tl.n, step.text, keys=marks,
                                        info={"count": step.count, "side": step.side}))
        self.state = State(cur, "standing", label=f"after {step.text}")

    def _travel(self, step) -> np.ndarray | None:
        """(2,) how far a travelling cycle ("jumps forward") moves the body, or None."""
        if not step.entry.get("travels") or not step.direction:
            return None
        offset = DIRECTION_ANGLE[step.direction]
        h = heading(self.k.joints(self.tl.last())) + offset
        return float(step.entry["travels"]) * np.array([math.cos(h), math.sin(h)], np.float32)

    def _key_params(self, base: State, key: dict, side: str | None) -> dict:
        """A cycle key: the base pose with the key's joints set, placed on the planted feet."""
        p = {k: v.copy() for k, v in base.params.items()}
        pose = p["body_pose"][:63].reshape(21, 3)
        table = table_pose(key["pose"], side).reshape(21, 3)
        for name in _joints_named(key["pose"], side):
            pose[J[name] - 1] = table[J[name] - 1]
        p["body_pose"][:63] = pose.reshape(-1)
        planted = [s if side != "right" else ("right" if s == "left" else "left") for s in key.get("planted", [])]
        jb, jk = self.k.joints(base.params), self.k.joints(p)
        ankles = [J[f"{s}_ankle"] for s in planted] or [J["left_ankle"], J["right_ankle"]]
        shift = jb[ankles, :2].mean(0) - jk[ankles, :2].mean(0)
        if len(planted) != 1:
            shift = jb[0, :2] - jk[0, :2]
        p["transl"][:2] += shift
        _, v = self.k.forward(p, vertices=True)
        soles = np.concatenate([self.k.body.parts[f"{s}_sole"] for s in (planted or ["left", "right"])])
        support = self.fm.height_at(v[soles, :2]).max()
        p["transl"][2] += support - min(v[soles, 2].min(), v[:, 2].min())
        return p

    def turn(self, i: int, step, degrees: float | None = None) -> None:
        cur = self.tl.last()
        h0 = heading(self.k.joints(cur))
        degrees = degrees if degrees is not None else step.degrees
        turn = math.pi if degrees is None else math.radians(degrees)
        xy0 = feet_xy(self.k, cur)
        f = np.array([math.cos(h0 + turn), math.sin(h0 + turn)])
        route = np.stack([xy0, xy0 + 0.15 * f])
        entry = dict(_table()["walk"], step=0.1)
        hands = {key: cur[key] for key in ("left_hand_pose", "right_hand_pose") if key in cur}
        w = gait.walk(self.k, self.fm, route, entry, self.fps, h0, None, None, hands, start_feet=self.tl.last_feet()[1])
        start, end = self.tl.add(w.frames, w.planted, w.ankle, w.toe)
        self._blend_in(start, cur)
        self.tl.segments.append(Segment(i, step.verb, "turn", start, end, step.text, path=route,
                                        info={"degrees": round(math.degrees(turn))}))
        self.state = State(self.tl.last(), "standing")



def _joints_named(pose: dict, side: str | None) -> list[str]:
    if side == "both":   # the left joints on both sides (see keystates.table_pose)
        return _joints_named(both_sides(pose), None)
    out = []
    for key in pose:
        names = [f"left_{key[5:]}", f"right_{key[5:]}"] if key.startswith("both_") else [key]
        for n in names:
            if side == "right":
                n = "right_" + n[5:] if n.startswith("left_") else ("left_" + n[6:] if n.startswith("right_") else n)
            out.append(n)
    return out


def _table() -> dict:
    from interact.motion.steps import verb_table

    return verb_table()


def _length(route: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(route, axis=0), axis=1).sum())

