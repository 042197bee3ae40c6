"""One vocabulary and validator for pose and motion suites (`interact.checks`)."""

import pytest

from interact.checks import MOTION, POSE, validate_checks
from interact.errors import InteractError


def test_both_kinds_are_checked_alike():
    validate_checks([{"check": "relation", "body_part": "buttocks", "object_part": "bench.seat", "within": 0.03}])
    validate_checks([{"check": "relation", "body_part": "buttocks", "object_part": "bench.seat", "at": "end"},
                     {"check": "path", "shape": "circle", "radius": [1, 3]}, {"check": "rises", "min": 0.5}],
                    kind="motion")
    for kind, bad, pattern in [
        ("pose", {"check": "teleport"}, r"check #0: unknown check 'teleport' \(known: distance, "),
        ("motion", {"check": "teleport"}, r"check #0: unknown check 'teleport' \(known: ends, hand_peaks, "),
        ("pose", {"check": "relation", "body_part": "hands"}, r"check #0 \(relation\): missing field\(s\) object_part"),
        ("motion", {"check": "hand_peaks", "count": 2.5}, r"`count` must be a whole number"),
        ("motion", {"check": "path", "shape": "circle", "radius": 2}, r"`radius` must be \[min, max\]"),
        ("motion", {"check": "lying", "at": "middle"}, r"`at` must be start or end"),
        ("motion", {"check": "rises"}, r"missing field\(s\) min"),
        ("pose", {"check": "near", "joints": "head", "part": "bed.mattress", "at": "end"}, r"unknown field\(s\) at"),
    ]:
        with pytest.raises(InteractError, match=pattern):
            validate_checks([bad], kind=kind)


def test_a_relation_has_the_same_fields_where_it_can_mean_the_same():
    assert {"body_part", "object_part", "within"} <= set(POSE["relation"].required) | set(POSE["relation"].optional)
    assert {"body_part", "object_part", "within"} <= set(MOTION["relation"].required) | set(MOTION["relation"].optional)


def test_a_motion_suite_with_a_misspelt_joint_fails_at_load(tmp_path):
    """A motion suite's joints are the SMPL joints: a misspelt one is a one-line error naming the check and
    the joint when the suite loads, not when it runs."""
    from interact.eval.suite import load_suite
    from interact.motion.checks import validate_motion_checks

    suite = tmp_path / "m.yaml"
    suite.write_text("kind: motion\nprompts:\n  - {scene: empty_room, text: sits down, checks: [{check: steps_hold}, "
                     "{check: lowers, joint: pelvsi, by: 0.3}]}\n")
    with pytest.raises(InteractError, match=r"prompts\[0\]: check #1 \(lowers\): unknown joint 'pelvsi'") as exc:
        load_suite(suite)
    assert "\n" not in str(exc.value)
    for bad in ({"check": "rises_above", "joint": "head", "over": "hed"}, {"check": "ends", "joint": "head", "below": "tail"},
                {"check": "hand_peaks", "count": 2, "hands": ["left_wrist", "right_wirst"]}):
        with pytest.raises(InteractError, match=r"check #0 \(\w+\): unknown joint"):
            validate_checks([bad], kind="motion")
        with pytest.raises(InteractError, match=r"check #0 \(\w+\): unknown joint"):
            validate_motion_checks([bad])
    validate_checks([{"check": "lowers", "joint": "pelvis", "by": 0.3}], kind="motion")
    validate_checks([{"check": "height", "joint": "pelvsi", "min": 0.3}])    # a pose suite's joints wait for its body
