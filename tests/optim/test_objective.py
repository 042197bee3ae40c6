"""Contact terms: fingertips touch finger by finger (the thumb free), contacts on a part's face
count on the face and not on its edge, parts meant to touch may press 1 mm in (no margin of air),
and self-penetration is one of the reported terms."""

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.optim.config import OptimConfig
from interact.optim.objective import TOUCH_MARGIN, Objective, contact_distance
from interact.optim.problem import Problem
from interact.scene import Scene
from interact.text.language.parse import parse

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


def test_parts_meant_to_touch_may_press_a_millimetre_in(piano):
    cfg = OptimConfig()
    obj = Objective(piano, cfg, None)
    margin = obj.margin.numpy()
    hand = piano.body.parts["left_hand"]
    assert np.all(margin[hand] == TOUCH_MARGIN) and np.all(margin[piano.body.parts["buttocks"]] == TOUCH_MARGIN)
    assert -0.002 <= TOUCH_MARGIN <= 0.0 < cfg.penetration_margin   # at or just under the surface: no fight with the contact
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


def test_a_hand_touching_a_face_turns_its_palm_to_it(piano):
    """Palms down over the keys cost nothing for their orientation; the same hands turned on their
    edge (the arms rolled a quarter turn) cost about 0.77^2 each, and hands held higher above the
    keys cost more (the palm stays within PALM_LIFT of the face)."""
    from interact.optim.candidates import pose_bodies, world_rotation

    t = _target(piano, "left_fingertips")
    assert t.palm is not None and _target(piano, "buttocks").palm is None
    obj = Objective(piano, OptimConfig(), None)
    body = piano.body
    pose = torch.zeros(3, 63)
    for side, sign in (("left", 1.0), ("right", -1.0)):   # roll each arm about its own axis (SMPL x)
        pose[1, 3 * (body.joint_names.index(f"{side}_shoulder") - 1)] = sign * np.pi / 2
    R = world_rotation(0.0, lying=False)[None].repeat(3, 1, 1)   # T-pose upright: palms face the floor
    out = pose_bodies(body.shaped(), R, pose, None, torch.zeros(3, 3))
    palm_z = out.vertices[0, torch.as_tensor(t.palm[0]), 2].mean()
    lift = torch.tensor([[0.0, 0.0, 0.74 - float(palm_z)]])          # palms 2 cm above the keys' top
    transl = lift.repeat(3, 1) + torch.tensor([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.1]])
    out = pose_bodies(body.shaped(), R, pose, None, transl)
    params = {"body_pose": pose, "orient6d": torch.zeros(3, 6), "transl": transl}
    palm = obj.terms(out.vertices, out.joints, params, pose, None)["palm"]
    assert 0.8 < float(palm[1] - palm[0]) < 1.6                     # two hands on edge: about 2 x 0.77^2
    assert float(palm[2] - palm[0]) > 0.5                           # 10 cm higher: at least one palm too far


def test_floating_sees_a_gap_of_a_few_centimetres(piano):
    """A body whose lowest point is 3 cm above the floor, clear of every object, floats: the term
    is the gap squared (a soft minimum over thousands of vertices would lie below the gap and hide it)."""
    from interact.optim.candidates import pose_bodies, world_rotation

    obj = Objective(piano, OptimConfig(), None)
    body = piano.body
    pose = torch.zeros(1, 63)
    R = world_rotation(0.0, lying=False)[None]
    out = pose_bodies(body.shaped(), R, pose, None, torch.zeros(1, 3))
    floor = piano.scene.floor_height or 0.0
    spot = torch.tensor([[0.0, 2.5, 0.0]])                    # behind the bench, nothing near
    spot[0, 2] = floor + 0.03 - out.vertices[0, :, 2].min()
    out = pose_bodies(body.shaped(), R, pose, None, spot)
    assert float(piano.scene_grid(out.vertices).min()) == pytest.approx(0.03, abs=0.004)
    params = {"body_pose": pose, "orient6d": torch.zeros(1, 6), "transl": spot}
    floating = float(obj.terms(out.vertices, out.joints, params, pose, None)["floating"][0])
    assert floating == pytest.approx(0.03 ** 2, rel=0.25)


def test_two_hands_on_one_face_sit_side_by_side(piano):
    """Palms down 2 cm over the keys: the right hand laid 5 cm beside the left costs
    10 x (HANDS_APART - 0.05) more than laid 30 cm beside it."""
    from interact.optim.candidates import pose_bodies, world_rotation
    from interact.optim.objective import HANDS_APART

    obj = Objective(piano, OptimConfig(), None)
    body = piano.body
    left, right = _target(piano, "left_fingertips"), _target(piano, "right_fingertips")
    pose = torch.zeros(1, 63)
    R = world_rotation(0.0, lying=False)[None]
    out = pose_bodies(body.shaped(), R, pose, None, torch.zeros(1, 3))
    lc = out.vertices[0, torch.as_tensor(left.palm[0])].mean(0)
    keys = piano.scene.part_mesh("piano.keys").bounds
    over = torch.tensor([0.3, 0.5 * (keys[0, 1] + keys[1, 1]), keys[1, 2] + 0.02], dtype=torch.float32)
    verts = out.vertices + (over - lc)                        # the left palm 2 cm over the keys
    rc = verts[0, torch.as_tensor(right.palm[0])].mean(0)
    hand = torch.as_tensor(body.parts["right_hand"])
    params = {"body_pose": pose, "orient6d": torch.zeros(1, 6), "transl": torch.zeros(1, 3)}
    palm = []
    for gap in (0.05, 0.30):
        v = verts.clone()
        v[0, hand] += over - rc - torch.tensor([gap, 0.0, 0.0])   # the right palm `gap` to the left one's right
        palm.append(float(obj.terms(v, out.joints, params, pose, None)["palm"][0]))
    assert palm[0] - palm[1] == pytest.approx(10 * (HANDS_APART - 0.05), abs=0.02)


def test_each_finger_pulls_as_a_contact_of_its_own(piano):
    """One fingertip 3 cm above the keys lifted 1 cm more costs 2 cm of contact (1 cm farther, and
    1 cm farther from having the keys beneath it), as a whole body part would: a mean over the
    four fingers pulled each one a quarter as hard, and fingertips hovered a centimetre up."""
    from interact.optim.candidates import initial_candidates
    from interact.optim.solver import _pose

    obj = Objective(piano, OptimConfig(), None)
    t = _target(piano, "left_fingertips")
    params, seeds, relaxed = initial_candidates(piano, 1, 0)
    with torch.no_grad():
        out = _pose(piano.body.shaped(), params)
        verts = out.vertices.clone()
        keys_top = piano.scene.part_mesh("piano.keys").bounds[1, 2]
        verts[..., 2] += keys_top + 0.03 - float(verts[0, torch.as_tensor(t.vertex_ids), 2].min())
        lifted = verts.clone()
        lifted[0, torch.as_tensor(t.groups[0]), 2] += 0.01
        before, after = (obj.terms(v, out.joints, params, seeds, relaxed)["contact"] for v in (verts, lifted))
    assert 0.015 < float(after - before) < 0.025


def test_a_seated_pelvis_lies_over_its_seat():
    """The support term's seat footprint: zero over the middle of the seat, growing as the pelvis
    nears and passes an edge (SEAT_MARGIN inside it), at most a quarter of a narrow plank's width."""
    import trimesh

    from interact.optim.objective import SEAT_MARGIN

    seat = trimesh.creation.box(extents=(0.5, 0.2, 0.05))       # a plank across a boat: 20 cm deep
    normals, offsets = Objective._footprint(seat, "cpu")
    outside = lambda x, y: float(torch.relu((torch.tensor([[x, y]]) @ normals.T + offsets).amax(1)))  # noqa: E731
    assert outside(0.0, 0.0) == 0.0
    margin = min(SEAT_MARGIN, 0.25 * 0.2)
    assert outside(0.0, 0.1 - margin - 0.005) == 0.0 and outside(0.0, 0.1 - margin + 0.005) > 0
    assert outside(0.0, 0.1) == pytest.approx(margin, abs=1e-6)          # on the edge: the margin short
    assert outside(0.0, 0.12) == pytest.approx(0.02 + margin, abs=1e-6)  # 2 cm off the plank
    assert outside(0.3, 0.0) > outside(0.26, 0.0) > 0


def test_the_pose_score_is_the_parsers_not_built_again(piano):
    """The parser matched the pose phrases once and made the score, rules included; the problem
    holds that score, which selects what matching the phrases again would."""
    from interact.text.pose.score import TextScore

    intent = piano.intent
    assert piano.text is intent.pose_score
    rules = [(p["id"], p["clause"]) for p in intent.posecodes]
    again = TextScore.from_phrases(intent.pose_phrases, extra=rules, allowed={a["action"] for a in intent.actions})
    assert [(s.ids, s.negated, s.similarity) for s in piano.text.posecodes] == \
        [(s.ids, s.negated, s.similarity) for s in again.posecodes]
    assert "pose_score" not in intent.to_dict()
