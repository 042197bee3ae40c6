"""Geometric checks on a motion's frames, for motion suites (`configs/suites/motions.yaml`).

Each check looks at the frames (joints, vertices, the scene), never at an objective term:

    {check: steps_hold}                                      every step's own checks hold
    {check: metric, metric: planted_skating_cm_s, max: 2.0}  a motion metric within bounds
    {check: path, shape: circle, clockwise: true, radius: [1, 3]}   the pelvis track of the walk
    {check: hand_peaks, hands: [left_wrist, right_wrist], count: 4}  times the hands rise above the head
    {check: lying, at: start}                                trunk horizontal on the first / last frame
    {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03, at: end}   (default within:
                                                             `tolerances.CONTACT`, as in a pose suite)
    {check: rises, min: 0.5}                                 the pelvis ends this much higher than it starts
    {check: moves, direction: backward, min: 0.5}            the pelvis's last-frame offset from its first, in
                                                             the first frame's facing (forward/backward/left/
                                                             right; `any`: the distance), within [min, max]
    {check: turns, min: 150, max: 210}                       the facing's change first to last frame (degrees,
                                                             + left), or its absolute value with `absolute: true`
    {check: leans, direction: forward, min: 30}              the trunk leans this far from vertical on some frame
    {check: rises_above, joint: left_ankle, over: right_knee, by: 0.0, count: 1}
                                                             times a joint rises above another (at least
                                                             `count`, at most `max`: `max: 0` never)
    {check: lowers, joint: pelvis, by: 0.3}                  a joint drops this much below its first height on
                                                             some frame
    {check: lifts, joint: left_ankle, by: 0.1}               ... or rises this much above it
    {check: ends, joint: right_wrist, below: right_shoulder, by: 0.1}   on the last frame, a joint lies this far
                                                             below (or `above`) another

Each returns {check, passed, value, detail}. The vocabulary (fields, types) is
`interact.checks.MOTION`, validated as a pose suite's is.
"""

from __future__ import annotations

import math

import numpy as np

from interact import tolerances
from interact.body.facing import across
from interact.checks import MOTION as SPECS
from interact.checks import validate_checks
from interact.errors import InteractError
from interact.motion import metrics
from interact.motion.keystates import J


def validate_motion_checks(checks: list) -> None:
    """`interact.checks.validate_checks` for a motion suite (its joints: the SMPL joints a motion's
    frames carry)."""
    validate_checks(checks, kind="motion")


def run_motion_checks(checks: list, motion) -> list[dict]:
    validate_motion_checks(checks)
    return [_CHECKS[c["check"]](c, motion) for c in checks]


def _out(c, passed, value, detail) -> dict:
    return {"check": c["check"], "passed": bool(passed), "value": value, "detail": detail}


def _steps_hold(c, m):
    failed = [s["text"] for s in m.step_reports if not s["holds"]]
    return _out(c, not failed, len(m.step_reports) - len(failed), "failed: " + "; ".join(failed) if failed
                else f"all {len(m.step_reports)} steps hold")


def _metric(c, m):
    v = m.metrics.get(c["metric"])
    if v is None:
        raise InteractError(f"motion metric {c['metric']!r} is not measured (metrics: {', '.join(sorted(m.metrics))})")
    ok = (c.get("min") is None or v >= c["min"]) and (c.get("max") is None or v <= c["max"])
    return _out(c, ok, v, f"{c['metric']} = {v} (want {c.get('min', '-inf')} .. {c.get('max', 'inf')})")


def _path(c, m):
    walks = [s for s in m.segments if s.kind == "locomotion"]
    if "step" in c:
        walks = [s for s in walks if s.step == c["step"]]
    if not walks:
        return _out(c, False, None, "no walking step")
    seg = max(walks, key=lambda s: s.end - s.start)
    xy = m.joints[seg.start:seg.end, 0, :2]
    ps = metrics.path_shape(xy, c["shape"], bool(c.get("clockwise", True)))
    ok = ps.get("holds", False)
    if c["shape"] == "circle":
        lo, hi = c.get("radius", [1.0, 3.0])
        ok = ok and lo <= ps["radius_m"] <= hi
        if "clockwise" in c:
            ok = ok and ps["clockwise"] == bool(c["clockwise"])
    return _out(c, ok, ps, f"pelvis track: {ps}")


def _hand_peaks(c, m):
    hands = tuple(c.get("hands") or ("left_wrist", "right_wrist"))
    n = metrics.hand_peaks(m.joints, hands)
    return _out(c, n == c["count"], n, f"{'+'.join(hands)} above the head {n} times (want {c['count']})")


def _lying(c, m):
    frame = 0 if c["at"] == "start" else len(m.joints) - 1
    ok = metrics.lying(m.joints[frame])
    return _out(c, ok, frame, f"trunk {'horizontal' if ok else 'not horizontal'} on frame {frame}")


def _relation(c, m):
    from interact.measure import relation_distance_sided

    frame = len(m.joints) - 1 if c.get("at", "end") == "end" else 0
    verts = m.vertices([frame])[0]
    d = relation_distance_sided(m.scene, m.body.parts, verts, c["body_part"], c["object_part"])
    within = float(c.get("within", tolerances.CONTACT))
    return _out(c, d <= within, round(float(d), 4), f"{c['body_part']} to {c['object_part']} {100 * d:.1f} cm on "
                                                    f"frame {frame} (within {100 * within:.0f})")


def _rises(c, m):
    z = m.joints[:, 0, 2]
    gain = float(z[-1] - z[0])
    return _out(c, gain >= c["min"], round(gain, 3), f"pelvis rises {gain:.2f} m (want >= {c['min']})")


def _frame_axes(joints: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The body's horizontal forward and left directions on each frame of `joints` (..., J, 3) (unit,
    (..., 2) each; `body.facing`)."""
    left = across(joints, J)[..., :2]
    left = left / np.maximum(np.linalg.norm(left, axis=-1, keepdims=True), 1e-9)
    return np.stack([left[..., 1], -left[..., 0]], -1), left


def _facing(joints: np.ndarray) -> float:
    f, _ = _frame_axes(joints)
    return math.atan2(f[1], f[0])


def _moves(c, m):
    fwd, left = _frame_axes(m.joints[0])
    d = m.joints[-1, 0, :2] - m.joints[0, 0, :2]
    value = {"forward": d @ fwd, "backward": -(d @ fwd), "left": d @ left, "right": -(d @ left),
             "any": np.linalg.norm(d)}[c["direction"]]
    value = round(float(value), 3)
    ok = value >= c.get("min", -math.inf) and value <= c.get("max", math.inf)
    return _out(c, ok, value, f"pelvis moved {value:.2f} m {c['direction']} (want {c.get('min', '-inf')} .. "
                              f"{c.get('max', 'inf')})")


def _turns(c, m):
    a = math.degrees(_facing(m.joints[-1]) - _facing(m.joints[0]))
    a = (a + 180.0) % 360.0 - 180.0
    if c.get("absolute"):
        a = abs(a)
    a = round(a, 1)
    ok = a >= c.get("min", -math.inf) and a <= c.get("max", math.inf)
    return _out(c, ok, a, f"facing turned {a:.0f} degrees (want {c.get('min', '-inf')} .. {c.get('max', 'inf')})")


def _leans(c, m):
    j = m.joints
    up = j[:, J["neck"]] - j[:, J["pelvis"]]
    up = up / np.linalg.norm(up, axis=1, keepdims=True)
    fwd, _ = _frame_axes(j)
    along = (up[:, :2] * fwd).sum(1) * (1 if c["direction"] == "forward" else -1)
    angle = np.degrees(np.arctan2(along, up[:, 2]))
    best = round(float(angle.max()), 1)
    return _out(c, best >= c["min"], best, f"trunk leans {best:.0f} degrees {c['direction']} at most (want >= {c['min']})")


def _rises_above(c, m):
    d = m.joints[:, J[c["joint"]], 2] - m.joints[:, J[c["over"]], 2] - float(c.get("by", 0.0))
    up = d > 0
    n = int(up[0]) + int(np.sum(up[1:] & ~up[:-1]))
    want, most = int(c.get("count", 1)), c.get("max")
    ok = n >= want and (most is None or n <= int(most))
    return _out(c, ok, n, f"{c['joint']} above {c['over']} {n} times (want {want} .. {'any' if most is None else most})")


def _lowers(c, m):
    z = m.joints[:, J[c["joint"]], 2]
    drop = round(float(z[0] - z.min()), 3)
    return _out(c, drop >= c["by"], drop, f"{c['joint']} drops {drop:.2f} m below its first height (want >= {c['by']})")


def _lifts(c, m):
    z = m.joints[:, J[c["joint"]], 2]
    gain = round(float(z.max() - z[0]), 3)
    return _out(c, gain >= c["by"], gain, f"{c['joint']} rises {gain:.2f} m above its first height (want >= {c['by']})")


def _ends(c, m):
    other = c.get("below") or c.get("above")
    d = float(m.joints[-1, J[c["joint"]], 2] - m.joints[-1, J[other], 2])
    by = float(c.get("by", 0.0))
    ok = d < -by if "below" in c else d > by
    rel = "below" if "below" in c else "above"
    return _out(c, ok, round(d, 3), f"last frame: {c['joint']} {100 * d:+.0f} cm over {other} (want {rel} by "
                                    f"{100 * by:.0f} cm)")


_CHECKS = {"steps_hold": _steps_hold, "metric": _metric, "path": _path, "hand_peaks": _hand_peaks, "lying": _lying,
           "relation": _relation, "rises": _rises, "moves": _moves, "turns": _turns, "leans": _leans,
           "rises_above": _rises_above, "lowers": _lowers, "lifts": _lifts, "ends": _ends}
__all__ = ["run_motion_checks", "validate_motion_checks", "SPECS"]
