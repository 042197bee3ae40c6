"""Reading scene specs (YAML) with line numbers, so every error can say where it is."""

from __future__ import annotations

from pathlib import Path

from interact import io
from interact.errors import InteractError
from interact.io import LDict  # noqa: F401  (the spec's mappings remember their lines)


def read_yaml(path: Path):
    """A scene spec's YAML as LDict/LList (`interact.io.read_yaml`); empty is an error."""
    spec = io.read_yaml(path, "scene spec")
    if spec is None:
        raise InteractError(f"scene spec {path} is empty; give at least `objects:` (see scenes/FORMAT.md)")
    return spec


def line_of(obj, key=None) -> int | None:
    """The line of `obj` (or of its `key`) when it came from a YAML file."""
    if key is not None and isinstance(obj, LDict) and key in obj.key_lines:
        return obj.key_lines[key]
    return getattr(obj, "line", None) or None


def where(path, obj=None, key=None) -> str:
    """'scene spec PATH line N' for error messages."""
    line = line_of(obj, key) if obj is not None else None
    return f"scene spec {path}" + (f" line {line}" if line else "")
