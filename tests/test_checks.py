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
