"""Walking along a path: footsteps, foot swings, the pelvis between the feet, leg and arm swing.

Speed and stride follow the body's leg length L: speed v = sqrt(Fr g L) for the verb's Froude
number Fr (0.16 a stroll, 0.45 a jog, 0.9 a run), step length = the verb's `step` times L, so
cadence = v / step length. Feet land on flat support (a stair's tread, not its edge): each
footstep slides along the path to where heel and toe are at one height. The result is the
initial guess for the trajectory optimiser and, for each foot, its target positions and
whether it is planted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.ndimage import gaussian_filter1d
from scipy.spatial.transform import Rotation

from interact.motion.keystates import J, Kinematics

G = 9.81
DOUBLE_SUPPORT = 0.2   # share of a step both feet are down (walking)


@dataclass
class Walk:
    frames: dict            # smplx-style per-frame parameters (n, D)
    ankle: np.ndarray       # (n, 2, 3) target ankle positions (left, right)
    toe: np.ndarray         # (n, 2, 3) target toe-joint positions
    planted: np.ndarray     # (n, 2) bool
    footsteps: np.ndarray   # (K, 3) where the feet landed
    cadence: float          # steps per minute
    speed: float            # m/s
    step_length: float      # m


def upright_orient(h: np.ndarray) -> np.ndarray:
    """(n,3) axis-angle of an upright body facing heading h (radians from +X)."""
    R = Rotation.from_euler("z", np.asarray(h)[:, None] + math.pi / 2) * Rotation.from_euler("x", math.pi / 2)
    return R.as_rotvec().astype(np.float32)


def _resample(path: np.ndarray, ds: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    keep = np.concatenate([[True], seg > 1e-9])
    path, s = path[keep], s[keep]
    if s[-1] < 1e-6:
        return path[:1], np.zeros(1)
    q = np.linspace(0, s[-1], max(2, int(s[-1] / ds) + 1))
    return np.stack([np.interp(q, s, path[:, 0]), np.interp(q, s, path[:, 1])], 1), q


def _smooth(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0, 1)
    return x * x * (3 - 2 * x)


def walk(k: Kinematics, fm, path: np.ndarray, entry: dict, fps: int, start_heading: float,
         final_feet: np.ndarray | None = None, final_heading: float | None = None,
         hand_pose: dict | None = None, start_feet: np.ndarray | None = None, facing: float = 0.0) -> Walk:
    """Walk (run, climb) along `path` (M, 2). `start_feet`, `final_feet` (2, 2): where the left
    and right ankles are at the start and must be at the end (the next key state's feet);
    `facing`: the body's heading less the path's (radians: pi walks backwards, -pi/2 steps left)."""
    L = k.leg_length
    speed = math.sqrt(entry.get("froude", 0.16) * G * L)
    pts, s = _resample(np.asarray(path, float))
    S = float(s[-1])
    want = entry.get("step", 0.72) * L
    n_steps = max(2, int(math.ceil(S / want)))
    step = S / n_steps
    Ts = step / speed
    tangent = np.gradient(pts, axis=0) if len(pts) > 1 else np.array([[math.cos(start_heading), math.sin(start_heading)]])
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-9)
    if facing:    # the feet point (and the body faces) away from the path's direction
        c, s_ = math.cos(facing), math.sin(facing)
        tangent = np.stack([c * tangent[:, 0] - s_ * tangent[:, 1], s_ * tangent[:, 0] + c * tangent[:, 1]], 1)
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], 1)     # to the left of the body
    rest = k.joints(k.neutral())
    half_width = 0.5 * abs(rest[J["left_ankle"], 0] - rest[J["right_ankle"], 0])
    toe_fwd = float(rest[J["left_ankle"], 1] - rest[J["left_foot"], 1])   # the neutral body faces -Y
    toe_up = float(rest[J["left_foot"], 2] - rest[J["left_ankle"], 2])

    def at(si):
        i = int(np.clip(np.searchsorted(s, si), 0, len(s) - 1))
        return pts[i], tangent[i], normal[i]

    def flat(si, side):
        """Slide a footstep along the path to where heel and toe stand at one height."""
        best = None
        for d in np.linspace(-0.45 * step, 0.45 * step, 19):
            sd = min(max(si + d, 0), S)
            p, t, nrm = at(sd)
            c = p + side * half_width * nrm
            hz = fm.height_at(np.stack([c - (k.heel_reach + 0.02) * t, c, c + (k.toe_reach + 0.03) * t]))
            cost = (hz.max() - hz.min()) * 10 + abs(d)
            if best is None or cost < best[0]:
                best = (cost, c, t, float(np.median(hz)), sd)
        return best[1:]

    # footsteps: index 0 = left, 1 = right; the right foot leads
    p0, t0, n0 = at(0.0)
    start_f = np.array([math.cos(start_heading), math.sin(start_heading)])
    start_n = np.array([-start_f[1], start_f[0]])
    steps = [(0, p0 + half_width * start_n, start_f, float(fm.height_at(p0)[0]), 0.0, 0.0),
             (1, p0 - half_width * start_n, start_f, float(fm.height_at(p0)[0]), 0.0, 0.0)]
    if start_feet is not None:
        steps = [(f, np.asarray(start_feet[f], float), start_f, float(fm.height_at(start_feet[f])[0]), 0.0, 0.0)
                 for f in (0, 1)]
    side_of = {0: 1.0, 1: -1.0}
    for i in range(1, n_steps + 2):
        foot = 1 if i % 2 == 1 else 0
        si = min(i * step, S)
        if i >= n_steps:
            si = S
        c, t, z, sd = flat(si, side_of[foot]) if si < S else (at(S)[0] + side_of[foot] * half_width * at(S)[2],
                                                               at(S)[1], float(fm.height_at(at(S)[0])[0]), S)
        steps.append((foot, c, t, z, (i + 0.5) * Ts, sd))      # half a step of standing first
    if final_feet is not None:                       # end exactly on the next state's feet
        for j in (-2, -1):
            foot = steps[j][0]
            c = np.asarray(final_feet[foot], float)
            fh = final_heading if final_heading is not None else math.atan2(steps[j][2][1], steps[j][2][0])
            steps[j] = (foot, c, np.array([math.cos(fh), math.sin(fh)]), float(fm.height_at(c)[0]), steps[j][4], S)
    t_end = steps[-1][4] + 0.4
    n = max(2, int(round(t_end * fps)) + 1)
    time = np.arange(n) / fps
    ankle = np.zeros((n, 2, 3))
    toe = np.zeros((n, 2, 3))
    planted = np.zeros((n, 2), bool)
    foot_heading = np.zeros((n, 2))
    ankle_h = k.ankle_height
    for foot in (0, 1):
        mine = [st for st in steps if st[0] == foot]
        for a, b in zip(mine[:-1] + [mine[-1]], mine[1:] + [None]):
            if b is None:
                sel = time >= a[4]
                _place(ankle, toe, planted, foot_heading, sel, foot, a, ankle_h, toe_fwd, toe_up)
                continue
            lift = b[4] - Ts * (1 - DOUBLE_SUPPORT)
            sel = (time >= a[4]) & (time < lift)
            _place(ankle, toe, planted, foot_heading, sel, foot, a, ankle_h, toe_fwd, toe_up)
            sw = (time >= lift) & (time < b[4])
            if sw.any():
                u = (time[sw] - lift) / (b[4] - lift)
                horiz = _smooth((u - 0.1) / 0.8)[:, None]
                # along the path (not the chord: a swing foot keeps off what the path goes round)
                sa, sb = a[5], b[5]
                base = np.array([at(sa + h * (sb - sa))[0] for h in horiz[:, 0]])
                off_a, off_b = a[1] - at(sa)[0], b[1] - at(sb)[0]
                c = base + (1 - horiz) * off_a + horiz * off_b
                rise = b[3] - a[3]
                clear = 0.06 + max(rise, 0.0)
                z = a[3] + rise * _smooth(u / 0.6) + clear * np.sin(math.pi * u) * (1 - 0.5 * (rise > 0))
                ha = math.atan2(a[2][1], a[2][0])
                hb = math.atan2(b[2][1], b[2][0])
                hh = ha + _wrapd(hb - ha) * horiz[:, 0]
                f = np.stack([np.cos(hh), np.sin(hh)], 1)
                ankle[sw, foot] = np.column_stack([c, z + ankle_h])
                toe[sw, foot] = np.column_stack([c + toe_fwd * f, z + ankle_h + toe_up])
                foot_heading[sw, foot] = hh
    # pelvis: between the feet (smoothed), at standing height above their support, facing the way it goes
    mid = 0.5 * (ankle[:, 0, :2] + ankle[:, 1, :2])
    sigma = max(1.0, 0.3 * Ts * fps)
    mid_s = gaussian_filter1d(mid, sigma, axis=0, mode="nearest")
    support = gaussian_filter1d(0.5 * (ankle[:, 0, 2] + ankle[:, 1, 2]) - ankle_h, sigma, mode="nearest")
    neutral = k.neutral()
    nj, nv = k.forward(neutral, vertices=True)
    sole = np.concatenate([k.body.parts["left_sole"], k.body.parts["right_sole"]])
    pelvis_h = nj[0, 2] - nv[sole, 2].min()
    bob = 0.015 * (1 - np.cos(2 * math.pi * time / Ts)) * (time < steps[-1][4])
    hd = np.unwrap(foot_heading[:, 0] + 0.5 * _wrapd(foot_heading[:, 1] - foot_heading[:, 0]))
    hd = gaussian_filter1d(hd, sigma, mode="nearest")
    frames = {key: np.repeat(neutral[key][None], n, 0) for key in neutral}
    if hand_pose:
        for key, v in hand_pose.items():
            frames[key] = np.repeat(np.asarray(v, np.float32)[None], n, 0)
    frames["global_orient"] = upright_orient(hd)
    pel = np.column_stack([mid_s, support + pelvis_h - 0.02 - bob])
    frames["transl"] = (pel - k.rest[0]).astype(np.float32)
    frames["body_pose"] = _gait_pose(neutral["body_pose"], time, steps, Ts, n).astype(np.float32)
    return Walk(frames=frames, ankle=ankle, toe=toe, planted=planted, footsteps=np.array([[*st[1], st[3]] for st in steps]),
                cadence=60.0 / Ts, speed=speed, step_length=step)


def _wrapd(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def _place(ankle, toe, planted, foot_heading, sel, foot, st, ankle_h, toe_fwd, toe_up):
    c, t, z = st[1], st[2], st[3]
    ankle[sel, foot] = [c[0], c[1], z + ankle_h]
    toe[sel, foot] = [c[0] + toe_fwd * t[0], c[1] + toe_fwd * t[1], z + ankle_h + toe_up]
    planted[sel, foot] = True
    foot_heading[sel, foot] = math.atan2(t[1], t[0])


GAIT_FILE = Path(__file__).with_name("assets") / "gait_walk.npz"
LEARNT = [J[f"{s}_{p}"] - 1 for s in ("left", "right") for p in ("hip", "knee", "ankle", "foot")] + \
         [J[n] - 1 for n in ("spine1", "spine2", "spine3")]     # body_pose rows the learnt cycle drives


@lru_cache(maxsize=1)
def learnt_cycle() -> np.ndarray | None:
    """(P, 21, 3) body pose over one stride from CMU walking (tools/learn_motion.py; phase 0 =
    the left heel strike), or None when the asset is missing."""
    if not GAIT_FILE.exists():
        return None
    with np.load(GAIT_FILE) as z:
        return z["body_pose"].reshape(-1, 21, 3).astype(np.float64)


def _phase(time: np.ndarray, strikes: np.ndarray, Ts: float) -> np.ndarray:
    first = strikes[0] - 2 * Ts
    return np.interp(time, np.concatenate([[first], strikes, [strikes[-1] + 2 * Ts]]),
                     np.arange(len(strikes) + 2, dtype=float)) % 1.0


def _gait_pose(base: np.ndarray, time: np.ndarray, steps: list, Ts: float, n: int) -> np.ndarray:
    """Leg and arm swing from each leg's phase (0 at its heel strike), blended in while moving:
    legs and trunk from the learnt CMU stride where it ships, arms from a swing opposite the legs."""
    pose = np.repeat(base[None], n, 0).reshape(n, 21, 3).copy()
    for side, sign in (("left", 1.0), ("right", -1.0)):      # arms close to the trunk, elbows a little bent
        pose[:, J[f"{side}_shoulder"] - 1] = np.radians([0.0, 0.0, -78.0 * sign])
        pose[:, J[f"{side}_elbow"] - 1] = np.radians([0.0, -20.0 * sign, 0.0])
    moving = _smooth(np.minimum(time / Ts, (steps[-1][4] - time) / Ts + 0.5))
    for foot, name in ((0, "left"), (1, "right")):
        strikes = np.array([st[4] for st in steps if st[0] == foot and st[4] > 0] or [Ts])
        psi = _phase(time, strikes, Ts)
        hip = -7.5 + 17.5 * np.cos(2 * math.pi * (psi - 0.55))
        knee = 5 + 55 * np.exp(-((psi - 0.78) / 0.11) ** 2) + 12 * np.exp(-((psi - 0.12) / 0.08) ** 2)
        if learnt_cycle() is None:
            pose[:, J[f"{name}_hip"] - 1, 0] = np.radians(hip) * moving
            pose[:, J[f"{name}_knee"] - 1, 0] = np.radians(knee) * moving
        # the opposite arm swings with this leg: forward (-x about the hanging arm) as the leg swings forward
        other = "right" if name == "left" else "left"
        swing = np.radians(-15 * np.cos(2 * math.pi * (psi - 0.55))) * moving
        sh = J[f"{other}_shoulder"] - 1
        R = Rotation.from_euler("x", -swing[:, None]) * Rotation.from_rotvec(pose[:, sh])
        pose[:, sh] = R.as_rotvec()
    cycle = learnt_cycle()
    if cycle is not None:
        left = np.array([st[4] for st in steps if st[0] == 0 and st[4] > 0] or [Ts])
        u = _phase(time, left, Ts) * len(cycle)
        i0 = np.floor(u).astype(int) % len(cycle)
        w = (u - np.floor(u))[:, None, None]
        legs = (1 - w) * cycle[i0][:, LEARNT] + w * cycle[(i0 + 1) % len(cycle)][:, LEARNT]
        pose[:, LEARNT] = (1 - moving[:, None, None]) * pose[:, LEARNT] + moving[:, None, None] * legs
    return pose.reshape(n, 63)
