"""Picture grid of the default body's shape space: `docs/default_body_shapes.png`.

    .venv/bin/python tools/render_default_body_shapes.py [--variant full] [--out docs/default_body_shapes.png]

Row i varies beta_i over -2, -1, 0, +1, +2 standard deviations (the other betas at 0), arms
lowered into an A-pose; every body stands on the floor, seen from the front.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    from interact.body import BodyModel
    from interact.body.params import place_on_floor, set_joint_rotation
    from interact.viz.render import render_views

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--variant", default="full", choices=["full", "lite"])
    parser.add_argument("--rows", type=int, default=4, help="number of betas to show (one row each)")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "default_body_shapes.png")
    args = parser.parse_args(argv)

    import trimesh

    model = BodyModel.default(variant=args.variant)
    values = (-2.0, -1.0, 0.0, 1.0, 2.0)
    meshes, dx, dz = [], 0.85, 2.2
    for i in range(args.rows):
        for c, value in enumerate(values):
            params = {}
            set_joint_rotation(model, params, "left_shoulder=0,0,-1.15")
            set_joint_rotation(model, params, "right_shoulder=0,0,1.15")
            betas = np.zeros((1, model.num_betas), dtype=np.float32)
            betas[0, i] = value
            params["betas"] = betas
            params = place_on_floor(model, params)
            with torch.no_grad():
                v = model(**params).vertices[0].numpy().astype(np.float64)
            v += [(c - 2) * dx, 0.0, -i * dz]
            colour = (0.86, 0.62, 0.50) if value == 0 else ((0.55, 0.68, 0.86) if value < 0 else (0.86, 0.55, 0.55))
            meshes.append((trimesh.Trimesh(v, model.faces, process=False), colour))
    width = 1400
    height = int(width * (args.rows * dz) / (len(values) * dx) * 0.9)
    out = render_views(meshes, args.out, views=("front",), size=(width, height))
    _label(out, args.rows, values)
    print(f"wrote {out}")
    return 0


def _label(path: Path, rows: int, values) -> None:
    """Row and column labels, if Pillow is available (it is not a dependency)."""
    try:
        from PIL import Image, ImageDraw, ImageFont
    except ImportError:
        return
    try:
        font = ImageFont.load_default(size=30)
    except TypeError:  # Pillow < 10.1
        font = ImageFont.load_default()
    img = Image.open(path).convert("RGB")
    draw = ImageDraw.Draw(img)
    W, H = img.size
    for i in range(rows):
        draw.text((10, int((i + 0.1) * H / rows)), f"beta {i}", fill=(0, 0, 0), font=font)
    for c, value in enumerate(values):
        draw.text((int((c + 0.42) * W / len(values)), H - 40), f"{value:+.0f} sd", fill=(0, 0, 0), font=font)
    img.save(path)


if __name__ == "__main__":
    raise SystemExit(main())
