"""Prompt parsing over the built-in scenes: relations, posture, pose phrases, leftovers, warnings."""

import json

import pytest

from interact.body.parts_vocab import PART_NAMES, PLURAL
from interact.errors import InteractError
from interact.text.language.parse import Intent, parse

_SCENES: dict = {}


def scene(name):
    """Each built-in scene, loaded once per test session."""
    if name not in _SCENES:
        from interact.scene import Scene

        _SCENES[name] = Scene.load(name)
    return _SCENES[name]


def expand(pairs):
    """{(body, part)} with plural groups split into sides ("soles" -> left_sole, right_sole)."""
    out = set()
    for body, part in pairs:
        if body in PLURAL and PLURAL[body] not in ("arm", "leg") and f"left_{PLURAL[body]}" in PART_NAMES:
            out |= {(f"left_{PLURAL[body]}", part), (f"right_{PLURAL[body]}", part)}
        else:
            out.add((body, part))
    return out


def rels(intent: Intent):
    return expand(intent.relation_set())


B = lambda *names: {(n, p) for n, p in (x.split(" ") for x in names)}  # noqa: E731

# (prompt, scene, posture, relations {"body object.part"}) -- relations are compared exactly
CASES = [
    ("sitting and playing piano, hands on piano keys, feet flat on the ground", "piano_room", "sitting",
     B("buttocks bench.seat", "fingertips piano.keys", "soles floor.surface")),
    # playing implies sitting, and sitting at this piano means the bench
    ("fingers on the keyboard", "piano_room", "sitting", B("fingertips piano.keys", "buttocks bench.seat")),
    ("fingers resting on the keyboard", "piano_room", "sitting", B("fingertips piano.keys", "buttocks bench.seat")),
    ("seated at the piano with the right foot on the pedal", "piano_room", "sitting",
     B("buttocks bench.seat", "right_sole piano.pedals")),
    ("perched on the bench", "bench", "sitting", B("buttocks bench.seat")),
    ("stretched out on the bench", "bench", "lying", B("back bench.seat")),
    ("taking a seat on the bench with hands on the knees", "bench", "sitting", B("buttocks bench.seat")),
    ("pedalling the bicycle", "bike", "riding",
     B("buttocks bike.saddle", "left_hand bike.left_grip", "right_hand bike.right_grip",
       "left_sole bike.left_pedal", "right_sole bike.right_pedal")),
    ("riding the bike, hands on the handlebar", "bike", "riding",
     B("buttocks bike.saddle", "hands bike.handlebar", "left_sole bike.left_pedal", "right_sole bike.right_pedal")),
    # holding the bike's handlebar is its `hold` affordance, done standing
    ("gripping the handlebar with both hands", "bike", "standing", B("hands bike.handlebar", "soles floor.surface")),
    ("working out on the exercise bike", "recumbent_bike", "riding",
     B("buttocks bike.seat", "back bike.backrest", "left_hand bike.left_handle", "right_hand bike.right_handle",
       "left_sole bike.left_pedal", "right_sole bike.right_pedal")),
    ("paddling the canoe", "boat", "sitting", B("buttocks boat.seat", "hands boat.shaft")),
    ("sitting in the boat", "boat", "sitting", B("buttocks boat.seat")),
    ("walking across the bridge", "bridge", "walking", B("soles bridge.deck")),
    ("resting on the mattress", "bedroom", "lying", B("back bed.mattress", "head bed.pillow")),
    ("leaning against the wall with arms crossed", "bedroom", "leaning", B("back wall.surface", "soles floor.surface")),
    ("sitting on the couch", "living_room", "sitting", B("buttocks sofa.seat")),
    # "hands on the table" is the table's `lean` affordance: leaning, feet on the floor
    ("both hands on the table", "living_room", "leaning", B("hands table.top", "soles floor.surface")),
    ("leaning on the table with both palms", "living_room", "leaning", B("palms table.top", "soles floor.surface")),
    ("standing next to the bike holding the handlebar", "bike", "standing",
     B("left_hand bike.left_grip", "right_hand bike.right_grip", "soles floor.surface")),
    ("sitting on the sofa with the right arm on the armrest", "living_room", "sitting",
     B("buttocks sofa.seat", "right_forearm sofa.right_armrest")),
    ("standing on the right leg with arms out to the sides", "empty_room", "standing", B("right_sole floor.surface")),
    ("on all fours", "empty_room", None, set()),
    ("sleeping in the bed", "bedroom", "lying", B("back bed.mattress", "head bed.pillow")),
    ("a woman sits at the piano and plays", "piano_room", "sitting", B("buttocks bench.seat", "fingertips piano.keys")),
    ("kayaking", "boat", "sitting", B("buttocks boat.seat", "hands boat.shaft")),
    ("lying on his stomach on the bed", "bedroom", "lying", B("belly bed.mattress")),
    ("pushing against the wall with both hands", "bedroom", "standing", B("hands wall.surface", "soles floor.surface")),
    ("hands on the hips", "empty_room", None, set()),
    ("squatting", "empty_room", "squatting", B("soles floor.surface")),
    ("crouching down low", "empty_room", "squatting", B("soles floor.surface")),
    ("raising both hands above the head", "empty_room", None, set()),
    ("kneeling on one knee", "empty_room", "kneeling", set()),
    ("standing with the left hand on the wall", "bedroom", "standing",
     B("left_hand wall.surface", "soles floor.surface")),
    ("lying on the back", "empty_room", "lying", B("back floor.surface")),
]


# every prompt of the public suite (configs/suites/public.yaml): scene, prompt, posture, relations
SUITE = [
    ("piano_room", "sitting and playing piano, hands on piano keys, feet flat on the ground", "sitting",
     ["buttocks bench.seat", "fingertips piano.keys", "soles floor.surface"]),
    ("piano_room", "playing the piano", "sitting", ["buttocks bench.seat", "fingertips piano.keys"]),
    ("piano_room", "a person seated on the piano bench with fingers on the keyboard", "sitting",
     ["buttocks bench.seat", "fingertips piano.keys"]),
    # "at the piano" is where, not what the body rests on: the bench, and no hands on the keys
    ("piano_room", "sitting at the piano with the right foot on the pedal", "sitting",
     ["buttocks bench.seat", "right_sole piano.pedals"]),
    ("bench", "sitting on the bench", "sitting", ["buttocks bench.seat"]),
    ("bench", "sitting on the bench, leaning back against the backrest", "sitting",
     ["buttocks bench.seat", "back bench.backrest"]),
    ("bench", "lying on the bench", "lying", ["back bench.seat"]),
    ("bench", "standing on the bench", "standing", ["soles bench.seat"]),
    ("bike", "riding the bike", "riding", ["buttocks bike.saddle", "left_hand bike.left_grip", "right_hand bike.right_grip",
                                           "left_sole bike.left_pedal", "right_sole bike.right_pedal"]),
    ("bike", "cycling, hands on the handlebar", "riding",
     ["buttocks bike.saddle", "hands bike.handlebar", "left_sole bike.left_pedal", "right_sole bike.right_pedal"]),
    ("bike", "standing next to the bike holding the handlebar", "standing",
     ["left_hand bike.left_grip", "right_hand bike.right_grip", "soles floor.surface"]),
    # two compatible stated postures (riding, sitting): the more specific wins
    ("recumbent_bike", "riding a recumbent bike, sitting", "riding",  # compatible postures: the more specific
     ["buttocks bike.seat", "back bike.backrest", "left_hand bike.left_handle", "right_hand bike.right_handle",
      "left_sole bike.left_pedal", "right_sole bike.right_pedal"]),
    ("recumbent_bike", "pedalling the exercise bike", "riding",
     ["buttocks bike.seat", "back bike.backrest", "left_hand bike.left_handle", "right_hand bike.right_handle",
      "left_sole bike.left_pedal", "right_sole bike.right_pedal"]),
    # a bare "sitting" gives way to the boat's seat (not the floor)
    ("boat", "sitting and paddling a wooden boat, spreading arms", "sitting", ["buttocks boat.seat", "hands boat.shaft"]),
    ("boat", "sitting in the boat", "sitting", ["buttocks boat.seat"]),
    ("boat", "rowing the canoe with both hands on the paddle", "sitting", ["buttocks boat.seat", "hands boat.shaft"]),
    ("bridge", "walking on a bridge", "walking", ["soles bridge.deck"]),
    ("bridge", "standing on the bridge holding the railing with the right hand", "standing",
     ["soles bridge.deck", "right_hand bridge.right_railing"]),
    ("bridge", "leaning on the railing of the bridge", "leaning", ["soles bridge.deck", "hands bridge.right_railing"]),
    ("bedroom", "lying on the bed", "lying", ["back bed.mattress", "head bed.pillow"]),
    ("bedroom", "sitting on the edge of the bed", "sitting", ["buttocks bed.mattress"]),
    ("bedroom", "lying face down on the bed", "lying", ["belly bed.mattress"]),   # "face down" is no contact
    ("bedroom", "leaning against the wall", "leaning", ["back wall.surface", "soles floor.surface"]),
    ("living_room", "sitting on the sofa", "sitting", ["buttocks sofa.seat"]),
    ("living_room", "sitting on the couch with the right arm on the armrest", "sitting",
     ["buttocks sofa.seat", "right_forearm sofa.right_armrest"]),
    ("living_room", "lying on the sofa", "lying", ["back sofa.seat"]),
    ("living_room", "leaning on the coffee table with both hands", "leaning", ["hands table.top", "soles floor.surface"]),
    ("empty_room", "raising both hands above the head", None, []),
    ("empty_room", "squatting", "squatting", ["soles floor.surface"]),
    ("empty_room", "kneeling on one knee", "kneeling", []),
    ("empty_room", "standing with arms spread wide", "standing", ["soles floor.surface"]),
    ("empty_room", "lying on the back", "lying", ["back floor.surface"]),
    ("empty_room", "standing on the left leg", "standing", ["left_sole floor.surface"]),
    ("empty_room", "sitting on the floor", "sitting", ["buttocks floor.surface"]),
    ("empty_room", "walking", "walking", ["soles floor.surface"]),
]

# paraphrases (held out while the rules were written, kept as regressions)
PARAPHRASES = [
    ("piano_room", "a pianist playing at the keyboard", "sitting", ["fingertips piano.keys", "buttocks bench.seat"]),
    ("piano_room", "pressing the piano keys with both hands", "sitting", ["fingertips piano.keys", "buttocks bench.seat"]),
    ("piano_room", "standing in front of the piano", "standing", ["soles floor.surface"]),
    ("bench", "lying flat on his back on the bench", "lying", ["back bench.seat"]),
    ("bench", "seated on the park bench with his back against the backrest", "sitting",
     ["buttocks bench.seat", "back bench.backrest"]),
    ("bike", "a person rides a bike", "riding", ["buttocks bike.saddle", "left_hand bike.left_grip",
                                                 "right_hand bike.right_grip", "left_sole bike.left_pedal",
                                                 "right_sole bike.right_pedal"]),
    ("boat", "paddling the kayak", "sitting", ["buttocks boat.seat", "hands boat.shaft"]),
    ("boat", "sitting on the seat of the boat", "sitting", ["buttocks boat.seat"]),
    ("boat", "holding the paddle with both hands", "sitting", ["buttocks boat.seat", "hands boat.shaft"]),
    ("bridge", "walking along the bridge", "walking", ["soles bridge.deck"]),
    ("bridge", "crossing the bridge on foot", "walking", ["soles bridge.deck"]),   # "on foot" is an idiom
    ("bridge", "standing on the bridge with both hands on the railing", "standing",
     ["soles bridge.deck", "hands bridge.right_railing"]),
    ("bedroom", "lying on the bed face up", "lying", ["back bed.mattress", "head bed.pillow"]),
    ("bedroom", "standing with the back against the wall", "standing", ["back wall.surface", "soles floor.surface"]),
    ("living_room", "sitting on the coffee table", "sitting", ["buttocks table.top"]),
    ("empty_room", "down on one knee", "kneeling", []),
    ("empty_room", "sitting cross-legged on the floor", "sitting", ["buttocks floor.surface"]),
    ("bench", "sitting on the ground next to the bench", "sitting", ["buttocks floor.surface"]),   # "next to": a place
    ("boat", "sitting in the kayak", "sitting", ["buttocks boat.seat"]),
    ("living_room", "sitting on the couch, leaning back", "sitting", ["buttocks sofa.seat", "back sofa.backrest"]),
    ("empty_room", "lying face down on the floor", "lying", ["belly floor.surface"]),
    ("bedroom", "lying on the bed on her stomach", "lying", ["belly bed.mattress"]),
    ("living_room", "sitting at the table", "sitting", ["buttocks sofa.seat"]),   # at it, not on it
    ("piano_room", "standing at the piano", "standing", ["soles floor.surface"]),
    ("empty_room", "lying on the floor face down with arms stretched forward", "lying", ["belly floor.surface"]),
]


def _more_cases():
    seen = {(c[0], c[1]) for c in CASES}
    return [(t, sc, p, B(*r)) for sc, t, p, r in SUITE + PARAPHRASES if (t, sc) not in seen]


ALL_CASES = CASES + _more_cases()


def test_suite_prompts_are_listed():
    """The public suite and this list agree, so a new suite prompt gets its parse expectation here."""
    from interact.eval.suite import load_suite

    suite = load_suite("public")
    assert {(p.scene, p.text) for p in suite.prompts} == {(sc, t) for sc, t, _, _ in SUITE}


@pytest.mark.parametrize("prompt,scene_name,posture,expected", ALL_CASES, ids=[c[0][:40] for c in ALL_CASES])
def test_prompt(prompt, scene_name, posture, expected):
    s = scene(scene_name)
    intent = parse(prompt, s)
    assert intent.posture == posture, intent.to_dict()
    assert rels(intent) == expand(expected), intent.to_dict()
    parts = set(s.part_names())
    assert all(r.object_part in parts for r in intent.relations)      # never an invented object
    assert all(r.body_part in PART_NAMES for r in intent.relations)
    # the only warning allowed here: which of the empty room's four walls was taken
    assert all(w.startswith("'wall' could be any of") for w in intent.warnings), intent.warnings


def test_several_walls():
    intent = parse("standing with the left hand on the wall", scene("empty_room"))
    walls = [r.object_part for r in intent.relations if r.body_part == "left_hand"]
    assert len(walls) == 1 and walls[0].startswith("wall_") and walls[0].endswith(".surface")
    assert any("could be any of" in w for w in intent.warnings)
    intent = parse("leaning with the back against the south wall", scene("empty_room"))
    assert ("back", "wall_south.surface") in intent.relation_set() and not intent.warnings, intent.to_dict()


def test_composition_details():
    intent = parse("sitting and playing piano, hands on piano keys, feet flat on the ground", scene("piano_room"))
    assert ("piano", "play") in intent.affordances and ("bench", "sit") in intent.affordances
    keys = [r for r in intent.relations if r.object_part == "piano.keys"]
    assert keys and all(r.source == "explicit" and r.clause == "hands on piano keys" for r in keys)
    assert not intent.unknown


def test_pose_phrases_kept():
    intent = parse("leaning against the wall with arms crossed", scene("bedroom"))
    assert intent.pose_phrases == ["arms crossed"]
    intent = parse("raising both hands above the head", scene("empty_room"))
    assert intent.pose_phrases == ["raising both hands above the head"] and not intent.unknown
    intent = parse("kneeling on one knee", scene("empty_room"))
    assert intent.pose_phrases == ["kneeling on one knee"]
    intent = parse("squatting", scene("empty_room"))   # a posture clause is also a pose to score
    assert intent.pose_phrases == ["squatting"] and intent.posture == "squatting"
    intent = parse("perched on the bench", scene("bench"))   # ... but a clause about an object is not
    assert intent.pose_phrases == []
    intent = parse("taking a seat on the bench with hands on the knees", scene("bench"))
    assert intent.pose_phrases == ["hands on the knees"]


def test_contact_kind():
    intent = parse("gripping the handlebar with both hands", scene("bike"))
    assert [r.kind for r in intent.relations if r.object_part == "bike.handlebar"] == ["gripping"]
    intent = parse("leaning against the wall", scene("bedroom"))
    assert {r.kind for r in intent.relations if r.object_part == "wall.surface"} == {"against"}
    intent = parse("holding the railing with the right hand", scene("bridge"))
    assert [(r.body_part, r.kind) for r in intent.relations if "railing" in r.object_part] == [("right_hand", "gripping")]


@pytest.mark.parametrize("prompt,word,where,support", [("playing the guitar", "guitar", "piano_room", None),
                                                      ("sitting on a chair", "chair", "piano_room", "bench.seat"),
                                                      ("sitting on a stool", "stool", "bedroom", "bed.mattress"),
                                                      ("sitting on a chair", "chair", "empty_room", "floor.surface")])
def test_missing_object_warns(prompt, word, where, support):
    """The absent object is recorded and warned of; a posture the clause states still holds, on
    what the scene gives for it (said in a warning), never in the air."""
    intent = parse(prompt, scene(where))
    assert any(word in w and where in w for w in intent.warnings), intent.warnings
    assert [m["named"] for m in intent.missing] == [word]
    if support is None:
        assert not intent.relations and intent.unknown == [prompt]
        return
    assert intent.posture == "sitting" and not intent.unknown
    assert [(r.body_part, r.object_part) for r in intent.relations] == [("buttocks", support)]
    assert any(w.endswith(f"sitting on {support} instead") for w in intent.warnings), intent.warnings


def test_a_missing_object_is_recorded_once_and_each_clause_naming_it_warns():
    intent = parse("lying on the sofa with the head on the sofa", scene("bench"))
    assert [(m["named"], m["clause"]) for m in intent.missing] == [("sofa", "lying on the sofa")]
    assert sum("names 'sofa'" in w for w in intent.warnings) == 2, intent.warnings
    intent = parse("standing on the counter, then sitting on the counter", scene("bench"))
    assert [m["named"] for m in intent.missing] == ["counter"]
    assert sum("no counter found" in w for w in intent.warnings) == 2, intent.warnings
    intent = parse("sitting on the chair next to the chair", scene("bench"))
    assert len(intent.missing) == 1 and sum("names 'chair'" in w for w in intent.warnings) == 1, intent.warnings


def test_the_pose_score_is_the_optimisers_rules_included():
    """A walk the words say no more of scores as "walking", a hand on the head keeps the head up,
    "held wide" sets the hands apart; a prompt that asks nothing of the pose has no score."""
    assert parse("walking on a bridge", scene("bridge")).pose_score.phrases == ("walking",)
    ts = parse("standing with the right hand on the head", scene("empty_room")).pose_score
    assert {"right_hand_on_head", "head_upright"} <= {s.id for s in ts.posecodes}
    ts = parse("rowing the canoe with both hands on the paddle held wide", scene("boat")).pose_score
    assert [s.id for s in ts.posecodes] == ["hands_wide"]
    assert parse("sitting on the saddle", scene("bike")).pose_score is None


def test_the_contacts_a_posture_implies_are_the_parsers():
    """Seated with nothing said of the feet, they rest on the floor, unless the floor before the
    seat is covered (a boat's hull); kneeling on one knee rests on either knee and the other foot,
    two options of one group; the intent carries them for the optimiser."""
    def implied(prompt, where):
        return [(r.body_part, r.object_part, r.alternative) for r in parse(prompt, scene(where)).implied]

    assert implied("sitting on the bench", "bench") == [("soles", "floor.surface", None)]
    assert implied("sitting in the boat", "boat") == []
    assert implied("sitting on the bed with both feet on the floor", "bedroom") == []
    assert implied("kneeling on one knee", "empty_room") == [
        ("left_knee", "floor.surface", (0, 0)), ("right_sole", "floor.surface", (0, 0)),
        ("right_knee", "floor.surface", (0, 1)), ("left_sole", "floor.surface", (0, 1))]
    assert parse("sitting").implied == []   # on the bare floor itself
    d = json.loads(json.dumps(parse("sitting on the bench", scene("bench")).to_dict()))
    assert d["implied"][0]["clause"] == "(implied: seated feet rest on the floor)"


def test_unrelated_and_negated_are_not_relations():
    s = scene("piano_room")
    for prompt in ("looking at the piano", "the weather is nice today", "not touching the piano"):
        intent = parse(prompt, s)
        assert not intent.relations and intent.unknown == [prompt], intent.to_dict()
    assert any("negated" in w for w in parse("not touching the piano", s).warnings)


def test_no_scene_means_a_floor():
    intent = parse("standing on both legs, arms spread wide")
    assert intent.posture == "standing"
    assert rels(intent) == expand({("soles", "floor.surface")})
    assert "arms spread wide" in intent.pose_phrases
    # on one leg: which sole stays down is the pose score's, so no sole is required (as "one knee")
    intent = parse("standing on one leg, arms spread wide")
    assert intent.posture == "standing" and not intent.relations


def test_json_and_errors():
    intent = parse("perched on the bench", scene("bench"))
    d = json.loads(json.dumps(intent.to_dict()))
    assert d["posture"] == "sitting" and d["relations"][0]["object_part"] == "bench.seat"
    assert d["affordances"] == [{"object": "bench", "action": "sit"}]
    for bad in ("", "   ", None):
        with pytest.raises(InteractError):
            parse(bad, scene("bench"))
