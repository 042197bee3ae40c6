"""The solver's packed Adam steps every group as torch.optim.Adam does; a bad stage is one clear error."""

import pytest
import torch

from interact.errors import InteractError
from interact.optim.config import OptimConfig
from interact.optim.solver import Adam


def test_packed_adam_matches_torch_adam():
    torch.manual_seed(0)
    start = {"a": torch.randn(4, 3), "b": torch.randn(4, 5), "c": torch.randn(4, 2)}
    target = {k: torch.randn_like(v) for k, v in start.items()}
    lrs = {"a": 0.05, "b": 0.01}

    ours = Adam(start, ["a", "b"], [lrs["a"], lrs["b"]])
    ref = {k: v.clone().requires_grad_(k in lrs) for k, v in start.items()}
    opt = torch.optim.Adam([{"params": [ref[k]], "lr": lr} for k, lr in lrs.items()])

    def loss(p):
        return sum(((p[k] - target[k]) ** 2 * (1 + p["c"].sum())).sum() for k in ("a", "b"))

    for it in range(30):
        scale = 1.0 if it < 15 else 0.5
        loss(ours.leaves()).backward()
        ours.step(scale)
        for g, lr in zip(opt.param_groups, lrs.values()):
            g["lr"] = lr * scale
        opt.zero_grad()
        loss(ref).backward()
        opt.step()
    got = ours.leaves()
    for k in ("a", "b"):
        assert torch.allclose(got[k], ref[k], atol=1e-6)
    assert torch.equal(got["c"], start["c"])   # not moving


def test_still_joints_converted_once_pose_the_same_bodies():
    """A stage whose fingers do not move converts their rotations once (`still_rotations`): the
    same vertices and gradient as converting every joint each time."""
    from interact.body import BodyModel
    from interact.optim.candidates import pose_bodies, still_rotations

    body = BodyModel.default()
    torch.manual_seed(1)
    pose = (0.3 * torch.randn(3, 63)).requires_grad_(True)
    hands, transl = 0.2 * torch.randn(3, 90), torch.randn(3, 3)
    R = torch.linalg.qr(torch.randn(3, 3, 3))[0]
    still = still_rotations(body, pose, hands)
    assert still.shape == (3, body.num_joints - 22, 3, 3) and not still.requires_grad
    out = []
    for s in (None, still):
        v = pose_bodies(body.shaped(), R, pose, hands, transl, s).vertices
        out.append((v, torch.autograd.grad(v.square().sum(), pose)[0]))
    assert torch.equal(out[0][0], out[1][0]) and torch.equal(out[0][1], out[1][1])


def test_a_stage_without_iterations_is_a_clear_error():
    stages = [{"name": "place", "iters": 0, "lr": 0.04}]
    with pytest.raises(InteractError, match="stage 'place': iters must be a whole number of at least 1"):
        OptimConfig.from_dict({"stages": stages})
