"""`interact body`: pose and shape a body model, write a mesh and a picture.

    interact body --picture body.png                       # the shipped default body, T-pose
    interact body --betas 2 0 -1 --pose "left_shoulder=0,0,1.2" --pose "right_knee=1.3,0,0" \\
                  --out body.ply --picture body.png
    interact body --model models/smplx --params pose.yaml --out body.obj

Parameters come from a small file (.npz / .json / .yaml with smplx-style keys: betas,
global_orient, body_pose, left_hand_pose, right_hand_pose, transl, ...) and/or flags; flags win.
Unless the parameters carry their own `transl`, the body is placed in the world frame: turned
from the model's +Y up to the world's +Z up (+90 degrees about X), pelvis above the origin,
lowest vertex on the floor z = 0.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from interact.body.params import numbers as _numbers, place_on_floor, read_params, set_joint_rotation
from interact.errors import InteractError


def register(sub) -> None:
    p = sub.add_parser(
        "body", help="pose/shape a body model; write .ply/.obj and a front+side picture",
        description=__doc__.split("\n\n")[0] + "\n\n" + __doc__.split("\n\n", 2)[2],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--model", default=None,
                   help="model file or smplx-style folder (SMPL/SMPL+H/SMPL-X); default: the shipped open body")
    p.add_argument("--variant", default="full", choices=["full", "lite"],
                   help="shipped body variant when --model is not given (full 13.5k vertices, lite ~6.9k)")
    p.add_argument("--gender", default="neutral", help="gender of the model file to load (neutral/male/female)")
    p.add_argument("--params", type=Path, help="parameters file (.npz/.json/.yaml) with smplx-style keys")
    p.add_argument("--index", type=int, default=0, help="which row to take when the parameters are batched")
    p.add_argument("--betas", nargs="+", help="shape coefficients, e.g. --betas 1.5 0 -1 (or 1.5,0,-1)")
    p.add_argument("--pose", action="append", default=[], metavar="JOINT=X,Y,Z",
                   help="axis-angle rotation of a joint by name (repeatable; ';' separates several), "
                        "e.g. 'left_shoulder=0,0,1.2'; 'global_orient' or 'pelvis' for the root")
    p.add_argument("--degrees", action="store_true", help="--pose angles are in degrees")
    p.add_argument("--no-place", action="store_true", help="keep the model's own frame (+Y up) instead of placing it on the floor")
    p.add_argument("--out", type=Path, help="mesh file to write (.ply or .obj)")
    p.add_argument("--picture", type=Path, help="PNG to write (front and side views)")
    p.add_argument("--views", nargs="+", default=["front", "side"], help="views for --picture (front side back top three_quarter)")
    p.add_argument("--size", type=int, nargs=2, default=[640, 720], metavar=("W", "H"), help="pixels per view")
    p.add_argument("--save-params", type=Path, help="write the final parameters (after placement) as .npz or .json")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.picture:
        from interact.viz.render import start_drawing_process

        start_drawing_process()   # Open3D loads in a second process while this one loads torch and the model
    model = _load_model(args)
    params = read_params(args.params, model, args.index) if args.params else {}
    if args.betas:
        params["betas"] = _numbers(" ".join(args.betas).replace(",", " "), "--betas")[None]
    for spec in args.pose:
        for item in filter(None, (s.strip() for s in spec.split(";"))):
            set_joint_rotation(model, params, item, degrees=args.degrees)
    placed = not args.no_place and "transl" not in params
    if placed:
        params = place_on_floor(model, params)
    out = model(**params)
    vertices = out.vertices[0].detach().cpu().numpy()
    up = "y" if args.no_place else "z"  # parameters with their own transl are taken to be world-frame
    height = vertices[:, 1 if up == "y" else 2]
    print(f"body: {model.name} ({model.kind}, {model.num_vertices} vertices, {model.num_joints} joints); "
          f"{up} from {height.min():+.3f} to {height.max():+.3f} m")

    import trimesh

    mesh = trimesh.Trimesh(vertices, model.faces, process=False)
    if args.out:
        suffix = args.out.suffix.lower()
        if suffix not in (".ply", ".obj"):
            raise InteractError(f"--out {args.out}: write .ply or .obj")
        args.out.parent.mkdir(parents=True, exist_ok=True)
        mesh.export(args.out)
        print(f"wrote {args.out}")
    if args.picture:
        from interact.viz.render import render_views

        render_views([mesh], args.picture, views=tuple(args.views), size=tuple(args.size), up=up)
        print(f"wrote {args.picture}")
    if args.save_params:
        _save_params(args.save_params, params)
        print(f"wrote {args.save_params}")
    if not (args.out or args.picture or args.save_params):
        print("add --out body.ply and/or --picture body.png to write files")
    return 0


def _load_model(args):
    from interact.body.model import BodyModel

    if args.model in (None, "default"):
        return BodyModel.default(variant=args.variant)
    return BodyModel.from_file(args.model, gender=args.gender)


def _save_params(path: Path, params: dict) -> None:
    import numpy as np

    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".npz":
        np.savez(path, **{k: np.asarray(v, dtype=np.float32) for k, v in params.items()})
    elif path.suffix.lower() == ".json":
        import json

        path.write_text(json.dumps({k: np.asarray(v).tolist() for k, v in params.items()}, indent=1))
    else:
        raise InteractError(f"--save-params {path}: write .npz or .json")
