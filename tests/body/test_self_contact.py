"""Self-penetration capsules: none in natural postures, a hand pushed through a thigh is caught,
the gradient separates the limbs, any model file gets its capsules, and the closest distance of
two segments matches a brute-force search."""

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
def capsules(body):
    return SelfContact(body)


def test_radii_are_body_sized_and_taper(body, capsules):
    names = body.joint_names
    r = {names[a]: rad for (a, _), rad in zip(capsules.segments, capsules.radii)}
    assert 0.04 < r["left_hip"].mean() < 0.09          # thigh
    assert 0.015 < r["left_elbow"].mean() < 0.04       # forearm
    assert r["left_hip"].mean() > r["left_knee"].mean() > r["left_elbow"].mean()
    assert r["pelvis"].mean() > r["left_hip"].mean()   # trunk
    assert r["left_hip"][0] > r["left_hip"][1] and r["left_knee"][0] > r["left_knee"][1]   # narrower downward
    assert r["spine2"][1] < 0.6 * r["spine2"][0]       # the chest narrows to the neck


def test_the_chest_capsule_leaves_the_chin_out_and_catches_a_hand_in_the_chest(body, capsules):
    """The upper trunk's capsule stops short of the chin (a hand at the chin is no penetration),
    while a hand pointing into the chest is caught once its tip is halfway in (rest: +Z forward)."""
    from interact.body.self_contact import surface

    names = list(body.joint_names)
    at = names.index
    out = body(body_pose=torch.zeros(1, 63))
    rest, v = out.joints.detach(), out.vertices.detach()[0]
    trunk = [(names[a], names[b]) for a, b in capsules.segments].index(("spine2", "neck"))
    neck, spine3 = rest[0, at("neck")], rest[0, at("spine3")]
    assert float((v[surface(body, "chin")].mean(0) - neck).norm()) > capsules.radii[trunk][1] + 0.02
    front = float(v[surface(body, "chest")][:, 2].max())
    for depth, caught in ((0.0, False), (0.5, True)):
        j = rest.clone()
        tip = torch.stack([spine3[0], 0.5 * (spine3[1] + neck[1]), spine3[2] + (1 - depth) * (front - spine3[2])])
        j[0, at("right_middle1")] = tip
        j[0, at("right_wrist")] = tip + torch.tensor([0.0, 0.0, 0.09])
        j[0, at("right_elbow")] = tip + torch.tensor([0.0, 0.0, 0.34])
        assert (float(capsules.overlap(j).max()) > 0.01) == caught, depth


@pytest.mark.parametrize("posture", ["standing", "sitting", "kneeling", "squatting", "lying"])
def test_natural_postures_do_not_overlap(body, capsules, posture):
    joints = body(body_pose=seed_pose(posture).reshape(1, -1)).joints
    assert float(capsules.overlap(joints).max()) < 0.005


def test_hand_through_thigh_is_penetration_and_the_gradient_separates(body, capsules):
    names = list(body.joint_names)
    joints = body(body_pose=seed_pose("sitting").reshape(1, -1)).joints.detach().clone()
    thigh = 0.5 * (joints[0, names.index("left_hip")] + joints[0, names.index("left_knee")])
    shift = thigh - joints[0, names.index("right_wrist")]
    for name in ("right_wrist", "right_middle1"):    # the whole hand moved into the left thigh
        joints[0, names.index(name)] += shift
    joints.requires_grad_(True)
    pen = capsules(joints)
    assert float(capsules.overlap(joints).detach().max()) > 0.04
    pen.sum().backward()
    g = joints.grad[0, names.index("right_wrist")]
    assert torch.isfinite(joints.grad).all() and float(g.norm()) > 0
    stepped = joints.detach() - 1e-3 * joints.grad / joints.grad.norm()
    assert float(capsules(stepped)) < float(pen.detach())


def test_any_model_file_gets_capsules(tmp_path):
    model = BodyModel.from_file(write_npz(make_arrays("smpl"), tmp_path / "SMPL_NEUTRAL.npz"))
    sc = SelfContact(model)
    assert len(sc.segments) == 13 and np.all(sc.radii > 0)
    out = model(body_pose=torch.zeros(2, 69))
    assert sc(out.joints).shape == (2,)


def test_segment_distance_matches_brute_force(capsules):
    rng = np.random.default_rng(0)
    joints = torch.tensor(rng.normal(scale=0.3, size=(4, 52, 3)), dtype=torch.float32)
    got = capsules.distances(joints).numpy()
    s = np.linspace(0, 1, 401)
    for b in range(4):
        for k, (i, j) in enumerate(capsules.pairs[:40]):
            (a0, a1), (b0, b1) = capsules.segments[i], capsules.segments[j]
            P = joints[b, a0].numpy() + s[:, None] * (joints[b, a1] - joints[b, a0]).numpy()
            Q = joints[b, b0].numpy() + s[:, None] * (joints[b, b1] - joints[b, b0]).numpy()
            brute = np.linalg.norm(P[:, None] - Q[None], axis=-1).min()
            assert got[b, k] == pytest.approx(brute, abs=2e-3)


def test_surface_gap_is_the_closest_approach_of_two_surfaces(body):
    """The self-contact measure: exact closest vertex distance, batched or for one body, the same
    whatever the chunking, and the vertices within a radius of the other surface."""
    from interact.body.self_contact import surface, surface_gap, touching

    with torch.no_grad():
        v = body(body_pose=seed_pose("sitting")[None]).vertices
    hand, thigh = surface(body, "left_hand"), surface(body, "left_thigh")
    brute = float(torch.cdist(v[0, hand].double(), v[0, thigh].double()).min())
    one = float(surface_gap(v[0], hand, thigh))
    assert one == pytest.approx(brute, abs=1e-6)
    assert surface_gap(v.expand(3, -1, -1), hand, thigh, chunk=7).shape == (3,)
    assert float(surface_gap(v, hand, thigh, chunk=7)[0]) == pytest.approx(one, abs=1e-6)
    near_a, near_b = touching(v[0].numpy(), hand, thigh, within=one + 0.01)
    assert len(near_a) > 0 and len(near_b) > 0 and set(near_a) <= set(hand.tolist())
    assert touching(v[0].numpy(), hand, thigh, within=one - 1e-4)[0].size == 0


def test_surface_gap_of_several_pairs_is_each_pairs_gap(body):
    """Pairs as rows (a short surface padded by repeating a vertex): (B, P), each entry the gap of
    that pair alone."""
    from interact.body.self_contact import surface, surface_gap

    with torch.no_grad():
        v = body(body_pose=torch.stack([seed_pose("sitting"), seed_pose("standing")])).vertices
    pairs = [("left_hand", "left_thigh"), ("right_hand", "chin"), ("left_foot", "right_knee")]
    a = [surface(body, p)[:30] for p, _ in pairs]
    b = [surface(body, s)[:50] for _, s in pairs]
    rows_a, rows_b = _padded(a), _padded(b)
    got = surface_gap(v, rows_a, rows_b, chunk=16)
    assert got.shape == (2, 3)
    for k in range(3):
        assert torch.allclose(got[:, k], surface_gap(v, a[k], b[k]), atol=1e-6)
    assert surface_gap(v[1], rows_a, rows_b).shape == (3,)


def _padded(samples):
    n = max(len(ids) for ids in samples)
    return np.stack([np.concatenate([ids, np.repeat(ids[-1:], n - len(ids))]) for ids in samples])


def test_facing_is_left_cross_up():
    """A body whose left is +X and whose trunk is +Z faces -Y (SMPL: left +X, up +Y, forward +Z)."""
    from interact.body.facing import across, forward, torso_axes
    from interact.body.skeleton import SMPL_JOINT

    j = np.zeros((22, 3))
    j[SMPL_JOINT["left_hip"]], j[SMPL_JOINT["right_hip"]] = (0.1, 0, 0.9), (-0.1, 0, 0.9)
    j[SMPL_JOINT["left_shoulder"]], j[SMPL_JOINT["right_shoulder"]] = (0.2, 0, 1.4), (-0.2, 0, 1.4)
    j[SMPL_JOINT["pelvis"]], j[SMPL_JOINT["neck"]] = (0, 0, 0.9), (0, 0, 1.5)
    assert across(j).tolist() == pytest.approx([0.6, 0, 0]) and across(j, shoulders=False)[0] == pytest.approx(0.2)
    assert forward(across(j)).tolist() == pytest.approx([0, -0.6, 0])
    up, fwd = torso_axes(j)
    assert up.tolist() == pytest.approx([0, 0, 1]) and fwd.tolist() == pytest.approx([0, -1, 0])
    t = forward(across(torch.as_tensor(j)[None]))
    assert t[0].tolist() == pytest.approx([0, -0.6, 0])
