"""The body's facing, one definition for every reader (suite checks, motion headings, cameras, the
pose-text features): the body's left runs from the right hip to the left hip (plus from the right
shoulder to the left shoulder, steadier when the pelvis twists), and its forward is left x up
(SMPL: left +X, up +Y, forward +Z = X x Y). World frame, +Z up. Joints are numpy arrays or torch
tensors (..., J, 3), indexed by name through `index` (the SMPL joints' order by default).
"""

from __future__ import annotations

import numpy as np

from interact.body.skeleton import SMPL_JOINT


def across(joints, index: dict = SMPL_JOINT, shoulders: bool = True):
    """(..., 3) the body's right-to-left axis: right hip to left hip, plus right shoulder to left
    shoulder where `shoulders` (not normalised)."""
    at = lambda name: joints[..., index[name], :]  # noqa: E731
    left = at("left_hip") - at("right_hip")
    return left + (at("left_shoulder") - at("right_shoulder")) if shoulders else left


def forward(left, up=None):
    """(..., 3) the way the chest faces: `left` x `up`. `up` defaults to world +Z (the heading, flat
    on the floor); the trunk's own axis gives the chest's direction in 3-D."""
    if isinstance(left, np.ndarray):
        return np.cross(left, np.array([0.0, 0.0, 1.0]) if up is None else up)
    import torch

    if up is None:
        up = torch.zeros_like(left)
        up[..., 2] = 1
    return torch.cross(left, up, dim=-1)


def torso_axes(joints: np.ndarray, index: dict = SMPL_JOINT) -> tuple[np.ndarray, np.ndarray]:
    """(up, forward) unit vectors of one body's torso (`joints` (J, 3)): pelvis -> neck, and the way
    the chest faces."""
    up = joints[index["neck"]] - joints[index["pelvis"]]
    up /= max(np.linalg.norm(up), 1e-12)
    fwd = forward(across(joints, index), up)
    fwd /= max(np.linalg.norm(fwd), 1e-12)
    return up, fwd
