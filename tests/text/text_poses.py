"""Pose builders for the text tests: one body model per session (fixture `bodies` in conftest.py)."""

from __future__ import annotations

import math
import warnings

import torch

# joint name -> body_pose slot (joint index - 1)
SLOT = {n: i - 1 for i, n in enumerate((
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2", "left_ankle", "right_ankle",
    "spine3", "left_foot", "right_foot", "neck", "left_collar", "right_collar", "head", "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist"))}


def world_orient(yaw, extra=None):
    """global_orient (B,3): +90 deg about X (SMPL +Y up -> world +Z up), then a yaw about world Z."""
    from interact.body.rotations import axis_angle_to_matrix, matrix_to_axis_angle

    yaw = torch.as_tensor(yaw, dtype=torch.float32).reshape(-1)
    z = torch.zeros_like(yaw)
    Rz = axis_angle_to_matrix(torch.stack([z, z, yaw], -1))
    Rx = axis_angle_to_matrix(torch.tensor([math.pi / 2, 0.0, 0.0])).expand_as(Rz)
    R = Rz @ Rx
    if extra is not None:
        R = R @ axis_angle_to_matrix(torch.as_tensor(extra, dtype=torch.float32).reshape(-1, 3).expand(R.shape[0], 3))
    return matrix_to_axis_angle(R)


class Bodies:
    """World joints from body_pose with the session's body: BodyModel.default(), or the generic skeleton."""

    def __init__(self):
        self.model = None
        try:
            from interact.body import BodyModel

            self.model = BodyModel.default()
            self.name = "BodyModel.default()"
        except Exception as exc:  # the default body asset is built by another stage
            from interact.text.pose.alignment import GENERIC_REST

            warnings.warn(f"default body unavailable ({exc}); text tests use the generic skeleton")
            self.rest = torch.tensor(GENERIC_REST)
            self.name = "generic skeleton"

    def joints(self, body_pose, global_orient=None, transl=None):
        body_pose = torch.as_tensor(body_pose, dtype=torch.float32).reshape(-1, 63)
        B = body_pose.shape[0]
        if global_orient is None:
            global_orient = world_orient(torch.zeros(B))
        if self.model is not None:
            out = self.model(body_pose=body_pose, global_orient=global_orient,
                             transl=transl if transl is not None else torch.zeros(B, 3))
            j = out.joints[:, :22]
        else:
            from interact.body.rotations import axis_angle_to_matrix
            from interact.text.pose.alignment import forward_kinematics

            rot = axis_angle_to_matrix(body_pose.reshape(B, 21, 3))
            j = forward_kinematics(self.rest, rot, axis_angle_to_matrix(global_orient))
            if transl is not None:
                j = j + transl[:, None]
        return j


_BODIES = None


def get_bodies() -> Bodies:
    global _BODIES
    if _BODIES is None:
        _BODIES = Bodies()
    return _BODIES


def pose(**joints) -> torch.Tensor:
    """body_pose (1,63) from joint name -> axis-angle."""
    bp = torch.zeros(21, 3)
    for k, v in joints.items():
        bp[SLOT[k]] = torch.tensor(v, dtype=torch.float32)
    return bp.reshape(1, 63)


ARMS_DOWN = dict(left_shoulder=[0, 0, -1.3], right_shoulder=[0, 0, 1.3])
CANON = {
    "t_pose": pose(),
    "standing": pose(**ARMS_DOWN),
    "arms_raised": pose(left_shoulder=[0, 0, 1.35], right_shoulder=[0, 0, -1.35]),
    "sitting": pose(left_hip=[-1.57, 0, 0], right_hip=[-1.57, 0, 0], left_knee=[1.57, 0, 0], right_knee=[1.57, 0, 0],
                    **ARMS_DOWN),
    "squatting": pose(left_hip=[-2.1, 0, 0.25], right_hip=[-2.1, 0, -0.25], left_knee=[2.3, 0, 0], right_knee=[2.3, 0, 0],
                      left_ankle=[0.4, 0, 0], right_ankle=[0.4, 0, 0], spine1=[0.3, 0, 0], left_shoulder=[0, -1.4, 0],
                      right_shoulder=[0, 1.4, 0]),
    "kneeling": pose(left_knee=[1.6, 0, 0], right_knee=[1.6, 0, 0], **ARMS_DOWN),
    "kneeling_on_left_knee": pose(left_knee=[1.6, 0, 0], right_hip=[-1.5, 0, 0], right_knee=[1.5, 0, 0], **ARMS_DOWN),
    "standing_on_left_leg": pose(right_hip=[-1.4, 0, 0], right_knee=[1.0, 0, 0], **ARMS_DOWN),
    "pointing_right": pose(left_shoulder=[0, 0, -1.3], right_shoulder=[0, 1.5, 0]),
    "lunging_left": pose(left_hip=[-1.4, 0, 0], left_knee=[1.4, 0, 0], right_hip=[0.93, 0, 0], right_knee=[0.1, 0, 0],
                         **ARMS_DOWN),
}
