"""Learn the shipped pose prior (interact/body/assets/pose_prior.npz) from CMU motion capture.

    .venv/bin/python tools/learn_pose_prior.py [--data ../shared/data/cmu-mocap] [--check]

Every clip's frames (subsampled to `--fps`) are retargeted to the open default body's skeleton
(`interact.body.mocap.retarget`: limb and trunk directions matched, within the joint limits),
the trunk's rotations taken relative to the subject's own rest pose (CMU's rest spine is
straight, ours curves forward: a straight spine would read as a backward bend), mirrored left/right, and a Gaussian mixture is fitted by EM, as SMPLify's prior was (8 components,
full covariances), to the rotations of the joints the retargeting observes (`mocap.OBSERVED`:
hips, knees, ankles, spine, neck, shoulders, elbows; 42 of the 63 body-pose numbers). The file records the clips, frame counts and the
data's credit. `--check` refits and compares with the shipped file instead of writing it.

The data used here was obtained from mocap.cs.cmu.edu. The database was created with funding
from NSF EIA-0196217.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import torch

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from interact.body import BodyModel  # noqa: E402
from interact.body.mocap import (  # noqa: E402
    CMU_CREDIT as CREDIT, OBSERVED, body_joints, joint_positions, read_amc, read_asf, retarget)
from interact.body.skeleton import SMPL_BODY_JOINTS  # noqa: E402
from interact.body.prior import PRIOR_FILE, mirror_body_pose  # noqa: E402



def frames(data: Path, fps: float, pattern: str) -> tuple[dict, list, dict]:
    """Target joint positions of the clips matching `pattern`, subsampled to `fps` (CMU clips are
    120 fps); the clips as (name, frames, subject); the subjects' skeletons."""
    step = max(1, round(120 / fps))
    skeletons = {p.name.split(".")[0]: read_asf(p) for p in sorted(data.glob("*.asf*"))}
    parts, clips = [], []
    for amc in sorted(data.glob(f"{pattern}.amc*")):
        subject = amc.name.split("_")[0]
        sk = skeletons[subject]
        J = body_joints(joint_positions(sk, read_amc(amc, sk)))
        J = {k: v[::step] for k, v in J.items()}
        parts.append(J)
        clips.append((amc.name.split(".")[0], len(J["pelvis"]), subject))
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}, clips, skeletons


def rest_offsets(body, skeleton) -> np.ndarray:
    """(63,) the body pose a subject's own rest pose (every angle 0: a straight spine) retargets
    to: the body's rest spine curves forward, so a straight one comes out as a backward bend."""
    motion = {"root": np.zeros((1, 6))} | {n: np.zeros((1, len(b.dofs))) for n, b in skeleton.bones.items()
                                            if n != "root" and b.dofs}
    return retarget(body, body_joints(joint_positions(skeleton, motion)))["body_pose"][0]


def fit_gmm(X: np.ndarray, k: int, iters: int, seed: int = 0, reg: float = 1e-3):
    """EM for a full-covariance Gaussian mixture, k-means++ start; returns weights, means, covariances."""
    rng = np.random.default_rng(seed)
    n, d = X.shape
    centres = [X[rng.integers(n)]]
    d2 = ((X - centres[0]) ** 2).sum(1)
    for _ in range(1, k):
        centres.append(X[rng.choice(n, p=d2 / d2.sum())])
        d2 = np.minimum(d2, ((X - centres[-1]) ** 2).sum(1))
    means = np.array(centres)
    covs = np.repeat(np.cov(X.T)[None] + reg * np.eye(d), k, 0)
    weights = np.full(k, 1.0 / k)
    for it in range(iters):
        logp = np.stack([_log_gauss(X, means[j], covs[j]) for j in range(k)], 1) + np.log(weights)
        top = logp.max(1, keepdims=True)
        resp = np.exp(logp - top)
        total = resp.sum(1, keepdims=True)
        ll = float((top[:, 0] + np.log(total[:, 0])).mean())
        resp /= total
        nk = resp.sum(0) + 1e-9
        weights = nk / n
        means = (resp.T @ X) / nk[:, None]
        for j in range(k):
            c = X - means[j]
            covs[j] = (resp[:, j, None] * c).T @ c / nk[j] + reg * np.eye(d)
        if it % 10 == 0:
            print(f"  EM {it:3d}: mean log-likelihood {ll:.2f}", flush=True)
    return weights, means, covs


def _log_gauss(X, mean, cov):
    L = np.linalg.cholesky(cov)
    z = np.linalg.solve(L, (X - mean).T)
    return -0.5 * (z ** 2).sum(0) - np.log(np.diag(L)).sum() - 0.5 * len(mean) * np.log(2 * np.pi)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=ROOT.parent / "shared" / "data" / "cmu-mocap")
    ap.add_argument("--clips", default="0[23]_*", help="clip names to learn from (glob); the default takes the "
                    "everyday motion (walking, running, jumping, bending, punching, washing) and leaves out subject "
                    "1's playground clips, whose hanging and climbing would make raised arms look usual")
    ap.add_argument("--fps", type=float, default=15.0, help="frames per second taken from each clip")
    ap.add_argument("--components", type=int, default=6)
    ap.add_argument("--iters", type=int, default=400, help="retargeting iterations")
    ap.add_argument("--em", type=int, default=60, help="EM iterations")
    ap.add_argument("--out", type=Path, default=PRIOR_FILE)
    ap.add_argument("--check", action="store_true", help="refit and compare with the shipped file")
    a = ap.parse_args(argv)
    if not a.data.is_dir():
        print(f"learn_pose_prior: {a.data} not found; pass --data with the CMU ASF/AMC clips", file=sys.stderr)
        return 2
    torch.manual_seed(0)
    t0 = time.perf_counter()
    J, clips, skeletons = frames(a.data, a.fps, a.clips)
    print(f"{len(clips)} clips, {len(J['pelvis'])} frames at {a.fps} fps ({time.perf_counter() - t0:.1f} s)")
    t0 = time.perf_counter()
    body = BodyModel.default()
    fit = retarget(body, J, iters=a.iters)
    pose = fit["body_pose"].astype(np.float64)
    # the trunk's rotations are taken relative to the subject's rest (limbs: their rest is the body's)
    names = SMPL_BODY_JOINTS[1:]
    trunk = [3 * names.index(j) + c for j in ("spine1", "spine2", "spine3", "neck") for c in range(3)]
    subject = np.concatenate([[s] * n for _, n, s in clips])
    for s in sorted(set(subject)):
        pose[np.ix_(subject == s, trunk)] -= rest_offsets(body, skeletons[s])[trunk]
    print(f"retargeted in {time.perf_counter() - t0:.1f} s")
    dims = np.array([3 * names.index(j) + c for j in OBSERVED for c in range(3)])
    X = np.concatenate([pose, mirror_body_pose(pose)])[:, dims]
    t0 = time.perf_counter()
    weights, means, covs = fit_gmm(X, a.components, a.em)
    print(f"GMM of {a.components} components on {len(X)} poses in {time.perf_counter() - t0:.1f} s")
    arrays = dict(weights=weights.astype(np.float32), means=means.astype(np.float32), covs=covs.astype(np.float32),
                  dims=dims,
                  clips=np.array([c for c, _, _ in clips]), clip_frames=np.array([n for _, n, _ in clips]),
                  fps=np.float32(a.fps), credit=np.array(CREDIT))
    if a.check:
        old = np.load(a.out)
        gap = float(np.abs(old["means"] - arrays["means"]).max())
        print(f"largest difference of the means from {a.out}: {gap:.2e}")
        return 0 if gap < 1e-3 else 1
    np.savez_compressed(a.out, **arrays)
    print(f"wrote {a.out} ({a.out.stat().st_size / 1024:.0f} KiB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
