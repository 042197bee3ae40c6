"""Motion metrics, as the text-to-motion literature defines them.

- foot skating: the horizontal speed of a foot (its sole's centre) while it is within
  `tolerances.NEAR_SUPPORT` (5 cm) of its support (both frames), in cm/s, averaged over those frames; and the same over the frames
  the motion plans the foot as planted;
- penetration per frame: the deepest and mean depth of body vertices inside the scene (m), as
  `interact.measure.penetration` measures one body;
- jerk: the mean magnitude of the third derivative of the joints' positions (m/s^3);
- the root's path shape: a circle fitted to the pelvis track (radius, residual, turning sense,
  angle swept), a line's straightness, the distance to an object at the end;
- hand peaks: how many times both hands rise above the head (jumping jacks, waving).
"""

from __future__ import annotations

import math

import numpy as np

from interact import measure
from interact.motion.keystates import J
from interact.tolerances import NEAR_SUPPORT


def foot_skating(vertices: np.ndarray, body, fm, fps: int, planted: np.ndarray | None = None) -> dict:
    """vertices (T, V, 3). Returns cm/s over near-support frames and over planted frames, per foot and mean."""
    out = {}
    near_all, plant_all = [], []
    for f, side in enumerate(("left", "right")):
        sole = vertices[:, body.parts[f"{side}_sole"]]              # (T, S, 3)
        centre = sole[..., :2].mean(1)
        low = sole[..., 2].min(1)
        support = fm.height_at(centre)
        h = low - support
        speed = np.linalg.norm(np.diff(centre, axis=0), axis=1) * fps * 100.0   # cm/s
        near = (h[1:] < NEAR_SUPPORT) & (h[:-1] < NEAR_SUPPORT)
        near_all.append(speed[near])
        if planted is not None:
            p = planted[1:, f] & planted[:-1, f]
            plant_all.append(speed[p])
    near = np.concatenate(near_all) if near_all else np.zeros(0)
    out["foot_skating_cm_s"] = round(float(near.mean()), 3) if len(near) else 0.0
    if planted is not None:
        pl = np.concatenate(plant_all)
        out["planted_skating_cm_s"] = round(float(pl.mean()), 3) if len(pl) else 0.0
        out["planted_skating_p95_cm_s"] = round(float(np.percentile(pl, 95)), 3) if len(pl) else 0.0
    return out


def penetration(sdf: np.ndarray, per_max: np.ndarray | None = None) -> dict:
    """sdf (T, V) of the body's vertices against the scene; `per_max` (T,), each frame's deepest
    penetration, where the caller has it (`measure.deepest_penetration(sdf)`)."""
    depth = measure.penetration_depth(sdf)                                  # (T, V), 0 outside
    if per_max is None:
        per_max = depth.max(-1)
    inside = (np.asarray(sdf) < 0).sum(-1)
    # each frame's mean depth over its penetrating vertices (0 with none), as `measure.penetration`
    per_mean = (depth.sum(-1) / np.maximum(inside, 1).astype(depth.dtype)).astype(np.float64)
    return {"penetration_max_m": round(float(per_max.max()), 4), "penetration_frame_max_mean_m": round(float(per_max.mean()), 4),
            "penetration_mean_m": round(float(per_mean.mean()), 5), "worst_frame": int(per_max.argmax()),
            "per_frame_max_m": np.round(per_max, 4).tolist()}


def jerk(joints: np.ndarray, fps: int) -> float:
    """Mean |d^3 x / dt^3| of the body joints (m/s^3)."""
    if len(joints) < 4:
        return 0.0
    j3 = np.diff(joints[:, :22], n=3, axis=0) * fps ** 3
    return round(float(np.linalg.norm(j3, axis=-1).mean()), 3)


def fit_circle(xy: np.ndarray) -> dict:
    """Least-squares circle through points (N, 2): centre, radius, RMS residual, the angle swept
    (degrees, signed: negative = clockwise seen from above)."""
    A = np.column_stack([2 * xy, np.ones(len(xy))])
    b = (xy ** 2).sum(1)
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    c = sol[:2]
    r = math.sqrt(max(sol[2] + c @ c, 0.0))
    resid = np.linalg.norm(xy - c, axis=1) - r
    ang = np.unwrap(np.arctan2(xy[:, 1] - c[1], xy[:, 0] - c[0]))
    return {"centre": np.round(c, 3).tolist(), "radius_m": round(r, 3), "rms_m": round(float(np.sqrt((resid ** 2).mean())), 4),
            "swept_deg": round(float(np.degrees(ang[-1] - ang[0])), 1)}


def path_shape(xy: np.ndarray, shape: str | None, clockwise: bool = True) -> dict:
    """Does the pelvis track (N, 2) follow the stated shape?"""
    length = float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum())
    out = {"shape": shape, "length_m": round(length, 3)}
    if shape == "circle":
        c = fit_circle(xy)
        swept = c["swept_deg"]
        ok = (1.0 <= c["radius_m"] <= 3.0 and c["rms_m"] < 0.15 * c["radius_m"] and abs(swept) >= 300
              and (swept < 0) == clockwise)
        out.update(c, clockwise=swept < 0, holds=bool(ok))
    elif shape == "line":          # on the track smoothed over about a stride (the pelvis sways side to side)
        from scipy.ndimage import gaussian_filter1d

        sm = gaussian_filter1d(xy, sigma=min(10.0, len(xy) / 6 + 1e-6), axis=0, mode="nearest")
        chord = float(np.linalg.norm(sm[-1] - sm[0]))
        straight = chord / max(float(np.linalg.norm(np.diff(sm, axis=0), axis=1).sum()), 1e-6)
        out.update(straightness=round(straight, 3), holds=bool(straight > 0.9 and chord > 0.5))
    return out


def toward(xy: np.ndarray, target_xy: np.ndarray) -> dict:
    d0, d1 = (float(np.linalg.norm(p - target_xy)) for p in (xy[0], xy[-1]))
    return {"start_distance_m": round(d0, 3), "end_distance_m": round(d1, 3), "holds": bool(d1 < d0)}


def hand_peaks(joints: np.ndarray, hands=("left_wrist", "right_wrist"), margin: float = 0.05) -> int:
    """How many separate times the given hands all rise above the head (by `margin`)."""
    above = np.all([joints[:, J[h], 2] - joints[:, J["head"], 2] > margin for h in hands], axis=0)
    return int(np.sum(above[1:] & ~above[:-1]) + int(above[0]))


def lying(joints: np.ndarray) -> bool:
    """The trunk (pelvis to neck) within 25 degrees of horizontal."""
    up = joints[J["neck"]] - joints[J["pelvis"]]
    return bool(abs(up[2]) < math.sin(math.radians(25)) * np.linalg.norm(up))
