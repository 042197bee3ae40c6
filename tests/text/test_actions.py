"""The action library and self-contacts in words: every action's phrasings, held-out paraphrases,
self-contacts with sides, negation and counts, props, modifiers, and what is not understood."""

import pytest

from interact.errors import InteractError
from interact.text.language.parse import parse
from interact.text.pose.actions import load
from interact.text.pose.score import TextScore
from tests.text.action_paraphrases import HELDOUT

ACTIONS = load()


def test_library_is_data_and_checked():
    assert len(ACTIONS) >= 60
    for a in ACTIONS.values():
        assert len(a.phrases) >= 3, a.name
        ids, touches = a.resolve()
        assert ids or touches, a.name


@pytest.mark.parametrize("name", sorted(ACTIONS))
def test_every_phrasing_selects_its_action(name):
    """Each listed phrasing selects its action, with the action's posecodes and touches."""
    a = ACTIONS[name]
    ids, touches = a.resolve()
    for phrase in a.phrases:
        ts = TextScore.from_phrases([phrase])
        assert [m.action for m in ts.actions] == [name], (phrase, [m.action for m in ts.actions])
        assert set(ids) <= {s.id for s in ts.posecodes} | {"hands_wide"}, phrase
        assert set(touches) == {(b, s) for b, s, _ in ts.touches}, phrase


def test_heldout_paraphrases_reach_their_action():
    """Paraphrases written before any result was seen (one per action), through the parser: 59 of 68
    on the last measurement (53 of 68 at first sight)."""
    hits = {p: a in [x["action"] for x in parse(p, "empty_room").actions] for p, a in HELDOUT.items()}
    assert len(HELDOUT) == len(ACTIONS)
    assert sum(hits.values()) >= 56, [p for p, ok in hits.items() if not ok]


def touches(prompt, scene="empty_room"):
    return {(c.body_part, c.surface, c.apart) for c in parse(prompt, scene).self_contacts}


@pytest.mark.parametrize("prompt,expected", [
    ("hands on the knees", {("left_hand", "left_knee", False), ("right_hand", "right_knee", False)}),
    ("right hand on the left knee", {("right_hand", "left_knee", False)}),
    ("left hand on the forehead", {("left_hand", "forehead", False)}),
    ("covering the eyes with both hands", {("left_hand", "eyes", False), ("right_hand", "eyes", False)}),
    ("right foot on the other knee", {("right_foot", "left_knee", False)}),
    ("left hand holding the other elbow", {("left_hand", "right_elbow", False)}),
    ("knee to the chest", {("right_knee", "chest", False)}),
    ("one hand on the head", {("right_hand", "head", False)}),
    ("two hands on the belly", {("left_hand", "belly", False), ("right_hand", "belly", False)}),
    ("not touching the face", {("right_hand", "face", True)}),
    ("palms pressed together", {("left_palm", "right_palm", False)}),
    ("hands on the hips", {("left_hand", "left_hip", False), ("right_hand", "right_hip", False)}),
    ("hand over the mouth", {("right_hand", "mouth", False)}),
    ("chin resting on the left hand", {("left_hand", "chin", False)}),
    ("left hand on the neck", {("left_hand", "neck", False)}),
    ("right hand on the left shoulder", {("right_hand", "left_shoulder", False)}),
    ("hands on the thighs", {("left_hand", "left_thigh", False), ("right_hand", "right_thigh", False)}),
    ("left hand touching the right shin", {("left_hand", "right_shin", False)}),
    ("right hand holding the left foot", {("right_hand", "left_foot", False)}),
    ("hands behind the back", {("left_hand", "back", False), ("right_hand", "back", False)}),
    ("right hand on the left hand", {("right_hand", "left_hand", False)}),
    ("left foot on the right thigh", {("left_foot", "right_thigh", False)}),
    ("right hand cupping the left ear", {("right_hand", "left_ear", False)}),
])
def test_self_contacts_in_words(prompt, expected):
    assert expected <= touches(prompt), touches(prompt)


def test_words_that_touch_nothing():
    assert touches("on hands and knees") == set()
    assert touches("arms crossed") == set()
    assert not {t for t in touches("palms together in front of the chest") if t[1] == "chest"}


def test_props_are_held_not_looked_for():
    intent = parse("talking on a phone held to the right ear", "empty_room")
    assert intent.props == ["phone: held object, not in the scene"]
    assert not any("no such object" in w for w in intent.warnings)
    assert [a["action"] for a in intent.actions] == ["phone_call"]
    assert ("right_hand", "right_ear", False) in {(c.body_part, c.surface, c.apart) for c in intent.self_contacts}
    # a scene object the scene lacks is still an error to report
    intent = parse("rowing the boat with both hands on the paddle", "empty_room")
    assert any("names 'boat'" in w and "no such object" in w for w in intent.warnings)


def test_an_action_explains_its_words():
    intent = parse("standing in the yoga tree pose", "empty_room")
    assert [a["action"] for a in intent.actions] == ["tree_pose"] and intent.posture == "standing"
    assert not any("tree" in w for w in intent.warnings)


def test_the_subject_of_a_verb_matters():
    """The hands rest; the body stands (a modifier on the hands must not move the body off its feet)."""
    intent = parse("standing at the table with both hands resting on its top", "living_room")
    assert intent.posture == "standing"
    assert {(r.body_part, r.object_part) for r in intent.relations} >= {("hands", "table.top"), ("soles", "floor.surface")}


def test_modifiers_change_posecodes():
    intent = parse("rowing the boat with the paddle held wide", "boat")
    assert [p["id"] for p in intent.posecodes] == ["hands_wide"]
    assert [p["id"] for p in parse("rowing the boat with both hands on the paddle", "boat").posecodes] == []
    assert {s.id for s in TextScore.from_phrases(["knees fully bent"]).posecodes} == {"left_knee_fully_bent+right_knee_fully_bent"}
    assert {s.id for s in TextScore.from_phrases(["knees bent"]).posecodes} == {"left_knee_bent+right_knee_bent"}
    assert "hands_wide" in {s.id for s in TextScore.from_phrases(["carrying a box held wide"]).posecodes}


def test_unknown_clauses_get_the_nearest_actions():
    intent = parse("doing a cartwheel", "empty_room")
    assert list(intent.suggestions) == ["doing a cartwheel"] and len(intent.suggestions["doing a cartwheel"]) == 3
    assert all(n in ACTIONS for n in intent.suggestions["doing a cartwheel"])
    assert any("nearest known actions" in w for w in intent.warnings)


def test_a_bad_library_entry_is_one_clear_error(tmp_path, monkeypatch):
    from interact.text.pose import actions

    bad = tmp_path / "actions.yaml"
    bad.write_text("waving:\n  phrases: [waving]\n  posecodes: [left_arm_flapping]\n")
    monkeypatch.setattr(actions, "LIBRARY", bad)
    actions.load.cache_clear()
    try:
        with pytest.raises(InteractError, match="left_arm_flapping"):
            actions.load()
    finally:
        monkeypatch.undo()
        actions.load.cache_clear()
