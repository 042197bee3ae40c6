"""Reproduce the shipped wordless pose encoder (interact/text/pose/assets/alignment.safetensors + .json).

    .venv/bin/python tools/train_alignment.py                 # full build (defaults below), seeded
    .venv/bin/python tools/train_alignment.py --poses 8000 --steps 160 --hard-steps 60   # a quicker, smaller build

Steps (all seeded):
 1. sample poses from a mixture of postures (standing, sitting, squatting, kneeling, one knee,
    lunges, raised legs, lying, all fours, bending) with random arms and spine; joints by forward
    kinematics on the default body's skeleton;
 2. drive a share of them (`--targeted`) toward a library action (its posecodes and touches, a
    random acting side) or one self-contact (a hand on the chin, a foot on the other knee), and
    add noisy copies of each (near misses: the touch may no longer hold, and the caption says so);
 3. caption every pose with the rule captioner, self-contacts (read off the mesh) and the action
    it performs included; embed the captions with MiniLM, and their left/right-swapped versions;
 4. train a small MLP with a symmetric InfoNCE loss (pose <-> caption), on noisy pose copies; the
    swapped caption of each pose is one more (hard) negative of it;
 5. hard negatives, `--hard-rounds` times: optimise poses from rest toward vocabulary and action
    prompts with the current (smoothed) model, caption where they landed; poses whose requested
    posecodes do not hold become (pose, own caption) positives and (pose, prompt) negatives; train again;
 6. held-out evaluation, for the new weights and the shipped ones (`--baseline`): retrieval on unseen
    sampled and unseen driven poses, with the training style of caption and with paraphrased ones
    (other templates, and the actions named by the held-out paraphrases of tests/text); and
    drive to text on held-out prompts by the alignment score alone, the posecode score alone, and both.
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


def _swap_sides(text: str) -> str:
    return text.replace("left", "\0").replace("right", "left").replace("\0", "right")


def touch_subset(model, smp):
    """The body posed on the touch samples' vertices only, and each vertex id's position among them."""
    ids = torch.unique(torch.cat(smp.a + smp.b)) if smp.pairs else torch.zeros(1, dtype=torch.long)
    local = torch.full((int(model.v_template.shape[0]),), -1, dtype=torch.long)
    local[ids] = torch.arange(len(ids))
    return model.shaped(vertex_ids=ids), local


def targeted_poses(model, n: int, g: torch.Generator, log, iters: int = 40, chunk: int = 512):
    """(body_pose (n,63), root (n,3,3)) driven from sampled postures toward a random library action
    or one candidate self-contact: posecode losses, soft closest distance of the touching surfaces,
    capsule self-penetration, joint limits and a pull back to the start."""
    from interact.body.prior import joint_limits, limit_penalty
    from interact.body.rotations import matrix_to_axis_angle
    from interact.body.self_contact import SelfContact, soft_closest
    from interact.text.pose import posecodes as pc
    from interact.text.pose.actions import SIDES, load
    from interact.text.pose.touches import CANDIDATES, _Samples

    acts = list(load().values())
    code_at = {c: i for i, c in enumerate(pc.IDS)}
    pair_at = {p: i for i, p in enumerate(CANDIDATES)}
    bp0, root = sample_poses(n, g)
    codes = torch.zeros(n, len(pc.IDS))
    want = torch.full((n, 2), -1, dtype=torch.long)
    for i in range(n):
        if float(torch.rand(1, generator=g)) < 0.55:
            a = acts[int(torch.randint(len(acts), (1,), generator=g))]
            ids, need = a.resolve(SIDES[int(torch.randint(2, (1,), generator=g))])
            codes[i, [code_at[c] for c in ids]] = 1.0
            for k, t in enumerate(need[:2]):
                want[i, k] = pair_at[t]
        else:
            want[i, 0] = int(torch.randint(len(CANDIDATES), (1,), generator=g))
    smp = _Samples(model, CANDIDATES)
    shaped, local = touch_subset(model, smp)
    fixed = lambda x, k: x[torch.arange(k) % len(x)]  # noqa: E731  (even samples are "about" k long)
    A = torch.stack([local[fixed(a, 48)] for a in smp.a])      # (P, 48) subset positions
    Bs = torch.stack([local[fixed(b, 120)] for b in smp.b])    # (P, 120)
    capsules, limits = SelfContact(model), joint_limits()
    out_bp = torch.empty(n, 63)
    t0 = time.time()
    for c0 in range(0, n, chunk):
        sl = slice(c0, min(n, c0 + chunk))
        start, go = bp0[sl], matrix_to_axis_angle(root[sl])
        mask, w = codes[sl], want[sl]
        used = torch.nonzero(mask.sum(0)).flatten().tolist()
        bp = start.clone().requires_grad_(True)
        opt = torch.optim.Adam([bp], lr=0.05)
        for _ in range(iters):
            o = shaped(body_pose=bp, global_orient=go)
            loss = 30.0 * limit_penalty(bp, limits) + 1000.0 * capsules(o.joints) + 0.02 * (bp - start).pow(2).sum(1)
            if used:
                F_ = pc.Features(o.joints[:, :22])
                L = torch.stack([pc.loss(F_, pc.IDS[k]) for k in used], 1)
                loss = loss + (L * mask[:, used]).sum(1)
            for k in range(2):
                on = w[:, k] >= 0
                if on.any():
                    rows = torch.nonzero(on).flatten()
                    va = o.vertices[rows[:, None], A[w[rows, k]]]
                    vb = o.vertices[rows[:, None], Bs[w[rows, k]]]
                    d = soft_closest(va, vb)
                    loss = loss.index_add(0, rows, 60.0 * torch.relu(d - 0.004))
            opt.zero_grad()
            loss.sum().backward()
            opt.step()
        out_bp[sl] = bp.detach()
    log(f"drove {n} poses toward actions and self-contacts in {time.time() - t0:.0f}s")
    return out_bp, root


def heldout_action_phrasings() -> dict[str, list[str]]:
    """action -> the held-out paraphrases of tests/text/action_paraphrases.py (never trained on)."""
    from tests.text.action_paraphrases import HELDOUT

    out: dict[str, list[str]] = {}
    for phrase, name in HELDOUT.items():
        out.setdefault(name, []).append(phrase)
    return out


def joints_of(rest, body_pose, root):
    rot = axis_angle_to_matrix(body_pose.reshape(-1, 21, 3))
    return rot, forward_kinematics(rest, rot, root)


def embed_texts(texts: list[str], log) -> torch.Tensor:
    from interact.text.encoder import get_encoder

    uniq = sorted(set(texts))
    t0 = time.time()
    enc = get_encoder()   # straight to the model: tens of thousands of one-off captions, not worth caching
    E = torch.cat([torch.as_tensor(enc.embed(uniq[c:c + 4096])) for c in range(0, len(uniq), 4096)]) if uniq \
        else torch.zeros(0, 384)
    log(f"embedded {len(uniq)} unique captions in {time.time() - t0:.0f}s")
    idx = {t: i for i, t in enumerate(uniq)}
    return E[torch.tensor([idx[t] for t in texts])]


def features_of(rest, body_pose, root, noise=0.0, g=None):
    if noise:
        body_pose = body_pose + noise * torch.randn(body_pose.shape, generator=g)
    rot, j = joints_of(rest, body_pose, root)
    return pose_features(rot, root, j)


def train(enc, rest, bp, root, T, steps, g, log, neg=None, temp=0.05, lr=1e-3, batch=512, sigma=0.12, swapped=None):
    """InfoNCE (pose <-> caption) with noisy copies; `neg`: (bp, root, own, prompt) triplets for margins;
    `swapped`: (N,384) each pose's left/right-swapped caption (a zero row: none), one more negative column."""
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
            rows = logits
            if swapped is not None:
                sw = swapped[idx]
                extra = torch.where(sw.abs().sum(1) > 0, (z * sw).sum(1) / temp, torch.full_like(logits[:, 0], -1e4))
                rows = torch.cat([logits, extra[:, None]], 1)
                tgt_r = torch.cat([tgt, torch.zeros_like(tgt[:, :1])], 1)
            else:
                tgt_r = tgt
            loss = 0.5 * (-(tgt_r * rows.log_softmax(1)).sum(1).mean() - (tgt * logits.log_softmax(0)).sum(0).mean())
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
MODES = ("alignment", "posecodes", "both")


def drive_to_text(model: AlignmentModel, body, prompts, mode: str, steps: int = 100, seed: int = 0):
    """From the rest pose, optimise one body per prompt by `mode`: the smoothed alignment score alone,
    the rule score alone (posecode losses and touch distances), or both; with joint limits, capsule
    self-penetration and a small L2 prior. Judged by geometry, never by a score: the posecodes the
    prompt selects hold, and its touches are within 2 cm on the full mesh."""
    from interact.body.prior import joint_limits, limit_penalty
    from interact.body.self_contact import SelfContact, soft_closest
    from interact.text.encoder import encode
    from interact.text.pose.score import TextScore
    from interact.text.pose.touches import _Samples, gaps

    g = torch.Generator().manual_seed(seed)
    P = torch.as_tensor(encode(prompts))
    scores = [TextScore.from_phrases([p]) for p in prompts]
    pairs = [(b, (a, s)) for b, ts in enumerate(scores) for a, s, _ in ts.touches]
    smp = _Samples(body, [p for _, p in pairs])
    shaped, local = touch_subset(body, smp)   # only the touching surfaces' samples, every step
    go = torch.tensor(TO_WORLD).expand(len(prompts), 3)
    capsules, limits = SelfContact(body), joint_limits()
    bp = torch.zeros(len(prompts), 63, requires_grad=True)
    opt = torch.optim.Adam([bp], lr=0.05)
    for _ in range(steps):
        loss = 30.0 * limit_penalty(bp, limits).sum() + 0.01 * bp.pow(2).sum()
        if mode in ("alignment", "both"):
            loss = loss - model.score(bp, P, copies=8, generator=g).sum()
        if mode in ("posecodes", "both"):
            out = shaped(body_pose=bp, global_orient=go)
            loss = loss + sum(s.loss(out.joints[i:i + 1, :22]).sum() for i, s in enumerate(scores) if s.posecodes)
            loss = loss + 1000.0 * capsules(out.joints).sum()
            for k, (b, _) in enumerate(pairs):
                va, vb = out.vertices[b, local[smp.a[k]]], out.vertices[b, local[smp.b[k]]]
                loss = loss + 60.0 * torch.relu(soft_closest(va, vb) - 0.004)
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        out = body(body_pose=bp.detach(), global_orient=go)
        gap = gaps(body, out.vertices, [p for _, p in pairs]) if pairs else None
    rows = []
    for i, p in enumerate(prompts):
        checks = scores[i].check(out.joints[i:i + 1, :22])
        touch = {f"{a} on {s}": round(float(gap[i, k]), 3) for k, (b, (a, s)) in enumerate(pairs) if b == i}
        asked = bool(checks) or bool(touch)
        rows.append({"prompt": p, "holds": asked and all(r["holds"] for r in checks) and all(d <= 0.02 for d in touch.values()),
                     "asked": asked})
    return {"mode": mode, "passed": sum(r["holds"] for r in rows), "of": len(rows),
            "failed": [r["prompt"] for r in rows if not r["holds"]]}


def held_out_prompts() -> list[str]:
    """Drive-to-text prompts never trained on: the stock postures and one held-out paraphrase per action."""
    from tests.text.action_paraphrases import HELDOUT

    return DRIVE_PROMPTS + sorted(HELDOUT)


def captions_for(body, bp, root, seed, phrasings=None, chunk: int = 500):
    """Captions of posed bodies with the self-contacts on their full meshes (`text.pose.touches.detect`,
    closest first), and those touches."""
    from interact.body.rotations import matrix_to_axis_angle
    from interact.text.pose.touches import detect

    touch, joints = [], []
    with torch.no_grad():
        for c0 in range(0, bp.shape[0], chunk):
            o = body(body_pose=bp[c0:c0 + chunk], global_orient=matrix_to_axis_angle(root[c0:c0 + chunk]))
            touch += detect(body, o.vertices)
            joints.append(o.joints[:, :22])
    return captioner.caption(torch.cat(joints), seed=seed, touches=touch, phrasings=phrasings), touch


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--poses", type=int, default=24000, help="sampled training poses")
    ap.add_argument("--targeted", type=int, default=2500, help="training poses driven toward actions and self-contacts")
    ap.add_argument("--copies", type=int, default=3, help="noisy copies of each driven pose (near misses)")
    ap.add_argument("--heldout", type=int, default=1000, help="held-out sampled poses")
    ap.add_argument("--heldout-targeted", type=int, default=400, help="held-out driven poses")
    ap.add_argument("--swapped", type=float, default=0.4, help="share of training poses given their left/right-swapped caption as a negative")
    ap.add_argument("--steps", type=int, default=1000, help="optimiser steps (batch 512) of the first stage")
    ap.add_argument("--hard-rounds", type=int, default=2)
    ap.add_argument("--hard-steps", type=int, default=100, help="steps of each hard-negative round")
    ap.add_argument("--hidden", type=int, default=512)
    ap.add_argument("--layers", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=str(WEIGHTS))
    ap.add_argument("--baseline", default=str(WEIGHTS), help="weights to compare against (read before --out is written)")
    ap.add_argument("--eval-only", action="store_true", help="drive to text with the weights at --out and exit")
    a = ap.parse_args(argv)
    torch.set_num_threads(a.threads)
    from interact.body import BodyModel

    body = BodyModel.default()
    prompts = held_out_prompts()
    if a.eval_only:
        m = AlignmentModel.load(a.out)
        for mode in MODES:
            print(json.dumps(drive_to_text(m, body, prompts, mode, seed=a.seed), indent=1))
        return
    torch.manual_seed(a.seed)
    g = torch.Generator().manual_seed(a.seed)
    t_start = time.time()
    logs = []

    def log(msg):
        line = f"[{time.time() - t_start:6.0f}s] {msg}"
        print(line, flush=True)
        logs.append(line)

    baseline = AlignmentModel.load(a.baseline) if Path(a.baseline).is_file() else None
    rest, body_name = rest_skeleton()
    # 1-2: sampled and driven poses (the held-out ones drawn apart, after the training ones)
    bp_s, root_s = sample_poses(a.poses + a.heldout, g)
    bp_d, root_d = targeted_poses(body, a.targeted + a.heldout_targeted, g, log)
    rep = lambda x, k: x[:, None].expand(-1, k, *x.shape[1:]).reshape(-1, *x.shape[1:])  # noqa: E731
    tr_d = slice(0, a.targeted)
    noise = 0.08 * torch.randn(a.targeted, a.copies, 63, generator=g)
    noise[:, 0] = 0.0  # the driven pose itself, then its noisy copies
    bp_dc = (bp_d[tr_d][:, None] + noise).reshape(-1, 63)
    root_dc = rep(root_d[tr_d], a.copies)
    bp_tr = torch.cat([bp_s[:a.poses], bp_dc])
    root_tr = torch.cat([root_s[:a.poses], root_dc])
    held = {"sampled": (bp_s[a.poses:], root_s[a.poses:]), "driven": (bp_d[a.targeted:], root_d[a.targeted:])}
    # 3: captions (with self-contacts and actions) and their embeddings
    caps, touch = captions_for(body, bp_tr, root_tr, a.seed)
    n_touch = sum(bool(t) for t in touch)
    log(f"captioned {len(caps)} training poses ({n_touch} with a self-contact); e.g. {caps[-1]!r}")
    paraphrases = heldout_action_phrasings()
    held_caps = {}
    for k, (hb, hr) in held.items():
        same, _ = captions_for(body, hb, hr, a.seed)
        para, _ = captions_for(body, hb, hr, a.seed + 7919, phrasings=paraphrases)
        held_caps[k] = (same, para)
    share = torch.rand(len(caps), generator=g) < a.swapped
    swapped = [_swap_sides(c) if share[i] else c for i, c in enumerate(caps)]
    texts = caps + swapped + [c for v in held_caps.values() for c in v[0] + v[1]]
    E = embed_texts(texts, log)
    n = len(caps)
    T, S = E[:n], E[n:2 * n]
    S = torch.where(torch.tensor([sw != c for sw, c in zip(swapped, caps)])[:, None], S, torch.zeros_like(S))
    off = 2 * n
    held_T = {}
    for k, (same, para) in held_caps.items():
        held_T[k] = (E[off:off + len(same)], E[off + len(same):off + 2 * len(same)])
        off += 2 * len(same)

    def evaluate(enc):
        return {f"{k}_{style}": retrieval(enc, rest, held[k][0], held[k][1], held_T[k][i])
                for k in held for i, style in enumerate(("same_style", "paraphrased"))}

    before = evaluate(baseline.encoder) if baseline is not None else None
    if before:
        log(f"held-out retrieval of the baseline weights: {json.dumps(before)}")
    # 4: train
    enc = PoseEncoder(hidden=a.hidden, layers=a.layers)
    nparams = sum(p.numel() for p in enc.parameters())
    log(f"encoder: {nparams} parameters")
    train(enc, rest, bp_tr, root_tr, T, a.steps, g, log, swapped=S)
    ev0 = evaluate(enc)
    log(f"held-out retrieval before hard negatives: {json.dumps(ev0)}")

    # 5: hard negatives
    from interact.text.pose.actions import load as load_actions
    from interact.text.pose.score import CONCEPTS, TextScore

    prompt_pool = sorted({p for _, _, ph in CONCEPTS.values() for p in ph} | {p for x in load_actions().values() for p in x.phrases})
    negs = []
    hard_stats = []
    for r in range(a.hard_rounds):
        model = AlignmentModel(enc, rest)
        k = min(256, len(prompt_pool))
        pick = torch.randperm(len(prompt_pool), generator=g)[:k].tolist()
        prompts_r = [prompt_pool[i] for i in pick]
        P = embed_texts(prompts_r, log)
        landed = hard_negatives(model, prompts_r, P, 60, log, g)
        for p in enc.parameters():
            p.requires_grad_(True)
        root_up = axis_angle_to_matrix(torch.tensor(TO_WORLD).expand(k, 3))
        own, _ = captions_for(body, landed, root_up, a.seed + 100 + r)
        with torch.no_grad():
            _, Jl = joints_of(rest, landed, root_up)
        bad = []
        for i, pr in enumerate(prompts_r):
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
        nb, nr, no, npr = (torch.cat([x[i] for x in negs]) for i in range(4))
        # the landed poses join the training set with their own captions
        train(enc, rest, torch.cat([bp_tr, nb]), torch.cat([root_tr, nr]), torch.cat([T, no]), a.hard_steps, g, log,
              neg=(nb, nr, no, npr), lr=3e-4, swapped=torch.cat([S, torch.zeros_like(no)]))

    # 6: evaluation, new against baseline
    ev = evaluate(enc)
    log(f"held-out retrieval: {json.dumps(ev)}")
    model = AlignmentModel(enc, rest)
    drive = {m: drive_to_text(model, body, prompts, m, seed=a.seed) for m in MODES}
    drive_before = {m: drive_to_text(baseline, body, prompts, m, seed=a.seed) for m in ("alignment", "both")} if baseline else None
    log("drive to text on %d held-out prompts: %s" % (len(prompts), ", ".join(f"{m} {r['passed']}" for m, r in drive.items()))
        + (f"; baseline weights: alignment {drive_before['alignment']['passed']}, both {drive_before['both']['passed']}"
           if drive_before else ""))
    record = {
        "what": "wordless pose encoder aligned to all-MiniLM-L6-v2 caption embeddings (OOHMG-style)",
        "command": "tools/train_alignment.py " + " ".join(sys.argv[1:] if argv is None else argv),
        "args": vars(a),
        "model": {"hidden": a.hidden, "layers": a.layers, "in_dim": int(enc.net[0].in_features), "parameters": nparams},
        "skeleton": body_name,
        "data": {"sampled_poses": a.poses, "driven_poses": a.targeted, "copies": a.copies, "train_poses": n,
                 "with_self_contact": n_touch, "unique_captions": len(set(caps)),
                 "heldout": {k: int(v[0].shape[0]) for k, v in held.items()}},
        "smoothing": {"sigma_rad": 0.12, "copies": 8},
        "hard_negatives": hard_stats,
        "eval_heldout_baseline": before,
        "eval_heldout_before_hard_negatives": ev0,
        "eval_heldout": ev,
        "drive_to_text": drive,
        "drive_to_text_baseline": drive_before,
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
