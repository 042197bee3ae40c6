"""Big-mesh benchmark: a room of 250k+ faces given as one mesh file loads, builds its
SDF once (then reads it from the cache, keyed by content) and optimises a prompt; the ratio is
against the same optimisation on a built-in scene in the same run (goal: at most 2x).

    .venv/bin/python benchmarks/mesh_scene.py [--mesh FILE] [--faces 250000] [--config fast]

Without --mesh the room is generated: a one-sided room shell on a floor slab with a counter
along one wall and chairs made of boxes (a triangle soup), subdivided to --faces faces. Cold
builds use a fresh temporary cache.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def make_room(path: Path, faces: int) -> int:
    """Write the generated room to `path`; returns its face count."""
    import numpy as np
    import trimesh

    T = trimesh.transformations.translation_matrix
    shell = trimesh.creation.box(extents=[6.0, 5.0, 2.6], transform=T([0, 0, 0.1 + 1.3]))
    shell.invert()                                        # one-sided walls, seen from inside
    parts = [shell, trimesh.creation.box(bounds=[[-3, -2.5, 0], [3, 2.5, 0.1]]),
             trimesh.creation.box(bounds=[[-2.9, 1.8, 0.1], [1.5, 2.45, 0.95]])]
    for x in (-1.5, 0.0, 1.5):                            # chairs facing +Y, backrests at -Y
        seat = trimesh.creation.box(bounds=[[x, -1.5, 0.52], [x + 0.45, -1.05, 0.56]])
        back = trimesh.creation.box(bounds=[[x, -1.5, 0.56], [x + 0.45, -1.45, 1.0]])
        legs = [trimesh.creation.box(bounds=[[x + dx, -1.5 + dy, 0.1], [x + dx + 0.04, -1.5 + dy + 0.04, 0.52]])
                for dx in (0.0, 0.41) for dy in (0.0, 0.41)]
        parts += [seat, back] + legs
    room = trimesh.util.concatenate(parts)
    v, f = room.vertices, room.faces
    while len(f) < faces:
        v, f = trimesh.remesh.subdivide(v, f)
    trimesh.Trimesh(v, f, process=False).export(path)
    return int(len(f))


def _optimise(text, scene, config, seed=0):
    from interact.optim.run import optimise

    t = time.perf_counter()
    r = optimise(text, scene, config=config, seed=seed, progress=False)
    return time.perf_counter() - t, r


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", help="a room mesh file (default: generate one)")
    ap.add_argument("--faces", type=int, default=250_000, help="faces of the generated room (default 250000)")
    ap.add_argument("--text", default="sitting on the kitchen counter", help="prompt for the room")
    ap.add_argument("--builtin", default="bench", help="built-in scene of the reference run")
    ap.add_argument("--builtin-text", default="sitting on the bench")
    ap.add_argument("--config", default="fast", help="optimiser preset for both runs (default fast)")
    args = ap.parse_args(argv)

    tmp = tempfile.TemporaryDirectory(prefix="interact_mesh_bench_")
    os.environ["INTERACT_CACHE_DIR"] = str(Path(tmp.name) / "cache")
    from interact.scene import Scene

    if args.mesh:
        mesh = Path(args.mesh)
        import trimesh

        nfaces = len(trimesh.load(str(mesh), force="mesh").faces)
    else:
        mesh = Path(tmp.name) / "kitchen.ply"
        nfaces = make_room(mesh, args.faces)
    print(f"room: {mesh.name}, {nfaces} faces")

    t = time.perf_counter()
    room = Scene.load(mesh)
    t_load = time.perf_counter() - t
    t = time.perf_counter()
    room.sdf_grid()
    t_build = time.perf_counter() - t
    print(f"  load + discovery      {t_load:7.2f} s   ({room.objects[0].notes[-1]})")
    print(f"  SDF build (cold)      {t_build:7.2f} s   {room.sdf_stats[0]['shape']} voxels, "
          f"inside by {room.sdf_stats[0]['inside']}")
    t = time.perf_counter()
    again = Scene.load(mesh)
    again.sdf_grid()
    t_warm = time.perf_counter() - t
    print(f"  load + SDF (cached)   {t_warm:7.2f} s   cache hit: {again.sdf_stats[0]['cached']}")

    # the comparison: each from its file (the room's SDF now cached), then optimised
    ref_scene = Scene.load(args.builtin)
    t_ref, r_ref = _optimise(args.builtin_text, ref_scene, args.config)
    t = time.perf_counter()
    scene = Scene.load(mesh)
    t_scene = time.perf_counter() - t
    t_room, r_room = _optimise(args.text, scene, args.config)
    t_room += t_scene
    print(f"built-in {args.builtin!r}, {args.builtin_text!r}: {t_ref:6.2f} s")
    print(f"room {mesh.name!r}, {args.text!r}: {t_room:6.2f} s (scene load {t_scene:.2f} s), "
          f"relations {[(x['body_part'], x['object_part']) for x in r_room.best['relations']]}")
    print(f"ratio room / built-in: {t_room / t_ref:.2f}x (goal <= 2x, preset {args.config})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
