"""Geometric checks on a result: what a suite prompt's body must satisfy (geometry, never the score).

    from interact.eval.checks import run_checks
    from interact.result import read_result
    result = read_result("out/piano")                      # or an `interact.optim.run.Result`
    run_checks([{"check": "feet_on", "part": "floor.surface", "within": 0.03}], result)
    # -> [{"check": "feet_on", "passed": True, "value": 0.004, "detail": "..."}]

The vocabulary (fields, types) is `interact.checks.POSE`, documented with defaults and units in
`configs/suites/README.md`; `CHECKS` maps each name to its function and `validate_checks` rejects
unknown names and bad fields with an `InteractError` naming the check. Distances are metres,
angles degrees, world frame +Z up. A `result` needs `vertices (V,3)`, `joints (J,3)`, `body` (`.joint_names`, `.parts`) and `scene`
(`.sdf`, `.part_sdf`, `.part_mesh`, `.part_names()`, `.floor_height`); `rows[0]` is not needed.
"""

from __future__ import annotations

import numpy as np

from interact import checks as vocabulary
from interact import measure, tolerances
from interact.body.facing import torso_axes
from interact.body.self_contact import surface, surface_gap
from interact.checks import POSE as SPECS
from interact.checks import angle_points, listed
from interact.errors import InteractError

# ---------------------------------------------------------------------------------------------
# shared pieces of the checks

class _Ctx:
    """Lazily computed quantities shared by a result's checks."""

    def __init__(self, result):
        self.r = result
        self.V = np.asarray(result.vertices, np.float64)
        self.J = np.asarray(result.joints, np.float64)
        self.index = {n: i for i, n in enumerate(result.body.joint_names)}
        self._scene_sdf = None

    def joint(self, name: str) -> np.ndarray:
        return self.J[self.index[name]]

    @property
    def scene_sdf(self) -> np.ndarray:
        if self._scene_sdf is None:
            self._scene_sdf = np.asarray(self.r.scene.sdf(self.V), np.float64)
        return self._scene_sdf

    @property
    def floor(self) -> float:
        z = getattr(self.r.scene, "floor_height", None)
        return 0.0 if z is None else float(z)

    def part_distance(self, body_part: str, object_part: str) -> float:
        """Closest approach (m, 0 when touching or inside) of a body part to an object part; a plural
        group of sided parts ("soles") counts its worst side: every side must touch."""
        return measure.relation_distance_sided(self.r.scene, self.r.body.parts, self.V, body_part, object_part)


def _result(name, passed, value, detail) -> dict:
    v = None if value is None else round(float(value), 4)
    return {"check": name, "passed": bool(passed), "value": v, "detail": detail}


def _in_range(v, lo, hi) -> bool:
    return (lo is None or v >= lo) and (hi is None or v <= hi)


def _range_text(lo, hi, unit="") -> str:
    if lo is not None and hi is not None:
        return f"in [{lo}, {hi}]{unit}"
    return f">= {lo}{unit}" if lo is not None else f"<= {hi}{unit}"


def _combine(vals: dict, any_: bool, ok) -> tuple[bool, str]:
    passed = [k for k, v in vals.items() if ok(v)]
    return (bool(passed) if any_ else len(passed) == len(vals)), ", ".join(f"{k} {v:.3f}" for k, v in vals.items())


# ---------------------------------------------------------------------------------------------
# the checks

def check_relation(c, x: _Ctx) -> dict:
    tol = c.get("within", tolerances.CONTACT)
    d = {p: x.part_distance(p, c["object_part"]) for p in listed(c["body_part"])}
    any_ = c.get("any", False)
    passed, text = _combine(d, any_, lambda v: v <= tol)
    value = min(d.values()) if any_ else max(d.values())
    return _result("relation", passed, value, f"{'any of ' if any_ and len(d) > 1 else ''}{text} m from "
                   f"{c['object_part']} (within {tol})")


def check_near(c, x: _Ctx) -> dict:
    tol = c.get("within", tolerances.NEAR)
    names = listed(c["joints"])
    sdf = np.asarray(x.r.scene.part_sdf(c["part"], np.stack([x.joint(j) for j in names])), np.float64)
    d = {j: max(float(v), 0.0) for j, v in zip(names, sdf)}
    any_ = c.get("any", False)
    passed, text = _combine(d, any_, lambda v: v <= tol)
    value = min(d.values()) if any_ else max(d.values())
    return _result("near", passed, value, f"joint distance to {c['part']}: {text} (within {tol})")


def check_pelvis_above(c, x: _Ctx) -> dict:
    joint = c.get("joint", "pelvis")
    p = x.joint(joint)
    mesh = x.r.scene.part_mesh(c["part"])
    top = float(mesh.vertices[:, 2].max())
    height = float(p[2] - top)
    problems = []
    if height <= 0:
        problems.append(f"{joint} {-height:.3f} m below the top of {c['part']}")
    if "max_height" in c and height > c["max_height"]:
        problems.append(f"{joint} {height:.3f} m above the top (max {c['max_height']})")
    outside = 0.0
    if c.get("within_footprint", True):
        outside = _outside_footprint(np.asarray(mesh.vertices)[:, :2], p[:2]) - c.get("margin", 0.0)
        if outside > 0:
            problems.append(f"{joint} {outside:.3f} m outside the footprint of {c['part']}")
    detail = "; ".join(problems) or f"{joint} {height:.3f} m above the top of {c['part']}, over its footprint"
    return _result("pelvis_above", not problems, height, detail)


def _outside_footprint(xy: np.ndarray, p: np.ndarray) -> float:
    """Distance (m) of point p outside the convex hull of 2-D points xy (0 inside)."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(xy)
    eq = hull.equations                       # n.x + d <= 0 inside
    s = eq[:, :2] @ p + eq[:, 2]
    if np.all(s <= 0):
        return 0.0
    pts = xy[hull.vertices]
    best = np.inf
    for a, b in zip(pts, np.roll(pts, -1, 0)):   # distance to the hull's edges (a handful)
        ab = b - a
        t = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-12), 0, 1)
        best = min(best, float(np.linalg.norm(a + t * ab - p)))
    return best


def _angle(a, b, c) -> float:
    u, v = a - b, c - b
    cos = np.dot(u, v) / max(np.linalg.norm(u) * np.linalg.norm(v), 1e-12)
    return float(np.degrees(np.arccos(np.clip(cos, -1, 1))))


def check_joint_angle(c, x: _Ctx) -> dict:
    lo, hi = c.get("min"), c.get("max")
    vals = {}
    for j in listed(c["joint"]):
        a, b, d = c["points"] if "points" in c else angle_points(j)
        vals[j] = _angle(x.joint(a), x.joint(b), x.joint(d))
    any_ = c.get("any", False)
    passed, _ = _combine(vals, any_, lambda v: _in_range(v, lo, hi))
    off = lambda v: max((lo - v) if lo is not None else 0.0, (v - hi) if hi is not None else 0.0, 0.0)  # noqa: E731
    value = (min if any_ else max)(vals.values(), key=off)   # the joint that decides
    text = ", ".join(f"{k} {v:.0f} deg" for k, v in vals.items())
    return _result("joint_angle", passed, value, f"{text} (want {'any ' if any_ else ''}{_range_text(lo, hi, ' deg')})")


def check_height(c, x: _Ctx) -> dict:
    by = c.get("by", 0.0)
    vals, problems = {}, []
    for j in listed(c["joint"]):
        z = float(x.joint(j)[2])
        bad = []
        if "above_joint" in c:
            dz = z - float(x.joint(c["above_joint"])[2])
            vals[j] = dz
            if dz < by:
                bad.append(f"{j} {dz:+.3f} m relative to {c['above_joint']} (want >= {by:+.3f})")
        if "below_joint" in c:
            dz = float(x.joint(c["below_joint"])[2]) - z
            vals.setdefault(j, dz)
            if dz < by:
                bad.append(f"{j} {-dz:+.3f} m relative to {c['below_joint']} (want <= {-by:+.3f})")
        h = z - x.floor
        vals.setdefault(j, h)
        if not _in_range(h, c.get("min"), c.get("max")):
            bad.append(f"{j} {h:.3f} m above the floor (want {_range_text(c.get('min'), c.get('max'), ' m')})")
        problems.append(bad)
    any_ = c.get("any", False)
    passed = any(not b for b in problems) if any_ else all(not b for b in problems)
    value = (max if any_ else min)(vals.values())
    detail = "; ".join(b for bs in problems for b in bs) or ", ".join(f"{k} {v:+.3f} m" for k, v in vals.items())
    return _result("height", passed, value, detail)


def check_distance(c, x: _Ctx) -> dict:
    a, b = listed(c["joints"])
    d = float(np.linalg.norm(x.joint(a) - x.joint(b)))
    lo, hi = c.get("min"), c.get("max")
    return _result("distance", _in_range(d, lo, hi), d, f"{a}-{b} {d:.3f} m (want {_range_text(lo, hi, ' m')})")


def check_torso(c, x: _Ctx) -> dict:
    tol = c.get("tolerance", tolerances.TORSO_DEG)
    up, fwd = torso_axes(x.J, x.index)
    tilt = float(np.degrees(np.arccos(np.clip(up[2], -1, 1))))   # 0 upright, 90 horizontal
    if c["orientation"] == "vertical":
        passed, value, text = tilt <= tol, tilt, f"torso {tilt:.0f} deg from vertical (want <= {tol})"
    else:
        off = abs(90.0 - tilt)
        passed, value, text = off <= tol, off, f"torso {off:.0f} deg from horizontal (want <= {tol})"
    if "facing" in c:
        want = 1.0 if c["facing"] == "up" else -1.0
        face = float(np.degrees(np.arccos(np.clip(want * fwd[2], -1, 1))))
        passed = passed and face <= tolerances.FACING_DEG
        text += f"; chest {face:.0f} deg from facing {c['facing']}"
    return _result("torso", passed, value, text)


def check_non_collision(c, x: _Ctx) -> dict:
    lo = c.get("min", tolerances.NON_COLLISION_MIN)
    nc = measure.non_collision(x.scene_sdf)
    return _result("non_collision", nc >= lo, nc, f"{nc:.4f} of vertices outside the scene (want >= {lo}); "
                   f"deepest {measure.deepest_penetration(x.scene_sdf):.3f} m")


def check_penetration(c, x: _Ctx) -> dict:
    hi = c.get("max", tolerances.PENETRATION_MAX)
    depth = float(measure.deepest_penetration(x.scene_sdf))
    return _result("penetration", depth <= hi, depth, f"deepest vertex {depth:.3f} m inside the scene (want <= {hi})")


def check_not_floating(c, x: _Ctx) -> dict:
    """Some vertex rests on a surface that lies below it (the SDF grows upwards there): a hand on a
    wall does not hold a body up."""
    tol = c.get("tolerance", tolerances.NEAR)
    sdf = x.scene_sdf
    near = np.flatnonzero(sdf <= tol)
    if near.size:
        h = 0.01
        p = x.V[near]
        grad_z = (np.asarray(x.r.scene.sdf(p + [0, 0, h]), np.float64)
                  - np.asarray(x.r.scene.sdf(p - [0, 0, h]), np.float64)) / (2 * h)
        supported = near[grad_z >= 0.5]
    else:
        supported = near
    gap = float(sdf[supported].min()) if supported.size else float(sdf.min())
    lowest = float(x.V[:, 2].min() - x.floor)
    if supported.size:
        return _result("not_floating", True, max(gap, 0.0),
                       f"{supported.size} vertices rest on a surface below them (within {tol} m)")
    return _result("not_floating", False, max(gap, 0.0),
                   f"no vertex within {tol} m of a surface below it; closest {max(gap, 0):.3f} m, lowest vertex "
                   f"{lowest:.3f} m above the floor")


def check_feet_on(c, x: _Ctx) -> dict:
    tol = c.get("within", tolerances.NEAR)
    d = {p: x.part_distance(p, c["part"]) for p in ("left_sole", "right_sole")}
    any_ = c.get("any", False)
    passed, text = _combine(d, any_, lambda v: v <= tol)
    value = min(d.values()) if any_ else max(d.values())
    either = ", either foot" if any_ else ""
    return _result("feet_on", passed, value, f"{text} m from {c['part']} (within {tol}{either})")


def check_self_contact(c, x: _Ctx) -> dict:
    """A body part resting on another surface of the body (`interact.body.self_contact.surface`
    names: forehead, left_knee, ...): the closest distance of their vertices on the mesh; with
    `apart: true`, the parts must stay farther than `within` (default `tolerances.APART`)."""
    apart = c.get("apart", False)
    tol = c.get("within", tolerances.APART if apart else tolerances.CONTACT)
    try:
        b = surface(x.r.body, c["surface"])
        d = {p: float(surface_gap(x.V, surface(x.r.body, p), b)) for p in listed(c["body_part"])}
    except KeyError as exc:
        raise InteractError(f"self_contact check: the body has no surface {exc.args[0]!r} "
                            f"(a body part, forehead, eyes, mouth, chin, crown, left_ear, left_hip, ...)") from None
    any_ = c.get("any", False)
    passed, text = _combine(d, any_, (lambda v: v > tol) if apart else (lambda v: v <= tol))
    value = min(d.values()) if any_ else max(d.values())
    return _result("self_contact", passed, value, f"{text} m from {c['surface']} "
                   f"({'beyond' if apart else 'within'} {tol})")


CHECKS = {
    "self_contact": check_self_contact,
    "relation": check_relation, "near": check_near, "pelvis_above": check_pelvis_above,
    "joint_angle": check_joint_angle, "height": check_height, "distance": check_distance, "torso": check_torso,
    "non_collision": check_non_collision, "penetration": check_penetration, "not_floating": check_not_floating,
    "feet_on": check_feet_on,
}


def validate_checks(checks, body=None, scene=None) -> None:
    """`interact.checks.validate_checks` for a pose suite."""
    vocabulary.validate_checks(checks, body, scene, kind="pose")


def run_checks(checks: list[dict], result) -> list[dict]:
    """Evaluate `checks` on `result`; one `{check, passed, value, detail}` per check, in order.
    Every check is validated against the result's body and scene first."""
    validate_checks(checks, getattr(result, "body", None), getattr(result, "scene", None))
    x = _Ctx(result)
    return [CHECKS[c["check"]](c, x) for c in checks]


__all__ = ["CHECKS", "SPECS", "run_checks", "validate_checks"]
