"""The text score: prompt phrases -> posecodes (sides, negation, counts), losses, checks, drive to text."""

import pytest
import torch

from interact.text.pose.score import TextScore
from tests.text.text_poses import CANON, world_orient

# prompt -> the posecode the score must select (display id); most phrasings are not in the vocabulary
MATCH = {
    "raising both hands above the head": "arms_raised",
    "both arms up in the air": "arms_raised",
    "right hand raised over the head": "right_arm_raised",
    "squatting": "squatting",
    "crouching down low": "squatting",
    "arms spread wide": "arms_spread",
    "stretching the arms out to both sides": "arms_spread",
    "kneeling on one knee": "kneeling_on_left_knee|kneeling_on_right_knee",
    "down on the left knee": "kneeling_on_left_knee",
    "pointing forward with the right arm": "pointing_right",
    "points ahead with his left hand": "pointing_left",
    "standing on the right leg": "standing_on_right_leg",
    "balancing on his left foot": "standing_on_left_leg",
    "sitting": "sitting",
    "sitting down on a chair": "sitting",
    "hands on hips": "hands_on_hips",
    "with her hands resting on her hips": "hands_on_hips",
    "left hand on the hip": "left_hand_on_hip",
    "on all fours": "all_fours",
    "lying face down": "lying_on_front",
    "lying on his back": "lying_on_back",
    "lunging forward with the left leg": "lunging_left",
    "bending over": "bending_forward",
    "arms folded": "arms_crossed",
    "kneeling down": "kneeling",
    "lifting the right leg": "right_leg_raised",
    "feet wide apart": "feet_wide_apart",
    "clapping hands": "hands_together",
}


# paraphrases written after the vocabulary, none of them in it: the matching must generalise
HELDOUT = {
"hands up high above his head":"arms_raised","lifting both arms toward the sky":"arms_raised","hunched down in a low crouch":"squatting",
"arms stretched wide like an airplane":"arms_spread","arms held out horizontally to the sides":"arms_spread",
"kneels on one knee":"kneeling_on_left_knee|kneeling_on_right_knee","one knee on the ground":"kneeling_on_left_knee|kneeling_on_right_knee",
"right arm pointing straight ahead":"pointing_right","points forward with the right index finger":"pointing_right",
"balancing on the right foot":"standing_on_right_leg","standing on her right leg only":"standing_on_right_leg",
"seated on a bench":"sitting","sits on a stool":"sitting","fists on the hips":"hands_on_hips","hands placed on the waist":"hands_on_hips",
"crawling on hands and knees":"all_fours","lying flat on his stomach":"lying_on_front","lies on her back":"lying_on_back",
"bent forward at the waist":"bending_forward","arms crossed over the chest":"arms_crossed","kneels on both knees":"kneeling",
"raising the left knee":"left_knee_raised","legs spread far apart":"feet_wide_apart","palms pressed together":"hands_together",
"touching his toes":"touching_toes","left arm hanging loosely by the side":"left_arm_down","stepping into a lunge with the right leg":"lunging_right",
"standing tall":"standing","reaching up to the ceiling with the left hand":"left_arm_raised","hand on the chin thinking":"right_hand_near_face",
"sitting cross-legged on the floor":"sitting_on_ground","both hands behind the back":"left_hand_behind+right_hand_behind",
}


def test_heldout_paraphrases():
    from interact.text.pose.score import CONCEPTS, _words

    vocab = {" ".join(_words(p)) for _, _, ph in CONCEPTS.values() for p in ph}
    assert not [p for p in HELDOUT if " ".join(_words(p)) in vocab]
    hits = sum(e in [s.id for s in TextScore.from_phrases([p]).posecodes] for p, e in HELDOUT.items())
    assert hits / len(HELDOUT) >= 0.9, hits


@pytest.fixture(scope="module")
def canon(bodies):
    names = list(CANON)
    J = bodies.joints(torch.cat([CANON[n] for n in names]))
    return {n: J[i:i + 1] for i, n in enumerate(names)}


def test_prompt_phrases_select_posecodes():
    wrong = {}
    for prompt, expected in MATCH.items():
        ts = TextScore.from_phrases([prompt])
        got = [s.id for s in ts.posecodes]
        if expected not in got:
            wrong[prompt] = got
    assert len(MATCH) >= 20
    assert not wrong, wrong


def test_negation_sides_and_clauses():
    ts = TextScore.from_phrases(["standing on the left leg with the right leg raised, not bending forward"])
    ids = {(s.id, s.negated) for s in ts.posecodes}
    assert ("standing_on_left_leg", False) in ids and ("right_leg_raised", False) in ids
    assert ("bending_forward", True) in ids
    ts = TextScore.from_phrases(["on hands and knees"])  # one clause, not "hands" + "knees"
    assert [s.id for s in ts.posecodes] == ["all_fours"]


def test_contradictions_keep_the_strongest():
    ts = TextScore.from_phrases(["sitting", "standing up tall"])
    ids = [s.id for s in ts.posecodes]
    assert "sitting" in ids and "standing" not in ids
    ts = TextScore.from_phrases(["left knee bent", "the left leg perfectly straight"])
    assert len([s for s in ts.posecodes if s.id.startswith("left_knee")]) == 1


def test_unmatched_is_reported():
    ts = TextScore.from_phrases(["squatting", "reading the quarterly tax report"])
    assert [s.id for s in ts.posecodes] == ["squatting"]
    assert ts.unmatched == ["reading the quarterly tax report"]


def test_allowing_some_actions_selects_what_matching_with_only_those_would():
    """The parser matches the phrases once and keeps the actions it accepts: the score it then
    holds is the one the phrases would give with only those actions."""
    phrases = ["waving with the right hand", "talking on the phone", "squatting"]
    ts = TextScore.from_phrases(phrases)
    assert [a.action for a in ts.actions] == ["waving", "phone_call"]
    for allowed in (set(), {"waving"}):
        got, again = ts.allowing(allowed), TextScore.from_phrases(phrases, allowed=allowed)
        assert got.allowed == again.allowed == frozenset(allowed)
        assert [(s.ids, s.negated, s.similarity) for s in got.posecodes] == \
            [(s.ids, s.negated, s.similarity) for s in again.posecodes]
        assert got.unmatched == again.unmatched == ["talking on the phone"]
        assert [a.action for a in got.actions] == sorted(allowed)
    assert ts.allowing(None).posecodes == ts.posecodes


def test_loss_score_check(canon):
    ts = TextScore.from_phrases(["kneeling on the left knee", "arms hanging down"])
    J = torch.cat([canon["kneeling_on_left_knee"], canon["squatting"], canon["t_pose"]])
    loss, score = ts.loss(J), ts.score(J)
    assert loss.shape == score.shape == (3,)
    assert loss[0] < loss[1] and loss[0] < loss[2] and score[0] > 0.6 > score[1]
    rows = ts.check(J, index=0)
    assert [r["holds"] for r in rows] == [True, True]
    assert not all(r["holds"] for r in ts.check(J, index=1))
    assert {"id", "phrase", "matched", "similarity", "holds", "truth", "value", "text"} <= set(rows[0])


DRIVE = [
    ("raising both hands above the head", "arms_raised"),
    ("squatting", "squatting"),
    ("arms spread wide", "arms_spread"),
    ("kneeling on one knee", None),
    ("pointing forward with the right arm", "pointing_right"),
    ("standing on the right leg", "standing_on_right_leg"),
    ("sitting", "sitting"),
    ("hands on hips", "hands_on_hips"),
    ("lunging forward with the left leg", "lunging_left"),
    ("bending forward", "bending_forward"),
]


def test_drive_to_text(bodies):
    """From the rest pose (random headings), the score alone + an L2 prior reaches every prompt's posecodes."""
    from interact.text.pose import captioner, posecodes

    scores = [TextScore.from_phrases([p]) for p, _ in DRIVE]
    B = len(DRIVE)
    go = world_orient(torch.linspace(0.0, 6.0, B))
    bp = torch.zeros(B, 63, requires_grad=True)
    opt = torch.optim.Adam([bp], lr=0.08)
    for _ in range(80):
        J = bodies.joints(bp, go)
        loss = sum(s.loss(J[i:i + 1]).sum() for i, s in enumerate(scores)) + 0.01 * bp.pow(2).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()
    J = bodies.joints(bp.detach(), go)
    failed = {}
    for i, ((prompt, pid), s) in enumerate(zip(DRIVE, scores)):
        rows = s.check(J[i:i + 1])
        ok = rows and all(r["holds"] for r in rows)
        # limb by limb: the posecodes the prompt's posture is made of hold too
        if pid is not None:
            F_ = posecodes.Features(J[i:i + 1])
            clauses = posecodes.clauses(F_, pid)
            ok = ok and all(float(torch.sigmoid(c)) > 0.5 for c in clauses)
        if not ok:
            failed[prompt] = (rows, captioner.caption(J[i:i + 1]))
    assert len(DRIVE) >= 8
    assert not failed, failed
