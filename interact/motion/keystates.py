"""Key states: the body at the end of a step. Object and posture states come from the pose
optimiser (`interact.optim.run.optimise`, with its checks); floor states are moved rigidly to
where the body is (the floor is flat, so their checks still hold); cycle poses come from the
verb table's joint rotations, placed on the body's planted feet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import torch
from scipy.spatial.transform import Rotation

from interact import tolerances
from interact.body.facing import across, forward
from interact.body.skeleton import JOINT_ROTATIONS
from interact.body.skeleton import SMPL_JOINT as J
POSE_KEYS = ("global_orient", *JOINT_ROTATIONS, "transl")   # a key state's (and a motion frame's) parameters


@dataclass
class State:
    """One body configuration: smplx-style parameters (1-D numpy arrays) and what it is."""

    params: dict
    posture: str = "standing"
    label: str = ""
    object: str | None = None          # the object that carries the body (None: the floor)
    checks: dict | None = None         # the optimiser's checks of this state (passed, total, relations, posecodes)
    seconds: float = 0.0               # optimisation time

    def copy(self) -> "State":
        return State({k: v.copy() for k, v in self.params.items()}, self.posture, self.label, self.object,
                     self.checks, self.seconds)


class Kinematics:
    """Forward kinematics of one body of fixed shape (numpy in, numpy out) for placing states."""

    floor_z: float | None = None        # the scene's floor, when a planner sets it

    def __init__(self, body):
        self.body = body
        self.shaped = body.shaped()
        self.rest = self.shaped.J_rest[0].cpu().numpy()      # (J, 3) rest joints, model frame
        self.dims = {k: v for k, v in body.param_dims().items() if k in POSE_KEYS}
        out, verts = self.forward(self.neutral(), vertices=True)
        sole = verts[body.parts["left_sole"]]
        # the sole's reach ahead of and behind the ankle (the neutral body faces -Y)
        self.toe_reach = float(out[J["left_ankle"], 1] - sole[:, 1].min())
        self.heel_reach = float(sole[:, 1].max() - out[J["left_ankle"], 1])
        self.ankle_height = float(0.5 * (out[J["left_ankle"], 2] + out[J["right_ankle"], 2]) - self._sole_z(self.neutral()))
        self.leg_length = float(np.linalg.norm(self.rest[J["left_hip"]] - self.rest[J["left_knee"]]) +
                                np.linalg.norm(self.rest[J["left_knee"]] - self.rest[J["left_ankle"]]) +
                                self.ankle_height)

    def neutral(self) -> dict:
        """Standing upright, arms down, facing world -Y, feet at the origin's height."""
        from interact.body.prior import seed_pose

        p = {k: np.zeros(d, np.float32) for k, d in self.dims.items()}
        p["global_orient"] = np.array([math.pi / 2, 0, 0], np.float32)
        p["body_pose"][:63] = seed_pose("standing").numpy()
        return p

    def forward(self, params: dict, vertices: bool = False):
        batch = {k: torch.as_tensor(np.atleast_2d(v), dtype=torch.float32) for k, v in params.items() if k in self.dims}
        with torch.no_grad():
            out = self.shaped(**batch)
        return (out.joints[0].numpy(), out.vertices[0].numpy()) if vertices else out.joints[0].numpy()

    def joints(self, params: dict) -> np.ndarray:
        return self.forward(params)

    def joints_batch(self, frames: dict) -> np.ndarray:
        """(n, J, 3) joints of per-frame parameters (n, D)."""
        batch = {k: torch.as_tensor(np.asarray(v), dtype=torch.float32) for k, v in frames.items() if k in self.dims}
        with torch.no_grad():
            return self.shaped(**batch).joints.numpy()

    def _sole_z(self, params: dict) -> float:
        _, v = self.forward(params, vertices=True)
        soles = np.concatenate([self.body.parts["left_sole"], self.body.parts["right_sole"]])
        return float(v[soles, 2].min())

    def lowest(self, params: dict) -> float:
        _, v = self.forward(params, vertices=True)
        return float(v[:, 2].min())


def heading(joints: np.ndarray) -> float:
    """The direction (radians from +X) an upright body faces, or for a lying body the direction
    from its head to its feet (the way it faces once it sits up)."""
    up = joints[J["neck"]] - joints[J["pelvis"]]
    if up[2] > 0.7 * np.linalg.norm(up):
        f = forward(across(joints, J, shoulders=False))[:2]
    else:
        f = -(up[:2])
    return float(math.atan2(f[1], f[0]))


def pelvis(k: Kinematics, params: dict) -> np.ndarray:
    return k.rest[0] + params["transl"]


def moved(k: Kinematics, state: State, turn: float, shift: np.ndarray) -> State:
    """The state turned by `turn` radians about the vertical through its pelvis, then shifted."""
    s = state.copy()
    Rz = Rotation.from_euler("z", turn)
    s.params["global_orient"] = (Rz * Rotation.from_rotvec(s.params["global_orient"])).as_rotvec().astype(np.float32)
    s.params["transl"] = (s.params["transl"] + np.asarray(shift, float)).astype(np.float32)
    return s


def feet_xy(k: Kinematics, params: dict) -> np.ndarray:
    j = k.joints(params)
    return 0.5 * (j[J["left_ankle"], :2] + j[J["right_ankle"], :2])


def anchor(k: Kinematics, state: State, xy: np.ndarray, facing: float) -> State:
    """Move a floor state so that it faces `facing` with its feet (upright) at `xy`, or, lying, its
    head away from `facing` and its feet just ahead of `xy` (a body that lay down where it stood)."""
    j = k.joints(state.params)
    turn = _wrap(facing - heading(j))
    s = moved(k, state, turn, np.zeros(3))
    j = k.joints(s.params)
    feet = feet_xy(k, s.params)
    target = np.asarray(xy, float)
    if s.posture == "lying":
        target = target + 0.3 * np.array([math.cos(facing), math.sin(facing)])
    return moved(k, s, 0.0, np.array([*(target - feet), 0.0]))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def both_sides(joints: dict) -> dict:
    """A pose table written for the left side, for both sides: each `left_` joint as `both_`; the
    `right_` joints it names (the other arm's) left out."""
    return {(f"both_{k[5:]}" if k.startswith("left_") else k): v for k, v in joints.items() if not k.startswith("right_")}


def table_pose(joints: dict, side: str | None = None) -> np.ndarray:
    """(63,) body_pose from {joint: [x, y, z] degrees}; `both_` sets left and mirrors right; a
    `side` of "right" mirrors the whole table (written for the left); "both": its left joints
    on both sides (the right ones it names are the other arm's, and left out)."""
    if side == "both":
        return table_pose(both_sides(joints))
    pose = np.zeros((21, 3))
    for key, (x, y, z) in joints.items():
        names = [(key[5:], "left"), (key[5:], "right")] if key.startswith("both_") else [(key, None)]
        for part, s in names:
            name = f"{s}_{part}" if s else part
            v = np.radians([x, y, z])
            if s == "right":
                v = v * np.array([1, -1, -1])
            if side == "right":
                name = _swap(name)
                v = v * np.array([1, -1, -1])
            pose[J[name] - 1] = v
    return pose.reshape(-1).astype(np.float32)


def _swap(name: str) -> str:
    if name.startswith("left_"):
        return "right_" + name[5:]
    if name.startswith("right_"):
        return "left_" + name[6:]
    return name


def check_pose(joints: np.ndarray, checks: list, side: str | None = None) -> list[dict]:
    """Evaluate the table's [joint, above|below, joint, metres] statements on one frame."""
    if side == "both":   # the acting side's statements, on both sides
        mine = [c for c in checks if not (c[0].startswith("right_") or c[2].startswith("right_"))]
        return check_pose(joints, mine) + check_pose(joints, mine, "right")
    rows = []
    for a, rel, b, margin in checks:
        if side == "right":
            a, b = _swap(a), _swap(b)
        d = joints[J[a], 2] - joints[J[b], 2]
        ok = d > margin if rel == "above" else d < -margin
        rows.append({"text": f"{a} {rel} {b} by {100 * margin:.0f} cm", "spec": [a, rel, b, margin],
                     "value": round(float(d), 4), "holds": bool(ok)})
    return rows


@dataclass
class Optimised:
    """Key states from the pose optimiser, cached per prompt (one run serves repeated states)."""

    scene: object
    body: object
    config: object = None
    seed: int = 0
    cache: dict = field(default_factory=dict)
    intents: dict = field(default_factory=dict)

    def state(self, prompt: str, object_name: str | None) -> State:
        """The optimised state for `prompt`; a state that fails its checks is optimised once more
        with the next seed and the better of the two kept (more checks, then less penetration)."""
        if prompt not in self.cache:
            import time

            t0 = time.perf_counter()
            best = None
            for seed in (self.seed, self.seed + 1):
                cand = self._run(prompt, object_name, seed)
                if best is None or (cand.checks["passed"] - cand.checks["total"], -cand.checks["penetration_max"]) > \
                        (best.checks["passed"] - best.checks["total"], -best.checks["penetration_max"]):
                    best = cand
                if best.checks["passed"] == best.checks["total"] and best.checks["penetration_max"] < tolerances.PENETRATION_MAX:
                    break
            best.seconds = time.perf_counter() - t0
            self.cache[prompt] = best
        return self.cache[prompt].copy()

    def _run(self, prompt: str, object_name: str | None, seed: int) -> State:
        from interact.optim.run import optimise

        r = optimise(prompt, self.scene, body=self.body, config=self.config, seed=seed)
        self.intents[prompt] = r.intent
        params = {k: np.asarray(v[0], np.float32) for k, v in r.params.items() if k in POSE_KEYS}
        b = r.best
        support = next((rel["object_part"] for rel in b["relations"] if rel["kind"] == "on"), None)
        on_floor = support is None or self.scene.owner(support).type == "floor"
        checks = {"passed": b["checks_passed"], "total": b["checks_total"], "relations": b["relations"],
                  "posecodes": b["posecodes"], "penetration_max": b["penetration_max"],
                  "non_collision": b["non_collision"], "seed": seed}
        return State(params, posture=r.intent.posture or "standing", label=prompt,
                     object=None if on_floor else (object_name or self.scene.owner(support).name), checks=checks)

    def verify(self, prompt: str, params: dict) -> dict:
        """The optimiser's checks (relations, posecodes, non-collision) of `params` for `prompt`."""
        from interact.optim.problem import Problem
        from interact.optim.verify import verify_candidates

        problem = Problem(self.intents[prompt], self.scene, self.body)
        batch = {k: torch.as_tensor(np.atleast_2d(v), dtype=torch.float32) for k, v in params.items()}
        with torch.no_grad():
            out = self.body(**batch)
        row = verify_candidates(problem, out.vertices, out.joints, {}, torch.zeros(1))[0]
        return {"passed": row["checks_passed"], "total": row["checks_total"], "relations": row["relations"],
                "posecodes": row["posecodes"], "self_contacts": row.get("self_contacts", []),
                "penetration_max": row["penetration_max"], "non_collision": row["non_collision"]}
