"""Self-penetration spheres: none in natural postures, a hand pushed through a thigh is caught,
the gradient separates the limbs, and any model file gets its spheres."""

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.body.prior import seed_pose
from interact.body.self_contact import SelfContact
from tests.body.synthetic import make_arrays, write_npz


@pytest.fixture(scope="module")
def body():
    return BodyModel.default()


@pytest.fixture(scope="module")
def spheres(body):
    return SelfContact(body)


def test_radii_are_body_sized(body, spheres):
    names = body.joint_names
    r = {names[a]: rad for (a, _), rad in zip(spheres.segments, spheres.radii)}
    assert 0.04 < r["left_hip"] < 0.09          # thigh
    assert 0.015 < r["left_elbow"] < 0.04       # forearm
    assert r["left_hip"] > r["left_knee"] > r["left_elbow"]
    assert r["pelvis"] > r["left_hip"]          # trunk


@pytest.mark.parametrize("posture", ["standing", "sitting", "kneeling", "squatting", "lying"])
def test_natural_postures_do_not_overlap(body, spheres, posture):
    joints = body(body_pose=seed_pose(posture).reshape(1, -1)).joints
    assert float(spheres.overlap(joints).max()) < 0.005


def test_hand_through_thigh_is_penetration_and_the_gradient_separates(body, spheres):
    names = list(body.joint_names)
    joints = body(body_pose=seed_pose("sitting").reshape(1, -1)).joints.detach().clone()
    thigh = 0.5 * (joints[0, names.index("left_hip")] + joints[0, names.index("left_knee")])
    shift = thigh - joints[0, names.index("right_wrist")]
    for name in ("right_wrist", "right_middle1"):    # the whole hand moved into the left thigh
        joints[0, names.index(name)] += shift
    joints.requires_grad_(True)
    pen = spheres(joints)
    assert float(spheres.overlap(joints).detach().max()) > 0.04
    pen.sum().backward()
    g = joints.grad[0, names.index("right_wrist")]
    assert torch.isfinite(joints.grad).all() and float(g.norm()) > 0
    stepped = joints.detach() - 1e-3 * joints.grad / joints.grad.norm()
    assert float(spheres(stepped)) < float(pen.detach())


def test_any_model_file_gets_spheres(tmp_path):
    model = BodyModel.from_file(write_npz(make_arrays("smpl"), tmp_path / "SMPL_NEUTRAL.npz"))
    sc = SelfContact(model)
    assert len(sc.segments) == 13 and np.all(sc.radii > 0)
    out = model(body_pose=torch.zeros(2, 69))
    assert sc(out.joints).shape == (2,)
