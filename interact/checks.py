"""The check vocabulary of suites: every check a pose suite (`interact.eval.checks` runs them on a
result) or a motion suite (`interact.motion.checks`, on a motion's frames) may name, its fields and
their types, and the one validator for both.

    from interact.checks import validate_checks
    validate_checks([{"check": "feet_on", "part": "floor.surface"}], kind="pose", scene=scene)

A check is a mapping with a `check:` name and the fields its spec lists; every check accepts
`note:`. `validate_checks` raises an `InteractError` naming the first bad check: an unknown name, a
missing or unknown field, a wrong type, or (given a body / scene) a joint, body part or scene part
that does not exist; a motion suite's joints are checked against the SMPL joints without a body.
Defaults come from `interact.tolerances`; `configs/suites/README.md` documents the vocabulary.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from interact.body.skeleton import SMPL_JOINT
from interact.errors import InteractError

KINDS = ("pose", "motion")
_COMMON = {"check", "note"}

# angle triplets (a, joint, c): the angle at `joint` between the segments to a and to c
ANGLE_POINTS = {
    "knee": ("{s}_hip", "{s}_knee", "{s}_ankle"),
    "elbow": ("{s}_shoulder", "{s}_elbow", "{s}_wrist"),
    "hip": ("neck", "{s}_hip", "{s}_knee"),          # trunk-thigh: ~180 standing, ~90 sitting
    "shoulder": ("{s}_hip", "{s}_shoulder", "{s}_elbow"),   # ~0 arm down, 90 out, 180 raised
    "ankle": ("{s}_knee", "{s}_ankle", "{s}_foot"),
}


@dataclass
class Spec:
    required: dict            # field -> type name (a key of TYPES)
    optional: dict = field(default_factory=dict)


def _num(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _names(x) -> bool:
    return isinstance(x, str) or (isinstance(x, list) and x and all(isinstance(v, str) for v in x))


TYPES = {"num": (_num, "a number"), "names": (_names, "a name or a list of names"),
         "str": (lambda x: isinstance(x, str), "a string"), "bool": (lambda x: isinstance(x, bool), "true or false"),
         "int": (lambda x: isinstance(x, int) and not isinstance(x, bool), "a whole number"),
         "range": (lambda x: isinstance(x, list) and len(x) == 2 and all(map(_num, x)), "[min, max]")}

POSE = {
    "relation": Spec({"body_part": "names", "object_part": "str"}, {"within": "num", "any": "bool"}),
    "near": Spec({"joints": "names", "part": "str"}, {"within": "num", "any": "bool"}),
    "pelvis_above": Spec({"part": "str"}, {"joint": "str", "within_footprint": "bool", "margin": "num",
                                           "max_height": "num"}),
    "joint_angle": Spec({"joint": "names"}, {"min": "num", "max": "num", "any": "bool", "points": "names"}),
    "height": Spec({"joint": "names"}, {"above_joint": "str", "below_joint": "str", "by": "num", "min": "num",
                                        "max": "num", "any": "bool"}),
    "distance": Spec({"joints": "names"}, {"min": "num", "max": "num"}),
    "torso": Spec({"orientation": "str"}, {"tolerance": "num", "facing": "str"}),
    "non_collision": Spec({}, {"min": "num"}),
    "penetration": Spec({}, {"max": "num"}),
    "not_floating": Spec({}, {"tolerance": "num"}),
    "feet_on": Spec({"part": "str"}, {"within": "num", "any": "bool"}),
    "self_contact": Spec({"body_part": "names", "surface": "str"}, {"within": "num", "apart": "bool", "any": "bool"}),
}
MOTION = {
    "steps_hold": Spec({}),
    "metric": Spec({"metric": "str"}, {"min": "num", "max": "num"}),
    "path": Spec({"shape": "str"}, {"clockwise": "bool", "radius": "range", "step": "int"}),
    "hand_peaks": Spec({"count": "int"}, {"hands": "names"}),
    "lying": Spec({"at": "str"}),
    # `relation` means what it means in a pose suite (within `tolerances.CONTACT`), on one frame
    "relation": Spec({"body_part": "str", "object_part": "str"}, {"within": "num", "at": "str"}),
    "rises": Spec({"min": "num"}),
    "moves": Spec({"direction": "str"}, {"min": "num", "max": "num"}),
    "turns": Spec({}, {"min": "num", "max": "num", "absolute": "bool"}),
    "leans": Spec({"direction": "str", "min": "num"}),
    "rises_above": Spec({"joint": "str", "over": "str"}, {"by": "num", "count": "int", "max": "int"}),
    "lowers": Spec({"joint": "str", "by": "num"}),
    "lifts": Spec({"joint": "str", "by": "num"}),
    "ends": Spec({"joint": "str"}, {"below": "str", "above": "str", "by": "num"}),
}
DIRECTIONS = ("forward", "backward", "left", "right", "any")
SPECS = {"pose": POSE, "motion": MOTION}


def validate_checks(checks, body=None, scene=None, kind: str = "pose") -> None:
    """Raise `InteractError` naming the first bad check of a `kind` suite: unknown name, missing or
    unknown field, a wrong type, or (given `body` / `scene`) a joint, body part or scene part that
    does not exist. A motion suite's joints are checked against the SMPL body joints when no `body`
    is given (`interact.body.skeleton.SMPL_JOINT`, what a motion's frames carry)."""
    if not isinstance(checks, list):
        raise InteractError(f"checks must be a list of mappings, got {type(checks).__name__}")
    for k, c in enumerate(checks):
        _validate(c, k, SPECS[kind], body, scene)


def _validate(c, k, specs: dict, body, scene) -> None:
    if not isinstance(c, dict) or "check" not in c:
        raise InteractError(f"check #{k}: each check is a mapping with a `check:` name, got {c!r}")
    name = c["check"]
    if name not in specs:
        raise InteractError(f"check #{k}: unknown check {name!r} (known: {', '.join(sorted(specs))})")
    spec = specs[name]
    where = f"check #{k} ({name})"
    missing = [f for f in spec.required if f not in c]
    if missing:
        raise InteractError(f"{where}: missing field(s) {', '.join(missing)}")
    allowed = set(spec.required) | set(spec.optional) | _COMMON
    bad = sorted(set(c) - allowed)
    if bad:
        raise InteractError(f"{where}: unknown field(s) {', '.join(bad)} "
                            f"(allowed: {', '.join(sorted(allowed - _COMMON))})")
    for f, t in (spec.required | spec.optional).items():
        if f in c and not TYPES[t][0](c[f]):
            raise InteractError(f"{where}: `{f}` must be {TYPES[t][1]}, got {c[f]!r}")
    if "at" in c and c["at"] not in ("start", "end"):
        raise InteractError(f"{where}: `at` must be start or end, got {c['at']!r}")
    if specs is POSE:
        _validate_pose(c, name, where)
    else:
        _validate_motion(c, name, where)
    if body is not None or specs is MOTION:
        # a motion's frames carry the SMPL body joints whatever the body, so a motion suite's joints
        # are known without one
        joints = set(body.joint_names) if body is not None else set(SMPL_JOINT)
        for f in ("joint", "joints", "above_joint", "below_joint", "points", "hands", "over", "below", "above"):
            if f in c:
                for j in listed(c[f]):
                    if j not in joints:
                        raise InteractError(f"{where}: unknown joint {j!r} " + (
                            f"for body {getattr(body, 'name', '')}" if body is not None
                            else "(joints: pelvis, head, left_wrist, right_knee, ...; interact/body/skeleton.py)"))
    if body is not None:
        if "body_part" in c:
            for p in listed(c["body_part"]):
                if p not in body.parts:
                    raise InteractError(f"{where}: unknown body part {p!r} (see interact/body/parts_vocab.py)")
    if scene is not None:
        parts = set(scene.part_names())
        for f in ("object_part", "part"):
            if f in c and c[f] not in parts:
                raise InteractError(f"{where}: scene {scene.name} has no part {c[f]!r} "
                                    f"(parts: {', '.join(sorted(parts))})")


def _validate_pose(c, name, where) -> None:
    if name == "torso":
        if c["orientation"] not in ("horizontal", "vertical"):
            raise InteractError(f"{where}: `orientation` must be horizontal or vertical, got {c['orientation']!r}")
        if c.get("facing", "up") not in ("up", "down"):
            raise InteractError(f"{where}: `facing` must be up or down, got {c['facing']!r}")
    if name == "joint_angle":
        if "points" in c and (not isinstance(c["points"], list) or len(c["points"]) != 3):
            raise InteractError(f"{where}: `points` must list three joints [a, joint, c]")
        if "points" not in c:
            for j in listed(c["joint"]):
                if angle_points(j) is None:
                    raise InteractError(f"{where}: no angle is defined at {j!r}; use one of "
                                        f"{', '.join(f'left_/right_{t}' for t in ANGLE_POINTS)} or give `points`")
    if name == "height" and not any(f in c for f in ("above_joint", "below_joint", "min", "max")):
        raise InteractError(f"{where}: give above_joint, below_joint, min or max")
    if name == "distance" and len(listed(c["joints"])) != 2:
        raise InteractError(f"{where}: `joints` must name two joints")


def _validate_motion(c, name, where) -> None:
    if name == "moves" and c["direction"] not in DIRECTIONS:
        raise InteractError(f"{where}: `direction` must be one of {', '.join(DIRECTIONS)}, got {c['direction']!r}")
    if name == "leans" and c["direction"] not in ("forward", "backward"):
        raise InteractError(f"{where}: `direction` must be forward or backward, got {c['direction']!r}")
    if name == "ends" and ("below" in c) == ("above" in c):
        raise InteractError(f"{where}: give one of `below` or `above`")


def listed(x) -> list[str]:
    """A name or a list of names, as a list."""
    return [x] if isinstance(x, str) else list(x)


def angle_points(joint: str):
    """The (a, joint, c) joints whose angle at `joint` a `joint_angle` check measures, or None."""
    for s in ("left", "right"):
        if joint.startswith(s + "_") and joint[len(s) + 1:] in ANGLE_POINTS:
            return tuple(p.format(s=s) for p in ANGLE_POINTS[joint[len(s) + 1:]])
    return None
