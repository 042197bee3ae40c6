"""The shipped open default body (interact/body/assets/default_body*.npz, built by
tools/build_default_body.py from anny / MakeHuman): layout, size, stature, pose semantics,
shape space, smplx compatibility, and the `interact body` command."""

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.body.params import place_on_floor

ASSETS = Path(__file__).resolve().parents[2] / "interact" / "body" / "assets"
FULL = ASSETS / "default_body.npz"
LITE = ASSETS / "default_body_lite.npz"


@pytest.fixture(scope="module")
def model():
    return BodyModel.default()


@pytest.fixture(scope="module")
def rest(model):
    with torch.no_grad():
        out = model()
    return out.vertices[0].numpy(), out.joints[0].numpy()


def J(model, name):
    return list(model.joint_names).index(name)


def landmarks(model):
    extra = model.data.extra
    return dict(zip(extra["landmark_names"].tolist(), extra["landmark_vertex_ids"].tolist()))


def posed(model, **joint_aa):
    """Pose by joint name -> axis-angle; returns (vertices, joints) numpy in the model frame."""
    full = torch.zeros(1, model.num_joints, 3)
    for name, aa in joint_aa.items():
        full[0, J(model, name)] = torch.tensor(aa, dtype=torch.float32)
    with torch.no_grad():
        out = model(global_orient=full[:, 0], body_pose=full[:, 1:22].reshape(1, -1),
                    left_hand_pose=full[:, 22:37].reshape(1, -1), right_hand_pose=full[:, 37:52].reshape(1, -1))
    return out.vertices[0].numpy(), out.joints[0].numpy()


def volume(v, faces):
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def test_layout_is_smplh(model):
    assert model.kind == "smplh" and model.num_joints == 52 and model.num_betas == 10
    assert 13000 < model.num_vertices < 14000
    assert tuple(model.data.extra["joint_names"].tolist()) == tuple(model.joint_names)
    marks = landmarks(model)
    for name in ("nose", "left_eye", "right_eye", "left_ear", "right_ear", "left_index_tip", "right_thumb_tip",
                 "left_pinky_tip", "left_big_toe", "right_small_toe", "left_heel", "right_heel"):
        assert 0 <= marks[name] < model.num_vertices
    w = model.data.weights
    assert np.allclose(w.sum(1), 1, atol=1e-5) and w.min() >= 0
    assert np.allclose(model.data.J_regressor.sum(1), 1, atol=1e-4)  # translation-equivariant joints


def test_asset_is_small_and_loads_fast():
    assert FULL.stat().st_size < 8e6
    t = time.perf_counter()
    BodyModel.from_file(FULL)
    assert time.perf_counter() - t < 1.0


def test_rest_pose_is_smpl_like_tpose(model, rest):
    v, j = rest
    stature = np.ptp(v[:, 1])
    assert 1.6 < stature < 1.8
    marks = landmarks(model)
    # SMPL frame: +Y up, facing +Z, the body's left at +X
    assert v[marks["nose"], 2] > j[J(model, "head"), 2]
    assert v[marks["nose"], 1] > j[J(model, "pelvis"), 1] + 0.4
    assert j[J(model, "left_shoulder"), 0] > 0.1 and j[J(model, "right_shoulder"), 0] < -0.1
    # arms horizontal and straight
    for side, s in (("left", 1), ("right", -1)):
        sh, el, wr = (j[J(model, f"{side}_{n}")] for n in ("shoulder", "elbow", "wrist"))
        arm = wr - sh
        assert s * arm[0] > 0.45 and abs(arm[1]) < 0.03 and abs(arm[2]) < 0.03
        assert np.linalg.norm(el - sh) + np.linalg.norm(wr - el) < np.linalg.norm(arm) * 1.01
        # palm down: the finger tips' pads face -Y, the back of the hand +Y; index in front of pinky
        assert j[J(model, f"{side}_index1"), 2] > j[J(model, f"{side}_pinky1"), 2] + 0.02
    # symmetric
    mirrored = j * np.array([-1, 1, 1])
    pairs = [(i, J(model, n.replace("left", "right"))) for i, n in enumerate(model.joint_names) if n.startswith("left")]
    assert max(np.linalg.norm(mirrored[a] - j[b]) for a, b in pairs) < 0.005


def test_feet_on_the_floor_after_placement(model):
    params = place_on_floor(model, {})
    with torch.no_grad():
        out = model(**params)
    v, j = out.vertices[0].numpy(), out.joints[0].numpy()
    assert abs(v[:, 2].min()) < 1e-5
    assert 1.6 < v[:, 2].max() < 1.8
    assert np.allclose(j[0, :2], 0, atol=1e-5)
    marks = landmarks(model)
    heels = [v[marks[f"{s}_heel"], 2] for s in ("left", "right")]
    assert max(heels) < 0.03  # it stands on its feet
    assert v[marks["nose"], 1] < j[0, 1]  # world: the body faces -Y
    assert j[J(model, "left_shoulder"), 0] > 0  # its left stays at +X


def test_left_shoulder_abduction_lifts_left_arm(model, rest):
    _, j0 = rest
    _, j = posed(model, left_shoulder=(0.0, 0.0, 1.0))
    lw, rw = J(model, "left_wrist"), J(model, "right_wrist")
    assert j[lw, 1] - j0[lw, 1] > 0.3 and j[lw, 0] > 0.2
    assert np.allclose(j[rw], j0[rw], atol=1e-6)
    _, j = posed(model, right_shoulder=(0.0, 0.0, -1.0))
    assert j[rw, 1] - j0[rw, 1] > 0.3 and j[rw, 0] < -0.2
    # lowering the arms to the sides (A-pose) keeps the hands beside the hips
    v, j = posed(model, left_shoulder=(0, 0, -1.2), right_shoulder=(0, 0, 1.2))
    assert j[lw, 1] < j0[J(model, "spine2"), 1] and j[lw, 0] > 0.15 and j[rw, 0] < -0.15


def test_knee_flexion_bends_the_knee_backward(model, rest):
    _, j0 = rest
    for side in ("left", "right"):
        knee, ankle = J(model, f"{side}_knee"), J(model, f"{side}_ankle")
        _, j = posed(model, **{f"{side}_knee": (1.2, 0.0, 0.0)})
        assert j[ankle, 2] < j[knee, 2] - 0.25  # the shin swings back (-Z)
        assert j[ankle, 1] > j0[ankle, 1] + 0.1
        _, j = posed(model, **{f"{side}_hip": (-1.2, 0.0, 0.0)})
        assert j[knee, 2] > j0[knee, 2] + 0.25  # hip flexion lifts the thigh forward (+Z)


def test_fingers_bend_naturally(model, rest):
    v0, j0 = rest
    marks = landmarks(model)
    curl = {f"left_{f}{k}": (0.0, 0.0, -0.7) for f in ("index", "middle", "ring", "pinky") for k in (1, 2, 3)}
    curl.update({f"right_{f}{k}": (0.0, 0.0, 0.7) for f in ("index", "middle", "ring", "pinky") for k in (1, 2, 3)})
    v, j = posed(model, **curl)
    for side in ("left", "right"):
        wrist = J(model, f"{side}_wrist")
        for finger in ("index", "middle", "ring", "pinky"):
            tip = marks[f"{side}_{finger}_tip"]
            k1 = J(model, f"{side}_{finger}1")
            # the tip curls down under the knuckle (palm side, -Y) and back toward the wrist
            assert v[tip, 1] < v0[tip, 1] - 0.01 and v[tip, 1] < j[k1, 1] - 0.03
            assert np.linalg.norm(v[tip] - j[wrist]) < np.linalg.norm(v0[tip] - j0[wrist]) - 0.02
            # rigid phalanges: the bone lengths are kept
            for a, b in ((k1, k1 + 1), (k1 + 1, k1 + 2)):
                assert abs(np.linalg.norm(j[b] - j[a]) - np.linalg.norm(j0[b] - j0[a])) < 1e-5
        # the palm and the rest of the body do not move
        assert np.allclose(j[:22], j0[:22], atol=1e-6)
    # skin stays attached: no edge of the curled hand stretches more than 2x
    faces = model.faces
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    l0 = np.linalg.norm(v0[edges[:, 0]] - v0[edges[:, 1]], axis=1)
    l1 = np.linalg.norm(v[edges[:, 0]] - v[edges[:, 1]], axis=1)
    assert (l1 / np.maximum(l0, 1e-6)).max() < 2.0


def test_subset_in_skinning_order_needs_no_permutation(model):
    """The optimiser's vertex subsets are listed block by block of their skinning basis (the hands'
    and forearms' vertices apart): they are then skinned with no permutation, to the same vertices."""
    ids = np.unique(np.concatenate([model.even_subset(1500), model.parts["left_hand"]]))
    ordered = model.skinning_order(ids)
    assert sorted(ordered) == list(ids) and not np.array_equal(ordered, ids)
    assert model.shaped(vertex_ids=ids).basis.inverse is not None
    assert model.shaped(vertex_ids=ordered).basis.inverse is None
    g = torch.Generator().manual_seed(4)
    pose = 0.3 * torch.randn(3, 63, generator=g)
    hands = 0.3 * torch.randn(3, 90, generator=g)
    with torch.no_grad():
        full = model(body_pose=pose, left_hand_pose=hands[:, :45], right_hand_pose=hands[:, 45:]).vertices
        sub = model.shaped(vertex_ids=ordered)(body_pose=pose, left_hand_pose=hands[:, :45],
                                                right_hand_pose=hands[:, 45:]).vertices
    torch.testing.assert_close(sub, full[:, ordered], atol=1e-6, rtol=0)


def test_betas_move_height_and_weight(model, rest):
    v0, _ = rest
    h0, vol0 = np.ptp(v0[:, 1]), volume(v0, model.faces)
    assert 0.05 < vol0 < 0.1  # m^3: an adult of ~50-100 kg
    K = model.num_betas
    betas = torch.cat([2 * torch.eye(K), -2 * torch.eye(K)])  # +-2 sd of each component, one batch
    with torch.no_grad():
        vs = model(betas=betas).vertices.numpy()
    heights = [np.ptp(vs[i, :, 1]) - np.ptp(vs[K + i, :, 1]) for i in range(K)]
    volumes = [volume(vs[i], model.faces) / volume(vs[K + i], model.faces) for i in range(K)]
    assert max(abs(h) for h in heights) > 0.15        # +-2 sd of the first component: 15+ cm of height
    assert heights[0] > 0                              # +beta_0 is taller (sign convention)
    # some component changes the volume by 20+% while changing height by under 3 cm (weight, not size)
    assert any(abs(r - 1) > 0.2 and abs(h) < 0.03 for h, r in zip(heights, volumes))


def test_loads_in_smplx_and_agrees(model, tmp_path):
    smplx = pytest.importorskip("smplx")
    shutil.copy(FULL, tmp_path / "SMPLH_NEUTRAL.npz")
    ref = smplx.SMPLH(model_path=str(tmp_path), ext="npz", use_pca=False, gender="neutral", num_betas=10)
    g = torch.Generator().manual_seed(0)
    B = 3
    params = dict(
        betas=torch.randn(B, 10, generator=g), global_orient=0.5 * torch.randn(B, 3, generator=g),
        body_pose=0.4 * torch.randn(B, 63, generator=g), left_hand_pose=0.4 * torch.randn(B, 45, generator=g),
        right_hand_pose=0.4 * torch.randn(B, 45, generator=g), transl=torch.randn(B, 3, generator=g),
    )
    with torch.no_grad():
        theirs = ref(**params, return_verts=True)
        ours = model(**params)
    assert (theirs.vertices - ours.vertices).abs().max() < 1e-5
    assert (theirs.joints[:, :52] - ours.joints[:, :52]).abs().max() < 1e-5


def test_lite_variant_matches_full(model, rest):
    lite = BodyModel.default(variant="lite")
    assert lite.kind == "smplh" and 6500 < lite.num_vertices < 7300
    with torch.no_grad():
        out = lite()
    v, j = out.vertices[0].numpy(), out.joints[0].numpy()
    v0, j0 = rest
    assert abs(np.ptp(v[:, 1]) - np.ptp(v0[:, 1])) < 0.01
    assert np.linalg.norm(j - j0, axis=1).mean() < 0.001
    assert set(landmarks(lite)) == set(landmarks(model))
    # same skeleton and shape space: parameters carry over between the variants
    g = torch.Generator().manual_seed(1)
    params = dict(betas=torch.randn(4, 10, generator=g), body_pose=0.4 * torch.randn(4, 63, generator=g),
                  right_hand_pose=0.3 * torch.randn(4, 45, generator=g))
    with torch.no_grad():
        a, b = model(**params), lite(**params)
    assert (a.joints - b.joints).norm(dim=-1).max() < 0.002


@pytest.mark.skipif(not os.environ.get("INTERACT_BUILD_TESTS"), reason="rebuilds the asset from anny (minutes); "
                    "set INTERACT_BUILD_TESTS=1 with the build extra installed")
def test_build_tool_reproduces_shipped_files():
    pytest.importorskip("anny")
    tool = Path(__file__).resolve().parents[2] / "tools" / "build_default_body.py"
    res = subprocess.run([sys.executable, str(tool), "--check"], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
