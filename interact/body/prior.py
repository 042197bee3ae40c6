"""Pose prior for the 21 SMPL body joints: anatomical limits per joint and axis, seed postures,
and a Gaussian mixture learnt from real motion capture (`PosePrior`).

Axes are SMPL's joint frames in the T-pose (+X the body's left, +Y up, +Z forward). Worked out
from the rest geometry: knee flexion is +x, hip flexion -x, forward bending of the spine +x,
raising the LEFT arm +z (the right arm -z), bending the left elbow -y (the right elbow +y).
Limits are on axis-angle components, a close proxy for Euler angles within these ranges.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import numpy as np
import torch

from interact.body.skeleton import SMPL_BODY_JOINTS

D = math.pi / 180.0
PRIOR_FILE = Path(__file__).resolve().parent / "assets" / "pose_prior.npz"

# joint: ((x_lo, x_hi), (y_lo, y_hi), (z_lo, z_hi)) in radians; the left side, mirrored for right
_LEFT_LIMITS = {
    "hip": ((-140 * D, 30 * D), (-50 * D, 50 * D), (-30 * D, 75 * D)),
    "knee": ((0.0, 155 * D), (-15 * D, 15 * D), (-10 * D, 10 * D)),
    "ankle": ((-45 * D, 45 * D), (-30 * D, 30 * D), (-25 * D, 25 * D)),
    "foot": ((-30 * D, 30 * D), (-10 * D, 10 * D), (-10 * D, 10 * D)),
    "collar": ((-20 * D, 20 * D), (-25 * D, 25 * D), (-15 * D, 30 * D)),
    "shoulder": ((-90 * D, 90 * D), (-110 * D, 80 * D), (-90 * D, 100 * D)),
    "elbow": ((-90 * D, 90 * D), (-150 * D, 5 * D), (-10 * D, 10 * D)),
    "wrist": ((-80 * D, 80 * D), (-40 * D, 40 * D), (-70 * D, 70 * D)),
}
_CENTRAL_LIMITS = {
    "spine1": ((-30 * D, 60 * D), (-35 * D, 35 * D), (-30 * D, 30 * D)),
    "spine2": ((-20 * D, 40 * D), (-25 * D, 25 * D), (-20 * D, 20 * D)),
    "spine3": ((-20 * D, 40 * D), (-25 * D, 25 * D), (-20 * D, 20 * D)),
    "neck": ((-40 * D, 50 * D), (-60 * D, 60 * D), (-35 * D, 35 * D)),
    "head": ((-30 * D, 40 * D), (-40 * D, 40 * D), (-30 * D, 30 * D)),
}


def _mirror(limits):
    """Left -> right: the y and z rotations change sign under the x-mirror."""
    (xl, xh), (yl, yh), (zl, zh) = limits
    return (xl, xh), (-yh, -yl), (-zh, -zl)


def joint_limits(device="cpu") -> torch.Tensor:
    """(21, 3, 2) lower/upper limits of `body_pose` (joints 1..21)."""
    rows = []
    for name in SMPL_BODY_JOINTS[1:]:
        if name in _CENTRAL_LIMITS:
            rows.append(_CENTRAL_LIMITS[name])
            continue
        side, part = name.split("_", 1)
        lim = _LEFT_LIMITS[part]
        rows.append(lim if side == "left" else _mirror(lim))
    return torch.tensor(rows, dtype=torch.float32, device=device)


def limit_penalty(body_pose: torch.Tensor, limits: torch.Tensor) -> torch.Tensor:
    """(B, 63) axis-angle -> (B,) sum of squared excursions beyond the limits."""
    p = body_pose.reshape(body_pose.shape[0], -1, 3)[:, : limits.shape[0]]
    lo, hi = limits[..., 0], limits[..., 1]
    return (torch.relu(lo - p) ** 2 + torch.relu(p - hi) ** 2).sum((1, 2))


def _pose(**joints) -> torch.Tensor:
    """A (63,) body_pose from {joint_name: (x, y, z) degrees}; `side_` keys set both sides mirrored."""
    pose = torch.zeros(21, 3)
    index = {n: i - 1 for i, n in enumerate(SMPL_BODY_JOINTS)}
    for key, (x, y, z) in joints.items():
        if key.startswith("both_"):
            part = key[5:]
            pose[index[f"left_{part}"]] = torch.tensor([x, y, z]) * D
            pose[index[f"right_{part}"]] = torch.tensor([x, -y, -z]) * D
        else:
            pose[index[key]] = torch.tensor([x, y, z]) * D
    return pose.reshape(-1)


ARMS_DOWN = dict(both_shoulder=(0, 0, -65), both_elbow=(0, -15, 0))
SEED_POSTURES = {
    "standing": _pose(**ARMS_DOWN),
    "sitting": _pose(both_hip=(-85, 0, 5), both_knee=(85, 0, 0), both_shoulder=(0, -20, -55),
                     both_elbow=(0, -40, 0)),
    "riding": _pose(both_hip=(-75, 0, 12), both_knee=(70, 0, 0), spine1=(15, 0, 0), both_shoulder=(0, -45, -40),
                    both_elbow=(0, -20, 0)),
    "lying": _pose(both_shoulder=(0, 0, -70), both_elbow=(0, -10, 0)),
    "kneeling": _pose(both_hip=(-5, 0, 5), both_knee=(100, 0, 0), both_ankle=(30, 0, 0), **ARMS_DOWN),
    "squatting": _pose(both_hip=(-115, 0, 15), both_knee=(130, 0, 0), both_ankle=(20, 0, 0), spine1=(20, 0, 0),
                       both_shoulder=(0, -40, -50), both_elbow=(0, -20, 0)),
    "leaning": _pose(spine1=(20, 0, 0), both_shoulder=(0, -50, -40), both_elbow=(0, -10, 0)),
}
SEED_POSTURES["sitting_floor"] = _pose(both_hip=(-85, 0, 8), both_knee=(15, 0, 0), spine1=(10, 0, 0),
                                       both_shoulder=(0, -20, -60), both_elbow=(0, -20, 0))
SEED_POSTURES["walking"] = _pose(left_hip=(-20, 0, 0), right_hip=(15, 0, 0), left_knee=(15, 0, 0),
                                 right_knee=(10, 0, 0), **ARMS_DOWN)


def seed_pose(posture: str | None, device="cpu") -> torch.Tensor:
    """(63,) body_pose to start an optimisation in `posture` (standing when unknown)."""
    return SEED_POSTURES.get(posture or "standing", SEED_POSTURES["standing"]).to(device, copy=True)


def relaxed_hand(num_joints: int = 15, side: str = "left", curl: float = 0.25, device="cpu") -> torch.Tensor:
    """(45,) finger pose with a natural slight curl (SMPL-H order: index, middle, pinky, ring, thumb).

    Finger flexion is about the joint's z axis: -z curls the left fingers toward the palm, +z the right.
    """
    sign = -1.0 if side == "left" else 1.0
    pose = torch.zeros(num_joints, 3, device=device)
    pose[:12, 2] = sign * curl                    # four fingers, all three joints
    pose[12:, 2] = sign * curl * 0.4              # thumb: less
    return pose.reshape(-1)


def mirror_body_pose(pose):
    """(N, 63) body poses of the mirror-image body (left and right swapped, reflected in x): each
    joint's axis-angle (x, y, z) becomes (x, -y, -z) on the other side. numpy or torch."""
    names = SMPL_BODY_JOINTS[1:]
    swap = [names.index(n.replace("left_", "@").replace("right_", "left_").replace("@", "right_")) for n in names]
    p = pose.reshape(pose.shape[0], len(names), 3)[:, swap]
    sign = p.new_tensor([1.0, -1.0, -1.0]) if isinstance(p, torch.Tensor) else np.array([1.0, -1.0, -1.0])
    return (p * sign).reshape(pose.shape[0], -1)


class PosePrior:
    """How unlike real people a body pose is: the negative log-likelihood of a Gaussian mixture
    over the `body_pose` numbers of the joints motion capture sees (`dims`: hips, knees, ankles,
    spine, neck, shoulders, elbows), learnt from CMU clips (`tools/learn_pose_prior.py`), in
    SMPLify's max-mixture form: min over components of 0.5 |L_k^-1 (x - mu_k)|^2 - log w_k +
    log |L_k| (L_k the covariance's Cholesky factor), offset so its smallest possible value is 0.
    `without(joints)` is the same mixture's marginal over the other joints."""

    def __init__(self, path: Path = PRIOR_FILE, device="cpu"):
        z = np.load(path)
        self._set(z["dims"], z["means"], z["covs"], z["weights"], device)
        self.clips = [str(c) for c in z["clips"]]

    def _set(self, dims, means, covs, weights, device):
        self._arrays = (np.asarray(dims), np.asarray(means, np.float64), np.asarray(covs, np.float64),
                        np.asarray(weights, np.float64), device)
        L = np.linalg.cholesky(self._arrays[2])
        const = -np.log(self._arrays[3]) + np.log(np.diagonal(L, axis1=1, axis2=2)).sum(1)
        f32 = dict(dtype=torch.float32, device=device)
        self.dims = torch.as_tensor(dims, dtype=torch.long, device=device)       # (D,) of the 63
        self.means = torch.as_tensor(means, **f32)                               # (K, D)
        self.whiten = torch.as_tensor(np.linalg.inv(L).transpose(0, 2, 1), **f32)  # (K, D, D): x @ W = L^-1 x
        self.const = torch.as_tensor(const - const.min(), **f32)                 # (K,)

    def without(self, joints) -> "PosePrior":
        """The mixture's marginal over every joint but `joints` (names of `SMPL_BODY_JOINTS`): what
        it says of the rest of the body, saying nothing of these (their rows and columns of each
        covariance dropped). All joints named: a prior of no dimensions, 0 for every pose."""
        dims, means, covs, weights, device = self._arrays
        drop = {3 * (SMPL_BODY_JOINTS.index(j) - 1) + a for j in joints for a in range(3)}
        keep = np.array([i for i, d in enumerate(dims) if int(d) not in drop], dtype=np.int64)
        out = object.__new__(PosePrior)
        out.clips = self.clips
        out._set(dims[keep], means[:, keep], covs[:, keep][:, :, keep], weights, device)
        return out

    def __call__(self, body_pose: torch.Tensor) -> torch.Tensor:
        """(B, 63) -> (B,)"""
        if self.dims.numel() == 0:
            return body_pose.new_zeros(body_pose.shape[0])
        d = body_pose[:, None, self.dims] - self.means                           # (B, K, D)
        z = torch.einsum("bkd,kde->bke", d, self.whiten)
        return (0.5 * (z ** 2).sum(-1) + self.const).amin(1)


@lru_cache(maxsize=32)
def pose_prior(device: str = "cpu", without: tuple = ()) -> PosePrior:
    """The shipped prior on `device`, loaded once; `without`: joint names it leaves out (its marginal)."""
    prior = PosePrior(PRIOR_FILE, device) if not without else pose_prior(device)
    return prior.without(without) if without else prior
