"""`interact animate`: text + scene in, a motion (npz, BVH, glTF, preview GIF, report) out."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def register(sub) -> None:
    p = sub.add_parser("animate", help="make a motion of the body doing what a sentence says in a scene",
                       description="Split TEXT into steps, optimise each step's key state, walk, transition and "
                                   "repeat between them, optimise the whole trajectory, and write motion.npz (AMASS "
                                   "layout), motion.bvh, motion.glb, preview.gif and report.json into OUT.")
    p.add_argument("--text", required=True, help="e.g. 'walks to the bench and sits down'")
    p.add_argument("--scene", required=True, help="built-in scene name (interact scenes), YAML spec or mesh file")
    p.add_argument("--out", required=True, help="output folder (must not exist unless --overwrite)")
    p.add_argument("--seconds", type=float, help="length of the motion (default: each step's natural time)")
    p.add_argument("--fps", type=int, default=30, help="frames per second (default 30)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the key-state optimiser")
    p.add_argument("--body", default="default", help="'default' (the shipped open body) or a model file/folder")
    p.add_argument("--config", help="pose-optimiser preset for the key states (default, fast, quality or a YAML file)")
    p.add_argument("--iters", type=int, help="trajectory optimisation iterations (default 60)")
    p.add_argument("--overwrite", action="store_true", help="replace OUT if it exists")
    p.add_argument("--no-preview", action="store_true", help="skip preview.gif")
    p.add_argument("--preview-frames", type=int, default=45, help="frames in preview.gif (default 45)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import sys
    import time

    from interact.errors import InteractError
    from interact.io import atomic_folder
    from interact.viz.render import start_drawing_process

    out = Path(args.out)
    if out.exists() and not args.overwrite:
        raise InteractError(f"{out} already exists; pass --overwrite or choose another --out")
    if not args.no_preview:
        start_drawing_process()   # Open3D loads in a second process while this one loads torch

    from interact.motion.animate import animate

    motion = animate(args.text, args.scene, body=args.body, seconds=args.seconds, fps=args.fps, seed=args.seed,
                     config=args.config, iters=args.iters, progress=not args.quiet and sys.stderr.isatty())
    with atomic_folder(out, args.overwrite) as tmp:
        motion.write(tmp)
        if not args.no_preview:
            t0 = time.perf_counter()
            preview_gif(motion, tmp / "preview.gif", max_frames=max(2, args.preview_frames))
            motion.timings["preview"] = time.perf_counter() - t0
            motion.write_report(tmp)
    print(motion.summary())
    print(f"wrote      {out}/ ({', '.join(sorted(p.name for p in out.iterdir()))})")
    return 0


def preview_gif(motion, path: Path, size=(360, 300), max_frames: int = 45, views: int = 2) -> Path:
    """An animated GIF of the motion in its scene (the renderer of preview.png): two fixed cameras
    framed on the whole motion, three-quarter on the body's front at the end and from its side."""
    from PIL import Image

    from interact.viz.preview import SCENE_RGB, _floor_patch
    from interact.viz.render import render_frames

    T = motion.num_frames
    idx = np.unique(np.linspace(0, T - 1, min(T, max_frames)).round().astype(int))
    verts = motion.vertices(idx)
    lo, hi = verts.reshape(-1, 3).min(0), verts.reshape(-1, 3).max(0)
    meshes = []
    for obj in motion.scene.objects:
        if obj.type == "wall":
            continue
        for mesh in obj.parts.values():
            if obj.type == "floor":
                mesh = _floor_patch(np.stack([lo, hi]), half=max(1.5, 0.6 * float(np.max(hi[:2] - lo[:2])) + 0.5))
            elif np.any(mesh.bounds[0] > hi + 1.0) or np.any(mesh.bounds[1] < lo - 1.0):
                continue
            meshes.append((mesh, SCENE_RGB))
    target = np.stack([lo - 0.2, hi + 0.2])
    az = _azimuth(motion)
    chosen = [(az, 15.0), (az - 90.0, 15.0)][:views]
    pictures = render_frames(meshes, verts, motion.body.faces, (0.90, 0.55, 0.35), chosen, size, target)
    frames = [Image.fromarray(p).convert("P", palette=Image.ADAPTIVE, colors=128) for p in pictures]
    step = (idx[1] - idx[0]) if len(idx) > 1 else 1
    duration = int(round(1000 * step / motion.fps))
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=duration, loop=0, optimize=True)
    return path


def _azimuth(motion) -> float:
    """Camera azimuth (render convention: 0 looks from -Y): three-quarter on the body's front as
    the motion ends (where the last step's key state is)."""
    from interact.viz.preview import body_azimuth

    return body_azimuth(motion.joints[-1]) + 35.0
