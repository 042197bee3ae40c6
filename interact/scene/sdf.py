"""Signed distance grids from solids, through Open3D's `RaycastingScene`, cached on disk.

A grid is the minimum over solids of each solid's own signed distance: the unsigned distance to
all triangles everywhere (exact outside every solid), and inside each solid minus the distance to
that solid's surface. Each solid says how its inside is decided (`Solid.method`):
- `closed`: a watertight mesh, by ray parity (Open3D) against that solid alone;
- `winding`: any triangle soup (open pieces, flipped or mixed normals), by the generalised winding
  number (libigl's fast winding number): inside where |w| > 1/2;
- `flood`: rooms and other walk-in meshes, by a flood fill of the space between the triangles:
  air is what connects to the outside or is big enough to stand in, solid is every other pocket
  (walls, counters, closed furniture); normals play no part;
- `unsigned`: distance only, no inside.

Grids are narrow-band: exact within `BAND` of every surface, interpolated from a coarser exact
grid further away (see `compute_grid`).

Grid layout follows PROX: `values[i, j, k]` is the SDF at `origin + (i, j, k) * spacing`
(x first), the first and last samples lie on the grid box's faces.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from interact import io

SDF_VERSION = 1
DEFAULT_VOXEL = 0.01       # metres
DEFAULT_MARGIN = 0.10      # metres of empty space kept around an object's grid
PART_MARGIN = 0.20         # part grids (contacts) reach further out
MAX_VOXELS = 8_000_000     # per grid; the voxel grows beyond this (32 MB float32)
COARSE = 2                 # narrow band: far-field samples come from a grid this many times coarser
BAND = 0.03                # metres: samples nearer than this to a surface are always exact
_CHUNK = 2_000_000


INSIDE_METHODS = ("closed", "winding", "flood", "unsigned")
FLOOD_VOXELS = 6_000_000   # label grid of a flood-filled solid (its voxel grows beyond this)
AIR_HEIGHT = 1.5           # metres: a closed pocket this tall ...
AIR_CLEARANCE = 0.35       # ... with this much room somewhere in it is air (a room), not solid


@dataclass
class Solid:
    """One mesh in some local frame and how its inside is decided (`INSIDE_METHODS`)."""

    mesh: trimesh.Trimesh
    signed: bool = True
    method: str = "closed"

    def __post_init__(self):
        if not self.signed:
            self.method = "unsigned"
        if self.method not in INSIDE_METHODS:
            raise ValueError(f"inside method {self.method!r} is not one of {INSIDE_METHODS}")
        self.signed = self.method != "unsigned"
        self._flood = None

    def inside(self, points: np.ndarray) -> np.ndarray:
        """Whether each point (N,3) float32 is inside (methods winding and flood)."""
        if self.method == "winding":
            import igl

            w = igl.fast_winding_number(np.asarray(self.mesh.vertices, np.float64),
                                        np.asarray(self.mesh.faces, np.int64), points.astype(np.float64))
            return np.abs(w) > 0.5
        if self._flood is None:
            self._flood = flood_labels(self.mesh)
        return self._flood.inside(points, self.mesh)


@dataclass
class VoxelGrid:
    """SDF samples on a regular grid: `values[i,j,k]` at `origin + (i,j,k) * spacing` (metres)."""

    values: np.ndarray     # (nx, ny, nz) float32
    origin: np.ndarray     # (3,) float64
    spacing: np.ndarray    # (3,) float64

    @property
    def upper(self) -> np.ndarray:
        """Position of the last sample (the grid box's far corner)."""
        return self.origin + (np.asarray(self.values.shape) - 1) * self.spacing

    @property
    def nbytes(self) -> int:
        return int(self.values.nbytes)


def cache_dir() -> Path:
    """Where grids are cached: `$INTERACT_CACHE_DIR/sdf`, default `~/.cache/interact/sdf`."""
    return io.cache_dir("sdf")


def solids_key(solids: list[Solid], **settings) -> str:
    """Content hash of solids (vertices quantised to 1e-6 m) and grid settings."""
    parts = [json.dumps({"v": SDF_VERSION, **settings}, sort_keys=True)]
    for s in solids:
        parts.append(b"S" if s.signed else b"U")
        if s.method in ("winding", "flood"):
            parts.append(f"{s.method}{AIR_HEIGHT},{AIR_CLEARANCE},{FLOOD_VOXELS}")
        parts += [np.round(np.asarray(s.mesh.vertices, np.float64) * 1e6).astype(np.int64),
                  np.asarray(s.mesh.faces, np.int64)]
    return io.content_hash(*parts)


def _o3d_scene(meshes):
    import open3d as o3d

    scene = o3d.t.geometry.RaycastingScene()
    for m in meshes:
        scene.add_triangles(o3d.core.Tensor(np.asarray(m.vertices, np.float32)),
                            o3d.core.Tensor(np.asarray(m.faces, np.uint32)))
    return scene


def _query(scene, fn: str, points: np.ndarray, **kw) -> np.ndarray:
    import open3d as o3d

    out = np.empty(len(points), np.float32)
    for a in range(0, len(points), _CHUNK):
        q = o3d.core.Tensor(np.ascontiguousarray(points[a:a + _CHUNK], np.float32))
        out[a:a + _CHUNK] = getattr(scene, fn)(q, **kw).numpy()
    return out


def grid_shape(lo, hi, voxel: float, max_voxels: int = MAX_VOXELS) -> tuple[np.ndarray, float]:
    """Sample counts and voxel size for box [lo, hi]: `voxel` unless that exceeds `max_voxels`."""
    ext = np.asarray(hi, float) - np.asarray(lo, float)
    n = np.ceil(ext / voxel).astype(int) + 1
    if np.prod(n.astype(float)) > max_voxels:
        voxel = voxel * (np.prod(n.astype(float)) / max_voxels) ** (1 / 3)
        n = np.ceil(ext / voxel).astype(int) + 1
    return n, float(voxel)


def compute_grid(solids: list[Solid], voxel: float = DEFAULT_VOXEL, margin: float = DEFAULT_MARGIN,
                 max_voxels: int = MAX_VOXELS, coarse: int = COARSE, band: float = BAND) -> VoxelGrid:
    """Signed distance grid of the union of `solids` (min over solids), box = bounds + margin.

    Narrow band: the SDF is computed exactly on a grid `coarse` times coarser, interpolated to the
    fine grid, and recomputed exactly at every fine sample whose interpolated |value| could be
    within `band` of a surface (|interp| <= band + coarse * voxel * sqrt(3), the Lipschitz bound),
    so every sample nearer than `band` to a surface is exact and the rest are smooth far-field
    interpolations. `coarse=1` computes every sample exactly.
    """
    bounds = np.array([s.mesh.bounds for s in solids])
    lo, hi = bounds[:, 0].min(0) - margin, bounds[:, 1].max(0) + margin
    n, voxel = grid_shape(lo, hi, voxel, max_voxels)
    axes = [lo[d] + np.arange(n[d]) * voxel for d in range(3)]
    if coarse <= 1 or np.prod(n.astype(float)) < 64 * coarse**3:
        values = np.empty(tuple(n), np.float32)
        slab = max(1, _CHUNK // int(n[1] * n[2]))
        for a in range(0, n[0], slab):
            pts = _points(axes[0][a:a + slab], axes[1], axes[2])
            values[a:a + slab] = exact_sdf(solids, pts).reshape(-1, n[1], n[2])
        return VoxelGrid(values, lo.astype(np.float64), np.full(3, voxel))
    cidx = [np.unique(np.append(np.arange(0, n[d], coarse), n[d] - 1)) for d in range(3)]
    cvals = exact_sdf(solids, _points(*(axes[d][cidx[d]] for d in range(3)))).reshape([len(c) for c in cidx])
    values = _upsample(cvals, cidx, n).astype(np.float32)
    flat = values.reshape(-1)
    near = np.flatnonzero(np.abs(flat) <= band + coarse * voxel * np.sqrt(3.0))
    for a in range(0, len(near), _CHUNK):
        idx = near[a:a + _CHUNK]
        ijk = np.unravel_index(idx, values.shape)
        pts = np.stack([axes[d][ijk[d]] for d in range(3)], 1).astype(np.float32)
        flat[idx] = exact_sdf(solids, pts)
    return VoxelGrid(values, lo.astype(np.float64), np.full(3, voxel))


def _upsample(c: np.ndarray, cidx, n) -> np.ndarray:
    """Separable linear interpolation of samples `c` at fine indices `cidx` (per axis) to all `n`."""
    out = c
    for d in range(3):
        fine = np.arange(n[d])
        j = np.clip(np.searchsorted(cidx[d], fine, side="right") - 1, 0, len(cidx[d]) - 2)
        w = (fine - cidx[d][j]) / (cidx[d][j + 1] - cidx[d][j])
        shape = [1, 1, 1]
        shape[d] = -1
        w = w.reshape(shape)
        out = np.take(out, j, axis=d) * (1 - w) + np.take(out, j + 1, axis=d) * w
    return out


def exact_sdf(solids: list[Solid], points: np.ndarray) -> np.ndarray:
    """The same min-over-solids SDF, evaluated by Open3D directly at `points` (N,3): the reference."""
    points = np.asarray(points, np.float32).reshape(-1, 3)
    out = _query(_o3d_scene([s.mesh for s in solids]), "compute_distance", points)
    for s in solids:
        if not s.signed:
            continue
        lo, hi = s.mesh.bounds
        near = np.flatnonzero(np.all((points >= lo - 1e-6) & (points <= hi + 1e-6), axis=1))
        if len(near) == 0:
            continue
        scene = _o3d_scene([s.mesh])
        if s.method == "closed":
            signed = _query(scene, "compute_signed_distance", points[near], nsamples=3)
            inside = signed < 0
        else:
            inside = s.inside(points[near])
            signed = _scatter(-_query(scene, "compute_distance", points[near][inside]), inside)
        out[near[inside]] = np.minimum(out[near[inside]], signed[inside])
    return out


def _scatter(values: np.ndarray, mask: np.ndarray) -> np.ndarray:
    full = np.zeros(len(mask), np.float32)
    full[mask] = values
    return full


@dataclass
class FloodLabels:
    """A flood-filled solid: `solid[i,j,k]` for the voxel centred at `origin + (i,j,k) * voxel`;
    `surface` marks voxels the triangles pass through."""

    solid: np.ndarray
    surface: np.ndarray
    origin: np.ndarray
    voxel: float

    def _lookup(self, pts):
        ijk = np.round((pts - self.origin) / self.voxel).astype(np.int64)
        ok = np.all((ijk >= 0) & (ijk < np.asarray(self.solid.shape)), axis=1)
        ijk = np.where(ok[:, None], ijk, 0)
        return ok, tuple(ijk.T)

    def inside(self, points: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
        """Inside where the point's voxel is solid; in a voxel the triangles pass through, the voxel
        1.5 voxels beyond the point, away from the nearest surface point, decides."""
        pts = np.asarray(points, np.float64)
        ok, ijk = self._lookup(pts)
        out = ok & self.solid[ijk]
        on = np.flatnonzero(ok & self.surface[ijk])
        if len(on):
            scene = _o3d_scene([mesh])
            import open3d as o3d

            closest = scene.compute_closest_points(o3d.core.Tensor(pts[on].astype(np.float32)))["points"].numpy()
            d = pts[on] - closest
            n = np.linalg.norm(d, axis=1, keepdims=True)
            step = np.where(n > 1e-9, d / np.maximum(n, 1e-12), 0.0) * 1.5 * self.voxel
            ok2, ijk2 = self._lookup(pts[on] + step)
            out[on] = ok2 & self.solid[ijk2]
        return out


def surface_points(mesh: trimesh.Trimesh, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points on every triangle no further than `spacing` apart (a barycentric grid per triangle),
    and the face each lies on."""
    tri = np.asarray(mesh.triangles, np.float64)
    edges = np.linalg.norm(tri[:, [1, 2, 0]] - tri, axis=2).max(1)
    k = np.clip(np.ceil(edges / spacing).astype(int), 1, 4000)
    pts, fidx = [], []
    for kk in np.unique(k):
        faces = np.flatnonzero(k == kk)
        i, j = np.meshgrid(np.arange(kk + 1), np.arange(kk + 1), indexing="ij")
        keep = (i + j) <= kk
        u, v = i[keep] / kk, j[keep] / kk
        w = np.stack([1 - u - v, u, v], 1)                       # (m, 3)
        for a in range(0, len(faces), max(1, 2_000_000 // len(w))):
            f = faces[a:a + max(1, 2_000_000 // len(w))]
            pts.append(np.einsum("mk,fkd->fmd", w, tri[f]).reshape(-1, 3))
            fidx.append(np.repeat(f, len(w)))
    return np.concatenate(pts), np.concatenate(fidx)


def flood_labels(mesh: trimesh.Trimesh, max_voxels: int = FLOOD_VOXELS) -> FloodLabels:
    """Voxelise the triangles, label the pockets of space between them, and call solid every pocket
    that neither reaches the grid's border nor is an enclosed room (AIR_HEIGHT tall with AIR_CLEARANCE)."""
    from scipy import ndimage

    lo, hi = mesh.bounds
    ext = hi - lo
    voxel = max(DEFAULT_VOXEL, float((np.prod(ext + 0.04) / max_voxels) ** (1 / 3)))
    origin = lo - 2 * voxel
    n = np.ceil((ext + 4 * voxel) / voxel).astype(int) + 1
    pts, _ = surface_points(mesh, voxel / 2)
    ijk = np.clip(np.round((pts - origin) / voxel).astype(np.int64), 0, n - 1)
    surface = np.zeros(tuple(n), bool)
    surface[tuple(ijk.T)] = True
    labels, count = ndimage.label(~surface)
    border = np.unique(np.concatenate([labels[0].ravel(), labels[-1].ravel(), labels[:, 0].ravel(),
                                       labels[:, -1].ravel(), labels[:, :, 0].ravel(), labels[:, :, -1].ravel()]))
    air = np.zeros(count + 1, bool)
    air[0] = True                       # label 0: the surface voxels themselves
    air[border] = True
    for lab, sl in enumerate(ndimage.find_objects(labels), start=1):
        if air[lab] or sl is None or (sl[2].stop - sl[2].start) * voxel < AIR_HEIGHT:
            continue
        pocket = labels[sl] == lab
        if ndimage.distance_transform_edt(pocket).max() * voxel >= AIR_CLEARANCE:
            air[lab] = True
    return FloodLabels(~air[labels], surface, origin, voxel)


def _inside(scene, pts: np.ndarray) -> np.ndarray:
    return _query(scene, "compute_occupancy", pts, nsamples=3) > 0.5


def _points(xs, ys, zs) -> np.ndarray:
    g = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), -1)
    return g.reshape(-1, 3).astype(np.float32)


def cached_grid(solids: list[Solid], voxel: float = DEFAULT_VOXEL, margin: float = DEFAULT_MARGIN,
                max_voxels: int = MAX_VOXELS, use_cache: bool = True) -> tuple[VoxelGrid, bool]:
    """`compute_grid` through the disk cache; returns (grid, whether it came from the cache)."""
    key = solids_key(solids, voxel=voxel, margin=margin, max_voxels=max_voxels, coarse=COARSE, band=BAND)
    def compute() -> dict:
        grid = compute_grid(solids, voxel, margin, max_voxels)
        return dict(values=grid.values, origin=grid.origin, spacing=grid.spacing)

    z, hit = io.cached_npz(cache_dir() / f"{key[:40]}.npz", compute, use_cache)
    return VoxelGrid(z["values"], z["origin"], z["spacing"]), hit
