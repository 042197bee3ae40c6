"""How the body's mass is spread: segments (one per SMPL body joint) with their mass, centre of mass
and inertia at human density, from voxels inside the closed rest mesh; and per-vertex weights
that make a vertex average a centre of mass. Used by the simulator and the optimiser's balance.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from interact.body.skeleton import NUM_BODY_JOINTS

DENSITY = 1010.0          # kg/m^3, whole human body (lungs included)
VOXEL = 0.012             # m, voxel edge for the mass integration


def segment_of_joint(parents) -> np.ndarray:
    """(J,) the body segment (0..21) each model joint belongs to: itself for the 22 body joints,
    else its nearest body-joint ancestor."""
    parents = np.asarray(parents)
    out = np.arange(len(parents))
    for j in range(len(parents)):
        k = j
        while k > NUM_BODY_JOINTS:
            k = int(parents[k])
        out[j] = k
    return out


def mass_properties(v_rest: np.ndarray, faces: np.ndarray, vertex_segment: np.ndarray, density: float) -> dict:
    """{segment: (mass, com (3,), inertia about com (3,3), volume)} and {"volume": mesh volume}, from
    voxels inside the closed rest mesh, each given to its nearest vertex's segment. Cached per shape,
    in memory and on disk (`$INTERACT_CACHE_DIR/physics`)."""
    from interact import io

    key = io.content_hash(f"mass-v1-{VOXEL}-{density}", v_rest, faces, vertex_segment)[:32]
    if key in _MASS_CACHE:
        return _MASS_CACHE[key]

    def compute() -> dict:
        out = _integrate(v_rest, faces, vertex_segment, density)
        segs = sorted(k for k in out if k != "volume")
        return dict(volume=out["volume"], segments=np.array(segs), mass=np.array([out[k][0] for k in segs]),
                    com=np.array([out[k][1] for k in segs]), inertia=np.array([out[k][2] for k in segs]),
                    seg_volume=np.array([out[k][3] for k in segs]))

    z = io.cached_npz(io.cache_dir("physics") / f"mass_{key}.npz", compute)[0]
    out = {"volume": float(z["volume"])}
    for s, m, c, i, v in zip(z["segments"], z["mass"], z["com"], z["inertia"], z["seg_volume"]):
        out[int(s)] = (float(m), c, i, float(v))
    _MASS_CACHE[key] = out
    return out


_MASS_CACHE: dict = {}


def _integrate(v_rest, faces, vertex_segment, density) -> dict:
    """Voxel integration of the closed rest mesh (see `_mass_properties`)."""
    import open3d as o3d
    import trimesh
    from scipy.spatial import cKDTree

    mesh = trimesh.Trimesh(v_rest, faces, process=False)
    lo, hi = v_rest.min(0), v_rest.max(0)
    axes = [np.arange(lo[a] + VOXEL / 2, hi[a], VOXEL) for a in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3).astype(np.float32)
    rc = o3d.t.geometry.RaycastingScene()
    rc.add_triangles(o3d.core.Tensor(v_rest.astype(np.float32)), o3d.core.Tensor(faces.astype(np.uint32)))
    inside = rc.compute_occupancy(o3d.core.Tensor(grid)).numpy() > 0.5
    pts = grid[inside].astype(np.float64)
    seg = vertex_segment[cKDTree(v_rest).query(pts)[1]]
    cell = VOXEL ** 3
    out = {"volume": float(abs(mesh.volume))}
    for s in np.unique(seg):
        q = pts[seg == s]
        m = density * cell * len(q)
        com = q.mean(0)
        r = q - com
        inertia = density * cell * (np.eye(3) * (r * r).sum() - r.T @ r)
        inertia += np.eye(3) * m * VOXEL ** 2 / 6.0   # each voxel's own inertia
        out[int(s)] = (float(m), com, inertia, float(cell * len(q)))
    # the voxel count misses or adds a thin skin: scale masses so the total is density x mesh volume
    total = sum(v[3] for k, v in out.items() if k != "volume")
    f = out["volume"] / total if total > 0 else 1.0
    for k in list(out):
        if k != "volume":
            m, com, inertia, vol = out[k]
            out[k] = (m * f, com, inertia * f, vol * f)
    return out


def vertex_segments(model) -> np.ndarray:
    """(V,) the body segment (0..21) of each vertex: its dominant joint's segment."""
    return segment_of_joint(model.parents)[model.dominant_joint]


@lru_cache(maxsize=8)
def segment_masses(model) -> np.ndarray:
    """(22,) kg of each body segment of `model` at its rest shape (betas 0)."""
    props = mass_properties(model.shaped().v_rest[0].detach().cpu().numpy().astype(np.float32),
                            np.asarray(model.faces), vertex_segments(model), DENSITY)
    return np.array([props.get(s, (0.0,))[0] for s in range(NUM_BODY_JOINTS + 1)])


def vertex_masses(model, vertex_ids=None) -> np.ndarray:
    """(V',) kg on the vertices `vertex_ids` (all if None): each segment's mass shared evenly by its
    vertices among them, so that their weighted mean is (close to) the body's centre of mass,
    however densely each part is meshed or sampled."""
    seg = vertex_segments(model)
    seg = seg if vertex_ids is None else seg[np.asarray(vertex_ids)]
    mass = segment_masses(model)
    return mass[seg] / np.maximum(np.bincount(seg, minlength=len(mass))[seg], 1)
