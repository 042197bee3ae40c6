"""Scene subcommands: `interact scenes`, `interact scene show|info|sdf|export-prox`."""

from __future__ import annotations

# distinct colours for parts (RGB 0..1), cycled
PART_COLOURS = (
    (0.90, 0.35, 0.30), (0.30, 0.55, 0.90), (0.35, 0.75, 0.40), (0.95, 0.70, 0.25), (0.60, 0.40, 0.80),
    (0.25, 0.75, 0.75), (0.85, 0.45, 0.65), (0.55, 0.55, 0.30), (0.45, 0.30, 0.20), (0.20, 0.35, 0.55),
)
FLOOR_COLOUR = (0.82, 0.82, 0.80)
REST_COLOUR = (0.70, 0.70, 0.72)   # the part of a mesh no surface was found in


def add_placement(p) -> None:
    """`--up`, `--scale`, `--on-floor`: how a mesh file given as the scene is placed."""
    p.add_argument("--up", help="a mesh file's up axis: z, y, -y, x, -x, -z or auto (default: Y for .obj/.glb/"
                                ".gltf, Z otherwise)")
    p.add_argument("--scale", help="a mesh file's units to metres: a factor (0.01 for centimetres) or auto "
                                   "(default: guessed from its size)")
    p.add_argument("--on-floor", action="store_true", default=None,
                   help="move a mesh file down (or up) so the floor it stands on is at z = 0")
    p.add_argument("--floor", type=float, metavar="Z",
                   help="a mesh file's floor is at height Z (metres, after --up/--scale) instead of the one found")


def load_scene(name, args):
    """The scene `name` with the placement options of `args` (see `add_placement`)."""
    import sys

    from interact.scene import Scene

    scene = Scene.load(name, up=getattr(args, "up", None), scale=getattr(args, "scale", None),
                       on_floor=getattr(args, "on_floor", None), floor=getattr(args, "floor", None))
    for o in scene.objects:
        for note in o.notes:
            print(f"interact: {note}", file=sys.stderr)
    return scene


def register(sub) -> None:
    p = sub.add_parser("scenes", help="list the built-in scenes with their objects, parts and affordances")
    p.add_argument("--brief", action="store_true", help="names only")
    p.set_defaults(func=_cmd_scenes)

    s = sub.add_parser("scene", help="inspect one scene (a built-in name, a YAML spec, a mesh file or a PROX SDF)")
    ss = s.add_subparsers(dest="scene_command", metavar="ACTION")
    show = ss.add_parser("show", help="render a picture of a scene with its parts coloured")
    show.add_argument("scene")
    add_placement(show)
    show.add_argument("--out", default="scene.png", help="PNG path (default scene.png)")
    show.add_argument("--views", default="back,side,top",
                      help="comma-separated views from interact.viz.VIEWS (default back,side,top: "
                           "objects face +Y, so 'back' looks at their fronts)")
    show.add_argument("--size", default="640x480", help="size of each view, WxH")
    show.set_defaults(func=_cmd_show)

    info = ss.add_parser("info", help="print a scene's objects, parts, affordances and fronts")
    info.add_argument("scene")
    add_placement(info)
    info.set_defaults(func=_cmd_info)

    sdf = ss.add_parser("sdf", help="build (or load from the cache) a scene's SDF grids and report them")
    sdf.add_argument("scene")
    add_placement(sdf)
    sdf.set_defaults(func=_cmd_sdf)

    ex = ss.add_parser("export-prox", help="write a scene's SDF as PROX files NAME_sdf.npy + NAME.json")
    ex.add_argument("scene")
    ex.add_argument("--out", required=True, help="directory (files named for the scene), or DIR/NAME.json")
    ex.add_argument("--dim", type=int, default=128, help="samples per axis (default 128; PROX ships 256)")
    ex.set_defaults(func=_cmd_export)
    s.set_defaults(func=lambda a: s.print_help() or 2)


def _cmd_scenes(args) -> int:
    from interact.scene import Scene, builtin_names

    for name in builtin_names():
        print(name if args.brief else Scene.load(name).summary())
    return 0


def _cmd_info(args) -> int:
    import numpy as np

    scene = load_scene(args.scene, args)
    print(scene.summary())
    for o in scene.objects:
        print(f"  {o.name}: front {np.round(o.front, 3).tolist()}, facing {np.round(o.facing, 3).tolist()}")
        for p in o.parts:
            n = scene.part_normal(p)
            b = np.round(o.parts[p].bounds, 3).tolist()
            print(f"    {p}: bounds {b}" + ("" if n is None else f", normal {np.round(n, 3).tolist()}"))
    return 0


def _cmd_sdf(args) -> int:
    import time

    scene = load_scene(args.scene, args)
    t = time.perf_counter()
    grid = scene.sdf_grid()
    print(f"{scene.name}: {grid} in {time.perf_counter() - t:.2f} s")
    for st in scene.sdf_stats:
        print(f"  {st['target']}: {st['shape']} at {st['voxel'] * 100:.2f} cm, "
              f"inside by {st.get('inside', 'closed')}, {'cache hit' if st['cached'] else 'built'} "
              f"in {st['seconds']:.2f} s")
    return 0


def _cmd_export(args) -> int:
    from interact.scene import Scene

    scene = Scene.load(args.scene)
    npy, js = scene.export_prox(args.out, dim=args.dim)
    print(f"wrote {npy} and {js}")
    return 0


def _cmd_show(args) -> int:
    import numpy as np

    from interact.errors import InteractError
    from interact.viz.render import render_views, start_drawing_process

    start_drawing_process()   # Open3D loads in a second process while this one loads the scene
    scene = load_scene(args.scene, args)
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        raise InteractError(f"--size {args.size!r} is not WxH (e.g. 640x480)") from None
    views = tuple(v.strip() for v in args.views.split(",") if v.strip())
    items, i, colours = [], 0, {}
    for o in scene.objects:
        for part, mesh in o.parts.items():
            if o.type == "floor":
                items.append((mesh, FLOOR_COLOUR))
            elif o.classes and part not in o.classes:      # the undiscovered rest of a mesh
                items.append((mesh, REST_COLOUR))
            else:
                colours[part] = PART_COLOURS[i % len(PART_COLOURS)]
                items.append((mesh, colours[part]))
                i += 1
    rooms = [o for o in scene.objects if o.walk_in]
    room = None if not rooms else np.array([rooms[0].mesh().bounds[0], rooms[0].mesh().bounds[1]])
    out = render_views(items, args.out, views=views, size=(w, h), target=scene.bounds,
                       cut=None if room is None else dict(room=room, floor=scene.floor_height))
    from interact.viz.legend import add_legend, part_rows

    rows = part_rows(scene, colours)      # every found part with what it affords, beside the views
    add_legend(out, rows)
    print(f"wrote {out} ({len(items)} parts, views {', '.join(views)}"
          + (", cut away: ceiling and the walls nearest each camera)" if room is not None else ")"))
    for _, text in rows:
        print(f"  {text}")
    return 0
