"""A self-contact end to end: parsed, optimised as a contact between two surfaces of the body while
self-penetration stays penalised, verified on the final mesh, listed in the report's checks, and
measured by the suite's `self_contact` check."""

import pytest

from interact.errors import InteractError


@pytest.fixture(scope="module")
def result():
    from interact.optim import optimise

    return optimise("standing with the right hand on the left shoulder", "empty_room", config="fast", seed=0)


def test_the_touch_is_optimised_and_verified(result):
    report = result.report()
    [touch] = report["checks"]["self_contacts"]
    assert (touch["body_part"], touch["surface"], touch["apart"]) == ("right_hand", "left_shoulder", False)
    assert touch["holds"] and touch["distance"] <= 0.02
    assert report["metrics"]["self_penetration"] < 0.01          # touching, not passing through
    assert report["checks"]["total"] == (len(report["checks"]["relations"]) + len(report["checks"]["posecodes"])
                                         + len(report["checks"]["self_contacts"]) + 1)


def test_the_suite_check_measures_it(result):
    from interact.eval.checks import run_checks

    near, far, apart = run_checks([
        {"check": "self_contact", "body_part": "right_hand", "surface": "left_shoulder"},
        {"check": "self_contact", "body_part": "left_hand", "surface": "forehead"},
        {"check": "self_contact", "body_part": "left_foot", "surface": "right_knee", "apart": True},
    ], result)
    assert near["passed"] and near["value"] <= 0.02
    assert not far["passed"] and far["value"] > 0.1
    assert apart["passed"]
    with pytest.raises(InteractError, match="no surface 'elbow_of_doom'"):
        run_checks([{"check": "self_contact", "body_part": "right_hand", "surface": "elbow_of_doom"}], result)
