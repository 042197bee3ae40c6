"""Reproduce the shipped wordless pose encoder (interact/text/pose/assets/alignment.safetensors + .json).

    .venv/bin/python tools/train_alignment.py                 # full build (defaults below), seeded
    .venv/bin/python tools/train_alignment.py --poses 8000 --steps 160 --hard-steps 60   # a quicker, smaller build

Steps (all seeded):
 1. sample poses from a mixture of postures (standing, sitting, squatting, kneeling, one knee,
    lunges, raised legs, lying, all fours, bending) with random arms and spine; joints by forward
    kinematics on the default body's skeleton;
 2. caption every pose with the rule captioner; embed the captions with MiniLM (no cache);
 3. train a small MLP with a symmetric InfoNCE loss (pose <-> caption), on noisy pose copies;
 4. hard negatives, `--hard-rounds` times: optimise poses from rest toward vocabulary prompts with
    the current (smoothed) model, caption where they landed; poses whose requested posecodes do not
    hold become (pose, own caption) positives and (pose, prompt) negatives; train again;
 5. held-out evaluation: retrieval on unseen poses with the same and with paraphrased captions.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
import torch  # noqa: E402
import torch.nn.functional as F  # noqa: E402

from interact.body.rotations import axis_angle_to_matrix  # noqa: E402
from interact.text.pose import captioner  # noqa: E402
from interact.text.pose.alignment import GENERIC_REST, TO_WORLD, WEIGHTS, AlignmentModel, PoseEncoder, forward_kinematics, pose_features  # noqa: E402

# body_pose slots (joint index - 1)
HIP = {1: 0, -1: 1}
KNEE = {1: 3, -1: 4}
ANKLE = {1: 6, -1: 7}
SPINE = (2, 5, 8)
NECK, HEAD = 11, 14
COLLAR = {1: 12, -1: 13}
SHOULDER = {1: 15, -1: 16}
ELBOW = {1: 17, -1: 18}
WRIST = {1: 19, -1: 20}


def rest_skeleton() -> tuple[torch.Tensor, str]:
    """Rest joints (22,3) in the SMPL frame of the default body (zero shape), else a generic one."""
    from interact.errors import InteractError

    try:
        from interact.body import BodyModel

        m = BodyModel.default()
        out = m(body_pose=torch.zeros(1, 63))
        return out.joints[0, :22].detach().float(), f"BodyModel.default() ({getattr(m, 'name', 'default')})"
    except (InteractError, ImportError, FileNotFoundError) as exc:
        print(f"default body unavailable ({exc}); using the generic SMPL-like skeleton", flush=True)
        return torch.tensor(GENERIC_REST), "generic SMPL-like skeleton (tools/train_alignment.py GENERIC_REST)"


def _rot(axis: str, angle: torch.Tensor) -> torch.Tensor:
    aa = torch.zeros(angle.shape + (3,))
    aa[..., "xyz".index(axis)] = angle
    return axis_angle_to_matrix(aa)


def sample_poses(n: int, g: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
    """(body_pose (n,63), global_orient rotation matrices (n,3,3)) from a posture mixture."""
    def U(a, b, *shape):
        return a + (b - a) * torch.rand(shape or (n,), generator=g)

    def N(m, s, *shape):
        return m + s * torch.randn(shape or (n,), generator=g)

    bp = torch.zeros(n, 21, 3)
    # spine, neck, head, collars, wrists, ankles: small noise
    for j in SPINE:
        bp[:, j] = torch.stack([N(0, 0.12), N(0, 0.1), N(0, 0.08)], -1)
    for j in (NECK, HEAD):
        bp[:, j] = torch.stack([N(0, 0.15), N(0, 0.2), N(0, 0.1)], -1)
    for s in (1, -1):
        bp[:, COLLAR[s]] = N(0, 0.08, n, 3)
        bp[:, WRIST[s]] = N(0, 0.3, n, 3)
        bp[:, ANKLE[s], 0] = N(0, 0.2)
    # legs
    mode = torch.multinomial(torch.tensor([0.30, 0.18, 0.12, 0.10, 0.06, 0.08, 0.06, 0.10]), n, True, generator=g)
    side = torch.where(torch.rand(n, generator=g) < 0.5, 1.0, -1.0)
    for s in (1, -1):
        hip_x = N(0, 0.15)
        hip_z = N(0, 0.08) * s
        knee = U(0, 0.3)
        rnd = mode == 1
        hip_x = torch.where(rnd, U(-2.0, 0.5), hip_x)
        hip_z = torch.where(rnd, U(-0.2, 0.6) * s, hip_z)
        knee = torch.where(rnd, U(0, 2.4), knee)
        hip_x = torch.where(mode == 2, N(-1.55, 0.2), hip_x)
        knee = torch.where(mode == 2, N(1.5, 0.25), knee)
        hip_x = torch.where(mode == 3, N(-2.1, 0.15), hip_x)
        knee = torch.where(mode == 3, N(2.3, 0.12), knee)
        bp[:, ANKLE[s], 0] = torch.where(mode == 3, N(0.35, 0.1), bp[:, ANKLE[s], 0])
        hip_z = torch.where(mode == 3, N(0.25, 0.1) * s, hip_z)
        hip_x = torch.where(mode == 4, N(0, 0.15), hip_x)
        knee = torch.where(mode == 4, N(1.6, 0.12), knee)
        this = side == s  # the "chosen" leg of one-sided modes
        hip_x = torch.where((mode == 5) & this, N(0, 0.15), hip_x)
        knee = torch.where((mode == 5) & this, N(1.6, 0.12), knee)
        hip_x = torch.where((mode == 5) & ~this, N(-1.5, 0.15), hip_x)
        knee = torch.where((mode == 5) & ~this, N(1.5, 0.15), knee)
        hip_x = torch.where((mode == 6) & this, N(-1.3, 0.15), hip_x)
        knee = torch.where((mode == 6) & this, N(1.4, 0.15), knee)
        hip_x = torch.where((mode == 6) & ~this, N(0.5, 0.1), hip_x)
        knee = torch.where((mode == 6) & ~this, N(0.15, 0.1), knee)
        hip_x = torch.where((mode == 7) & this, U(-1.7, -0.4), hip_x)
        knee = torch.where((mode == 7) & this, U(0, 1.8), knee)
        hip_z = torch.where((mode == 7) & this & (torch.rand(n, generator=g) < 0.3), U(0.3, 1.0) * s, hip_z)
        bp[:, HIP[s], 0] = hip_x
        bp[:, HIP[s], 2] = hip_z
        bp[:, KNEE[s], 0] = knee.clamp(min=0)
    # arms
    for s in (1, -1):
        am = torch.multinomial(torch.tensor([0.45, 0.15, 0.12, 0.08, 0.10, 0.10]), n, True, generator=g)
        elev = U(-1.45, 1.5)
        swing = U(-1.6, 0.5)
        elbow = torch.where(torch.rand(n, generator=g) < 0.4, N(0, 0.08).abs(), U(0, 2.4))
        elev = torch.where(am == 1, N(-1.3, 0.12), elev)  # down
        elev = torch.where(am == 2, N(1.3, 0.15), elev)  # up
        swing = torch.where(am == 2, N(0, 0.2), swing)
        elev = torch.where(am == 3, N(-0.9, 0.1), elev)  # hand on hip
        swing = torch.where(am == 3, N(0.3, 0.1), swing)
        elbow = torch.where(am == 3, N(1.7, 0.15), elbow)
        elev = torch.where(am == 4, N(0, 0.12), elev)  # forward / pointing
        swing = torch.where(am == 4, N(-1.5, 0.12), swing)
        elbow = torch.where(am == 4, N(0, 0.08).abs(), elbow)
        elev = torch.where(am == 5, N(0, 0.1), elev)  # out to the side
        swing = torch.where(am == 5, N(0, 0.12), swing)
        elbow = torch.where(am == 5, N(0, 0.08).abs(), elbow)
        bp[:, SHOULDER[s]] = torch.stack([N(0, 0.3), swing * s, elev * s], -1)
        bp[:, ELBOW[s], 1] = -elbow * s
    # global orientation
    gm = torch.multinomial(torch.tensor([0.72, 0.06, 0.04, 0.04, 0.06, 0.08]), n, True, generator=g)
    tilt = torch.where(gm == 0, N(0, 0.08), torch.zeros(n))
    # all fours: legs folded, arms down toward the floor
    af = gm == 4
    for s in (1, -1):
        bp[af, HIP[s]] = torch.stack([N(-1.5, 0.12), torch.zeros(n), N(0, 0.05)], -1)[af]
        bp[af, KNEE[s], 0] = N(1.55, 0.12)[af]
        bp[af, SHOULDER[s]] = torch.stack([N(0, 0.1), N(-1.5, 0.12) * s, N(0, 0.1)], -1)[af]
        bp[af, ELBOW[s], 1] = 0.0
    bend = gm == 5
    lean = U(0.5, 1.4)
    tilt = torch.where(bend, lean, tilt)
    for s in (1, -1):
        bp[bend, HIP[s], 0] = (-lean + N(0, 0.08))[bend]
        bp[bend, KNEE[s], 0] = U(0, 0.3)[bend]
    yaw = U(-math.pi, math.pi)
    up = _rot("z", yaw) @ _rot("x", torch.full((n,), TO_WORLD[0])) @ _rot("x", tilt)
    flat = {1: torch.zeros(n), 2: torch.full((n,), math.pi), 3: torch.full((n,), math.pi / 2), 4: torch.full((n,), math.pi)}
    lying = torch.eye(3).expand(n, 3, 3).clone()
    lying[gm == 2] = _rot("x", flat[2])[gm == 2]
    lying[gm == 3] = _rot("y", torch.where(torch.rand(n, generator=g) < 0.5, 1.0, -1.0) * math.pi / 2)[gm == 3]
    lying[gm == 4] = _rot("x", flat[4])[gm == 4]
    lying = _rot("z", yaw) @ lying
    root = torch.where(((gm == 0) | (gm == 5))[:, None, None], up, lying)
    return bp.reshape(n, 63), root


def joints_of(rest, body_pose, root):
    rot = axis_angle_to_matrix(body_pose.reshape(-1, 21, 3))
    return rot, forward_kinematics(rest, rot, root)


def embed_texts(texts: list[str], log) -> torch.Tensor:
    from interact.text.language.encoder import encode

    uniq = sorted(set(texts))
    t0 = time.time()
    E = torch.as_tensor(encode(uniq))  # the shared on-disk cache makes a rebuild skip this
    log(f"embedded {len(uniq)} unique captions in {time.time() - t0:.0f}s")
    idx = {t: i for i, t in enumerate(uniq)}
    return E[torch.tensor([idx[t] for t in texts])]


def features_of(rest, body_pose, root, noise=0.0, g=None):
    if noise:
        body_pose = body_pose + noise * torch.randn(body_pose.shape, generator=g)
    rot, j = joints_of(rest, body_pose, root)
    return pose_features(rot, root, j)


def train(enc, rest, bp, root, T, steps, g, log, neg=None, temp=0.05, lr=1e-3, batch=512, sigma=0.12):
    """InfoNCE (pose <-> caption) with noisy copies; `neg`: (bp, root, own, prompt) triplets for margins."""
    opt = torch.optim.AdamW(enc.parameters(), lr=lr, weight_decay=1e-4)
    n = bp.shape[0]
    steps_per_epoch = max(1, n // batch)
    t0, step = time.time(), 0
    enc.train()
    while step < steps:
        perm = torch.randperm(n, generator=g)
        for b in range(steps_per_epoch):
            frac = step / steps
            for gr in opt.param_groups:
                gr["lr"] = lr * 0.5 * (1 + math.cos(math.pi * frac))
            idx = perm[b * batch:(b + 1) * batch]
            x = features_of(rest, bp[idx], root[idx], noise=sigma * float(torch.rand(1, generator=g)), g=g)
            z = enc(x)
            t = T[idx]
            logits = z @ t.T / temp
            # captions repeat: treat identical texts as positives
            same = (t @ t.T > 0.999).float()
            tgt = same / same.sum(1, keepdim=True)
            loss = 0.5 * (-(tgt * logits.log_softmax(1)).sum(1).mean() - (tgt * logits.log_softmax(0)).sum(0).mean())
            if neg is not None:
                nb, nr, own, prompt = neg
                k = torch.randint(0, nb.shape[0], (min(128, nb.shape[0]),), generator=g)
                zn = enc(features_of(rest, nb[k], nr[k], noise=sigma, g=g))
                loss = loss + F.relu((zn * prompt[k]).sum(-1) - (zn * own[k]).sum(-1) + 0.1).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            step += 1
            if step >= steps:
                break
    enc.eval()
    log(f"trained {step} steps ({step * batch / n:.1f} epochs) in {time.time() - t0:.0f}s, last loss {loss.item():.3f}")
    return step


@torch.no_grad()
def retrieval(enc, rest, bp, root, T, ks=(1, 5, 10)):
    z = enc(features_of(rest, bp, root))
    S = z @ T.T
    # a caption counts as found if its text equals the pose's own caption text
    same = (T @ T.T > 0.999)
    ranks = []
    for i in range(S.shape[0]):
        order = torch.argsort(S[i], descending=True)
        hit = same[i][order].nonzero()
        ranks.append(int(hit[0]) if len(hit) else S.shape[1])
    ranks = np.asarray(ranks)
    pos = float((S.diag()).mean())
    return {f"top{k}": float((ranks < k).mean()) for k in ks} | {"mean_pos_cos": round(pos, 3), "n": int(S.shape[0])}


def hard_negatives(model: AlignmentModel, prompts: list[str], P: torch.Tensor, steps: int, log, g):
    """Optimise body_pose from rest toward each prompt with the smoothed model; return the landed poses."""
    bp = torch.zeros(len(prompts), 63, requires_grad=True)
    opt = torch.optim.Adam([bp], lr=0.05)
    for _ in range(steps):
        s = model.score(bp, P, copies=4, generator=g)
        loss = -s.sum() + 0.02 * bp.pow(2).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()
    return bp.detach()


DRIVE_PROMPTS = [
    "raising both hands above the head", "squatting", "arms spread wide", "kneeling on one knee",
    "pointing forward with the right arm", "standing on the right leg", "sitting", "hands on hips",
]


def drive_to_text(model: AlignmentModel, prompts=DRIVE_PROMPTS, steps: int = 100, seed: int = 0, weight_primary=0.0):
    """From the rest pose, maximise the smoothed alignment score (+ an L2 prior); report which prompts'
    posecodes then hold (checked with the rule score). weight_primary > 0 adds the posecode loss."""
    from interact.text.language.encoder import encode
    from interact.text.pose.score import TextScore

    g = torch.Generator().manual_seed(seed)
    P = torch.as_tensor(encode(prompts))
    scores = [TextScore.from_phrases([p]) for p in prompts]
    bp = torch.zeros(len(prompts), 63, requires_grad=True)
    opt = torch.optim.Adam([bp], lr=0.05)
    for _ in range(steps):
        loss = -model.score(bp, P, copies=8, generator=g).sum() + 0.01 * bp.pow(2).sum()
        if weight_primary:
            J = model.joints(bp)
            loss = loss + weight_primary * sum(s.loss(J[i:i + 1]).sum() for i, s in enumerate(scores))
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        J = model.joints(bp)
        final = model.score(bp, P, copies=32, generator=g)
        caps = captioner.caption(J, seed=seed)
    out = []
    for i, p in enumerate(prompts):
        rows = scores[i].check(J[i:i + 1])
        out.append({"prompt": p, "holds": bool(rows) and all(r["holds"] for r in rows),
                    "alignment_score": round(float(final[i]), 3), "caption": caps[i]})
    return {"passed": sum(r["holds"] for r in out), "of": len(out), "prompts": out}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--poses", type=int, default=24000)
    ap.add_argument("--heldout", type=int, default=1000)
    ap.add_argument("--steps", type=int, default=700, help="optimiser steps (batch 512) of the first stage")
    ap.add_argument("--hard-rounds", type=int, default=2)
    ap.add_argument("--hard-steps", type=int, default=100, help="steps of each hard-negative round")
    ap.add_argument("--hidden", type=int, default=512)
    ap.add_argument("--layers", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=str(WEIGHTS))
    ap.add_argument("--eval-only", action="store_true", help="evaluate the weights at --out (drive to text) and exit")
    a = ap.parse_args(argv)
    if a.eval_only:
        torch.set_num_threads(a.threads)
        m = AlignmentModel.load(a.out)
        for w in (0.0, 1.0):
            r = drive_to_text(m, seed=a.seed, weight_primary=w)
            print(json.dumps({"weight_primary": w, **r}, indent=1))
        return
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    g = torch.Generator().manual_seed(a.seed)
    t_start = time.time()
    logs = []

    def log(msg):
        line = f"[{time.time() - t_start:6.0f}s] {msg}"
        print(line, flush=True)
        logs.append(line)

    rest, body_name = rest_skeleton()
    n = a.poses + a.heldout
    bp, root = sample_poses(n, g)
    with torch.no_grad():
        _, J = joints_of(rest, bp, root)
        caps = captioner.caption(J, seed=a.seed)
        paraphrase = captioner.caption(J[a.poses:], seed=a.seed + 7919)
    log(f"sampled and captioned {n} poses; {len(set(caps))} unique captions; e.g. {caps[0]!r}")
    T = embed_texts(caps + paraphrase, log)
    Tp = T[n:]
    T = T[:n]
    tr, te = slice(0, a.poses), slice(a.poses, n)

    enc = PoseEncoder(hidden=a.hidden, layers=a.layers)
    nparams = sum(p.numel() for p in enc.parameters())
    log(f"encoder: {nparams} parameters")
    train(enc, rest, bp[tr], root[tr], T[tr], a.steps, g, log)
    ev0 = retrieval(enc, rest, bp[te], root[te], T[te])
    log(f"held-out retrieval before hard negatives: {ev0}")

    # hard negatives
    from interact.text.pose.score import CONCEPTS, TextScore

    prompt_pool = sorted({p for _, _, ph in CONCEPTS.values() for p in ph})
    negs = []
    hard_stats = []
    for r in range(a.hard_rounds):
        model = AlignmentModel(enc, rest)
        k = min(256, len(prompt_pool))
        pick = torch.randperm(len(prompt_pool), generator=g)[:k].tolist()
        prompts = [prompt_pool[i] for i in pick]
        P = embed_texts(prompts, log)
        landed = hard_negatives(model, prompts, P, 60, log, g)
        for p in enc.parameters():
            p.requires_grad_(True)
        root_up = axis_angle_to_matrix(torch.tensor(TO_WORLD).expand(k, 3))
        with torch.no_grad():
            _, Jl = joints_of(rest, landed, root_up)
            own = captioner.caption(Jl, seed=a.seed + 100 + r)
        bad = []
        for i, pr in enumerate(prompts):
            rows = TextScore.from_phrases([pr]).check(Jl[i:i + 1])
            if rows and not all(x["holds"] for x in rows):
                bad.append(i)
        hard_stats.append({"round": r, "prompts": k, "mismatches": len(bad)})
        log(f"hard-negative round {r}: {len(bad)}/{k} optimised poses do not do what the prompt says")
        if not bad:
            continue
        O = embed_texts([own[i] for i in bad], log)
        bi = torch.tensor(bad)
        negs.append((landed[bi], root_up[bi], O, P[bi]))
        nb = torch.cat([x[0] for x in negs])
        nr = torch.cat([x[1] for x in negs])
        no = torch.cat([x[2] for x in negs])
        npr = torch.cat([x[3] for x in negs])
        # the landed poses join the training set with their own captions
        bp_tr = torch.cat([bp[tr], nb])
        root_tr = torch.cat([root[tr], nr])
        T_tr = torch.cat([T[tr], no])
        train(enc, rest, bp_tr, root_tr, T_tr, a.hard_steps, g, log, neg=(nb, nr, no, npr), lr=3e-4)

    ev = retrieval(enc, rest, bp[te], root[te], T[te])
    evp = retrieval(enc, rest, bp[te], root[te], Tp)
    log(f"held-out retrieval: same-style captions {ev}; paraphrased captions {evp}")
    model = AlignmentModel(enc, rest)
    drive = drive_to_text(model, seed=a.seed)
    drive_both = drive_to_text(model, seed=a.seed, weight_primary=1.0)
    log(f"drive to text, alignment score alone: {drive['passed']}/{drive['of']}; with the posecode score: "
        f"{drive_both['passed']}/{drive_both['of']}")
    record = {
        "what": "wordless pose encoder aligned to all-MiniLM-L6-v2 caption embeddings (OOHMG-style)",
        "command": "tools/train_alignment.py " + " ".join(sys.argv[1:] if argv is None else argv),
        "args": vars(a),
        "model": {"hidden": a.hidden, "layers": a.layers, "in_dim": int(enc.net[0].in_features), "parameters": nparams},
        "skeleton": body_name,
        "data": {"train_poses": a.poses, "heldout_poses": a.heldout, "unique_captions": len(set(caps))},
        "smoothing": {"sigma_rad": 0.12, "copies": 8},
        "hard_negatives": hard_stats,
        "eval_heldout_before_hard_negatives": ev0,
        "eval_heldout": ev,
        "eval_heldout_paraphrased": evp,
        "drive_to_text_alignment_alone": drive,
        "drive_to_text_alignment_plus_posecodes": drive_both,
        "seconds": round(time.time() - t_start, 1),
        "threads": a.threads,
        "torch": torch.__version__,
        "python": platform.python_version(),
        "log": logs,
    }
    model.save(a.out, record)
    log(f"saved {a.out}")


if __name__ == "__main__":
    main()
