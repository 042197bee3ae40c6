"""Sentences as people write them: several clauses about one final state, references between
clauses, whole-body configurations in plain words, and what each clause was read as."""

from interact.text.language.parse import parse
from interact.text.pose.score import TextScore


def codes(intent) -> set[str]:
    ts = TextScore.from_phrases(intent.pose_phrases, allowed={a["action"] for a in intent.actions})
    return {i for sel in ts.posecodes for i in sel.ids}


def test_a_foot_lifted_off_the_ground_is_no_contact():
    it = parse("balancing on the left foot with the right foot lifted off the ground")
    assert {(r.body_part, r.object_part) for r in it.relations} == {("left_sole", "floor.surface")}
    assert {"standing_on_left_leg", "right_leg_raised"} <= codes(it)


def test_each_clause_states_the_final_state():
    it = parse("A person sits down and stretches out both legs, crosses his arms, and leans back.", "bench")
    got = codes(it)
    assert {"left_knee_straight", "right_knee_straight", "arms_crossed", "torso_lean_back"} <= got
    assert "sitting" not in got   # sitting's bent knees give way to the stretched-out legs
    assert ("buttocks", "bench.seat") in it.relation_set()


def test_them_is_the_body_parts_named_before():
    it = parse("a man sits down, raises his hands and places them on the back of his head", "bench")
    assert {(s.body_part, s.surface) for s in it.self_contacts} >= {("left_hand", "head"), ("right_hand", "head")}
    assert any(c["clause"] == "places the hands on the back of his head" for c in it.clauses)


def test_a_clause_going_on_about_the_subject_before():
    it = parse("both arms straight and symmetrically apart at the shoulders' level")
    assert "t_pose" in codes(it) and not it.self_contacts


def test_levels_are_not_touches():
    it = parse("he holds his arms at the height of his shoulders")
    assert not it.self_contacts
    assert {"left_hand_shoulder_height", "right_hand_shoulder_height"} <= codes(it)


def test_whole_body_configurations():
    assert "deep_bow" in codes(parse("a person takes a deep bow"))
    bow = parse("bowing forward with both hands on her thighs")
    assert {"bowing", "hands_on_thighs"} <= codes(bow) and bow.posture == "standing"
    lunge = parse("a wide lunge to the left")
    assert "side_lunge_left" in codes(lunge) and lunge.posture == "standing"
    assert "handstand" in codes(parse("a person performs a handstand"))
    assert "right_leg_crossed" in codes(parse("a person sits down and crosses the right leg over the left"))
    assert "arms_down" in codes(parse("the person sits and lets his hands hang down", "bench"))


def test_what_is_not_about_the_pose_asks_nothing():
    it = parse("The person is standing with the left knee bent. She is looking upfront. The arms are down.")
    assert not it.actions and not it.self_contacts and not it.unknown
    assert "left_knee_bent" in codes(it) and "arms_down" in codes(it)


def test_clauses_say_what_they_were_read_as():
    it = parse("sitting on the bench, hands on the knees, does a quadruple backflip", "bench")
    read = {c["clause"]: c["read_as"] for c in it.clauses}
    assert read["sitting on the bench"] == "affordance"
    assert read["does a quadruple backflip"] == "not understood"
