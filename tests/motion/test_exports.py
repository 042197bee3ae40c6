"""Motion files: AMASS-layout npz, BVH and animated glTF all reproduce the body's joints."""

import numpy as np
import pytest
import torch
from scipy.spatial.transform import Rotation

from interact.body import BodyModel
from interact.motion.amass import read_npz, write_npz
from interact.motion.export_bvh import read_bvh, write_bvh
from interact.motion.export_gltf import write_glb


@pytest.fixture(scope="module")
def clip():
    """A short random motion of the default body (its joints from the model itself)."""
    body = BodyModel.default()
    rng = np.random.default_rng(0)
    T = 6
    params = {"global_orient": rng.normal(scale=0.5, size=(T, 3)), "body_pose": rng.normal(scale=0.3, size=(T, 63)),
              "left_hand_pose": rng.normal(scale=0.2, size=(T, 45)), "right_hand_pose": rng.normal(scale=0.2, size=(T, 45)),
              "transl": rng.normal(size=(T, 3))}
    params = {k: v.astype(np.float32) for k, v in params.items()}
    with torch.no_grad():
        out = body(**{k: torch.as_tensor(v) for k, v in params.items()})
    return body, params, out.joints.numpy(), out.vertices.numpy()


def test_npz_is_amass_layout_and_reproduces_the_body(clip, tmp_path):
    body, params, joints, verts = clip
    write_npz(tmp_path / "motion.npz", body, params, 30, joints)
    z = np.load(tmp_path / "motion.npz")
    assert z["poses"].shape == (6, 156) and z["trans"].shape == (6, 3)
    assert float(z["mocap_framerate"]) == 30.0 and str(z["gender"]) == "neutral"
    np.testing.assert_allclose(z["poses"][:, :3], params["global_orient"], atol=1e-6)
    back = read_npz(tmp_path / "motion.npz")
    with torch.no_grad():
        v = body(**{k: torch.as_tensor(x) for k, x in back["params"].items()}).vertices.numpy()
    np.testing.assert_allclose(v, verts, atol=1e-5)


def test_bvh_reads_back_into_the_same_joints(clip, tmp_path):
    body, params, joints, _ = clip
    write_bvh(tmp_path / "motion.bvh", body, params, 30)
    bvh = read_bvh(tmp_path / "motion.bvh")
    assert sorted(bvh["names"]) == sorted(body.joint_names)
    assert bvh["frame_time"] == pytest.approx(1 / 30, abs=1e-6)
    order = [bvh["names"].index(n) for n in body.joint_names]
    np.testing.assert_allclose(bvh["positions"][:, order], joints, atol=2e-4)


def _node_world(gltf, frame: int):
    """World matrices of all nodes at `frame` from the file's own animation samplers."""
    import pygltflib

    def data(acc_id):
        acc = gltf.accessors[acc_id]
        view = gltf.bufferViews[acc.bufferView]
        blob = gltf.binary_blob()[view.byteOffset:view.byteOffset + view.byteLength]
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc.type]
        return np.frombuffer(blob, dtype=np.float32).reshape(acc.count, width)

    local = {}
    for i, n in enumerate(gltf.nodes):
        local[i] = [np.array(n.translation or [0, 0, 0], float), np.array(n.rotation or [0, 0, 0, 1], float)]
    anim = gltf.animations[0]
    for ch in anim.channels:
        out = data(anim.samplers[ch.sampler].output)[frame]
        local[ch.target.node][0 if ch.target.path == "translation" else 1] = out
    parent = {c: i for i, n in enumerate(gltf.nodes) for c in (n.children or [])}
    world = {}

    def get(i):
        if i not in world:
            M = np.eye(4)
            M[:3, :3] = Rotation.from_quat(local[i][1]).as_matrix()
            M[:3, 3] = local[i][0]
            world[i] = (get(parent[i]) @ M) if i in parent else M
        return world[i]

    assert isinstance(gltf, pygltflib.GLTF2)
    return {i: get(i) for i in range(len(gltf.nodes))}


def test_glb_loads_and_its_animation_moves_the_skeleton_like_the_body(clip, tmp_path):
    import pygltflib
    import trimesh

    body, params, joints, _ = clip
    path = write_glb(tmp_path / "motion.glb", body, params, 30)
    gltf = pygltflib.GLTF2().load(str(path))
    assert len(gltf.skins[0].joints) == body.num_joints
    assert len(gltf.animations[0].channels) == body.num_joints + 1
    mesh = trimesh.load(path, force="scene")
    assert sum(len(g.vertices) for g in mesh.geometry.values()) == body.num_vertices
    y_up_to_z_up = Rotation.from_euler("x", np.pi / 2).as_matrix()
    for frame in (0, 5):
        world = _node_world(gltf, frame)
        pos = np.array([world[j][:3, 3] for j in gltf.skins[0].joints]) @ y_up_to_z_up.T
        np.testing.assert_allclose(pos, joints[frame], atol=2e-4)
