"""`Scene`: objects with named parts and affordances, with signed distances in numpy (`sdf`) and
torch (`sdf_grid`). Where scenes come from is `interact.scene.load`; spec to objects is
`interact.scene.build`."""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import numpy as np
import trimesh

from interact.errors import InteractError
from interact.scene.affordance import Affordance
from interact.scene.build import SceneObject, floor_z
from interact.scene.load import SCENES_DIR, SceneParts, builtin_names, load_parts, mesh_parts, spec_parts
from interact.scene.meshes import join
from interact.scene.sdf import DEFAULT_MARGIN, MAX_VOXELS, PART_MARGIN, VoxelGrid, cached_grid, exact_sdf

__all__ = ["Scene", "SceneObject", "builtin_names", "SCENES_DIR"]


class Scene:
    """A scene: objects (`SceneObject`), their parts (`obj.part`) and affordances, and SDFs.

    Load with `Scene.load(name_or_path)`: a built-in name (`builtin_names()`), a YAML spec, a mesh
    file, or a PROX SDF (`NAME.json` / `NAME_sdf.npy`). SDF grids are built on first use and cached
    on disk (see `interact.scene.sdf.cache_dir`).
    """

    def __init__(self, name: str, objects: list[SceneObject], source: str | None = None,
                 prox_grid: VoxelGrid | None = None, description: str = ""):
        self.name = name
        self.objects = objects
        self.source = source
        self.description = description
        self.prox_grid = prox_grid
        self._by_part = {p: o for o in objects for p in o.parts}
        self._grids: dict = {}
        self.sdf_stats: list[dict] = []   # one entry per object/part grid built or loaded
        self.options: dict = {}           # placement options a mesh file was loaded with (up, scale, on_floor)
        self.id = self._content_hash()

    # ------------------------------------------------------------------ loading
    @classmethod
    def load(cls, name_or_path, up=None, scale=None, on_floor=None, floor=None) -> "Scene":
        """A built-in scene name, a YAML spec, a mesh file or a PROX SDF file (see `interact.scene.load`).
        `up` ('z', 'y', '-y', 'x', 'auto'), `scale` (a number or 'auto'), `on_floor` and `floor` (the z
        of its floor in metres, as placed, instead of the one found) place a mesh file."""
        if isinstance(name_or_path, Scene):
            return name_or_path
        return cls._of(load_parts(name_or_path, up=up, scale=scale, on_floor=on_floor, floor=floor))

    @classmethod
    def from_mesh(cls, path, up=None, scale=None, on_floor=None, floor=None) -> "Scene":
        """A single mesh file as a scene (see `interact.scene.load.mesh_parts`)."""
        return cls._of(mesh_parts(path, up=up, scale=scale, on_floor=on_floor, floor=floor))

    @classmethod
    def from_spec(cls, spec, path=None, name: str | None = None, floor_at_mesh_bottom: bool = False) -> "Scene":
        """Build from a parsed spec (a dict as in scenes/FORMAT.md); `path` resolves relative files."""
        return cls._of(spec_parts(spec, path, name=name, floor_at_mesh_bottom=floor_at_mesh_bottom))

    @classmethod
    def _of(cls, p: SceneParts) -> "Scene":
        scene = cls(p.name, p.objects, p.source, p.prox_grid, p.description)
        scene.options.update(p.options)
        return scene

    # ------------------------------------------------------------------ queries
    @property
    def affordances(self) -> list[Affordance]:
        """All objects' affordances (qualified), in object order."""
        return [a for o in self.objects for a in o.affordances]

    @property
    def floor_height(self) -> float | None:
        """The floor's z, or None when the scene has no floor."""
        for o in self.objects:
            if o.type == "floor":
                return floor_z(o)
        return None

    def object(self, name: str) -> SceneObject:
        for o in self.objects:
            if o.name == name:
                return o
        raise InteractError(f"scene {self.name}: no object {name!r} (objects: {', '.join(self.object_names())})")

    def object_names(self) -> list[str]:
        return [o.name for o in self.objects]

    def part_names(self) -> list[str]:
        """Every part's full name (`object.part`)."""
        return list(self._by_part)

    def owner(self, part: str) -> SceneObject:
        """The object a part `obj.part` (or an object name) belongs to."""
        if part not in self._by_part:
            if part in self.object_names():   # an object name stands for all its parts
                return self.object(part)
            raise InteractError(f"scene {self.name}: unknown part {part!r} (parts: {', '.join(self.part_names())})")
        return self._by_part[part].seen_from(part)

    def _part_keys(self, name: str) -> tuple[SceneObject, list[str]]:
        o = self._by_part[name] if name in self._by_part else self.owner(name)
        return o, ([name] if name in o.parts else list(o.parts))

    def part_mesh(self, name: str) -> trimesh.Trimesh:
        """World-frame mesh of part `obj.part` (or of a whole object, given its name)."""
        o, keys = self._part_keys(name)
        return o.parts[keys[0]].copy() if len(keys) == 1 else trimesh.util.concatenate([o.parts[k] for k in keys])

    def part_normal(self, name: str) -> np.ndarray | None:
        """Preferred contact normal of a part (world, unit), or None when it has none."""
        o = self.owner(name)
        n = o.normals.get(name)
        return None if n is None else n.copy()

    def mesh(self) -> trimesh.Trimesh:
        """Everything in one world-frame mesh (geometry only)."""
        return join(m for o in self.objects for m in o.parts.values())

    @property
    def bounds(self) -> np.ndarray:
        """(2,3) world bounds of all objects except the floor slab."""
        ms = [m for o in self.objects if o.type != "floor" for m in o.parts.values()]
        if not ms:
            ms = [m for o in self.objects for m in o.parts.values()]
        if not ms:
            if self.prox_grid is not None:
                return np.stack([self.prox_grid.origin, self.prox_grid.upper])
            return np.zeros((2, 3))
        b = np.array([m.bounds for m in ms])
        return np.stack([b[:, 0].min(0), b[:, 1].max(0)])

    # ------------------------------------------------------------------ signed distance
    def sdf_grid(self, device="cpu"):
        """The scene SDF as a differentiable torch `SDFGrid` (built or loaded from the cache once)."""
        return self._cached(("scene",), device, lambda: self._make_grid(self.objects, None))

    def part_grid(self, name: str, device="cpu"):
        """The SDF of one part `obj.part` alone (or of an object, given its name), as an `SDFGrid`."""
        o, keys = self._part_keys(name)
        return self._cached(("part", name), device, lambda: self._make_grid([o], keys))

    def _cached(self, key, device, make):
        """One SDFGrid per (what, device): built once on the CPU, moved once per device."""
        dev = str(device)
        if (key, "cpu") not in self._grids:
            self._grids[(key, "cpu")] = make()
        if (key, dev) not in self._grids:
            self._grids[(key, dev)] = self._grids[(key, "cpu")].to(device)
        return self._grids[(key, dev)]

    def sdf(self, points, exact: bool = False) -> np.ndarray:
        """Scene signed distance at world points (...,3), metres, negative inside. `exact=True` asks
        Open3D directly (slow, the reference) instead of interpolating the cached grids."""
        pts = np.asarray(points, np.float64)
        if exact and self.prox_grid is None:
            return self._exact(self.objects, None, pts)
        return self.sdf_grid().numpy(pts)

    def part_sdf(self, name: str, points, exact: bool = False) -> np.ndarray:
        """Signed distance to part `obj.part` alone at world points (...,3)."""
        pts = np.asarray(points, np.float64)
        if exact:
            o, keys = self._part_keys(name)
            return self._exact([o], keys, pts)
        return self.part_grid(name).numpy(pts)

    def _exact(self, objects, keys, pts) -> np.ndarray:
        flat = pts.reshape(-1, 3)
        out = np.full(len(flat), np.inf, np.float32)
        for o in objects:
            if o.analytic == "plane":
                d = flat[:, 2] - floor_z(o)
            else:
                d = exact_sdf(o.sdf_solids(keys), o.local(flat))
            out = np.minimum(out, d)
        return out.reshape(pts.shape[:-1])

    def _make_grid(self, objects, keys):
        from interact.scene.grid import SDFGrid, voxel_grid_term

        grids, boxes, planes = [], [], []
        if keys is None and self.prox_grid is not None:
            grids.append(voxel_grid_term(self.prox_grid))
            objects = [o for o in objects if o.type == "floor"]
        for o in objects:
            ks = keys or list(o.solids)
            if o.analytic == "plane":
                planes.append(((0.0, 0.0, 1.0), floor_z(o)))
                continue
            solids = o.sdf_solids(keys)
            if o.analytic == "box":
                for s in solids:
                    lo, hi = s.mesh.bounds
                    boxes.append((o.rotation @ ((lo + hi) / 2) + o.position, (hi - lo) / 2, o.rotation))
                continue
            margin = DEFAULT_MARGIN if keys is None else PART_MARGIN
            t0 = time.perf_counter()
            grid, hit = cached_grid(solids, o.sdf_voxel, margin, MAX_VOXELS)
            self.sdf_stats.append(dict(target=o.name if keys is None else ",".join(ks), voxels=int(grid.values.size),
                                       voxel=float(grid.spacing[0]), seconds=time.perf_counter() - t0, cached=hit,
                                       inside=o.inside if keys is None else "surface",
                                       shape=tuple(grid.values.shape)))
            grids.append((grid, o.rotation, o.position))
        return SDFGrid(grids=grids, boxes=boxes, planes=planes)

    # ------------------------------------------------------------------ export, identity
    def export_prox(self, out, dim: int = 128, margin: float = 0.1) -> tuple[Path, Path]:
        """Write this scene's SDF in PROX format into directory `out` (`NAME_sdf.npy`, `NAME.json`), or to
        `out` = `DIR/NAME.json`; see `interact.scene.prox`."""
        from interact.scene.prox import export_prox

        return export_prox(self, out, dim=dim, margin=margin)

    def _content_hash(self) -> str:
        h = hashlib.sha256(b"interact-scene-v1")
        for o in self.objects:
            h.update(json.dumps([o.name, o.type, o.analytic, sorted(o.parts)], sort_keys=True).encode())
            for k in sorted(o.parts):
                m = o.parts[k]
                h.update(k.encode())
                h.update(np.round(np.asarray(m.vertices) * 1e5).astype(np.int64).tobytes())
                h.update(np.asarray(m.faces, np.int64).tobytes())
            h.update(repr([(a.action, a.posture, a.contacts) for a in o.affordances]).encode())
        if self.prox_grid is not None:
            h.update(self.prox_grid.values.tobytes())
            h.update(np.asarray([self.prox_grid.origin, self.prox_grid.spacing]).tobytes())
        return h.hexdigest()[:16]

    def summary(self) -> str:
        """Several lines: objects, parts and affordances (what `interact scenes` prints)."""
        lines = [f"{self.name}  (id {self.id})" + (f": {self.description}" if self.description else "")]
        for o in self.objects:
            pos = ", ".join(f"{v:g}" for v in np.round(o.position, 3))
            inside = "" if o.analytic else f", inside by {o.inside}"
            lines.append(f"  {o.name} [{o.type}{inside}] at ({pos}) yaw {o.yaw:g}: parts "
                         + ", ".join(p.split(".", 1)[1] + (f" ({o.classes[p]})" if p in o.classes else "")
                                     for p in o.parts))
            for a in o.affordances:
                cs = ", ".join(f"{c.body_part} {c.kind} {c.object_part}" for c in a.contacts)
                lines.append(f"    {a.action}" + (f" ({a.posture})" if a.posture else "") + f": {cs}")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return f"Scene({self.name!r}, objects={self.object_names()}, id={self.id})"

