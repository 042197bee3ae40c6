"""Linear blend skinning: the chain's gradients against finite differences, and the block-split
shared skinning against one dense GEMM (the body's gradients against smplx: test_parity.py)."""

import numpy as np
import pytest
import torch

from interact.body.lbs import KinematicChain, skin_shared, skinning_basis, skinning_blocks
from interact.body.rotations import axis_angle_to_matrix


def test_chain_gradcheck():
    parents = np.array([-1, 0, 1, 1, 0, 4, 5, 2, 7])   # branches of different depths
    chain = KinematicChain(parents)
    g = torch.Generator().manual_seed(3)
    rot = axis_angle_to_matrix(torch.randn(2, 9, 3, generator=g, dtype=torch.float64)).requires_grad_(True)
    joints = torch.randn(2, 9, 3, generator=g, dtype=torch.float64).requires_grad_(True)
    assert torch.autograd.gradcheck(lambda r, j: chain(r, j), (rot, joints), eps=1e-6, atol=1e-7)


@pytest.mark.parametrize("in_blocks", [True, False])
def test_split_skinning_equals_dense(in_blocks):
    """Joints 4-5 move only the last 30 vertices (a hand's fingers): two blocks, the same result;
    listed block by block the vertices need no permutation, in another order they are put back."""
    g = torch.Generator().manual_seed(1)
    V, J = 200, 6
    w = torch.rand(V, J, generator=g, dtype=torch.float64)
    w[:-30, 4:] = 0
    w[torch.rand(V, J, generator=g) < 0.3] = 0
    w = w / w.sum(1, keepdim=True).clamp_min(1e-9)
    x = torch.randn(V, 3, generator=g, dtype=torch.float64)
    order = torch.cat(skinning_blocks(w)) if in_blocks else torch.randperm(V, generator=g)
    w, x = w[order], x[order]
    basis = skinning_basis(w, x)
    assert len(basis.blocks) == 2 and len(basis.blocks[0][0]) < J
    assert (basis.inverse is None) == in_blocks
    A = torch.randn(3, J, 3, 4, generator=g, dtype=torch.float64).requires_grad_(True)
    dense = (A.permute(0, 2, 1, 3).reshape(9, -1) @ (w[:, :, None] * torch.cat([x, torch.ones(V, 1, dtype=x.dtype)], 1)[:, None])
             .reshape(V, -1).T).reshape(3, 3, -1).transpose(1, 2)
    split = skin_shared(basis, A)
    torch.testing.assert_close(split, dense, rtol=0, atol=1e-12)
    weights = torch.randn(3, V, 3, generator=g, dtype=torch.float64)
    ga, = torch.autograd.grad((split * weights).sum(), A)
    gd, = torch.autograd.grad((dense * weights).sum(), A)
    torch.testing.assert_close(ga, gd, rtol=0, atol=1e-12)
