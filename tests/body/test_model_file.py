"""Loading model files: kinds, folders, chumpy-era pickles without chumpy, and clear errors."""

import os
import pickle

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.body.model_file import load_model_file
from interact.errors import InteractError
from tests.body.synthetic import make_arrays, write_npz, write_pkl


@pytest.mark.parametrize("kind,joints,verts", [("smpl", 24, 6890), ("smplh", 52, 6890), ("smplx", 55, 10475)])
def test_kind_is_inferred_from_arrays(model_files, kind, joints, verts):
    for ext in ("npz", "pkl"):
        m = BodyModel.from_file(model_files[kind][ext])
        assert (m.kind, m.num_joints, m.num_vertices) == (kind, joints, verts)
        assert len(m.joint_names) == joints and m.joint_names[0] == "pelvis"


def test_smplx_style_folder(model_files):
    root = model_files["smpl"]["root"]
    assert BodyModel.from_file(root, kind="smplh").kind == "smplh"
    assert BodyModel.from_file(root / "smplx").kind == "smplx"
    with pytest.raises(InteractError, match="several model kinds"):
        BodyModel.from_file(root)
    with pytest.raises(InteractError, match="no female model file"):
        BodyModel.from_file(root / "smpl", gender="female")


def test_smplh_without_mano_components_loads(tmp_path):
    arrays = make_arrays("smplh", hand_pca=False)
    m = BodyModel.from_file(write_npz(arrays, tmp_path / "SMPLH_NEUTRAL.npz"))
    out = m(left_hand_pose=torch.randn(2, 45) * 0.3)
    assert out.vertices.shape == (2, 6890, 3)
    with pytest.raises(InteractError, match="no hand PCA components"):
        BodyModel.from_file(tmp_path / "SMPLH_NEUTRAL.npz", use_pca=True)


def test_zero_posedirs_are_skipped(tmp_path):
    path = write_npz(make_arrays("smpl", zero_posedirs=True), tmp_path / "m.npz")
    assert load_model_file(path).posedirs is None


class _Evil:
    def __reduce__(self):
        return (os.system, ("touch /tmp/interact_pwned",))


def test_pickle_that_runs_code_is_refused(tmp_path):
    if os.path.exists("/tmp/interact_pwned"):
        os.remove("/tmp/interact_pwned")
    path = tmp_path / "evil.pkl"
    with open(path, "wb") as fh:
        pickle.dump({"v_template": _Evil()}, fh, protocol=2)
    with pytest.raises(InteractError, match="refused by the safe model-file unpickler"):
        BodyModel.from_file(path)
    assert not os.path.exists("/tmp/interact_pwned")


def test_official_chumpy_pickles_load(tmp_path):
    """The stand-in pickles what chumpy and the old scipy pickled: `__builtin__.set` in every Ch's
    state and `scipy.sparse.csc.csc_matrix`; both load, and equal the .npz of the same arrays."""
    data = make_arrays("smpl")
    path = write_pkl(data, tmp_path / "SMPL_NEUTRAL.pkl")
    raw = path.read_bytes()
    assert b"c__builtin__\nset" in raw and b"cscipy.sparse.csc\ncsc_matrix" in raw and b"cchumpy.ch\nCh" in raw
    m = load_model_file(path)
    np.testing.assert_allclose(m.v_template, data["v_template"], rtol=1e-6)
    np.testing.assert_allclose(m.J_regressor, data["J_regressor"])


def test_a_set_of_objects_is_refused(tmp_path):
    path = tmp_path / "sets.pkl"
    with open(path, "wb") as fh:
        pickle.dump({"v_template": {("a", 1)}}, fh, protocol=2)
    with pytest.raises(InteractError, match="non-plain values"):
        BodyModel.from_file(path)


@pytest.mark.parametrize("case", ["missing", "corrupted", "other_kind", "mano", "wrong_ext"])
def test_bad_files_give_one_clear_line(tmp_path, case):
    if case == "missing":
        path, pattern = tmp_path / "nope.npz", "not found"
    elif case == "corrupted":
        path, pattern = tmp_path / "bad.npz", "corrupted"
        path.write_bytes(b"PK\x03\x04 this is not a zip")
    elif case == "other_kind":
        path, pattern = tmp_path / "o.npz", "missing v_template"
        np.savez(path, vertices=np.zeros((5, 3)))
    elif case == "mano":
        arrays = make_arrays("smpl")
        arrays["J_regressor"] = arrays["J_regressor"][:16]
        arrays["weights"] = arrays["weights"][:, :16]
        arrays["kintree_table"] = arrays["kintree_table"][:, :16]
        arrays.pop("posedirs")
        path, pattern = write_npz(arrays, tmp_path / "MANO.npz"), "16 joints"
    else:
        path, pattern = tmp_path / "m.obj", "unsupported model file type"
        path.write_text("v 0 0 0\n")
    with pytest.raises(InteractError, match=pattern) as err:
        BodyModel.from_file(path)
    assert "\n" not in str(err.value)


def test_wrong_kind_requested(model_files):
    with pytest.raises(InteractError, match="is a smplh file"):
        BodyModel.from_file(model_files["smplh"]["npz"], kind="smplx")


def test_parameter_errors(model_files):
    m = BodyModel.from_file(model_files["smplh"]["npz"])
    with pytest.raises(InteractError, match=r"body_pose has shape \(2, 60\)"):
        m(body_pose=torch.zeros(2, 60))
    with pytest.raises(InteractError, match="NaN"):
        m(global_orient=torch.tensor([[float("nan"), 0, 0]]))
    with pytest.raises(InteractError, match="unknown body parameter"):
        m(jaw_pose=torch.zeros(1, 3))
    with pytest.raises(InteractError, match="different batch sizes"):
        m(body_pose=torch.zeros(2, 63), transl=torch.zeros(3, 3))


def test_missing_parameters_default_to_zero_at_batch_size(model_files):
    m = BodyModel.from_file(model_files["smplx"]["npz"])
    out = m(transl=torch.ones(4, 3))  # smplx fails here unless every tensor is passed
    rest = m()
    assert out.vertices.shape[0] == 4
    torch.testing.assert_close(out.vertices[2] - 1.0, rest.vertices[0], atol=1e-5, rtol=0)  # float32 of v + 1 - 1


def test_fewer_betas_than_the_file_holds(model_files):
    m = BodyModel.from_file(model_files["smplx"]["npz"])
    assert m.num_betas == 300
    b = torch.randn(2, 3)
    full = torch.zeros(2, 300)
    full[:, :3] = b
    torch.testing.assert_close(m(betas=b).vertices, m(betas=full).vertices, atol=1e-5, rtol=0)
