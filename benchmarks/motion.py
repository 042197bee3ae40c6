"""Motion speed: a 5 s, 150-frame motion with the default preset, against one
`optimise` call of its key state measured in the same run (the reference).

    .venv/bin/python benchmarks/motion.py [--prompt TEXT] [--scene NAME] [--seconds 5]

The goal: the whole motion in under a minute on 2 CPU cores (key states, plan, trajectory,
measurement; files and the preview GIF are timed apart).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--prompt", default="walks to the bench and sits down")
    ap.add_argument("--scene", default="bench")
    ap.add_argument("--reference", default="sitting on the bench", help="the optimise prompt timed as reference")
    ap.add_argument("--seconds", type=float, default=5.0)
    args = ap.parse_args(argv)

    from interact.motion.animate import animate
    from interact.optim.run import optimise
    from interact.scene import Scene

    scene = Scene.load(args.scene)
    optimise(args.reference, scene)                  # warm caches (SDF grids, text embeddings)
    t0 = time.perf_counter()
    optimise(args.reference, scene)
    ref = time.perf_counter() - t0
    t0 = time.perf_counter()
    motion = animate(args.prompt, scene, seconds=args.seconds)
    total = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        t1 = time.perf_counter()
        motion.save(Path(tmp) / "m")
        files = time.perf_counter() - t1
    t0 = time.perf_counter()
    optimise(args.reference, scene)                  # the reference again: the machine's speed drifts
    ref = min(ref, time.perf_counter() - t0)
    m = motion.metrics
    print(f"motion      {args.prompt!r} in {args.scene}: {motion.num_frames} frames ({args.seconds:g} s at {motion.fps} fps)")
    print(f"reference   one optimise of {args.reference!r}: {ref:.1f} s")
    print(f"motion      {total:.1f} s total = {total / ref:.2f}x the reference  (goal: < 60 s)  "
          + "  ".join(f"{k} {v:.1f}s" for k, v in motion.timings.items() if k not in ("total", "files")))
    print(f"files       {files:.1f} s (motion.npz, motion.bvh, motion.glb, report.json)")
    print(f"quality     steps holding {m['steps_holding']:.2f}  planted skating {m['planted_skating_cm_s']:.2f} cm/s  "
          f"max penetration {100 * m['penetration_max_m']:.1f} cm")
    print(f"verdict     {'PASS' if total < 60 else 'FAIL'}: {total:.1f} s for {motion.num_frames} frames")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
