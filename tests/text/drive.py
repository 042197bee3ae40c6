"""Drive to text for the action library: from a start pose, the pose-text score of an action's
phrase, its self-contacts (soft closest distance of the two surfaces), capsule self-penetration
(as the optimiser builds it: the capsules carrying a body's touching skin not compared), joint
limits and a small L2 prior move the body, by Adam with a step that settles at the end; then the
action is checked by geometry on the full mesh (posecodes re-evaluated, every touch within 2 cm),
never by the score."""

from __future__ import annotations

import math

import numpy as np
import torch

from tests.text.text_poses import SLOT, world_orient

TOUCH_OK = 0.02   # metres on the full mesh (the report's contact tolerance)
SETTLE = 0.6      # share of the iterations at the full step; the rest decays it to a tenth


def seated_pose(B: int) -> torch.Tensor:
    """(B, 63) a person sitting on a chair: hips and knees bent at right angles."""
    bp = torch.zeros(B, 63)
    for s in ("left", "right"):
        bp[:, 3 * SLOT[f"{s}_hip"]] = -math.pi / 2
        bp[:, 3 * SLOT[f"{s}_knee"]] = math.pi / 2
    return bp


def drive(model, phrases: list[str], start: torch.Tensor, iters: int = 100, lr: float = 0.08):
    """Optimise one body per phrase from `start` (B, 63). Returns (body_pose, [rows]) where each row
    says which posecodes and touches hold on the full mesh."""
    from interact.body.prior import joint_limits, limit_penalty
    from interact.body.self_contact import SelfContact, soft_closest, surface, surface_gap
    from interact.body.subset import even_subset
    from interact.text.pose.score import TextScore

    B = len(phrases)
    scores = [TextScore.from_phrases([p]) for p in phrases]
    v = model.v_template.cpu().numpy()
    touches = []   # (body index, part ids, surface ids, part sample, surface sample)
    for b, ts in enumerate(scores):
        for part, surf, _ in ts.touches:
            a, s = surface(model, part), surface(model, surf)
            touches.append((b, part, surf, a, s, a[even_subset(v[a], 40)], s[even_subset(v[s], 40)]))
    ids = np.unique(np.concatenate([np.concatenate([t[5], t[6]]) for t in touches] + [np.zeros(1, np.int64)]))
    where = {int(i): k for k, i in enumerate(ids)}
    local = [(b, torch.as_tensor([where[int(i)] for i in sa]), torch.as_tensor([where[int(i)] for i in ss]))
             for b, _, _, _, _, sa, ss in touches]
    shaped = model.shaped(vertex_ids=ids)
    # capsules as the optimiser builds them: per body, those carrying its touching skin not compared
    exempt = {}
    for b, _, _, a, s, _, _ in touches:
        exempt.setdefault(b, []).append((a, s))
    capsules = [SelfContact(model, touching=exempt.get(b, ())) for b in range(B)]
    limits = joint_limits()
    go = world_orient(torch.linspace(0.0, 6.0, B))
    bp = start.clone().requires_grad_(True)
    opt = torch.optim.Adam([bp], lr=lr)
    for k in range(iters):
        late = max(0.0, (k - SETTLE * iters) / ((1.0 - SETTLE) * iters))   # settle over the last 40%
        opt.param_groups[0]["lr"] = lr * (0.1 + 0.45 * (1.0 + math.cos(math.pi * late)))
        out = shaped(body_pose=bp, global_orient=go)
        loss = sum(s.loss(out.joints[i:i + 1]).sum() for i, s in enumerate(scores) if s.posecodes)
        for b, a, s in local:
            loss = loss + 60.0 * torch.relu(soft_closest(out.vertices[b, a], out.vertices[b, s]) - 0.004)
        loss = loss + 1000.0 * sum(c(out.joints[b:b + 1]).sum() for b, c in enumerate(capsules))
        loss = loss + 30.0 * limit_penalty(bp, limits).sum() + 0.01 * bp.pow(2).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        full = model(body_pose=bp.detach(), global_orient=go)
    rows = []
    for b, ts in enumerate(scores):
        checks = ts.check(full.joints[b:b + 1])
        gaps = {f"{part} on {surf}": float(surface_gap(full.vertices[b], a, s[even_subset(v[s], 400)]))
                for bb, part, surf, a, s, _, _ in touches if bb == b}
        rows.append({"phrase": phrases[b], "actions": [m.action for m in ts.actions],
                     "posecodes": {r["id"]: r["holds"] for r in checks},
                     "touches": {k: round(d, 4) for k, d in gaps.items()},
                     "ok": bool(ts.actions) and all(r["holds"] for r in checks) and all(d <= TOUCH_OK for d in gaps.values())})
    return bp.detach(), rows
