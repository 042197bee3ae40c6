"""`interact view`: the interactive viewer on an optimisation result."""

from __future__ import annotations

import argparse

from interact.cli.scene import add_placement, load_scene
from interact.viz.viewer import help_text


def register(sub) -> None:
    p = sub.add_parser("view", help="open a window on an optimisation result (body, candidates, scene)",
                       description="Open an Open3D window with the scene and the body of an `interact optimise`\n"
                                   "result, framed on the body, starting on the best candidate.",
                       epilog=help_text(), formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("path", metavar="DIR", help="an `interact optimise` output folder or a result.npz; or an "
                                               "`interact animate` folder (a motion: space plays it)")
    p.add_argument("--scene", help="scene name or file (default: the one named in report.json)")
    add_placement(p)
    p.add_argument("--body", help="body model file, for results made with a non-default body")
    p.add_argument("--candidate", type=int, help="candidate index (a motion: frame) to start on (default: the best)")
    p.add_argument("--width", type=int, default=1024, help="window width in pixels (default 1024)")
    p.add_argument("--height", type=int, default=768, help="window height in pixels (default 768)")
    p.add_argument("--keys", default="", help="keys to press once the window is open, one per frame, e.g. "
                                              "'csnsq' (contacts, screenshot, next, screenshot, quit)")
    p.add_argument("--screenshot-after", type=float, metavar="SECONDS",
                   help="save a screenshot after SECONDS (after --keys) and close the window")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from interact.errors import InteractError
    from interact.result import read_result
    from interact.viz.viewer import Viewer, script_keys

    if args.width < 64 or args.height < 64:
        raise InteractError("--width and --height must be at least 64 pixels")
    if args.screenshot_after is not None and args.screenshot_after < 0:
        raise InteractError("--screenshot-after must be zero or more seconds")
    script_keys(args.keys)  # a typo fails before the slow part
    scene = load_scene(args.scene, args) if args.scene else None
    from interact.motion.folder import is_motion_folder, read_motion

    if is_motion_folder(args.path):    # `interact animate` output: frames where a result has candidates
        data = read_motion(args.path, scene=scene, body=args.body)
    else:
        data = read_result(args.path, scene=scene, body=args.body)
    viewer = Viewer(data, width=args.width, height=args.height, candidate=args.candidate)
    return viewer.run(keys=args.keys, screenshot_after=args.screenshot_after)
