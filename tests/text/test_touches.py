"""Self-contacts read off a mesh (text/pose/touches.py), and captions that say them."""

import pytest
import torch

from interact.body.self_contact import surface
from interact.text.pose import captioner, touches


@pytest.fixture(scope="module")
def body(bodies):
    if bodies.model is None:
        pytest.skip("the default body is not installed")
    return bodies.model


@pytest.fixture(scope="module")
def rest(body):
    with torch.no_grad():
        return body(body_pose=torch.zeros(1, 63)).vertices[0]


def _moved_onto(body, V, part, surf):
    """The rest mesh with `part`'s vertices shifted rigidly so its closest point lies on `surf`."""
    a, s = surface(body, part), surface(body, surf)
    d = torch.cdist(V[a], V[s])
    i, j = divmod(int(d.argmin()), d.shape[1])
    out = V.clone()
    out[a] += V[s[j]] - V[a[i]]
    return out


def test_gaps_are_the_surfaces_closest_distance(body, rest):
    """The sampled gap is never below the exact closest distance of the two full surfaces, and
    near contact within a sample's spacing of it."""
    V = _moved_onto(body, rest, "right_hand", "left_knee")
    V[surface(body, "right_hand")] += torch.tensor([0.0, 0.0, 0.03])
    pairs = [("right_hand", "left_knee"), ("left_hand", "chest"), ("right_foot", "left_thigh")]
    g = touches.gaps(body, V, pairs)[0]
    for k, (p, s) in enumerate(pairs):
        exact = float(torch.cdist(V[surface(body, p)], V[surface(body, s)]).min())
        slack = 0.012 if exact < 0.1 else 0.05
        assert exact - 1e-6 <= float(g[k]) <= exact + slack, (p, s, exact, float(g[k]))


def test_a_surface_the_model_lacks_never_touches(body, rest, monkeypatch):
    """A body whose segmentation has no vertices for a surface (a model with an unusual mesh):
    that pair's gap is infinite, the others are read as before."""
    real = touches.surface
    monkeypatch.setattr(touches, "surface", lambda model, name: real(model, name)[:0] if name == "chin" else
                        real(model, name))
    pairs = (("right_hand", "chin"), ("left_hand", "chest"), ("chin", "right_knee"))
    on_chin = _moved_onto(body, rest, "right_hand", "chin")
    g = touches.gaps(body, on_chin, pairs)[0]
    assert torch.isinf(g[0]) and torch.isinf(g[2]) and torch.isfinite(g[1])
    assert touches.detect(body, on_chin, pairs) == [[]]
    body.__dict__["_touch_samples"].pop(pairs)


def test_detect_finds_a_touch_and_nothing_at_rest(body, rest):
    assert touches.detect(body, rest) == [[]]
    on_chin = _moved_onto(body, rest, "right_hand", "chin")
    found = touches.detect(body, on_chin)[0]
    assert ("right_hand", "chin") in found and all(p == "right_hand" for p, _ in found)
    both = _moved_onto(body, on_chin, "left_foot", "right_knee")
    assert {("right_hand", "chin"), ("left_foot", "right_knee")} <= set(touches.detect(body, both)[0])


def test_every_action_touch_can_be_detected():
    """The candidates cover every touch of the action library (so a caption can name any action)."""
    from interact.text.pose.actions import SIDES, load

    need = {t for a in load().values() for s in SIDES for t in a.resolve(s)[1]}
    assert need <= set(touches.CANDIDATES)


def test_action_named_only_when_posecodes_and_touches_hold():
    held = {"right_elbow_bent": 0.9, "left_arm_down": 0.9}
    assert ("saluting", "right") in captioner.performed_actions(held, [("right_hand", "forehead")])
    assert "saluting" not in [n for n, _ in captioner.performed_actions(held, [])]
    assert "saluting" not in [n for n, _ in captioner.performed_actions({"right_elbow_bent": 0.9}, [("right_hand", "forehead")])]


def test_caption_says_the_touch_and_the_action(bodies):
    import random

    from interact.text.pose.actions import load

    J = bodies.joints(torch.zeros(1, 63))
    assert captioner.caption(J, seed=3) == captioner.caption(J, seed=3, touches=None)   # without touches: as before
    cap = captioner.caption(J, seed=3, touches=[[("right_hand", "chin")]])
    assert "right hand" in cap and "chin" in cap, cap
    held = {"right_elbow_bent": 0.9, "right_hand_near_face": 0.9}
    chin = [("right_hand", "chin")]
    assert captioner.performed_actions(held, chin)[0] == ("thinking", "right")
    caps = [captioner._caption_one(held, random.Random(k), 5, chin) for k in range(10)]
    assert sum(any(p in c for p in load()["thinking"].phrases) for c in caps) >= 6, caps
    caps = [captioner._caption_one(held, random.Random(k), 5, chin, {"thinking": ["lost in thought"]}) for k in range(10)]
    assert sum("poses, lost in thought" in c for c in caps) >= 6, caps
    assert not any("lost in thought" in c for c in [captioner._caption_one(held, random.Random(k), 5, []) for k in range(10)])


def test_both_sides_merge(bodies):
    J = bodies.joints(torch.zeros(1, 63))
    for pair in ([("left_hand", "left_knee"), ("right_hand", "right_knee")],
                 [("right_hand", "right_knee"), ("left_hand", "left_knee")]):   # either closest first
        cap = captioner.caption(J, seed=1, touches=[pair])
        assert "knees" in cap and "left hand" not in cap and "right hand" not in cap, cap


def test_region_keeps_the_closest_touch_per_region():
    assert touches.region("right_hand", "chin") == touches.region("right_hand", "mouth")
    assert touches.region("right_hand", "left_knee") != touches.region("right_hand", "right_knee")
    assert all(touches.phrases(p, s) for p, s in touches.CANDIDATES)


def test_heldout_touch_paraphrases_parse():
    """Self-contact paraphrases written before any result was seen (tests/text/touch_paraphrases.py):
    11 of 22 on first sight, 21 of 22 after the parser's rules were made general (the instrument
    after "with" acts, "the back of the neck" is the neck, "away from" keeps apart, kneecap/ankle).
    A part counts with its family's others (a palm is a hand)."""
    from interact.body.parts_vocab import family
    from interact.text.language.parse import parse
    from tests.text.touch_paraphrases import HELDOUT_TOUCHES

    def same(a, b):
        return a == b or (a.split("_")[0] == b.split("_")[0] and family(a) == family(b))

    missed = []
    for prompt, expected in HELDOUT_TOUCHES.items():
        got = {(c.body_part, c.surface, c.apart) for c in parse(prompt, "empty_room").self_contacts}
        if not all(any(same(p, gp) and gs in opts and ga == apart for gp, gs, ga in got) for p, opts, apart in expected):
            missed.append((prompt, sorted(got)))
    assert len(HELDOUT_TOUCHES) - len(missed) >= 20, missed
    # nothing extra: a clause that states its own contact gets no action's other touches
    assert {(c.body_part, c.surface) for c in parse("right foot propped against the left thigh", "empty_room").self_contacts} \
        == {("right_foot", "left_thigh")}
    assert {(c.body_part, c.surface) for c in parse("gripping the left shoulder with the right hand", "empty_room").self_contacts} \
        == {("right_hand", "left_shoulder")}


def test_caption_body_reads_the_mesh(body, rest):
    on_chin = _moved_onto(body, rest, "right_hand", "chin")
    J = body(body_pose=torch.zeros(1, 63)).joints[0]
    assert "chin" in captioner.caption_body(body, J, on_chin) or "mouth" in captioner.caption_body(body, J, on_chin)
    assert "right hand" not in captioner.caption_body(body, J, rest)
