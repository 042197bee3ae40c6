"""The scene as static collision geometry for the simulator.

Each object part becomes exact primitives where it has them, convex pieces where it does not:
the floor a plane, walls and box solids boxes (axis-aligned in the object frame, or oriented),
convex solids their hull, other closed solids (a wheel, a boat's hull, a closed user mesh) a
convex decomposition by CoACD, cached on disk by content hash beside the SDF grids
(`$INTERACT_CACHE_DIR/convex`), and open meshes (triangle soups, room shells) a thin slab per
triangle near the body.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from interact import io

DECOMPOSITION_VERSION = 1
COACD_THRESHOLD = 0.05     # CoACD's concavity threshold (its default)
_BOX_TOL = 0.01            # a solid within 1% of its box's volume is that box
_CONVEX_TOL = 0.02         # ... within 2% of its hull's volume is convex
MIN_THICKNESS = 0.002      # m: flat convex pieces (open sheets) are thickened to this


@dataclass
class SceneGeom:
    """One static collision geometry, world frame."""

    part: str                  # the scene part it belongs to ("bench.seat")
    kind: str                  # "plane", "box" or "mesh" (a convex piece)
    pos: np.ndarray            # (3,) centre (plane: a point on it)
    quat: np.ndarray           # (4,) orientation w x y z
    size: np.ndarray | None = None       # box half extents
    vertices: np.ndarray | None = None   # convex piece, world frame (N, 3)


def convex_cache_dir() -> Path:
    """`$INTERACT_CACHE_DIR/convex` (default `~/.cache/interact/convex`), beside the SDF grids."""
    return io.cache_dir("convex")


def scene_geoms(scene, region: np.ndarray | None = None, progress=None) -> list[SceneGeom]:
    """Collision geometry of `scene` (a `Scene`); with `region` ((2,3) world bounds), only the
    solids that reach into it (the floor always). `progress(message)` is told about decompositions."""
    from scipy.spatial.transform import Rotation

    out = []
    for o in scene.objects:
        R, t = o.rotation, o.position
        if o.analytic == "plane":
            z = float(o.params["height"]) + float(o.position[2])
            part = next(iter(o.parts))
            out.append(SceneGeom(part, "plane", np.array([t[0], t[1], z]), np.array([1.0, 0, 0, 0])))
            continue
        for part, solids in o.solids.items():
            for solid in solids:
                mesh = solid.mesh
                lo, hi = _world_bounds(mesh.vertices, R, t)
                if region is not None and (np.any(lo > region[1]) or np.any(hi < region[0])):
                    continue
                if not mesh.is_watertight and o.analytic != "box":   # an open surface or a room shell
                    out.extend(_sheet_geoms(part, mesh, R, t, region))
                    continue
                out.extend(_solid_geoms(part, mesh, R, t, o.analytic == "box", progress, Rotation))
    return out


def _world_bounds(vertices, R, t):
    w = np.asarray(vertices) @ R.T + t
    return w.min(0), w.max(0)


def _quat(Rm, Rotation) -> np.ndarray:
    x, y, z, w = Rotation.from_matrix(Rm).as_quat()
    return np.array([w, x, y, z])


def _solid_geoms(part, mesh, R, t, is_box, progress, Rotation) -> list[SceneGeom]:
    volume = abs(mesh.volume) if mesh.is_watertight else 0.0
    lo, hi = mesh.bounds
    if is_box or (volume > 0 and abs(np.prod(hi - lo) - volume) < _BOX_TOL * volume):
        return [SceneGeom(part, "box", R @ ((lo + hi) / 2) + t, _quat(R, Rotation), size=(hi - lo) / 2)]
    if volume > 0:
        obb = mesh.bounding_box_oriented
        if abs(obb.volume - volume) < _BOX_TOL * volume:
            T = obb.primitive.transform
            return [SceneGeom(part, "box", R @ T[:3, 3] + t, _quat(R @ T[:3, :3], Rotation),
                              size=np.asarray(obb.primitive.extents) / 2)]
        hull = mesh.convex_hull
        if abs(hull.volume - volume) < _CONVEX_TOL * hull.volume:
            return [_piece(part, np.asarray(hull.vertices), R, t)]
    return [_piece(part, p, R, t) for p in decompose(mesh, progress)]


def _sheet_geoms(part, mesh, R, t, region) -> list[SceneGeom]:
    """An open mesh (a triangle soup, a room's shell) as one thin convex slab per triangle that
    reaches into `region`: it has no inside to decompose, and a voxel remesh would thicken it."""
    tri = np.asarray(mesh.triangles) @ R.T + t                     # (F, 3, 3) world
    if region is not None:
        tri = tri[((tri.min(1) <= region[1]) & (tri.max(1) >= region[0])).all(1)]   # boxes overlap
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = np.linalg.norm(n, axis=1)
    tri, n = tri[area > 1e-10], n[area > 1e-10] / area[area > 1e-10, None]
    half = n[:, None] * MIN_THICKNESS / 2
    slabs = np.concatenate([tri + half, tri - half], 1)               # (F, 6, 3)
    return [SceneGeom(part, "mesh", np.zeros(3), np.array([1.0, 0, 0, 0]), vertices=v) for v in slabs]


def _piece(part, vertices, R, t) -> SceneGeom:
    v = np.asarray(vertices, np.float64)
    centred = v - v.mean(0)
    _, sv, axes = np.linalg.svd(centred, full_matrices=False)
    if np.ptp(centred @ axes[-1]) < MIN_THICKNESS:   # a flat piece (an open sheet): give it thickness
        v = np.concatenate([v + axes[-1] * MIN_THICKNESS / 2, v - axes[-1] * MIN_THICKNESS / 2])
    return SceneGeom(part, "mesh", np.zeros(3), np.array([1.0, 0, 0, 0]), vertices=v @ R.T + t)


def decompose(mesh, progress=None) -> list[np.ndarray]:
    """Convex pieces (vertex arrays) of a closed mesh by CoACD, cached by the mesh's content."""
    key = io.content_hash(f"coacd-v{DECOMPOSITION_VERSION}-{COACD_THRESHOLD}",
                          np.round(np.asarray(mesh.vertices, np.float64) * 1e6).astype(np.int64),
                          np.asarray(mesh.faces, np.int64))

    def compute() -> dict:
        import coacd

        if progress:
            progress(f"convex decomposition of a {len(mesh.faces)}-face solid (once; cached)")
        coacd.set_log_level("error")
        pieces = coacd.run_coacd(coacd.Mesh(np.asarray(mesh.vertices, np.float64), np.asarray(mesh.faces, np.int64)),
                                 threshold=COACD_THRESHOLD, preprocess_mode="off", seed=0)
        return {f"p{i}": np.asarray(v, np.float64) for i, (v, _) in enumerate(p for p in pieces if len(p[0]) >= 4)}

    z = io.cached_npz(convex_cache_dir() / f"{key[:32]}.npz", compute)[0]
    return [z[k] for k in sorted(z, key=lambda k: int(k[1:]))]
