"""The solver's packed Adam steps every group as torch.optim.Adam does."""

import torch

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
