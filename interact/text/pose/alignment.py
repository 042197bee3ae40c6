"""The secondary text score: a wordless pose encoder aligned with MiniLM sentence space (after OOHMG).

A pose becomes 6D rotations of its 21 body joints, its root orientation relative to its own
heading, and its 22 joints centred on the pelvis in the heading frame (yaw and position free).
A small MLP maps that to a unit 384-d vector; training (tools/train_alignment.py) pulled it toward
the MiniLM embedding of the pose's rule caption, with poses that had gamed an earlier model
added as hard negatives. It is always scored smoothed: the mean cosine over noisy copies of the
pose (sigma ~0.12 rad), which a pose can only raise by truly moving toward the text.

    m = AlignmentModel.load()
    m.score(body_pose (B,63), text_embedding (384,) or (B,384), global_orient=None) -> (B,) cosine
    m.embed(body_pose, global_orient=None) -> (B,384) unit vectors
    m.joints(body_pose, global_orient=None) -> (B,22,3) with the model's own skeleton
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from interact.body.facing import across, forward
from interact.body.lbs import KinematicChain
from interact.body.rotations import axis_angle_to_matrix, matrix_to_rot6d
from interact.text.pose.features import JOINT

ASSETS = Path(__file__).resolve().parent / "assets"
WEIGHTS = ASSETS / "alignment.safetensors"
RECORD = ASSETS / "alignment.json"
PARENTS = (-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19)
IN_DIM = 21 * 6 + 6 + 22 * 3
# A skeleton with SMPL-like proportions (rest joints, metres, SMPL frame): the fallback when the
# default body is not installed (training, tests); features are pelvis-centred, so bodies differ little.
GENERIC_REST = [
    [0.0, -0.223, 0.028], [0.070, -0.314, 0.024], [-0.068, -0.315, 0.021], [-0.002, -0.104, 0.012],
    [0.103, -0.676, 0.017], [-0.106, -0.679, 0.015], [0.005, 0.033, 0.026], [0.089, -1.096, -0.025],
    [-0.092, -1.099, -0.026], [0.001, 0.084, 0.027], [0.118, -1.153, 0.095], [-0.122, -1.155, 0.098],
    [-0.001, 0.300, -0.016], [0.077, 0.207, 0.005], [-0.080, 0.206, 0.004], [0.005, 0.410, 0.038],
    [0.165, 0.239, -0.010], [-0.162, 0.237, -0.014], [0.418, 0.219, -0.024], [-0.415, 0.216, -0.039],
    [0.673, 0.225, -0.028], [-0.670, 0.222, -0.038],
]
# SMPL frame (+Y up, facing +Z) -> world (+Z up): +90 degrees about X
TO_WORLD = (math.pi / 2, 0.0, 0.0)


_CHAIN = KinematicChain(np.asarray(PARENTS))


def forward_kinematics(rest: torch.Tensor, rotmats: torch.Tensor, root: torch.Tensor) -> torch.Tensor:
    """Posed joints (B,22,3) from rest joints (22,3), local rotations (B,21,3,3), root rotation (B,3,3).

    The root rotates about the origin. Evaluated level by level of the tree (the body core's
    `KinematicChain`), not joint by joint: the optimiser calls this every iteration.
    """
    B = rotmats.shape[0]
    rot = torch.cat([root[:, None], rotmats], 1)
    joints, _, _ = _CHAIN(rot, rest.expand(B, -1, -1))
    return joints + root_offset(rest, root)


def root_offset(rest: torch.Tensor, root: torch.Tensor) -> torch.Tensor:
    """(B, 1, 3) what joints from a kinematic chain (which rotates the root about its own rest
    position) need added for this model, which rotates the root about the origin."""
    return (torch.einsum("bij,j->bi", root, rest[0]) - rest[0])[:, None]


def heading_frame(joints: torch.Tensor) -> torch.Tensor:
    """(B,3,3) rows: left, forward, up of the body's heading (`interact.body.facing`, flat on the
    floor; world +Z up)."""
    left = across(joints, JOINT)
    left = torch.stack([left[:, 0], left[:, 1], torch.zeros_like(left[:, 0])], -1)
    left = F.normalize(left + torch.tensor([1e-6, 0, 0], dtype=left.dtype, device=left.device), dim=-1)
    up = torch.zeros_like(left)
    up[:, 2] = 1
    return torch.stack([left, forward(left, up), up], 1)


def pose_features(rotmats: torch.Tensor, root: torch.Tensor, joints: torch.Tensor) -> torch.Tensor:
    """(B, IN_DIM): 6D local rotations, root in the heading frame, heading-frame joints."""
    H = heading_frame(joints).detach()
    rel = torch.einsum("bij,bkj->bki", H, joints - joints[:, :1])
    root_h = H @ root
    return torch.cat([matrix_to_rot6d(rotmats).flatten(1), matrix_to_rot6d(root_h), rel.flatten(1)], -1)


class PoseEncoder(nn.Module):
    def __init__(self, hidden: int = 512, out: int = 384, layers: int = 3):
        super().__init__()
        mods, d = [], IN_DIM
        for _ in range(layers - 1):
            mods += [nn.Linear(d, hidden), nn.LayerNorm(hidden), nn.GELU()]
            d = hidden
        mods.append(nn.Linear(d, out))
        self.net = nn.Sequential(*mods)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.normalize(self.net(x), dim=-1)


class AlignmentModel:
    """The trained pose encoder with the skeleton it was trained on."""

    def __init__(self, encoder: PoseEncoder, rest_joints: torch.Tensor, record: dict | None = None):
        self.encoder = encoder.eval()
        for p in self.encoder.parameters():
            p.requires_grad_(False)
        self.rest = rest_joints.float()
        self.record = record or {}

    # ---- files --------------------------------------------------------------------------------
    @classmethod
    def load(cls, path: str | Path | None = None) -> "AlignmentModel":
        from safetensors.torch import load_file

        from interact.errors import InteractError

        path = Path(path) if path else WEIGHTS
        if not path.is_file():
            raise InteractError(f"alignment weights {path} are missing: run tools/train_alignment.py to rebuild them")
        state = load_file(str(path))
        rec_path = path.with_suffix(".json")
        record = json.loads(rec_path.read_text()) if rec_path.is_file() else {}
        cfg = record.get("model", {})
        with torch.device("cpu"):   # the weights are read to the CPU; `to` moves them
            enc = PoseEncoder(hidden=cfg.get("hidden", 512), layers=cfg.get("layers", 3))
        rest = state.pop("rest_joints")
        enc.load_state_dict(state)
        return cls(enc, rest, record)

    def to(self, device) -> "AlignmentModel":
        """This model with its encoder and skeleton on `device`."""
        return type(self)(self.encoder.to(device), self.rest.to(device), self.record)

    def save(self, path: str | Path, record: dict) -> None:
        from safetensors.torch import save_file

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        state = {k: v.detach().contiguous() for k, v in self.encoder.state_dict().items()}
        state["rest_joints"] = self.rest.contiguous()
        save_file(state, str(path))
        path.with_suffix(".json").write_text(json.dumps(record, indent=2))

    # ---- use ------------------------------------------------------------------------------------
    def _root(self, global_orient, B, dtype, device):
        """The root rotation matrices (B,3,3): `global_orient` is axis-angle (B,3), already a
        matrix (B,3,3), or None (upright)."""
        if global_orient is None:
            global_orient = torch.tensor(TO_WORLD, dtype=dtype, device=device).expand(B, 3)
        if global_orient.shape[-2:] == (3, 3):
            return global_orient
        return axis_angle_to_matrix(global_orient)

    def joints(self, body_pose: torch.Tensor, global_orient: torch.Tensor | None = None) -> torch.Tensor:
        B = body_pose.shape[0]
        rot = axis_angle_to_matrix(body_pose.reshape(B, 21, 3))
        return forward_kinematics(self.rest, rot, self._root(global_orient, B, body_pose.dtype, body_pose.device))

    def embed(self, body_pose: torch.Tensor, global_orient: torch.Tensor | None = None) -> torch.Tensor:
        """(B,384) unit pose embeddings (body_pose (B,63) axis-angle; global_orient world, default upright)."""
        B = body_pose.shape[0]
        rot = axis_angle_to_matrix(body_pose.reshape(B, 21, 3))
        root = self._root(global_orient, B, body_pose.dtype, body_pose.device)
        j = forward_kinematics(self.rest, rot, root)
        return self.encoder(pose_features(rot, root, j))

    def score(self, body_pose: torch.Tensor, text_embedding, global_orient: torch.Tensor | None = None,
              copies: int = 8, sigma: float = 0.12, generator: torch.Generator | None = None) -> torch.Tensor:
        """(B,) cosine between pose and text, averaged over `copies` noisy copies of the pose.

        Differentiable in body_pose; copies=0 scores the pose itself (only for diagnostics).
        """
        if copies <= 0:
            return (self.embed(body_pose, global_orient) * self._text(text_embedding, body_pose)).sum(-1)
        B = body_pose.shape[0]
        rot = axis_angle_to_matrix(self.noisy(body_pose, copies, sigma, generator).reshape(copies * B, 21, 3))
        go = None if global_orient is None else \
            global_orient[None].expand(copies, *global_orient.shape).reshape(copies * B, *global_orient.shape[1:])
        root = self._root(go, copies * B, body_pose.dtype, body_pose.device)
        return self.score_posed(rot, root, forward_kinematics(self.rest, rot, root), text_embedding, copies)

    @staticmethod
    def noisy(body_pose: torch.Tensor, copies: int, sigma: float = 0.12,
              generator: torch.Generator | None = None) -> torch.Tensor:
        """(copies, B, 63) the noisy copies `score` averages over: Gaussian noise of `sigma` radians
        on every axis-angle component."""
        noise = torch.randn((copies, *body_pose.shape), generator=generator, dtype=body_pose.dtype,
                            device=body_pose.device) * sigma
        return body_pose[None] + noise

    def score_posed(self, rot: torch.Tensor, root: torch.Tensor, joints: torch.Tensor, text_embedding,
                    copies: int) -> torch.Tensor:
        """`score` of noisy copies already posed: their local rotations (copies*B, 21, 3, 3), root
        rotations (copies*B, 3, 3) and this model's skeleton posed (copies*B, 22, 3), copy-major.
        (A caller that runs a kinematic chain anyway poses the copies in the same call.)"""
        e = self.encoder(pose_features(rot, root, joints))
        return (e.reshape(copies, -1, e.shape[-1]) * self._text(text_embedding, e)[None]).sum(-1).mean(0)

    @staticmethod
    def _text(text_embedding, like: torch.Tensor) -> torch.Tensor:
        t = torch.as_tensor(np.asarray(text_embedding), dtype=like.dtype, device=like.device) \
            if not torch.is_tensor(text_embedding) else text_embedding.to(like)
        return F.normalize(t.reshape(-1, t.shape[-1]), dim=-1)
