"""`interact parse`: show how a prompt is understood (posture, contacts, pose phrases, leftovers)."""

from __future__ import annotations

import json
import sys


def register(sub) -> None:
    p = sub.add_parser("parse", help="parse a prompt into an intent and print it as JSON",
                       description="Parse a prompt against a scene's affordances and print the intent "
                                   "(posture, contact relations, pose phrases, unknown clauses, warnings).")
    p.add_argument("--text", "-t", required=True, help="the prompt, e.g. 'sitting on the bench'")
    p.add_argument("--scene", "-s", default=None,
                   help="built-in scene name, scene YAML or mesh (default: a bare floor)")
    p.add_argument("--compact", action="store_true", help="one-line JSON")
    p.add_argument("--motion", action="store_true",
                   help="read the text as a motion (interact animate): its steps and what each clause was read as")
    p.set_defaults(func=_parse)


def _parse(args) -> int:
    if args.motion:
        return _motion(args)
    from interact.text.language.parse import parse

    intent = parse(args.text, args.scene)
    print(json.dumps(intent.to_dict(), indent=None if args.compact else 2))
    for w in intent.warnings:
        print(f"interact: warning: {w}", file=sys.stderr)
    return 0


def _motion(args) -> int:
    from interact.motion.steps import read_clauses, split_steps
    from interact.scene import Scene

    scene = Scene.load(args.scene) if args.scene else None
    clauses = read_clauses(args.text)
    steps = [s.to_dict() for s in split_steps(args.text, scene)]
    print(json.dumps({"text": args.text, "clauses": clauses, "steps": steps}, indent=None if args.compact else 2))
    for c in clauses:
        if not c["understood"]:
            print(f"interact: warning: '{c['clause']}' is not understood (no verb of interact/motion/verbs.yaml)",
                  file=sys.stderr)
    return 0
