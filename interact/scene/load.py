"""Where a scene comes from: a built-in name, a YAML spec, a mesh file or a PROX SDF, turned into
the pieces a `Scene` is made of (`SceneParts`). `Scene.load` is the front door."""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from interact.errors import InteractError
from interact.scene.build import SceneObject, build_object, floor_object
from interact.scene.meshes import MESH_SUFFIXES
from interact.scene.prox import load_prox_sdf, prox_spec
from interact.scene.sdf import VoxelGrid
from interact.scene.spec import LDict, read_yaml, where

from interact import SCENES_DIR  # noqa: E402  (scenes/ at the repository top, shipped in the wheel)
SCENE_KEYS = {"name", "floor", "objects", "sdf", "description"}
PLACEMENT_KEYS = ("up", "scale", "on_floor", "floor")   # how a mesh file is placed


@dataclass
class SceneParts:
    """What `Scene(...)` is built from."""

    name: str
    objects: list[SceneObject]
    source: str | None = None
    prox_grid: VoxelGrid | None = None
    description: str = ""
    options: dict = field(default_factory=dict)   # placement options a mesh file was loaded with


def builtin_names() -> list[str]:
    """Names of the built-in scenes (the YAML specs in `scenes/`)."""
    return sorted(p.stem for p in SCENES_DIR.glob("*.yaml"))


def load_parts(name_or_path, up=None, scale=None, on_floor=None, floor=None) -> SceneParts:
    """A built-in scene name, a YAML spec, a mesh file or a PROX SDF file. `up`, `scale`,
    `on_floor` and `floor` (the z of its floor, as placed) place a mesh file (a YAML spec sets them
    per object instead)."""
    options = {k: v for k, v in zip(PLACEMENT_KEYS, (up, scale, on_floor, floor)) if v is not None}
    text = str(name_or_path)
    path = Path(text).expanduser()
    if path.is_file():
        suffix = path.suffix.lower()
        if suffix in MESH_SUFFIXES:
            return mesh_parts(path, **options)
        if options:
            raise InteractError(f"scene {path}: up, scale, on_floor and floor place a mesh file; in a YAML spec "
                                "set `up:`, `scale:`, `on_floor:`, `floor:` on the mesh object (see scenes/FORMAT.md)",
                                arg=next(iter(options)))
        if suffix in (".yaml", ".yml"):
            return spec_parts(read_yaml(path), path)
        if suffix == ".json" or path.name.endswith("_sdf.npy"):
            spec, src = prox_spec(path)
            with warnings.catch_warnings():   # an open scan mesh is fine here: the PROX grid is the SDF
                warnings.simplefilter("ignore")
                return spec_parts(spec, src)
        raise InteractError(f"scene {path}: unknown file kind {suffix!r}; give a .yaml spec, a mesh "
                            f"({', '.join(MESH_SUFFIXES)}) or a PROX NAME.json / NAME_sdf.npy")
    if text in builtin_names():
        if options:
            raise InteractError(f"scene {text}: up, scale, on_floor and floor place a mesh file, not a built-in "
                                "scene", arg=next(iter(options)))
        return spec_parts(read_yaml(SCENES_DIR / f"{text}.yaml"), SCENES_DIR / f"{text}.yaml")
    raise InteractError(f"unknown scene {text!r}: no such file and not a built-in scene "
                        f"(built-ins: {', '.join(builtin_names())})")


def mesh_parts(path, up=None, scale=None, on_floor=None, floor=None) -> SceneParts:
    """A single mesh file as a scene: one object (named for the file) and a floor at the surface people
    stand on (a room's floor), else at the mesh's lowest point."""
    path = Path(path)
    stem = re.sub(r"[^A-Za-z0-9_\-]", "_", path.stem) or "mesh"
    if stem[0].isdigit():
        stem = f"mesh_{stem}"
    options = {k: v for k, v in zip(PLACEMENT_KEYS, (up, scale, on_floor, floor)) if v is not None}
    obj = LDict(name=stem, mesh=str(path.resolve()))
    obj.update(options)
    spec = LDict(objects=[obj])
    parts = spec_parts(spec, path, name=stem, floor_at_mesh_bottom=True)
    parts.options = options
    return parts


def spec_parts(spec, path=None, name: str | None = None, floor_at_mesh_bottom: bool = False) -> SceneParts:
    """Build from a parsed spec (a dict as in scenes/FORMAT.md); `path` resolves relative files."""
    from interact.scene.library import TYPES

    path = Path(path) if path is not None else Path("<spec>")
    base = path.parent if path.suffix else Path.cwd()
    if not isinstance(spec, dict):
        raise InteractError(f"{where(path, spec)}: a scene spec is a mapping with `objects:` "
                            "(see scenes/FORMAT.md)")
    unknown = set(spec) - SCENE_KEYS
    if unknown:
        k = sorted(unknown)[0]
        raise InteractError(f"{where(path, spec, k)}: unknown key {k!r} (known: {', '.join(sorted(SCENE_KEYS))})")
    raw_objects = spec.get("objects") or []
    if not isinstance(raw_objects, list):
        raise InteractError(f"{where(path, spec, 'objects')}: `objects` must be a list")
    objects, names, pending = [], set(), []
    for raw in raw_objects:
        obj = build_object(raw, path, base, TYPES, names, pending)
        names.add(obj.name)
        objects.append(obj)
    floor = spec.get("floor", True)
    if floor is not False and not any(o.type == "floor" for o in objects):
        objects.append(floor_object(floor, objects, path, spec, floor_at_mesh_bottom))
    all_parts = {p for o in objects for p in o.parts}
    for o in objects:   # a discovered affordance may count on a floor the spec turned off
        if o.classes:
            o.affordances = [a for a in o.affordances if all(c.object_part in all_parts for c in a.contacts)]
    for part, message in pending:
        if part not in all_parts:
            raise InteractError(f"{message} (parts: {', '.join(sorted(all_parts))})")
    prox_grid = None
    if spec.get("sdf") is not None:
        ref = spec["sdf"]["prox"] if isinstance(ref := spec["sdf"], dict) and "prox" in ref else spec["sdf"]
        prox_grid = load_prox_sdf((base / str(ref)), context=where(path, spec, "sdf"))
    nm = name or spec.get("name") or (path.stem if path.suffix else "scene")
    return SceneParts(str(nm), objects, str(path), prox_grid, str(spec.get("description", "")))
