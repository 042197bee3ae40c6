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

Each returns {check, passed, value, detail}. The vocabulary (fields, types) is
`interact.checks.MOTION`, validated as a pose suite's is.
"""

from __future__ import annotations

from interact import tolerances
from interact.checks import MOTION as SPECS
from interact.checks import validate_checks
from interact.errors import InteractError
from interact.motion import metrics


def validate_motion_checks(checks: list, body=None, scene=None) -> None:
    """`interact.checks.validate_checks` for a motion suite."""
    validate_checks(checks, body, scene, kind="motion")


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


_CHECKS = {"steps_hold": _steps_hold, "metric": _metric, "path": _path, "hand_peaks": _hand_peaks, "lying": _lying,
           "relation": _relation, "rises": _rises}
__all__ = ["run_motion_checks", "validate_motion_checks", "SPECS"]
