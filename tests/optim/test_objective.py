"""Contact terms: fingertips touch finger by finger (the thumb free), contacts on a part's face
count on the face and not on its edge, parts meant to touch rest on surfaces (a 1 mm margin, not 4),
and self-penetration is one of the reported terms."""

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.optim.config import OptimConfig
from interact.optim.objective import TOUCH_MARGIN, Objective, contact_distance
from interact.optim.problem import Problem
from interact.scene import Scene
from interact.text.parse import parse

PIANO = "sitting and playing piano, hands on piano keys, feet flat on the ground"


@pytest.fixture(scope="module")
def piano():
    scene = Scene.load("piano_room")
    body = BodyModel.default()
    return Problem(parse(PIANO, scene), scene, body)


def _target(problem, body_part):
    return next(t for t in problem.targets if t.body_part == body_part)


def test_fingertips_touch_finger_by_finger_without_the_thumb(piano):
    t = _target(piano, "left_fingertips")
    names = piano.body.joint_names
    dominant = piano.body.weights.argmax(1).numpy()
    assert len(t.groups) == 4
    drivers = {names[int(np.bincount(dominant[g]).argmax())] for g in t.groups}
    assert drivers == {"left_index3", "left_middle3", "left_ring3", "left_pinky3"}
    assert all(np.isin(g, t.vertex_ids).all() for g in t.groups)
    assert _target(piano, "buttocks").groups is None         # other parts touch as a whole


def test_touching_the_keys_means_their_top_not_their_front_edge(piano):
    t = _target(piano, "left_fingertips")
    assert t.normal is not None and float(t.normal[2]) > 0.99   # the keys are touched from above
    lo, hi = piano.scene.part_mesh("piano.keys").bounds
    centre = 0.5 * (lo + hi)
    on_top = torch.tensor([[[centre[0], centre[1], hi[2]]]], dtype=torch.float32)
    front = np.argmax([abs(lo[1]), abs(hi[1])])                 # the edge facing the player (+y here)
    edge_y = hi[1] if front == 1 else lo[1]
    on_edge = torch.tensor([[[centre[0], edge_y + 0.002, centre[2]]]], dtype=torch.float32)
    assert float(t.grid(on_edge).abs()) < 0.005                 # the SDF alone calls both touching
    assert float(contact_distance(t, on_top)) < 0.002
    assert float(contact_distance(t, on_edge)) > 0.004


def test_parts_meant_to_touch_have_a_hair_of_penetration_margin(piano):
    cfg = OptimConfig()
    obj = Objective(piano, cfg, None)
    margin = obj.margin.numpy()
    hand = piano.body.parts["left_hand"]
    assert np.all(margin[hand] == TOUCH_MARGIN) and np.all(margin[piano.body.parts["buttocks"]] == TOUCH_MARGIN)
    assert TOUCH_MARGIN < cfg.penetration_margin
    assert np.all(margin[piano.body.parts["head"]] == cfg.penetration_margin)


def test_self_penetration_is_a_reported_term(piano):
    obj = Objective(piano, OptimConfig(), None)
    shaped = piano.body.shaped()
    from interact.optim.candidates import initial_candidates
    from interact.optim.solver import _evaluate

    params, seeds, relaxed = initial_candidates(piano, 2, 0)
    with torch.no_grad():
        terms = _evaluate(shaped, obj, params, seeds, relaxed)
    assert terms["self_penetration"].shape == (2,) and torch.isfinite(terms["self_penetration"]).all()
