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
    each level reads its parents' world transforms (3x4) from the previous level's block and
    composes them with the joints' homogeneous local transforms (4x4) in one batched matmul. The
    read is no op where a level's joints follow their parents one to one (a finger's next
    segment), a slice where they follow a run of them, a broadcast where each parent has the same
    number of children (a wrist's five fingers), and a gather only otherwise: a gather's backward
    pass scatters into a zero tensor, the others' do not.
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
        self._reads = [_read(pp, len(prev)) for pp, prev in zip(parent_in_prev, self.levels[:-1])]
        self._sizes = [len(level) for level in self.levels]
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
        # level-major (J, B, 4, 4): each level's block is contiguous, and (n, B) rows are one batch of bmm
        local = torch.cat([torch.cat([rotmats, rel[..., None]], -1), bottom], -2).transpose(0, 1)[ix["order"]]
        root, *blocks = local.split(self._sizes)    # one node backward, not a zero-padded slice a level
        prev = root[..., :3, :].reshape(B, 3, 4)   # the root's world transform is its local one
        parts = [prev]
        for read, pp, block in zip(self._reads, ix["pp"], blocks):
            if read is None:
                parent = prev
            else:
                levels = prev.view(-1, B, 3, 4)
                if isinstance(read, slice):
                    parent = levels[read]
                elif isinstance(read, tuple):
                    run, r = read
                    parent = levels[run, None].expand(-1, r, -1, -1, -1)
                else:
                    parent = levels[pp]
                parent = parent.reshape(-1, 3, 4)
            prev = torch.bmm(parent, block.view(-1, 4, 4))
            parts.append(prev)
        world = torch.cat(parts).view(J, B, 3, 4)[ix["inverse"]].transpose(0, 1)  # (B, J, 3, 4)
        R_world, posed_joints = world.split([3, 1], -1)
        posed_joints = posed_joints.squeeze(-1)
        # Skinning transform: x -> R_world (x - J_rest) + posed_joint
        t_skin = posed_joints - (R_world * joints[..., None, :]).sum(-1)
        A = torch.cat([R_world, t_skin[..., None]], dim=-1)
        return posed_joints, R_world, A


def _read(pp: list[int], n_prev: int):
    """How a level reads its parents (`pp`: each joint's parent within the previous level of
    `n_prev`): None (all of them, in order), a slice (a run of them), (run, r) (each of a run
    r times in a row), or "gather"."""
    pp = np.asarray(pp)
    a, m = int(pp[0]), int(pp.max() - pp[0] + 1)
    if not len(pp) % m and np.array_equal(pp, np.repeat(np.arange(a, a + m), len(pp) // m)):
        if len(pp) == m:
            return None if m == n_prev else slice(a, a + m)
        return slice(a, a + m), len(pp) // m
    return "gather"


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


def skinning_blocks(weights: torch.Tensor) -> list[torch.Tensor]:
    """The vertex blocks of `skinning_basis` for (V, J) skinning weights: ascending vertex ids, one
    block of every vertex or two. Most vertices carry weight on a few of the joints (a hand's
    fingers move only the hand); of the splits that set apart the vertices moved by the joints that
    move the fewest, the one with the fewest multiplications."""
    used = weights != 0                                            # (V, J)
    V, J = used.shape
    rank = torch.empty(J, dtype=torch.long, device=weights.device)
    rank[torch.argsort(used.sum(0), stable=True)] = torch.arange(J, device=weights.device)  # fewest vertices first
    # split k sets apart the vertices moved by any of the k rarest joints: those whose rarest joint
    # ranks below k; a joint moves that block when its lowest-ranked vertex ranks below k, the
    # other block when its highest-ranked one does not
    r = torch.where(used, rank, J).amin(1)                          # (V,) each vertex's rarest joint
    low = torch.where(used, r[:, None], J).amin(0)                  # (J,)
    high = torch.where(used, r[:, None], -1).amax(0)
    k = torch.arange(1, J, device=weights.device)[:, None]
    n2 = (r[None] < k).sum(1)                                       # (J-1,) vertices in the second block
    cost = (high[None] >= k).sum(1) * (V - n2) + (low[None] < k).sum(1) * n2
    cost = torch.where((n2 > 0) & (n2 < V), cost, J * V)       # J * V: one block of every vertex
    if not len(cost) or int(cost.min()) >= J * V:
        return [torch.arange(V, device=weights.device)]
    second = r < int(cost.argmin()) + 1
    return [torch.nonzero(~second).squeeze(1), torch.nonzero(second).squeeze(1)]


def skinning_basis(weights: torch.Tensor, v_rest: torch.Tensor) -> "SkinningBasis":
    """The basis of a rest shape shared by the batch, for `skin_shared`.

    Skinning is then linear in the transforms: posed = A' @ M with M[4j+k, v] = w[v,j] * [x_v, 1][k],
    one GEMM forward and backward, with no per-vertex transform ever formed; a GEMM a block of
    `skinning_blocks`, each with the rows of the joints that move its vertices. Vertices listed
    block by block (`skinning_blocks` order) come out with no permutation.
    """
    groups = skinning_blocks(weights)
    blocks = []
    for g in groups:
        joints = torch.nonzero((weights[g] != 0).any(0)).squeeze(1)
        xh = torch.cat([v_rest[g], torch.ones_like(v_rest[g, :1])], -1)  # (V_g, 4)
        blocks.append((joints, (weights[g][:, joints, None] * xh[:, None, :]).reshape(len(g), -1).T.contiguous()))
    order = torch.cat(groups)
    in_order = torch.equal(order, torch.arange(len(order), device=order.device))
    inverse = None if in_order else torch.empty_like(order).index_copy_(0, order, torch.arange(len(order), device=order.device))
    return SkinningBasis(blocks, inverse)


class SkinningBasis:
    """Blocks of (joint ids, (4 J_b, V_b) basis), and the permutation that puts their vertices back
    in order (None: they are in order)."""

    def __init__(self, blocks: list, inverse: torch.Tensor | None):
        self.blocks, self.inverse = blocks, inverse


def skin_shared(basis: SkinningBasis, A: torch.Tensor) -> torch.Tensor:
    """Skin a rest shape shared by the batch: its `skinning_basis`, (B, J, 3, 4) transforms -> (B, V, 3)."""
    B = A.shape[0]
    out = []
    for joints, M in basis.blocks:
        Ab = A if len(joints) == A.shape[1] else A.index_select(1, joints)
        out.append(Ab.permute(0, 2, 1, 3).reshape(B * 3, -1) @ M)   # row 3b+i, column 4j+k = A[b, j, i, k]
    posed = out[0] if len(out) == 1 else torch.cat(out, 1)
    if basis.inverse is not None:
        posed = posed.index_select(1, basis.inverse)
    return posed.reshape(B, 3, -1).transpose(1, 2)
