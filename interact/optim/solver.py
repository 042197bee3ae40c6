"""The batched, staged solver: every candidate is optimised at once with Adam, coarse to fine.

Stages (see `OptimConfig.stages`): placement and torso on a small vertex subset, then all body
joints with contacts and penetration on a larger one, then the full mesh (and the fingers when
a hand contact is asked). Then every candidate is verified on the full mesh and ranked.
"""

from __future__ import annotations

import math
import time

import numpy as np
import torch

from interact.body.rotations import rot6d_to_matrix
from interact.errors import InteractError
from interact.optim import joint_terms
from interact.optim.candidates import initial_candidates, pose_bodies, still_rotations
from interact.optim.objective import Objective
from interact.optim.problem import Problem
from interact.optim.verify import rank_candidates, verify_candidates

GROUPS = {"transl": ("transl",), "orient": ("orient6d",), "body_pose": ("body_pose",)}
# Adam steps are about lr per parameter whatever the gradient's size: metres and radians need
# different step sizes (a 4 cm step of the whole body is large, a 0.04 rad step of a joint is not)
LR_SCALE = {"transl": 0.25, "orient6d": 0.5, "body_pose": 1.0, "hands": 1.0}


def _progress(total: int, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="it", dynamic_ncols=True, leave=False)


def solve(intent, scene, body, config, device="cpu", progress: bool = True, timings: dict | None = None):
    """Optimise `config.candidates` bodies for `intent` in `scene`. Returns (params, problem,
    verification rows sorted best first, rank order, per-stage records, final full-mesh output)."""
    threads = torch.get_num_threads()
    if config.threads and str(device) == "cpu":
        torch.set_num_threads(config.threads)
    try:
        return _solve(intent, scene, body, config, device, progress, {} if timings is None else timings)
    finally:
        torch.set_num_threads(threads)


def _solve(intent, scene, body, config, device, progress, timings):
    torch.manual_seed(config.seed)
    t0 = time.perf_counter()
    problem = Problem(intent, scene, body, device)
    timings["setup"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    params, seeds, relaxed = initial_candidates(problem, config.candidates, config.seed)
    timings["candidates"] = time.perf_counter() - t0
    joint = joint_terms.start(problem, config, device, (config.candidates, sum(v.shape[1] for v in params.values())))
    try:
        return _stages(problem, config, params, seeds, relaxed, joint, progress, timings)
    finally:
        joint.close()


def _stages(problem, config, params, seeds, relaxed, joint, progress, timings):
    body = problem.body

    stage_log = []
    survivors = torch.arange(config.candidates, device=problem.device)  # original candidate index of each row
    bar = _progress(sum(s.iters for s in config.stages), progress)
    for stage in config.stages:
        t0 = time.perf_counter()
        ids = None
        if stage.vertices is not None and stage.vertices < body.num_vertices:
            ids = stage_subset(problem, stage.vertices)
        shaped = body.shaped(vertex_ids=ids)
        objective = Objective(problem, config, ids)
        moving = [k for g in stage.params for k in GROUPS[g]]
        fingers = stage.hands is True or (stage.hands == "fingertips" and problem.fingertip_contact)
        if fingers and problem.hand_contact and "hands" in params:
            moving.append("hands")
        opt = Adam(params, moving, [stage.lr * LR_SCALE[k] for k in moving])
        joint.stage(ids, opt.moving, opt.widths, opt.fixed, seeds, relaxed)
        still = None if "hands" in moving else still_rotations(body, params["body_pose"], params.get("hands"))
        for it in range(stage.iters):
            joint.ask(opt.x)     # the joint terms, here or in the second process, while the vertex terms run
            terms = _evaluate(shaped, objective, opt.leaves(), seeds, relaxed, with_joint_terms=False, still=still)
            loss = objective.total(terms)
            loss.sum().backward()
            joint_values, grad = joint.answer()
            opt.x.grad += grad
            opt.step(annealed(stage.anneal, it, stage.iters))
            if bar is not None:
                bar.update(1)
                if it % 10 == 0:
                    loss = loss.detach() + objective.total(joint_values)
                    bar.set_description(f"{stage.name}")
                    bar.set_postfix(loss=f"{float(loss.min()):.3f}")
        params = {k: v.detach() for k, v in opt.leaves().items()}
        if not all(torch.isfinite(v).all() for v in params.values()):
            raise InteractError("the optimisation diverged (NaN parameters); try a lower learning rate preset")
        # the stage's log reads the terms of its last iteration; pruning ranks the final parameters
        terms = {**{k: v.detach() for k, v in terms.items()}, **joint_values}
        if stage.keep and stage.keep < len(params["transl"]):  # coarse to fine: prune candidates
            joint.ask(opt.x, grad=False)
            with torch.no_grad():
                terms = _evaluate(shaped, objective, params, seeds, relaxed, with_joint_terms=False)
            terms.update(joint.answer()[0])
            best = torch.argsort(objective.total(terms))[: stage.keep]
            params = {k: v[best] for k, v in params.items()}
            seeds = seeds[best]
            relaxed = None if relaxed is None else relaxed[best]
            terms = {k: v[best] for k, v in terms.items()}
            survivors = survivors[best]
        stage_log.append({"stage": stage.name, "iters": stage.iters,
                          "vertices": body.num_vertices if ids is None else len(ids),
                          "seconds": round(time.perf_counter() - t0, 3),
                          "terms_best": {k: float(v.min()) for k, v in terms.items()},
                          "terms_mean": {k: float(v.mean()) for k, v in terms.items()}})
        timings[f"stage_{stage.name}"] = time.perf_counter() - t0
    if bar is not None:
        bar.close()

    t0 = time.perf_counter()
    keys = list(params)   # the joint terms on the full mesh too: every draw of noise from one place
    joint.stage(None, keys, [params[k].shape[1] for k in keys], {}, seeds, relaxed)
    joint.ask(torch.cat([params[k] for k in keys], 1), grad=False)
    with torch.no_grad():
        shaped = body.shaped()
        objective = Objective(problem, config, None)
        terms = _evaluate(shaped, objective, params, seeds, relaxed, with_joint_terms=False)
        terms.update(joint.answer()[0])
        total = objective.total(terms)
        out = _pose(shaped, params)
    rows = verify_candidates(problem, out.vertices, out.joints, terms, total)
    for row, origin in zip(rows, survivors.tolist()):
        row["origin"] = origin
    order = rank_candidates(rows)
    timings["verify"] = time.perf_counter() - t0
    return params, problem, [rows[i] for i in order], order, stage_log, out


class Adam:
    """Adam (as `torch.optim.Adam`, no weight decay) over the moving parameter groups packed side
    by side into one (B, D) tensor: a step is a handful of whole-batch operations, whatever the
    number of groups, each group with its own learning rate."""

    def __init__(self, params: dict, moving: list[str], lrs: list[float], betas=(0.9, 0.999), eps: float = 1e-8):
        self.fixed = {k: v.detach() for k, v in params.items() if k not in moving}
        self.moving = moving
        self.widths = [params[k].shape[1] for k in moving]
        self.x = torch.cat([params[k].detach() for k in moving], 1).requires_grad_(True)
        self.lr = torch.cat([torch.full((w,), lr, device=self.x.device) for w, lr in zip(self.widths, lrs)])
        self.m = torch.zeros_like(self.x)
        self.v = torch.zeros_like(self.x)
        self.betas, self.eps, self.t = betas, eps, 0

    def leaves(self) -> dict[str, torch.Tensor]:
        """The parameters: views of the packed tensor for the moving groups, constants for the rest."""
        return {**self.fixed, **dict(zip(self.moving, self.x.split(self.widths, 1)))}

    @torch.no_grad()
    def step(self, scale: float = 1.0) -> None:
        """One step with every learning rate times `scale`; clears the gradient."""
        b1, b2 = self.betas
        self.t += 1
        g = self.x.grad
        if g is None:
            return
        self.m.lerp_(g, 1 - b1)
        self.v.mul_(b2).addcmul_(g, g, value=1 - b2)
        denom = (self.v.sqrt() / math.sqrt(1 - b2 ** self.t)).add_(self.eps)
        self.x.addcdiv_(self.m * (self.lr * (-scale / (1 - b1 ** self.t))), denom)
        self.x.grad = None


def annealed(share: float, it: int, iters: int) -> float:
    """The learning rate's factor at iteration `it` of `iters`: 1 at the start, cosine down to
    `share` at the last iteration (1 throughout when `share` is 1)."""
    if share >= 1.0 or iters < 2:
        return 1.0
    return share + (1.0 - share) * 0.5 * (1.0 + np.cos(np.pi * it / (iters - 1)))


def stage_subset(problem, n: int, per_part: int = 48) -> np.ndarray:
    """Vertex ids for a coarse stage: `n` spread over the surface, plus up to `per_part` spread
    over each contact part (so every target and the soles stay represented); in skinning order."""
    body = problem.body
    parts = {t.body_part for t in problem.targets} | {"left_sole", "right_sole"}
    return body.skinning_order(np.unique(np.concatenate([body.even_subset(n), problem.palm_ids, problem.touch_ids] +
                                                        [body.even_subset(per_part, p) for p in sorted(parts)])))


def _pose(shaped, params, still=None):
    return pose_bodies(shaped, rot6d_to_matrix(params["orient6d"]), params["body_pose"], params.get("hands"),
                       params["transl"], still)


def _evaluate(shaped, objective, params, seeds, relaxed, with_joint_terms=True, still=None):
    out = _pose(shaped, params, still)
    return objective.terms(out.vertices, out.joints, params, seeds, relaxed, with_joint_terms)

