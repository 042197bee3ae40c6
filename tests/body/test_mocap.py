"""CMU ASF/AMC reading and retargeting, on files written here (the tests never read ../shared),
and the pose prior learnt from those clips."""

from __future__ import annotations

import gzip

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.body.mocap import CMU_JOINTS, SEGMENTS, joint_positions, read_amc, read_asf, retarget
from interact.body.prior import PosePrior, SEED_POSTURES, joint_limits, mirror_body_pose
from interact.errors import InteractError

ASF = """# a two-bone arm in CMU form
:version 1.10
:units
  mass 1.0
  length 0.45
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name upper
     direction 1 0 0
     length 10
     axis 0 0 0  XYZ
    dof rz
  end
  begin
     id 2
     name lower
     direction 0 1 0
     length 5
     axis 0 0 90  XYZ
    dof rx
  end
:hierarchy
  begin
    root upper
    upper lower
  end
"""
AMC = """:FULLY-SPECIFIED
:DEGREES
1
root 0 0 0 0 0 0
upper 0
lower 0
2
root 1 2 3 0 90 0
upper 90
lower 90
"""


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mocap")
    (tmp / "arm.asf.gz").write_bytes(gzip.compress(ASF.replace("\n", "\r\n").encode()))   # CMU files: CRLF
    (tmp / "arm.amc").write_text(AMC)
    sk = read_asf(tmp / "arm.asf.gz")
    return sk, read_amc(tmp / "arm.amc", sk)


def test_forward_kinematics_by_hand(arm):
    sk, motion = arm
    assert sk.scale == pytest.approx(0.0254 / 0.45) and sk.bones["lower"].dofs == ("rx",)
    p = joint_positions(sk, motion)
    u = sk.scale
    to_z_up = lambda v: np.array([v[0], -v[2], v[1]]) * u      # the file's +Y up -> +Z up
    # frame 1: rest; the upper bone ends 10 units along +x, the lower 5 along +y beyond it
    np.testing.assert_allclose(p["upper"][0], to_z_up([10, 0, 0]), atol=1e-9)
    np.testing.assert_allclose(p["lower"][0], to_z_up([10, 5, 0]), atol=1e-9)
    # frame 2: root at (1,2,3) turned 90 deg about y; upper 90 about z (+x -> +y); lower's rx in its
    # axis frame C = Rz(90), i.e. about the world's y: its +y direction stays
    Ry = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    end_upper = np.array([1, 2, 3]) + Ry @ np.array([0, 10, 0])
    lower_dir = Ry @ np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]]) @ np.array([0, 1, 0])
    np.testing.assert_allclose(p["upper"][1], to_z_up(end_upper), atol=1e-9)
    np.testing.assert_allclose(p["lower"][1], to_z_up(end_upper + 5 * lower_dir), atol=1e-9)


def test_bad_files_are_one_line(tmp_path, arm):
    with pytest.raises(InteractError, match="not found"):
        read_asf(tmp_path / "none.asf")
    (tmp_path / "x.asf").write_text("nothing here")
    with pytest.raises(InteractError, match="not an ASF skeleton"):
        read_asf(tmp_path / "x.asf")
    (tmp_path / "x.amc").write_text("upper 1 2\n")
    with pytest.raises(InteractError, match="before the first frame"):
        read_amc(tmp_path / "x.amc", arm[0])


@pytest.fixture(scope="module")
def body():
    return BodyModel.default()


def test_retarget_recovers_a_posed_body(body):
    """Targets made by the body itself in known poses come back: every matched segment's direction
    within 3 degrees (twist about a limb is not seen in joint positions, so pose vectors may differ),
    and the fitted pose keeps within the joint limits."""
    rng = np.random.default_rng(0)
    lim = joint_limits().numpy()
    pose = rng.uniform(lim[..., 0] * 0.5, lim[..., 1] * 0.5).reshape(1, -1).repeat(6, 0)
    pose += rng.normal(0, 0.05, pose.shape)
    pose = np.clip(pose.reshape(6, 21, 3), lim[..., 0], lim[..., 1]).reshape(6, 63).astype(np.float32)
    orient = rng.normal(0, 0.4, (6, 3)).astype(np.float32)
    with torch.no_grad():
        J = body(global_orient=torch.as_tensor(orient), body_pose=torch.as_tensor(pose)).joints.numpy()
    names = list(body.joint_names)
    targets = {j: J[:, names.index(j)] for j in CMU_JOINTS}
    fit = retarget(body, targets, iters=400)
    with torch.no_grad():
        out = body(**{k: torch.as_tensor(v) for k, v in fit.items()}).joints.numpy()
    for s, e in SEGMENTS:
        a, b = out[:, names.index(e)] - out[:, names.index(s)], J[:, names.index(e)] - J[:, names.index(s)]
        cos = (a * b).sum(1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        assert np.degrees(np.arccos(np.clip(cos, -1, 1))).max() < 3.0, (s, e)
    np.testing.assert_allclose(out[:, 0], J[:, 0], atol=1e-5)                    # transl puts the pelvis back
    from interact.body.prior import limit_penalty

    assert float(limit_penalty(torch.as_tensor(fit["body_pose"]), joint_limits()).max()) < 1e-3


def test_mirroring_twice_is_the_identity_and_swaps_sides():
    pose = torch.randn(4, 63)
    torch.testing.assert_close(mirror_body_pose(mirror_body_pose(pose)), pose)
    m = mirror_body_pose(pose).reshape(4, 21, 3)
    torch.testing.assert_close(m[:, 0], pose.reshape(4, 21, 3)[:, 1] * torch.tensor([1.0, -1.0, -1.0]))  # hips


def test_the_learnt_prior_prefers_poses_people_take():
    prior = PosePrior()
    assert len(prior.clips) >= 10 and prior.dims.numel() == 42
    natural = torch.stack([SEED_POSTURES[k] for k in ("standing", "sitting", "kneeling")])
    lim = joint_limits()
    g = torch.Generator().manual_seed(0)
    odd = (lim[..., 0] + (lim[..., 1] - lim[..., 0]) * torch.rand(64, 21, 3, generator=g)).reshape(64, 63)
    assert prior(natural).max() < prior(odd).median()
    # its gradient leads an odd pose toward likelier ones
    x = odd[:8].clone().requires_grad_(True)
    before = prior(x).detach()
    opt = torch.optim.Adam([x], lr=0.02)
    for _ in range(50):
        opt.zero_grad()
        prior(x).sum().backward()
        opt.step()
    assert (prior(x).detach() < 0.5 * before).all()


def test_a_real_cmu_walk_reads_and_retargets(body):
    """2 s of CMU clip 02_01 (walking, shipped in tests/body/data with its credit): a person's height
    and walking speed come out of the reader, and the retargeted body walks with straight-ish,
    alternating legs."""
    from pathlib import Path

    from interact.body.mocap import body_joints

    data = Path(__file__).parent / "data"
    sk = read_asf(data / "cmu_02.asf.gz")
    motion = read_amc(data / "cmu_02_01_first240.amc.gz", sk)
    J = body_joints(joint_positions(sk, motion))
    assert len(J["pelvis"]) == 240
    assert 0.85 < np.median(J["pelvis"][:, 2]) < 1.1                          # hips about a metre up
    assert 1.35 < np.median(J["head"][:, 2] - np.minimum(J["left_ankle"][:, 2], J["right_ankle"][:, 2])) < 1.7
    speed = np.linalg.norm(J["pelvis"][-1, :2] - J["pelvis"][0, :2]) / 2.0    # 120 fps
    assert 0.8 < speed < 1.8                                                  # a walk, m/s
    step = {k: v[::20] for k, v in J.items()}
    fit = retarget(body, step, iters=250)
    names = list(body.joint_names)
    knee = fit["body_pose"].reshape(-1, 21, 3)[:, names.index("left_knee") - 1]
    assert np.degrees(np.linalg.norm(knee, axis=1)).max() > 20                 # the knee bends in the swing
    with torch.no_grad():
        out = body(**{k: torch.as_tensor(v) for k, v in fit.items()}).joints.numpy()
    ahead = out[:, names.index("left_ankle"), :2] - out[:, names.index("right_ankle"), :2]
    direction = (J["pelvis"][-1, :2] - J["pelvis"][0, :2]) / (2.0 * speed)
    lead = ahead @ direction
    assert lead.max() > 0.1 and lead.min() < -0.1                             # the feet take turns in front
