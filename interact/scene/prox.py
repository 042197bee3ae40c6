"""PROX-format SDFs: `NAME_sdf.npy` (dim^3 float32) and `NAME.json` (`min`, `max`, `dim`).

As PROX and POSA read them: the array reshaped to (dim, dim, dim) is indexed [x, y, z], and
looked up with `grid_sample(sdf[None, None], p_norm[..., [2, 1, 0]], align_corners=True)` where
`p_norm = (p - min) / (max - min) * 2 - 1`: the coordinates go in as (z, y, x), sample i of an
axis sits at `min + i * (max - min) / (dim - 1)`. POSA's files also carry `bbox`, `badding_val`
and `voxel_size`; they are read if present and written for compatibility.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from interact.errors import InteractError
from interact.scene.sdf import VoxelGrid


def prox_paths(path) -> tuple[Path, Path, str]:
    """(npy path, json path, NAME) from `NAME.json`, `NAME_sdf.npy` or the prefix `DIR/NAME`."""
    p = Path(path)
    if p.name.endswith("_sdf.npy"):
        name = p.name[: -len("_sdf.npy")]
    elif p.suffix == ".json":
        name = p.stem
    else:
        name = p.name
    return p.parent / f"{name}_sdf.npy", p.parent / f"{name}.json", name


def load_prox_sdf(path, context: str = "PROX SDF") -> VoxelGrid:
    """Read a PROX SDF as a world-frame `VoxelGrid`."""
    npy, js, _ = prox_paths(path)
    for f in (npy, js):
        if not f.exists():
            raise InteractError(f"{context}: {f} not found (a PROX SDF is NAME_sdf.npy next to NAME.json)")
    try:
        meta = json.loads(js.read_text())
        lo, hi = np.asarray(meta["min"], float), np.asarray(meta["max"], float)
        dim = meta["dim"]
    except (ValueError, KeyError, TypeError) as exc:
        raise InteractError(f"{context}: {js} is not a PROX SDF header with min, max, dim ({exc})") from None
    dims = (int(dim),) * 3 if np.isscalar(dim) else tuple(int(d) for d in dim)
    values = np.load(npy).astype(np.float32)
    if values.size != np.prod(dims):
        raise InteractError(f"{context}: {npy} holds {values.size} values, but dim {dim} needs {np.prod(dims)}")
    values = values.reshape(dims)
    return VoxelGrid(np.ascontiguousarray(values), lo, (hi - lo) / (np.asarray(dims) - 1))


def save_prox_sdf(grid: VoxelGrid, out) -> tuple[Path, Path]:
    """Write `grid` as PROX files; `out` is `DIR/NAME.json`, `DIR/NAME_sdf.npy` or the prefix `DIR/NAME`."""
    npy, js, _ = prox_paths(out)
    npy.parent.mkdir(parents=True, exist_ok=True)
    dims = grid.values.shape
    lo, hi = grid.origin, grid.upper
    np.save(npy, grid.values.astype(np.float32))
    dim = int(dims[0]) if len(set(dims)) == 1 else [int(d) for d in dims]
    meta = {"min": lo.tolist(), "max": hi.tolist(), "dim": dim,
            "voxel_size": ((hi - lo) / (np.asarray(dims) - 1)).tolist(),
            "bbox": [lo.tolist(), hi.tolist()], "badding_val": float(grid.values.max())}
    js.write_text(json.dumps(meta, indent=1))
    return npy, js


def export_prox(scene, out, dim: int = 128, margin: float = 0.1) -> tuple[Path, Path]:
    """Sample `scene.sdf` on a dim^3 grid over the scene's bounds (+ margin) and write PROX files.

    `out` is a directory (created if needed; files named for the scene), or `DIR/NAME.json` /
    `DIR/NAME_sdf.npy` to choose the name."""
    out = Path(out)
    if not (out.suffix == ".json" or out.name.endswith("_sdf.npy")):
        out = out / scene.name
    lo, hi = scene.bounds
    floor = scene.floor_height
    if floor is not None:
        lo = lo.copy()
        lo[2] = min(lo[2], floor)
    lo, hi = lo - margin, hi + margin
    axes = [np.linspace(lo[d], hi[d], dim) for d in range(3)]
    values = np.empty((dim, dim, dim), np.float32)
    sdf = scene.sdf_grid()
    for i in range(dim):
        pts = np.stack(np.meshgrid([axes[0][i]], axes[1], axes[2], indexing="ij"), -1).reshape(-1, 3)
        values[i] = sdf.numpy(pts).reshape(dim, dim)
    return save_prox_sdf(VoxelGrid(values, lo, (hi - lo) / (dim - 1)), out)


def prox_spec(path):
    """(spec, grid file) of a scene whose SDF is a PROX grid; the PROX mesh (NAME.ply beside it or in
    ../scenes/) is its object when found. No extra floor: PROX scenes carry their own."""
    from interact.scene.spec import LDict

    npy, js, name = prox_paths(path)
    grid_src = js if js.exists() else npy
    objects = []
    for cand in (js.parent / f"{name}.ply", js.parent.parent / "scenes" / f"{name}.ply",
                 js.parent / f"{name}.obj"):
        if cand.exists():
            objects.append(LDict(name=_safe(name), mesh=str(cand.resolve()), up="z", scale=1.0))
            break
    return LDict(name=name, floor=False, objects=objects, sdf=str(grid_src.resolve())), grid_src


def _safe(name: str) -> str:
    import re

    return re.sub(r"[^A-Za-z0-9_\-]", "_", name) or "scene"
