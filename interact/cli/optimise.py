"""`interact optimise`: text + scene in, a posed body and its report out."""

from __future__ import annotations

import argparse

from interact.cli.scene import add_placement, load_scene

UNMET_STATUS = 3   # a result was written, but something the prompt names is not in the scene (2: bad input)


def register(sub) -> None:
    p = sub.add_parser("optimise", aliases=["optimize"], help="place a body in a scene from a sentence",
                       description="Optimise a body that does what TEXT says in SCENE; write result.npz, body.ply, "
                                   "scene_with_body.ply, report.json and preview.png into OUT.")
    p.add_argument("--text", required=True, help="the prompt, e.g. 'sitting on the bench'")
    p.add_argument("--scene", required=True, help="built-in scene name (interact scenes), YAML spec or mesh file")
    add_placement(p)
    p.add_argument("--out", required=True, help="output folder (must not exist unless --overwrite)")
    p.add_argument("--body", default="default", help="'default' (the shipped open body) or a model file/folder")
    p.add_argument("--gender", default="neutral", choices=["neutral", "male", "female"])
    p.add_argument("--candidates", type=int, help="number of candidates optimised in one batch")
    p.add_argument("--iters", type=int, help="total iterations over all stages (scales the preset's stages)")
    p.add_argument("--seed", type=int, help="random seed (results are deterministic for a seed on one device)")
    p.add_argument("--device", default="cpu", help="cpu or cuda")
    p.add_argument("--config", help="preset name in configs/ (default, fast, quality) or a YAML file")
    p.add_argument("--top-k", type=int, help="how many diverse candidates to list in the report")
    p.add_argument("--overwrite", action="store_true", help="replace OUT if it exists")
    p.add_argument("--no-picture", action="store_true", help="skip preview.png")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--physics", action="store_true", help="re-rank the final candidates by a MuJoCo stability check "
                                                         "so the top one stays put (as `physics: true` in a preset); "
                                                         "writes simulation.json and simulation.npz")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import sys
    from pathlib import Path

    from interact.io import check_writable
    from interact.viz.render import start_drawing_process

    out = Path(args.out)
    check_writable(out, args.overwrite)  # fail before any work
    if not args.no_picture:
        start_drawing_process()   # Open3D loads in a second process while this one loads torch

    from interact.optim.run import optimise
    from interact.result import RESULT_FILES
    from interact.viz.preview import draw_preview

    result = optimise(args.text, load_scene(args.scene, args), body=args.body, config=args.config, device=args.device,
                      seed=args.seed, candidates=args.candidates, iters=args.iters, top_k=args.top_k,
                      progress=not args.quiet and sys.stderr.isatty(), gender=args.gender)
    for w in result.warnings:
        print(f"interact: warning: {w}", file=sys.stderr)
    draw = None if args.no_picture else draw_preview
    if args.physics or result.config.physics:
        from interact.physics.stability import physics_stage

        draw, line = physics_stage(result, draw)
        print(f"physics    {line}", file=sys.stderr)
    result.save(out, overwrite=args.overwrite, draw=draw)
    print(result.summary())
    print(f"wrote      {out}/ ({', '.join(f for f in RESULT_FILES if (out / f).exists())})")
    if result.unmet:
        print(f"interact: the result does not do what was asked: {result.unmet[0]['reason']} "
              f"('{result.unmet[0]['clause']}'); exit status {UNMET_STATUS}", file=sys.stderr)
        return UNMET_STATUS
    return 0
