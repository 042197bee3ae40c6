"""The articulated body is built from the body model: masses from its volume, segments from its
skinning, joints where the model's joints are."""

import mujoco
import numpy as np
import pytest
import torch
import trimesh

from interact.body import BodyModel
from interact.body.skeleton import SMPL_BODY_JOINTS
from interact.physics.body_model import DENSITY, build_body, segment_of_joint
from interact.physics.mjcf import ModelSettings, model_xml
from interact.physics.simulate import _frames
from tests.body.synthetic import parents_for
from tests.physics.conftest import seated


@pytest.fixture(scope="module")
def built(body):
    params = seated(body)
    return params, build_body(body, params)


def test_total_mass_is_the_mesh_volume_at_human_density(body, built):
    _, pb = built
    volume = abs(trimesh.Trimesh(body.data.v_template, body.faces, process=False).volume)
    assert pb.mesh_volume == pytest.approx(volume, rel=1e-6)
    assert pb.mass == pytest.approx(DENSITY * volume, rel=1e-3)
    assert 50 < pb.mass < 100   # an adult


def test_segment_masses_match_anthropometry(built):
    """Mass fractions near de Leva's (1996) adult tables, allowing for the cut between segments."""
    _, pb = built
    frac = {s.name: s.mass / pb.mass for s in pb.segments}
    thigh, shank, foot = frac["left_hip"], frac["left_knee"], frac["left_ankle"] + frac["left_foot"]
    head = frac["head"] + frac["neck"]
    trunk = sum(frac[n] for n in ("pelvis", "spine1", "spine2", "spine3", "left_collar", "right_collar"))
    upper_arm, forearm, hand = frac["left_shoulder"], frac["left_elbow"], frac["left_wrist"]
    assert 0.08 < thigh < 0.16 and 0.03 < shank < 0.06 and 0.008 < foot < 0.02
    assert 0.05 < head < 0.10 and 0.40 < trunk < 0.58
    assert 0.02 < upper_arm < 0.045 and 0.01 < forearm < 0.025 and 0.003 < hand < 0.01
    assert frac["left_hip"] == pytest.approx(frac["right_hip"], rel=0.02)   # a symmetric body


def test_segment_hulls_fill_the_body_volume(body):
    """In the rest pose the hulls cover the body's interior, their volumes sum to near the body's
    (they overlap at the joints), and each large segment's hull is about its share of the volume."""
    from scipy.spatial import Delaunay

    rest = dict(body_pose=np.zeros((1, 63), np.float32))
    pb = build_body(body, rest)
    with torch.no_grad():
        joints = body(**{k: torch.as_tensor(v) for k, v in rest.items()}).joints[0].numpy()
    hulls = [Delaunay(s.hull + joints[i]) for i, s in enumerate(pb.segments)]
    inside = _interior_points(body.data.v_template, body.faces, 20000)
    covered = np.zeros(len(inside), bool)
    for h in hulls:
        covered |= h.find_simplex(inside) >= 0
    assert covered.mean() > 0.97
    hull_volumes = [trimesh.convex.convex_hull(s.hull).volume for s in pb.segments]
    assert pb.mesh_volume < sum(hull_volumes) < 1.3 * pb.mesh_volume
    for s, hv in zip(pb.segments, hull_volumes):
        if s.mass > 2.0:
            assert 0.8 * hv < s.volume < 1.05 * hv, s.name


def test_simulator_joints_and_frames_reproduce_the_pose(body, built):
    """MuJoCo's bodies sit on the model's joints; frames read back reproduce the vertices."""
    params, pb = built
    m = mujoco.MjModel.from_xml_string(model_xml(pb, [], ModelSettings()))
    d = mujoco.MjData(m)
    qadr = np.array([[m.jnt_qposadr[m.joint(f"{s.name}_{a}").id] for a in "xyz"] for s in pb.segments[1:]])
    d.qpos[qadr] = pb.q0
    mujoco.mj_forward(m, d)
    with torch.no_grad():
        out = body(**{k: torch.as_tensor(v) for k, v in params.items()})
    xpos = d.xpos[[m.body(n).id for n in SMPL_BODY_JOINTS]]
    assert np.abs(xpos - out.joints[0, :22].numpy()).max() < 1e-5
    frames = _frames(body, params, d.qpos[None].copy(), qadr)
    with torch.no_grad():
        again = body(**{k: torch.as_tensor(v) for k, v in frames.items()}).vertices[0]
    assert (again - out.vertices[0]).abs().max() < 1e-4


def test_another_topology_and_shape_give_consistent_bodies(body):
    """The lite default body (another mesh, same skeleton) weighs what the full one does; a taller,
    heavier shape weighs more."""
    lite = BodyModel.default("lite")
    p = dict(global_orient=np.zeros((1, 3), np.float32), body_pose=np.zeros((1, 63), np.float32))
    full_mass = build_body(body, p).mass
    assert build_body(lite, p).mass == pytest.approx(full_mass, rel=0.03)
    big = dict(p, betas=np.array([[2.0, 2.0] + [0.0] * (body.num_betas - 2)], np.float32))
    small = dict(p, betas=-big["betas"])
    assert build_body(body, big).mass > full_mass > build_body(body, small).mass


def test_pose_outside_the_limits_widens_them(body):
    """A pose beyond the optimiser's limits is admitted (and reported), not snapped back."""
    pose = np.zeros((1, 63), np.float32)
    pose[0, 3 * 3] = np.radians(170)           # left knee (body joint 4) beyond its 155 degrees
    pb = build_body(body, dict(body_pose=pose))
    assert "left_knee_x" in pb.widened and pb.beyond == ["left_knee_x"]
    knee = pb.segments[4]
    assert knee.limits[0, 1] >= np.radians(170) > knee.limits[0, 0]


def _interior_points(vertices, faces, n: int) -> np.ndarray:
    """Random points in the bounding box that Open3D finds inside the closed mesh."""
    import open3d as o3d

    rng = np.random.default_rng(0)
    lo, hi = vertices.min(0), vertices.max(0)
    pts = (lo + rng.random((n, 3)) * (hi - lo)).astype(np.float32)
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(vertices.astype(np.float32)), o3d.core.Tensor(faces.astype(np.uint32)))
    return pts[scene.compute_occupancy(o3d.core.Tensor(pts)).numpy() > 0.5]


@pytest.mark.parametrize("kind", ["smpl", "smplh", "smplx"])
def test_every_model_joint_belongs_to_a_body_segment(kind):
    """Fingers, SMPL's hand joints and SMPL-X's jaw and eyes ride on a body segment."""
    parents = parents_for(kind)
    seg = segment_of_joint(parents)
    assert list(seg[:22]) == list(range(22))
    assert set(seg[22:]) <= ({20, 21, 15} if kind == "smplx" else {20, 21})
    for j in range(22, len(parents)):     # each one on the segment of its nearest body ancestor
        k = j
        while k > 21:
            k = parents[k]
        assert seg[j] == k


def smpl_layout(model: BodyModel) -> BodyModel:
    """The default body re-rigged as an SMPL file (24 joints): each hand's finger joints merged
    into one hand joint, as SMPL has."""
    from dataclasses import replace

    d = model.data
    W, Jr = np.asarray(d.weights), np.asarray(d.J_regressor)
    parents = np.asarray(d.parents)
    seg = segment_of_joint(parents)
    weights = np.zeros((W.shape[0], 24), np.float32)
    weights[:, :22] = W[:, :22]
    reg = np.zeros((24, Jr.shape[1]), np.float32)
    reg[:22] = Jr[:22]
    for hand, wrist in ((22, 20), (23, 21)):
        fingers = [j for j in range(22, len(parents)) if seg[j] == wrist]
        weights[:, hand] = W[:, fingers].sum(1)
        reg[hand] = Jr[fingers].mean(0)
    data = replace(d, kind="smpl", weights=weights, J_regressor=reg, parents=np.append(parents[:22], [20, 21]),
                   posedirs=None, hands_components={}, hands_mean={}, source="default-as-smpl")
    return BodyModel(data)


def test_an_smpl_layout_body_simulates_alike(body, scenes):
    """The same mesh rigged as SMPL (hand joints, 69-wide body_pose) weighs the same and sits as
    stably on the bench."""
    from interact.physics.simulate import simulate

    smpl = smpl_layout(body)
    assert smpl.kind == "smpl" and smpl.num_joints == 24
    params = seated(smpl)
    sim = simulate(smpl, params, scenes["bench"], [dict(body_part="buttocks", object_part="bench.seat")])
    r = sim.report
    assert r["mass_kg"] == pytest.approx(build_body(body, seated(body)).mass, rel=0.005)
    assert r["stable"] and r["contacts"][0]["weight_share"] > 0.5
    assert sim.frames["body_pose"].shape[1] == params["body_pose"].shape[1]
