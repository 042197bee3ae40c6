"""`interact` entry point. Each command module here registers its subcommands (`register(sub)`),
and imports heavy dependencies only inside the command, so `interact --help` stays fast."""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from interact import __version__
from interact.errors import InteractError

# Modules that define `register(subparsers)`; a module not yet present is skipped.
COMMAND_MODULES = [
    "interact.cli.body",
    "interact.cli.scene",
    "interact.cli.text",
    "interact.cli.optimise",
    "interact.cli.view",
    "interact.cli.evaluate",
    "interact.cli.simulate",
    "interact.cli.animate",
]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="interact",
        description="Place a posed SMPL-family human in a 3D scene from a sentence.",
    )
    parser.add_argument("--version", action="version", version=f"interact {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:
                continue
            raise
        module.register(sub)
    for command in set(sub.choices.values()):
        _know_options(command, {})
    return parser


def _know_options(command: argparse.ArgumentParser, outer: dict) -> None:
    """Each command (and each sub-command, `scene info`) knows its options by argument name."""
    options = outer | {a.dest: max(a.option_strings, key=len) for a in command._actions
                       if a.option_strings and a.dest != "help"}
    command.set_defaults(_options=options)
    for action in command._actions:
        if isinstance(action, argparse._SubParsersAction):
            for inner in set(action.choices.values()):
                _know_options(inner, options)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0 if args.command is None else 2
    try:
        return int(args.func(args) or 0)
    except InteractError as exc:
        print(f"interact: error: {message(exc, args)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interact: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `interact scenes | head`: the reader left; stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


def entry() -> None:
    """The `interact` command: `main`, its exit handlers (temporary folders, child processes), and
    an exit that skips tearing the interpreter down, which takes about 0.5 s with torch and Open3D
    loaded and frees nothing the system would not. Under a profiler, tracer or debugger, which
    write their results as the interpreter ends, the exit is the usual one."""
    import atexit

    code = main()
    if sys.getprofile() is not None or sys.gettrace() is not None:
        raise SystemExit(code)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (BrokenPipeError, OSError, ValueError):
            pass
    os._exit(code)


def message(exc: InteractError, args: argparse.Namespace) -> str:
    """The error's line, with the command's option for the argument it is about (`--candidates`)."""
    option = getattr(args, "_options", {}).get(exc.arg)
    return f"{exc} ({option})" if option else str(exc)


if __name__ == "__main__":
    raise SystemExit(main())
