"""Splitting motion sentences into steps: verbs from the table, counts, sides, objects, shapes."""

import pytest

from interact.errors import InteractError
from interact.motion.steps import read_clauses, split_steps, verb_table
from interact.scene import Scene


@pytest.fixture(scope="module")
def room():
    return Scene.load("empty_room")


def test_seed_prompt_rise_circle_lie(room):
    steps = split_steps("the person rises from a laying position and walks in a clockwise circle, and then lays "
                        "back down the ground", room)
    assert [s.verb for s in steps] == ["stand_up", "walk", "lie_down"]
    assert steps[0].start == "lie_down"
    assert steps[1].shape == "circle" and steps[1].clockwise
    assert steps[2].object == "floor"


def test_counts_and_sides(room):
    jj, lunge = split_steps("a person does four jumping jacks then three front lunges", room)
    assert (jj.verb, jj.count, lunge.verb, lunge.count) == ("jumping_jack", 4, "lunge", 3)
    (wave,) = split_steps("a person waves his right hand repeatedly above his head", room)
    assert wave.verb == "wave" and wave.side == "right" and wave.count >= 4
    (wave,) = split_steps("waves the left hand three times", room)
    assert (wave.side, wave.count) == ("left", 3)
    (jog,) = split_steps("jogging in place", room)
    assert jog.verb == "in_place_jog"
    (circle,) = split_steps("walks in a counterclockwise circle", room)
    assert circle.shape == "circle" and not circle.clockwise


def test_objects_come_from_the_scene_and_carry_over():
    bench = Scene.load("bench")
    walk, sit = split_steps("walks to the bench and sits down", bench)
    assert (walk.verb, walk.object, sit.verb, sit.object) == ("walk", "bench", "sit_down", "bench")
    (off,) = split_steps("gets off the bicycle", Scene.load("bike"))
    assert off.verb == "stand_up" and off.object == "bike"
    stand, walk, play = split_steps("stands up from the bench, walks to the piano and starts playing",
                                    Scene.load("piano_room"))
    assert [s.verb for s in (stand, walk, play)] == ["stand_up", "walk", "play"]
    assert (stand.object, walk.object, play.object) == ("bench", "piano", "piano")


def test_bad_text_is_one_clear_error(room):
    with pytest.raises(InteractError, match="empty"):
        split_steps("  ", room)
    with pytest.raises(InteractError, match="no motion verb"):
        split_steps("a blue sky", room)


def test_every_table_verb_is_reachable_by_its_phrases():
    for verb, entry in verb_table().items():
        for phrase in entry["phrases"][:1]:
            steps = split_steps(phrase)
            assert steps[0].verb == verb, (verb, phrase)


def test_directions_goals_and_lengths(room):
    (back,) = split_steps("A person walks five steps backwards.", room)
    assert (back.verb, back.direction, back.strides) == ("walk", "backward", 5)
    left, right = split_steps("a person takes a step to the left and then one to the right", room)
    assert (left.direction, left.strides, right.verb, right.direction) == ("left", 1, "walk", "right")
    walk, turn, ret = split_steps("someone goes forward, turns around and goes back to the starting point", room)
    assert (walk.verb, turn.verb, turn.degrees, ret.verb, ret.goal) == ("walk", "turn", 180.0, "walk", "start")
    (push,) = split_steps("the man gets pushed from the front", room)
    assert (push.verb, push.direction) == ("stumble", "backward")
    (quarter,) = split_steps("turns 90 degrees to the right", room)
    assert quarter.degrees == -90.0
    steps = split_steps("walks back and forth twice", room)
    assert [s.goal for s in steps] == [None, "start", None, "start"]


def test_repetitions_start_states_and_weak_verbs(room):
    jump, again = split_steps("a person jumps and again", room)
    assert jump.verb == again.verb == "jump"
    (up,) = split_steps("A kneeling person stands up.", room)
    assert (up.verb, up.start) == ("stand_up", "kneel_down")
    (kneel,) = split_steps("a person goes down on his knees", room)
    assert kneel.verb == "kneel_down"          # "goes" walks only where nothing else is named
    (walk,) = split_steps("a human goes two steps", room)
    assert (walk.verb, walk.strides) == ("walk", 2)
    (wave,) = split_steps("waves with the left hand once", room)
    assert (wave.side, wave.count) == ("left", 1)
    raise_, lower = split_steps("briefly raises both hands and moves them back down", room)
    assert (raise_.verb, lower.verb) == ("raise_arms", "lower_arms")


def test_clauses_say_what_they_were_read_as():
    rows = read_clauses("a person walks forward slowly, then quickly, and juggles three balls")
    assert [r["read_as"] for r in rows] == ["step: walk", "modifier of the step before", None]
    assert [r["understood"] for r in rows] == [True, True, False]


def test_one_sided_cycles_leave_the_other_arm_down():
    """A waving (or throwing, punching...) hand moves; the other arm hangs below its shoulder."""
    from interact.body import BodyModel
    from interact.motion.keystates import J, Kinematics, table_pose

    k = Kinematics(BodyModel.default())
    for verb, entry in verb_table().items():
        if entry["kind"] != "cycle" or not entry.get("side"):
            continue
        for side, other in (("left", "right"), ("right", "left")):
            for key in entry["keys"]:
                p = k.neutral()
                p["body_pose"] = p["body_pose"].copy()
                p["body_pose"][:63] = table_pose(key["pose"], side)
                j = k.joints(p)
                assert j[J[f"{other}_wrist"], 2] < j[J[f"{other}_shoulder"], 2] - 0.1, (verb, side)


def test_both_hands_and_travelling_cycles(room):
    from interact.body import BodyModel
    from interact.motion.keystates import J, Kinematics, check_pose, table_pose

    (wave,) = split_steps("a human waves with both hands", room)
    assert wave.side == "both"
    k = Kinematics(BodyModel.default())
    p = k.neutral()
    key = wave.entry["keys"][0]
    p["body_pose"] = p["body_pose"].copy()
    p["body_pose"][:63] = table_pose(key["pose"], "both")
    j = k.joints(p)
    assert j[J["left_wrist"], 2] > j[J["head"], 2] and j[J["right_wrist"], 2] > j[J["head"], 2]
    rows = check_pose(j, key["checks"], "both")
    assert len(rows) == 2 and all(r["holds"] for r in rows)
    (jump,) = split_steps("a person jumps forward", room)
    assert (jump.verb, jump.direction) == ("jump", "forward")


def test_a_variant_of_a_verb_by_its_words(room):
    (low,) = split_steps("a person claps", room)
    (high,) = split_steps("a human claps his hands above his head", room)
    assert low.verb == high.verb == "clap" and high.entry["keys"] != low.entry["keys"]


def test_climbing_names_the_stairs_it_climbs():
    (up,) = split_steps("A person walks upstairs.", Scene.load("stairs"))
    assert (up.verb, up.object) == ("climb", "stairs")
