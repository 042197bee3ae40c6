"""The whole motion optimised as one trajectory: every frame's root and body joints at once.

Terms: feet on their targets (planted feet held where they land, swing feet along their arcs),
smooth corrections (accelerations of the joints' displacements from the initial motion, which
is smooth by construction; velocities of the pose), scene
penetration on every frame (the scene SDF on a vertex subset, floor included), key states
pinned from the frame they are reached (so their contacts hold), the centre of mass over the
planted feet (balance), two joints meeting where a key asks (a clap), a hand down to the floor
where one asks (picking up), joint limits, and
staying near the initial motion.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import torch

from interact.body.prior import joint_limits, limit_penalty
from interact.motion.keystates import J

FOOT_JOINTS = ((J["left_ankle"], J["left_foot"]), (J["right_ankle"], J["right_foot"]))


@dataclass
class TrajectoryConfig:
    iters: int = 60
    lr: float = 0.01
    vertices: int = 350
    feet: float = 20000.0
    swing: float = 300.0
    smooth: float = 10.0
    pose_velocity: float = 0.5
    pin: float = 20.0
    prior: float = 0.05
    penetration: float = 30000.0
    balance: float = 20.0
    pair: float = 200.0
    limits: float = 5.0
    ik_iters: int = 80
    knot: int = 3
    ease: int = 6


HARD_PIN = 4.0   # frames pinned at least this much are key states: not changed at all


def _free_mask(hard: np.ndarray, ease: int) -> np.ndarray:
    """(T,) 0 on hard frames, rising smoothly to 1 within `ease` frames of them."""
    T = len(hard)
    if not hard.any():
        return np.ones(T)
    idx = np.where(hard)[0]
    d = np.abs(np.arange(T)[:, None] - idx[None]).min(1) / max(ease, 1)
    d = np.clip(d, 0, 1)
    return d * d * (3 - 2 * d)


def _hat_basis(T: int, knots: np.ndarray) -> np.ndarray:
    """(T, K) linear interpolation weights from control frames `knots` to every frame."""
    B = np.zeros((T, len(knots)))
    t = np.arange(T)
    k = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(knots) - 2)
    w = (t - knots[k]) / np.maximum(knots[k + 1] - knots[k], 1)
    B[t, k] = 1 - w
    B[t, k + 1] += w
    return B


LEGS = [J[f"{s}_{p}"] - 1 for s in ("left", "right") for p in ("hip", "knee", "ankle")]   # body_pose rows


def leg_ik(body, x0: dict, fixed: dict, target: torch.Tensor, weight: torch.Tensor, iters: int) -> dict:
    """Legs (hips, knees, ankles) and pelvis height per frame so the feet reach their targets:
    joints only (no skin), smooth over time, within the joint limits. The initial guess for the
    whole-body optimisation."""
    if iters <= 0 or float(weight.sum()) == 0:
        return x0
    shaped = body.shaped(vertex_ids=np.arange(4))
    T = x0["transl"].shape[0]
    legs = torch.zeros(T, len(LEGS), 3, requires_grad=True)
    dz = torch.zeros(T, 1, requires_grad=True)
    limits = joint_limits()
    opt = torch.optim.LBFGS([legs, dz], lr=1.0, max_iter=iters, history_size=20, line_search_fn="strong_wolfe")
    idx = torch.tensor(LEGS)
    foot_idx = torch.tensor([list(p) for p in FOOT_JOINTS])
    w = weight[..., None]

    def compose():
        pose = x0["body_pose"].reshape(T, -1, 3).clone()
        pose[:, idx] = pose[:, idx] + legs
        transl = x0["transl"] + torch.cat([torch.zeros(T, 2), dz], 1)
        return {"global_orient": x0["global_orient"], "body_pose": pose.reshape(T, -1), "transl": transl}

    def closure():
        opt.zero_grad()
        x = compose()
        j = shaped(**x, **fixed).joints
        err = ((j[:, foot_idx] - target) ** 2).sum(-1)                 # (T, 2, 2)
        loss = 1e3 * (w * err).sum() / max(1.0, float(weight.sum()))
        loss = loss + 10.0 * limit_penalty(x["body_pose"], limits).mean()
        acc = legs[2:] - 2 * legs[1:-1] + legs[:-2]
        loss = loss + 1.0 * (acc ** 2).sum((1, 2)).mean() + 0.01 * (legs ** 2).sum((1, 2)).mean()
        loss = loss + 50.0 * ((dz[2:] - 2 * dz[1:-1] + dz[:-2]) ** 2).mean() + 0.5 * (dz ** 2).mean()
        loss.backward()
        return loss

    opt.step(closure)
    with torch.no_grad():
        return {k: v.detach().clone() for k, v in compose().items()}


def fill_targets(arrays: dict, joints0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T, 2, 2, 3) foot targets [foot, (ankle, toe)] and (T, 2) weights: a planted run holds the
    position it has where the run starts (a given target there, else the initial motion's)."""
    T = len(joints0)
    target = np.stack([arrays["ankle"], arrays["toe"]], 2)          # (T, 2, 2, 3)
    weight = np.where(np.isnan(target[..., 0, 0]), 0.0, 1.0)
    planted = arrays["planted"]
    for f in range(2):
        t = 0
        while t < T:
            if not planted[t, f]:
                t += 1
                continue
            e = t
            while e < T and planted[e, f]:
                e += 1
            first = target[t, f]
            if np.isnan(first).any():
                first = joints0[t, list(FOOT_JOINTS[f])]
            target[t:e, f] = first
            weight[t:e, f] = 1.0
            t = e
    return np.nan_to_num(target), weight


def optimise_trajectory(body, scene, arrays: dict, pairs: list, cfg: TrajectoryConfig | None = None,
                        progress=None, reach: list | None = None) -> tuple[dict, dict]:
    """Optimise the frames in `arrays` (smplx-style per-frame parameters plus targets); returns
    the new parameters and per-term losses."""
    cfg = cfg or TrajectoryConfig()
    threads = torch.get_num_threads()
    torch.set_num_threads(1)          # many small ops: one thread is fastest (as the pose optimiser's presets)
    try:
        return _optimise(body, scene, arrays, pairs, cfg, progress, reach or [])
    finally:
        torch.set_num_threads(threads)


def _optimise(body, scene, arrays, pairs, cfg, progress, reach):
    t0 = time.perf_counter()
    ids = np.unique(np.concatenate([body.even_subset(cfg.vertices), body.parts["left_sole"][::8],
                                    body.parts["right_sole"][::8]]))
    shaped = body.shaped(vertex_ids=ids)
    f32 = dict(dtype=torch.float32)
    x0 = {k: torch.as_tensor(arrays[k], **f32) for k in ("global_orient", "body_pose", "transl")}
    fixed = {k: torch.as_tensor(arrays[k], **f32) for k in ("left_hand_pose", "right_hand_pose") if k in arrays}
    T = x0["transl"].shape[0]
    with torch.no_grad():
        joints0 = shaped(**x0, **fixed).joints.numpy()
    target, weight = fill_targets(arrays, joints0)
    planted = torch.as_tensor(arrays["planted"], **f32)
    swing_w = torch.as_tensor(weight, **f32) * (1 - planted)
    plant_w = planted
    target = torch.as_tensor(target, **f32)
    t_ik = time.perf_counter()
    x0 = leg_ik(body, x0, fixed, target, torch.as_tensor(weight, **f32), cfg.ik_iters)
    with torch.no_grad():
        joints0 = shaped(**x0, **fixed).joints.numpy()
    ik_seconds = time.perf_counter() - t_ik
    joints0_t = torch.as_tensor(joints0[:, :22], **f32)
    pin = torch.as_tensor(arrays["pin"], **f32)
    grid = scene.sdf_grid()
    limits = joint_limits()
    # corrections live on control frames every `knot` frames, linearly interpolated between them:
    # no frame can jitter on its own
    knots = np.unique(np.concatenate([np.arange(0, T, cfg.knot), [T - 1]]))
    interp = torch.as_tensor(_hat_basis(T, knots), **f32)              # (T, K)
    # key states stay exactly as the pose optimiser left them (their checks hold), easing in
    interp = interp * torch.as_tensor(_free_mask(arrays["pin"] >= HARD_PIN, cfg.ease), **f32)[:, None]
    control = {k: torch.zeros(len(knots), v.shape[1], requires_grad=True) for k, v in x0.items()}
    delta = {k: interp @ c for k, c in control.items()}
    # Adam steps every parameter by about its learning rate: small ones for the root keep frames
    # that need no correction from drifting
    opt = torch.optim.Adam([{"params": [control["body_pose"]], "lr": cfg.lr},
                            {"params": [control["global_orient"]], "lr": 0.4 * cfg.lr},
                            {"params": [control["transl"]], "lr": 0.25 * cfg.lr}])
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lambda i: max(0.05, 1.0 - i / max(cfg.iters, 1)))
    both = (planted[:, 0] * planted[:, 1]) * (pin < 1.0)
    pair_idx = [(f, J[a], J[b], d) for f, a, b, d in pairs if f < T]
    reach_idx = [(f, J[a], z) for f, a, z in reach if f < T]
    foot_idx = torch.tensor([list(p) for p in FOOT_JOINTS])
    terms = {}
    for it in range(cfg.iters):
        delta = {k: interp @ c for k, c in control.items()}
        x = {k: x0[k] + delta[k] for k in x0}
        out = shaped(**x, **fixed)
        j, v = out.joints, out.vertices
        feet = j[:, foot_idx]                                         # (T, 2, 2, 3)
        err = ((feet - target) ** 2).sum(-1).sum(-1)                  # (T, 2)
        L = {}
        L["feet"] = cfg.feet * (plant_w * err).sum() / max(1.0, float(plant_w.sum()))
        L["swing"] = cfg.swing * (swing_w * err).sum() / max(1.0, float(swing_w.sum()))
        r = j[:, :22] - joints0_t                                     # corrections must be smooth
        acc = r[2:] - 2 * r[1:-1] + r[:-2]
        L["smooth"] = cfg.smooth * 1e3 * (acc ** 2).sum(-1).mean()
        L["pose_velocity"] = cfg.pose_velocity * ((x["body_pose"][1:] - x["body_pose"][:-1]) ** 2).sum(-1).mean()
        d2 = sum(((delta[k]) ** 2).sum(-1) for k in delta)             # (T,)
        L["pin"] = cfg.pin * (pin * d2).sum() / T
        L["prior"] = cfg.prior * d2.mean()
        sdf = grid(v)
        L["penetration"] = cfg.penetration * (torch.relu(-sdf - 0.002) ** 2).sum(-1).mean()
        com = v[..., :2].mean(1)
        mid = 0.5 * (j[:, J["left_ankle"], :2] + j[:, J["right_ankle"], :2])
        off = torch.relu(torch.linalg.norm(com - mid, dim=-1) - 0.08)
        L["balance"] = cfg.balance * (both * off ** 2).sum() / max(1.0, float(both.sum()))
        if pair_idx:
            L["pair"] = cfg.pair * sum(torch.relu(torch.linalg.norm(j[f, a] - j[f, b]) - d) ** 2 for f, a, b, d in pair_idx)
        if reach_idx:
            L["reach"] = cfg.pair * sum(torch.relu(j[f, a, 2] - z) ** 2 for f, a, z in reach_idx)
        L["limits"] = cfg.limits * limit_penalty(x["body_pose"], limits).mean()
        total = sum(L.values())
        opt.zero_grad()
        total.backward()
        opt.step()
        sched.step()
        if it == 0:
            terms["initial"] = {k: round(float(v.detach()), 5) for k, v in L.items()}
        if progress is not None:
            progress(it)
    if cfg.iters:
        terms["final"] = {k: round(float(v.detach()), 5) for k, v in L.items()}
    terms["seconds"] = round(time.perf_counter() - t0, 3)
    terms["ik_seconds"] = round(ik_seconds, 3)
    with torch.no_grad():
        result = {k: (x0[k] + interp @ control[k]).numpy() for k in x0}
    for k, v in fixed.items():
        result[k] = v.numpy()
    return result, terms
