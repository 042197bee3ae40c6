"""What the viewer draws, as plain numpy and Open3D geometry: colours, the penetration heat map,
skeletons, framing a camera on points, flat and wireframe meshes, a floor patch."""

from __future__ import annotations

import numpy as np

HEAT_SCALE = 0.03          # metres of depth that reach full red

BODY_RGB = (0.90, 0.55, 0.35)
BODY_GREY = (0.80, 0.80, 0.80)     # the body under the heat map
CONTACT_RGB = (0.10, 0.78, 0.22)
SELF_CONTACT_RGB = (0.62, 0.20, 0.80)   # body touching body (a hand on the forehead)
PART_RGB = (0.35, 0.65, 0.95)      # requested object parts
SCENE_RGB = (0.72, 0.72, 0.75)
FLOOR_RGB = (0.86, 0.86, 0.86)
BONE_RGB = (0.10, 0.10, 0.12)
JOINT_RGB = (0.85, 0.10, 0.10)
PALETTE = ((0.12, 0.47, 0.71), (0.84, 0.15, 0.16), (0.58, 0.40, 0.74), (0.55, 0.34, 0.29),
           (0.89, 0.47, 0.76), (0.74, 0.74, 0.13), (0.09, 0.75, 0.81), (0.40, 0.40, 0.40),
           (0.99, 0.75, 0.44), (0.65, 0.81, 0.89))
FLOOR_PARTS_RGB = (0.93, 0.90, 0.80)
BACKGROUND = (1.0, 1.0, 1.0)
FOV_DEG = 40.0


def heat_colours(depth: np.ndarray, base=BODY_GREY, scale: float = HEAT_SCALE) -> np.ndarray:
    """(V,3) colours: `base` outside, yellow (just inside) to red (`scale` deep or more) inside."""
    out = np.tile(np.asarray(base, np.float64), (len(depth), 1))
    inside = depth > 0
    t = np.clip(depth[inside] / scale, 0.0, 1.0)[:, None]
    out[inside] = (1 - t) * np.array([1.0, 0.80, 0.0]) + t * np.array([0.80, 0.0, 0.0])
    return out


def skeleton(joints: np.ndarray, parents) -> tuple[np.ndarray, np.ndarray]:
    """Bones as (E,2) joint index pairs (child, parent) for every joint with a parent."""
    parents = np.asarray(parents)
    child = np.nonzero(parents >= 0)[0]
    return joints, np.stack([child, parents[child]], axis=1)


def joint_balls(joints: np.ndarray, radius: float = 0.018, hand_radius: float = 0.007):
    """One mesh of small spheres at the joints, (vertices, faces); hand joints (index >= 22) smaller."""
    import trimesh

    ball = trimesh.creation.icosphere(subdivisions=1, radius=1.0)
    r = np.where(np.arange(len(joints)) >= 22, hand_radius, radius)
    verts = (ball.vertices[None] * r[:, None, None] + joints[:, None]).reshape(-1, 3)
    faces = (ball.faces[None] + len(ball.vertices) * np.arange(len(joints))[:, None, None]).reshape(-1, 3)
    return verts, faces


def frame_points(points: np.ndarray, view: tuple[float, float], aspect: float, fov_deg: float = FOV_DEG,
                 margin: float = 1.2) -> np.ndarray:
    """World-to-camera extrinsic (4,4, Open3D: x right, y down, z forward) looking at the centre of
    `points` from (azimuth, elevation) degrees, just far enough that every point is in the frame
    (`margin` leaves a border). `aspect`: width / height; `fov_deg`: the vertical field of view."""
    back = direction(*view)
    world_up = np.array([0.0, 1.0, 0.0]) if view[1] > 80 else np.array([0.0, 0.0, 1.0])
    right = np.cross(world_up, back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    lo, hi = points.min(0), points.max(0)
    centre = (lo + hi) / 2
    rel = points - centre
    tan_v = np.tan(np.radians(fov_deg) / 2) / margin
    tan_h = tan_v * aspect
    # a point at depth b toward the camera and offset x across is in frame when |x| <= tan * (dist - b)
    dist = float(np.max(np.maximum(np.abs(rel @ right) / tan_h, np.abs(rel @ up) / tan_v) + rel @ back))
    eye = centre + back * max(dist, 0.3)
    rot = np.stack([right, -up, -back])
    extrinsic = np.eye(4)
    extrinsic[:3, :3] = rot
    extrinsic[:3, 3] = -rot @ eye
    return extrinsic


def direction(azimuth_deg: float, elevation_deg: float) -> np.ndarray:
    """Unit vector from the target toward a camera at (azimuth from -Y toward +X, elevation)."""
    a, e = np.radians(azimuth_deg), np.radians(elevation_deg)
    return np.array([np.sin(a) * np.cos(e), -np.cos(a) * np.cos(e), np.sin(e)])


def flat_mesh(vertices: np.ndarray, faces: np.ndarray):
    """An Open3D mesh with one vertex per face corner (flat-shaded boxes), unless it is large."""
    import open3d as o3d

    if len(faces) < 200_000:
        vertices = vertices[faces.reshape(-1)]
        faces = np.arange(len(vertices)).reshape(-1, 3)
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(np.ascontiguousarray(vertices, np.float64)),
                                     o3d.utility.Vector3iVector(np.ascontiguousarray(faces, np.int32)))
    mesh.compute_vertex_normals()
    return mesh


def wireframe(vertices: np.ndarray, faces: np.ndarray):
    """The mesh's feature edges as a LineSet (edges between faces that are not coplanar, and
    boundary edges): a box shows its 12 edges, not its triangle diagonals."""
    import open3d as o3d

    n = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]], vertices[faces[:, 2]] - vertices[faces[:, 0]])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    owner = np.tile(np.arange(len(faces)), 3)
    key = np.sort(edges, axis=1)
    uniq, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inv = inv.reshape(-1)
    first = np.full(len(uniq), -1)
    last = np.full(len(uniq), -1)
    first[inv[::-1]] = owner[::-1]
    last[inv] = owner
    crease = (counts != 2) | (np.einsum("ij,ij->i", n[first], n[last]) < 0.99)
    lines = uniq[crease]
    return o3d.geometry.LineSet(o3d.utility.Vector3dVector(np.ascontiguousarray(vertices, np.float64)),
                                o3d.utility.Vector2iVector(np.ascontiguousarray(lines, np.int32)))


def floor_patch(mesh, lo: np.ndarray, hi: np.ndarray):
    """The floor clipped to the region around the scene and the body (a scene floor may be huge)."""
    import trimesh

    b = mesh.bounds
    x0, y0 = max(b[0, 0], lo[0]), max(b[0, 1], lo[1])
    x1, y1 = min(b[1, 0], hi[0]), min(b[1, 1], hi[1])
    if x1 <= x0 or y1 <= y0:
        return np.asarray(mesh.vertices, np.float64), np.asarray(mesh.faces)
    top = b[1, 2]
    box = trimesh.creation.box(extents=(x1 - x0, y1 - y0, 0.02))
    box.apply_translation(((x0 + x1) / 2, (y0 + y1) / 2, top - 0.01))
    return np.asarray(box.vertices, np.float64), np.asarray(box.faces)


def colour_name(rgb) -> str:
    return "#" + "".join(f"{round(255 * c):02x}" for c in rgb)
