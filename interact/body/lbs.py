"""Linear blend skinning as small pure functions (after smplx's lbs.py), arranged to do less work:

- the kinematic chain is evaluated level by level of the tree (one batched matmul per depth,
  not one per joint);
- transforms are 3x4 (no homogeneous-coordinate waste) and skinning applies them elementwise
  instead of as millions of tiny batched matmuls;
- pose blend shapes take pre-flattened (P, V*3) bases so a zero or frozen part can be skipped.
"""

from __future__ import annotations

import numpy as np
import torch


def blend_shapes(coeffs: torch.Tensor, dirs_flat: torch.Tensor) -> torch.Tensor:
    """(B, K) coefficients x (K, V*3) flattened directions -> (B, V, 3) offsets."""
    return (coeffs @ dirs_flat).reshape(coeffs.shape[0], -1, 3)


def vertices_to_joints(J_regressor: torch.Tensor, vertices: torch.Tensor) -> torch.Tensor:
    """(J, V) regressor, (B, V, 3) vertices -> (B, J, 3) joints."""
    return torch.einsum("jv,bvc->bjc", J_regressor, vertices)


def pose_features(rotmats: torch.Tensor) -> torch.Tensor:
    """(B, J, 3, 3) rotations -> (B, (J-1)*9) pose-blend-shape features: R - I for every joint
    but the root, row-major, as SMPL defines them."""
    eye = torch.eye(3, dtype=rotmats.dtype, device=rotmats.device)
    return (rotmats[:, 1:] - eye).reshape(rotmats.shape[0], -1)


def tree_levels(parents: np.ndarray) -> list[np.ndarray]:
    """Joint indices grouped by depth in the kinematic tree (root first)."""
    depth = np.zeros(len(parents), dtype=np.int64)
    for j in range(1, len(parents)):
        depth[j] = depth[parents[j]] + 1
    return [np.nonzero(depth == d)[0] for d in range(depth.max() + 1)]


class KinematicChain:
    """Forward kinematics batched by tree depth.

    Joints are renumbered level by level; a joint's parent is always on the previous level, so
    each level reads its parents' world transforms (3x4) from the previous level's block with one
    gather and composes them with the joints' homogeneous local transforms (4x4) in one batched
    matmul: two small ops per level, forward, and few more backward.
    """

    def __init__(self, parents: np.ndarray):
        parents = np.asarray(parents, dtype=np.int64)
        self.parents = parents
        self.levels = tree_levels(parents)
        order = np.concatenate(self.levels)
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        # for each level after the root: the index of each joint's parent within the previous level
        parent_in_prev = []
        for prev, lvl in zip(self.levels[:-1], self.levels[1:]):
            where = {j: i for i, j in enumerate(prev)}
            parent_in_prev.append([where[p] for p in parents[lvl]])
        self._host = dict(parents=parents[1:], order=order, inverse=rank, pp=parent_in_prev)
        self._on: dict = {}

    def _index(self, device) -> dict:
        """The index tensors on `device`, made once."""
        key = str(device)
        if key not in self._on:
            h = self._host
            self._on[key] = {"parents": torch.as_tensor(h["parents"], device=device),
                             "order": torch.as_tensor(h["order"], device=device),
                             "inverse": torch.as_tensor(h["inverse"], device=device),
                             "pp": [torch.as_tensor(pp, device=device) for pp in h["pp"]]}
        return self._on[key]

    def __call__(self, rotmats: torch.Tensor, joints: torch.Tensor):
        """Local rotations (B, J, 3, 3), rest joints (B, J, 3) ->
        world joint positions (B, J, 3), world rotations (B, J, 3, 3), and the skinning transforms
        (B, J, 3, 4) that carry rest-pose points to posed points."""
        ix = self._index(joints.device)
        B, J = rotmats.shape[:2]
        rel = torch.cat([joints[:, :1], joints[:, 1:] - joints[:, ix["parents"]]], 1)
        bottom = rotmats.new_tensor([0.0, 0.0, 0.0, 1.0]).expand(B, J, 1, 4)
        local = torch.cat([torch.cat([rotmats, rel[..., None]], -1), bottom], -2)[:, ix["order"]]   # (B,J,4,4)
        prev = local[:, :1, :3]                      # the root's world transform is its local one
        parts, start = [prev], 1
        for pp in ix["pp"]:
            stop = start + len(pp)
            prev = prev[:, pp] @ local[:, start:stop]
            parts.append(prev)
            start = stop
        world = torch.cat(parts, 1)[:, ix["inverse"]]  # (B, J, 3, 4)
        R_world, posed_joints = world[..., :3], world[..., 3]
        # Skinning transform: x -> R_world (x - J_rest) + posed_joint
        t_skin = posed_joints - (R_world @ joints[..., None]).squeeze(-1)
        A = torch.cat([R_world, t_skin[..., None]], dim=-1)
        return posed_joints, R_world, A


def skin(weights_t: torch.Tensor, A: torch.Tensor, xs: tuple[torch.Tensor, torch.Tensor, torch.Tensor]) -> torch.Tensor:
    """Skin rest-pose vertices with the joints' (B, J, 3, 4) transforms.

    `weights_t` is the (J, V) transposed weight matrix and `xs` the rest vertices as three
    coordinate planes, each (B or 1, V). Each entry of the blended 3x4 transform is one
    (B, J) @ (J, V) GEMM, applied with fused multiply-adds: no per-vertex matrix is formed,
    sliced or broadcast, and the backward pass allocates no full-size zero tensors.
    Returns (B, V, 3).
    """
    planes = A.permute(2, 3, 0, 1)  # (3, 4, B, J): small
    out = []
    for i in range(3):
        acc = planes[i, 3] @ weights_t
        for k in range(3):
            acc = torch.addcmul(acc, planes[i, k] @ weights_t, xs[k])
        out.append(acc)
    return torch.stack(out, -1)


def skinning_basis(weights: torch.Tensor, v_rest: torch.Tensor) -> torch.Tensor:
    """(J*4, V) basis M with M[4j+k, v] = w[v,j] * [x_v, 1][k], for a rest shape shared by the batch.

    Then skinning is linear in the transforms: posed = A' @ M, one GEMM forward and backward
    (see `skin_shared`), with no per-vertex transform ever formed.
    """
    xh = torch.cat([v_rest, torch.ones_like(v_rest[:, :1])], -1)  # (V, 4)
    return (weights[:, :, None] * xh[:, None, :]).reshape(weights.shape[0], -1).T.contiguous()


def skin_shared(basis: torch.Tensor, A: torch.Tensor) -> torch.Tensor:
    """Skin a rest shape shared by the batch: (J*4, V) basis, (B, J, 3, 4) transforms -> (B, V, 3)."""
    B, J = A.shape[:2]
    At = A.permute(0, 2, 1, 3).reshape(B * 3, J * 4)  # row 3b+i, column 4j+k = A[b, j, i, k]
    return (At @ basis).reshape(B, 3, -1).transpose(1, 2)
