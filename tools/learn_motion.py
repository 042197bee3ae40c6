"""Learn the walking gait cycle `animate` uses (interact/motion/assets/gait_walk.npz) from CMU
motion capture.

    .venv/bin/python tools/learn_motion.py [--data ../shared/data/cmu-mocap] [--clips 02_01 02_02]

The clips are retargeted to the open default body (`interact.body.mocap.retarget`), cut into
strides at the left foot's most forward point relative to the pelvis along the walking direction
(its heel strike), each stride resampled to `--bins` phases, the strides averaged (body pose
axis-angles, per joint) and made left-right symmetric (the right side half a stride later is
the left mirrored). Phase 0 is the left heel strike. The file records the clips, the number
of strides and the data's credit.

The data used here was obtained from mocap.cs.cmu.edu. The database was created with funding
from NSF EIA-0196217.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from interact.body import BodyModel  # noqa: E402
from interact.body.mocap import (  # noqa: E402
    CMU_CREDIT as CREDIT, body_joints, joint_positions, read_amc, read_asf, retarget)
from interact.body.prior import mirror_body_pose  # noqa: E402

OUT = ROOT / "interact" / "motion" / "assets" / "gait_walk.npz"


def strides(J: dict, pose: np.ndarray, bins: int, fps: float) -> list[np.ndarray]:
    """(bins, 63) body poses of each full stride (left heel strike to the next)."""
    from scipy.ndimage import gaussian_filter1d
    from scipy.signal import find_peaks

    pel = J["pelvis"][:, :2]
    vel = gaussian_filter1d(np.gradient(pel, axis=0), 6, axis=0)
    fwd = vel / np.maximum(np.linalg.norm(vel, axis=1, keepdims=True), 1e-9)
    lead = ((J["left_ankle"][:, :2] - J["right_ankle"][:, :2]) * fwd).sum(1)
    speed = np.linalg.norm(vel, axis=1) * fps
    peaks, _ = find_peaks(lead, distance=int(0.6 * fps), prominence=0.15)
    out = []
    for a, b in zip(peaks[:-1], peaks[1:]):
        if not (0.7 * fps <= b - a <= 1.8 * fps) or speed[a:b].min() < 0.5:   # a steady stride only
            continue
        t = np.linspace(a, b, bins, endpoint=False)
        out.append(np.stack([np.interp(t, np.arange(len(pose)), pose[:, k]) for k in range(pose.shape[1])], 1))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "cmu-mocap"))
    ap.add_argument("--clips", nargs="+", default=["02_01", "02_02", "03_02"],
                    help="walking clips on level ground (03_03, 03_04 are uneven terrain: higher knees)")
    ap.add_argument("--bins", type=int, default=32)
    ap.add_argument("--fps", type=float, default=30.0)
    args = ap.parse_args(argv)
    data = Path(args.data)
    body = BodyModel.default()
    cycles, used = [], []
    for clip in args.clips:
        subject = clip.split("_")[0]
        asf = next(data.glob(f"{subject}.asf*"), None)
        amc = next(data.glob(f"{clip}.amc*"), None)
        if asf is None or amc is None:
            raise SystemExit(f"{clip}: no {subject}.asf / {clip}.amc under {data}")
        sk = read_asf(asf)
        step = max(1, round(120 / args.fps))
        J = {k: v[::step] for k, v in body_joints(joint_positions(sk, read_amc(amc, sk))).items()}
        fit = retarget(body, J)
        found = strides(J, fit["body_pose"], args.bins, args.fps)
        print(f"{clip}: {len(J['pelvis'])} frames, {len(found)} strides")
        cycles += found
        used.append(clip)
    if not cycles:
        raise SystemExit("no steady strides found")
    cycle = np.mean(cycles, axis=0)
    # left and right alike: the right leg at phase p is the mirrored left leg at p + 1/2
    half = np.roll(cycle, -args.bins // 2, axis=0)
    cycle = (0.5 * (cycle + mirror_body_pose(half))).astype(np.float32)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    np.savez(OUT, body_pose=cycle, clips=np.array(used), strides=np.array(len(cycles)), credit=np.array(CREDIT),
             phase0=np.array("left heel strike"))
    print(f"wrote {OUT} ({len(cycles)} strides, {args.bins} phases)")


if __name__ == "__main__":
    main()
