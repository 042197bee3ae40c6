"""The body core agrees with the smplx library on the same model file (vertices and joints, 1e-5 m)."""

import numpy as np
import pytest
import smplx
import torch

from interact.body import BodyModel

ATOL = 1e-5


def random_params(kind, B, seed, num_betas=10, num_expr=10):
    g = torch.Generator().manual_seed(seed)
    r = lambda *s, scale=0.4: (torch.randn(*s, generator=g) * scale)  # noqa: E731
    p = dict(betas=r(B, num_betas, scale=1.0), global_orient=r(B, 3), transl=r(B, 3, scale=0.5))
    p["body_pose"] = r(B, 69 if kind == "smpl" else 63)
    if kind != "smpl":
        p["left_hand_pose"] = r(B, 45)
        p["right_hand_pose"] = r(B, 45)
    if kind == "smplx":
        p.update(jaw_pose=r(B, 3), leye_pose=r(B, 3), reye_pose=r(B, 3), expression=r(B, num_expr, scale=1.0))
    return p


def reference(kind, path, B, **kw):
    cls = {"smpl": smplx.SMPL, "smplh": smplx.SMPLH, "smplx": smplx.SMPLX}[kind]
    if kind != "smpl":
        kw.setdefault("use_pca", False)
    if kind == "smpl":  # smplx's SMPL class always unpickles a path; hand it the arrays
        kw["data_struct"] = smplx.utils.Struct(**np.load(path))
    else:
        kw["ext"] = "npz"
    return cls(model_path=str(path), batch_size=B, num_betas=10, **kw)


@pytest.mark.parametrize("kind", ["smpl", "smplh", "smplx"])
@pytest.mark.parametrize("B", [1, 64])
def test_matches_smplx(model_files, kind, B):
    path = model_files[kind]["npz"]
    ours = BodyModel.from_file(path, num_betas=10)
    ref = reference(kind, path, B)
    params = random_params(kind, B, seed=B)
    with torch.no_grad():
        expected = ref(**params)
    got = ours(**params)
    J = ours.num_joints
    assert got.vertices.shape == (B, ours.num_vertices, 3)
    assert got.joints.shape == (B, J, 3)
    assert got.vertices.dtype == torch.float32
    torch.testing.assert_close(got.vertices, expected.vertices, atol=ATOL, rtol=0)
    torch.testing.assert_close(got.joints, expected.joints[:, :J], atol=ATOL, rtol=0)


@pytest.mark.parametrize("kind", ["smplh", "smplx"])
def test_pca_hands_and_hand_mean_match_smplx(model_files, kind):
    path = model_files[kind]["npz"]
    for flat in (False, True):
        ours = BodyModel.from_file(path, num_betas=10, use_pca=True, num_pca_comps=12, flat_hand_mean=flat)
        ref = reference(kind, path, 4, use_pca=True, num_pca_comps=12, flat_hand_mean=flat)
        params = random_params(kind, 4, seed=3)
        params["left_hand_pose"] = torch.randn(4, 12)
        params["right_hand_pose"] = torch.randn(4, 12)
        with torch.no_grad():
            expected = ref(**params)
        torch.testing.assert_close(ours(**params).vertices, expected.vertices, atol=ATOL, rtol=0)


@pytest.mark.parametrize("kind", ["smpl", "smplh", "smplx"])
def test_pkl_loads_without_chumpy_and_equals_npz(model_files, kind):
    import sys

    assert "chumpy" not in sys.modules
    a = BodyModel.from_file(model_files[kind]["npz"])
    b = BodyModel.from_file(model_files[kind]["pkl"])
    assert a.kind == b.kind == kind
    params = random_params(kind, 3, seed=7, num_betas=a.num_betas if kind != "smplx" else 10)
    torch.testing.assert_close(a(**params).vertices, b(**params).vertices, atol=1e-6, rtol=0)


@pytest.mark.parametrize("kind", ["smpl", "smplh"])
def test_gradients_match_smplx(model_files, kind):
    """Gradients in the pose, the fingers and the shape (through the rest joints of the chain)."""
    path = model_files[kind]["npz"]
    ours, ref = BodyModel.from_file(path, num_betas=10), reference(kind, path, 8)
    params = random_params(kind, 8, seed=11)
    names = [k for k in ("body_pose", "right_hand_pose", "betas") if k in params]
    grads = []
    for model in (ours, ref):
        leaves = {k: params[k].clone().requires_grad_(True) for k in names}
        out = model(**{**params, **leaves})
        ((out.vertices ** 2).sum() + (out.joints[:, :22] ** 2).sum()).backward()
        grads.append([leaves[k].grad for k in names])
    for a, b in zip(*grads):
        torch.testing.assert_close(a, b, atol=1e-4, rtol=1e-4)


def test_shaped_body_subset_and_frozen_are_exact(model_files):
    path = model_files["smplh"]["npz"]
    model = BodyModel.from_file(path, num_betas=10)
    params = random_params("smplh", 5, seed=5)
    full = model(**params)
    betas = params.pop("betas")
    ids = np.arange(0, model.num_vertices, 7)
    frozen = {"left_hand_pose": params["left_hand_pose"][:1], "right_hand_pose": params["right_hand_pose"][:1]}
    params["left_hand_pose"] = params["left_hand_pose"][:1].expand(5, -1)
    params["right_hand_pose"] = params["right_hand_pose"][:1].expand(5, -1)
    full = model(betas=betas, **params)
    fixed = {k: v for k, v in params.items() if k not in frozen}
    sub = model.shaped(betas, vertex_ids=ids, frozen=frozen)(**fixed)
    torch.testing.assert_close(sub.vertices, full.vertices[:, ids], atol=1e-6, rtol=0)
    torch.testing.assert_close(sub.joints, full.joints, atol=1e-6, rtol=0)


def test_zero_posedirs_fast_path_matches_smplx(tmp_path):
    from tests.body.synthetic import make_arrays, write_npz

    path = write_npz(make_arrays("smplh", zero_posedirs=True), tmp_path / "SMPLH_NEUTRAL.npz")
    ours = BodyModel.from_file(path, num_betas=10)
    assert ours.posedirs is None
    params = random_params("smplh", 8, seed=2)
    betas = params.pop("betas")[:1]
    with torch.no_grad():
        expected = reference("smplh", path, 8)(betas=betas.expand(8, -1), **params)
    got = ours.shaped(betas)(**params)
    torch.testing.assert_close(got.vertices, expected.vertices, atol=ATOL, rtol=0)
    torch.testing.assert_close(got.joints, expected.joints[:, :52], atol=ATOL, rtol=0)
