"""Splitting motion sentences into steps: verbs from the table, counts, sides, objects, shapes."""

import pytest

from interact.errors import InteractError
from interact.motion.steps import split_steps, verb_table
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
