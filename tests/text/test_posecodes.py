"""Posecodes: soft truths of canonical poses, invariance to heading and position, gradients."""

import math

import pytest
import torch

from interact.text.pose import posecodes as pc
from tests.text.text_poses import CANON, world_orient


@pytest.fixture(scope="module")
def canon(bodies):
    names = list(CANON)
    bp = torch.cat([CANON[n] for n in names])
    J = bodies.joints(bp)
    return {n: J[i:i + 1] for i, n in enumerate(names)}


def holds(J, id):
    return float(pc.evaluate(J, [id])[id].truth[0]) > 0.5


@pytest.mark.parametrize("name,expected,absent", [
    ("t_pose", ["t_pose", "standing", "left_elbow_straight", "hands_spread_wide", "left_arm_sideways", "right_arm_sideways"],
     ["sitting", "arms_raised", "left_arm_down"]),
    ("standing", ["standing", "arms_down", "left_knee_straight", "right_knee_straight", "torso_vertical"],
     ["t_pose", "squatting", "sitting", "left_foot_raised"]),
    ("arms_raised", ["arms_raised", "left_hand_above_head", "right_hand_above_head", "left_arm_up"], ["arms_down"]),
    ("sitting", ["sitting", "left_knee_right_angle", "right_thigh_horizontal", "left_hip_right_angle"],
     ["standing", "squatting", "left_knee_straight"]),
    ("squatting", ["squatting", "left_knee_bent", "pelvis_low"], ["standing", "sitting", "kneeling"]),
    ("kneeling", ["kneeling", "left_knee_on_ground", "right_knee_on_ground"], ["standing", "squatting"]),
    ("kneeling_on_left_knee", ["kneeling_on_left_knee", "left_knee_on_ground", "right_foot_on_ground"],
     ["kneeling_on_right_knee", "kneeling", "right_knee_on_ground"]),
    ("standing_on_left_leg", ["standing_on_left_leg", "right_foot_raised", "right_leg_raised"],
     ["standing_on_right_leg", "left_foot_raised"]),
    ("pointing_right", ["pointing_right", "right_arm_forward", "right_hand_in_front", "left_arm_down"],
     ["pointing_left", "left_arm_forward"]),
    ("lunging_left", ["lunging_left", "left_foot_forward", "right_foot_back"], ["lunging_right", "squatting"]),
])
def test_canonical_poses(canon, name, expected, absent):
    J = canon[name]
    ev = pc.evaluate(J)
    wrong = [i for i in expected if not ev[i].truth[0] > 0.5] + [i for i in absent if ev[i].truth[0] > 0.5]
    assert not wrong, {i: round(float(ev[i].truth[0]), 3) for i in wrong}


def test_lying_from_the_torso_normal(bodies):
    # global orientation alone decides: identity = SMPL facing +Z = chest to the sky in a +Z-up world
    bp = CANON["standing"].expand(4, 63)
    go = torch.tensor([[0.0, 0, 0], [math.pi, 0, 0], [0, math.pi / 2, 0], [0, -math.pi / 2, 0]])
    J = bodies.joints(bp, go)
    t = pc.truth(J, ["lying_on_back", "lying_on_front", "lying_on_left_side", "lying_on_right_side", "standing"])
    assert torch.equal(t[:, :4] > 0.5, torch.eye(4, dtype=torch.bool)), t
    assert (t[:, 4] < 0.5).all()


def test_heading_and_position_invariance(bodies):
    names = list(CANON)
    bp = torch.cat([CANON[n] for n in names])
    B = bp.shape[0]
    J0 = bodies.joints(bp)
    yaw = torch.linspace(0.3, 5.9, B)
    J1 = bodies.joints(bp, world_orient(yaw), transl=torch.tensor([[1.5, -2.0, 0.7]]).expand(B, 3))
    t0, t1 = pc.truth(J0), pc.truth(J1)
    assert (t0 - t1).abs().max() < 1e-3


def test_all_posecodes_differentiable_and_bounded(bodies):
    g = torch.Generator().manual_seed(0)
    bp = (torch.randn(16, 63, generator=g) * 0.5).requires_grad_(True)
    J = bodies.joints(bp)
    ev = pc.evaluate(J)
    assert len(ev) == len(pc.IDS) > 100
    total = sum(v.loss.sum() for v in ev.values()) + sum(v.truth.sum() for v in ev.values())
    total.backward()
    assert torch.isfinite(bp.grad).all() and bp.grad.abs().sum() > 0
    T = torch.stack([v.truth for v in ev.values()])
    assert ((T >= 0) & (T <= 1)).all()
    # the rest pose too (zero rotations: exact gradients at the identity)
    bp0 = torch.zeros(2, 63, requires_grad=True)
    sum(v.loss.sum() for v in pc.evaluate(bodies.joints(bp0)).values()).backward()
    assert torch.isfinite(bp0.grad).all()


def test_negated_loss_and_conflicts(canon):
    J = canon["squatting"]
    assert float(pc.loss(J, "squatting")) < 0.5 < float(pc.loss(J, "squatting", negate=True))
    assert pc.conflicts("left_knee_bent", "left_knee_straight")
    assert not pc.conflicts("left_knee_bent", "right_knee_straight")
    assert pc.conflicts("standing", "sitting")


def test_bad_shape_is_a_clear_error():
    from interact.errors import InteractError

    with pytest.raises(InteractError, match="joints of shape"):
        pc.evaluate(torch.zeros(2, 5, 3))
