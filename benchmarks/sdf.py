"""SDF benchmark: grid build time per built-in scene (cold, then from the cache) and query
throughput of the torch sampler (forward, forward+backward) against Open3D's exact query.

    .venv/bin/python benchmarks/sdf.py [--scenes a,b] [--points 448000] [--device cpu|cuda]

Cold builds use a fresh temporary cache unless --cache-dir is given. The query batch defaults to
the optimiser's load: 64 bodies x 7000 vertices.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def _timeit(fn, repeat: int) -> float:
    fn()  # warm-up
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", default="", help="comma-separated scene names (default: all built-ins)")
    ap.add_argument("--points", type=int, default=64 * 7000)
    ap.add_argument("--device", default="cpu", help="torch device: cpu or cuda")
    ap.add_argument("--query-scene", default="piano_room")
    ap.add_argument("--cache-dir", default=None, help="use this cache (default: a fresh temporary one)")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)

    tmp = None
    if args.cache_dir:
        os.environ["INTERACT_CACHE_DIR"] = args.cache_dir
    else:
        tmp = tempfile.TemporaryDirectory(prefix="interact_sdf_bench_")
        os.environ["INTERACT_CACHE_DIR"] = tmp.name

    import numpy as np
    import torch

    from interact.scene import Scene, builtin_names

    device = args.device
    names = [n for n in args.scenes.split(",") if n] or builtin_names()
    print(f"torch {torch.__version__}, device {device}, threads {torch.get_num_threads()}, "
          f"cache {os.environ['INTERACT_CACHE_DIR']}")
    print(f"{'scene':<16}{'grids':>6}{'voxels':>12}{'MiB':>8}{'build s':>10}{'cached s':>10}")
    import open3d  # noqa: F401  (import once, outside the timings)

    for name in names:
        scene = Scene.load(name)
        t = time.perf_counter()
        grid = scene.sdf_grid()
        cold = time.perf_counter() - t
        again = Scene.load(name)
        t = time.perf_counter()
        again.sdf_grid()
        warm = time.perf_counter() - t
        vox = sum(st["voxels"] for st in scene.sdf_stats)
        hit = " (was cached)" if any(st["cached"] for st in scene.sdf_stats) else ""
        print(f"{name:<16}{grid.num_terms['grids']:>6}{vox:>12,}{grid.nbytes / 2**20:>8.1f}{cold:>10.2f}"
              f"{warm:>10.3f}{hit}")

    scene = Scene.load(args.query_scene)
    grid = scene.sdf_grid().to(device)
    lo, hi = scene.bounds
    rng = np.random.default_rng(0)
    pts = rng.uniform(lo - 0.2, hi + 0.2, (args.points, 3)).astype(np.float32)
    p = torch.from_numpy(pts).to(device)
    from benchmarks.optimise import _sync

    def fwd():
        with torch.no_grad():
            grid(p)
        _sync(device)

    def fwd_bwd():
        q = p.detach().requires_grad_(True)
        torch.relu(-grid(q)).sum().backward()
        _sync(device)

    n = args.points
    t_f, t_fb = _timeit(fwd, args.repeat), _timeit(fwd_bwd, args.repeat)
    ref_n = min(n, 100_000)
    t = time.perf_counter()
    exact = scene.sdf(pts[:ref_n], exact=True)
    t_ref = time.perf_counter() - t
    t = time.perf_counter()
    approx = scene.sdf(pts[:ref_n])
    t_np = time.perf_counter() - t
    near = np.abs(exact) < 0.03
    err = np.abs(approx - exact)[near]
    print(f"\nquery scene {args.query_scene} ({grid}), {n:,} points:")
    print(f"  torch sampler forward           {n / t_f / 1e6:10.2f} M points/s  ({t_f * 1e3:.1f} ms/call)")
    print(f"  torch sampler forward+backward  {n / t_fb / 1e6:10.2f} M points/s  ({t_fb * 1e3:.1f} ms/call)")
    print(f"  scene.sdf (numpy, grids)        {ref_n / t_np / 1e6:10.2f} M points/s")
    print(f"  Open3D exact (reference)        {ref_n / t_ref / 1e6:10.2f} M points/s")
    print(f"  speed-up torch fwd+bwd / Open3D {(n / t_fb) / (ref_n / t_ref):10.1f} x")
    print(f"  grid vs exact within 3 cm of surfaces: max {err.max() * 1e3:.2f} mm, "
          f"mean {err.mean() * 1e3:.3f} mm over {near.sum()} points")
    lookups(max((st["shape"] for st in scene.sdf_stats), key=np.prod), device, args.repeat)
    if tmp is not None:
        tmp.cleanup()
    return 0


def lookups(shape, device, repeat: int) -> None:
    """The trilinear lookup inside a grid's box as the sampler does it (two bilinear lookups of the
    slice atlas) against one 3-D grid_sample of the volume, at the optimiser's point counts, for a
    grid of `shape` (nx, ny, nz) holding a sphere's signed distances."""
    import numpy as np
    import torch
    import torch.nn.functional as F

    from interact.scene.grid import _atlas, _trilinear

    axes = np.meshgrid(*[np.linspace(-1, 1, n) for n in shape], indexing="ij")
    values = (np.sqrt(sum(a ** 2 for a in axes)) - 0.6).astype(np.float32)
    from benchmarks.optimise import _sync

    e = _atlas(values, torch.float32, device)
    vol = torch.as_tensor(np.ascontiguousarray(np.transpose(values, (2, 1, 0))), device=device)[None, None]
    print(f"\ntrilinear lookup inside a grid's box ({' x '.join(map(str, shape))} samples, a sphere's distances), "
          f"slice atlas vs 3-D grid_sample:")
    rng = np.random.default_rng(1)
    for n in (1_000, 5_000, 20_000):
        u = torch.as_tensor(rng.uniform(-1, 1, (3, n)), dtype=torch.float32, device=device)
        q = u.T.contiguous().view(1, -1, 1, 1, 3)
        ones = torch.ones(1, 1, n, 1, 1, device=device)

        def volume(grad):
            out = F.grid_sample(vol, q, mode="bilinear", padding_mode="border", align_corners=True)
            if grad:
                torch.ops.aten.grid_sampler_3d_backward(ones, vol, q, 0, 1, True, [False, True])
            _sync(device)
            return out.view(-1)

        def atlas(grad):
            out = _trilinear(u, e, grad)
            _sync(device)
            return out

        t3, t2 = _timeit(lambda: volume(False), repeat * 4), _timeit(lambda: atlas(False), repeat * 4)
        g3, g2 = _timeit(lambda: volume(True), repeat * 4), _timeit(lambda: atlas(True), repeat * 4)
        diff = (_trilinear(u, e, False)[0] - volume(False)).abs().max()
        print(f"  {n:>6,} points: values {t3 * 1e6:7.0f} -> {t2 * 1e6:6.0f} us ({t3 / t2:.2f}x), with the gradient "
              f"{g3 * 1e6:7.0f} -> {g2 * 1e6:6.0f} us ({g3 / g2:.2f}x); largest difference {float(diff):.1e} of the box's half-width")

if __name__ == "__main__":
    raise SystemExit(main())
