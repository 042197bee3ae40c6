"""Cut-away views: which faces of a scene hide the body from a camera, found by casting rays.

Rays go from the eye to points on the body; every face a ray meets before it reaches the body is
dropped, and the ray goes on past it, until nothing more stands in the way. Large faces (a wall
in one or two triangles) and fine ones (a scanned wall) are treated alike: what is dropped is
exactly what stood in the way, and only that.
"""

from __future__ import annotations

import numpy as np

MAX_LAYERS = 16      # faces one ray may pass through (walls, shelves, a counter's sides ...)


def occluding_faces(meshes: list, eye: np.ndarray, points: np.ndarray, layers: int = MAX_LAYERS) -> list[np.ndarray]:
    """For each mesh in `meshes` (world frame: trimesh meshes or (vertices, faces) pairs), a bool
    mask of the faces that stand between `eye` (3,) and any of `points` (N, 3): the faces to leave
    out of the picture."""
    import open3d as o3d

    meshes = [(m.vertices, m.faces) if hasattr(m, "faces") else m for m in meshes]
    scene = o3d.t.geometry.RaycastingScene()
    ids = []
    for vertices, faces in meshes:
        ids.append(scene.add_triangles(np.asarray(vertices, np.float32), np.asarray(faces, np.uint32)))
    which = {gid: i for i, gid in enumerate(ids)}
    masks = [np.zeros(len(faces), bool) for _, faces in meshes]
    eye = np.asarray(eye, np.float64)
    d = np.asarray(points, np.float64) - eye
    length = np.linalg.norm(d, axis=1)
    d = d / np.maximum(length, 1e-9)[:, None]
    origin = np.repeat(eye[None], len(d), 0)
    remaining = length - 0.01            # stop just short of the body
    for _ in range(layers):
        live = remaining > 0
        if not live.any():
            break
        rays = np.concatenate([origin[live], d[live]], 1).astype(np.float32)
        hit = scene.cast_rays(o3d.core.Tensor(rays))
        t = hit["t_hit"].numpy().astype(np.float64)
        gid = hit["geometry_ids"].numpy()
        prim = hit["primitive_ids"].numpy()
        blocked = np.isfinite(t) & (t < remaining[live])
        if not blocked.any():
            break
        for g, p in zip(gid[blocked], prim[blocked]):
            masks[which[int(g)]][int(p)] = True
        idx = np.nonzero(live)[0]
        step = np.where(blocked, t + 1e-4, remaining[live])
        origin[idx] += d[idx] * step[:, None]
        remaining[idx] = np.where(blocked, remaining[idx] - step, 0.0)
    return masks


def eye_of(extrinsic: np.ndarray) -> np.ndarray:
    """The camera centre of a world-to-camera extrinsic (4, 4)."""
    return -extrinsic[:3, :3].T @ extrinsic[:3, 3]
