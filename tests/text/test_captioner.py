"""Rule captions: canonical poses are described in words, with variety, sides and determinism."""

import re

import pytest
import torch

from interact.text.pose import captioner, posecodes
from tests.text.text_poses import CANON


@pytest.fixture(scope="module")
def canon(bodies):
    names = list(CANON)
    J = bodies.joints(torch.cat([CANON[n] for n in names]))
    return {n: J[i:i + 1] for i, n in enumerate(names)}


@pytest.mark.parametrize("name,words", [
    ("standing", r"stand"),
    ("t_pose", r"T-pose|spread|out|sideways"),
    ("arms_raised", r"raised|overhead|above the head|up high|reach"),
    ("sitting", r"sit|seated"),
    ("squatting", r"squat|crouch"),
    ("kneeling", r"kneel|knees"),
    ("kneeling_on_left_knee", r"left knee"),
    ("standing_on_left_leg", r"left (leg|foot)"),
    ("pointing_right", r"right arm"),
    ("lunging_left", r"lunge|lunging"),
])
def test_caption_names_the_posture(canon, name, words):
    for seed in range(3):
        text = captioner.caption(canon[name], seed=seed)
        assert isinstance(text, str) and text.endswith(".")
        assert re.search(words, text), (name, text)


def test_describe_lists_what_holds(canon):
    rows = captioner.describe(canon["kneeling_on_left_knee"])
    ids = [r[0] for r in rows]
    assert ids[0] in {"kneeling_on_left_knee", "arms_down"} and "kneeling_on_left_knee" in ids
    assert "kneeling_on_right_knee" not in ids
    assert "left_knee_on_ground" in ids and "right_knee_on_ground" not in ids
    # exactly the posecodes whose truth clears the threshold, with their truths, postures first
    truth = posecodes.truth(canon["kneeling_on_left_knee"])[0]
    held = {posecodes.IDS[i]: float(t) for i, t in enumerate(truth) if t > captioner.HOLD}
    assert {r[0]: r[2] for r in rows} == pytest.approx(held)
    kinds = [posecodes.POSECODES[i].kind == "posture" for i in ids]
    assert kinds == sorted(kinds, reverse=True)
    assert all(text == posecodes.POSECODES[i].text or text in captioner.TABLE[i][0] for i, text, _ in rows)


def test_sides_are_right(canon):
    for seed in range(5):
        text = captioner.caption(canon["pointing_right"], seed=seed)
        assert "left arm points" not in text and "pointing forward with the left" not in text


def test_seeded_variety_and_batches(canon):
    J = torch.cat([canon["sitting"], canon["squatting"], canon["standing"]])
    a = captioner.caption(J, seed=1)
    assert isinstance(a, list) and len(a) == 3
    assert a == captioner.caption(J, seed=1)
    variants = {captioner.caption(canon["sitting"], seed=s) for s in range(8)}
    assert len(variants) >= 5
