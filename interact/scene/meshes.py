"""User mesh files (.ply/.obj/.stl/.off/.glb/.gltf) as scene objects: loading, glTF nodes, closing.

A mesh becomes solids for the SDF (`to_solids`): closed pieces, a winding-number soup, or a
flood-filled room; see `interact.scene.sdf` for the inside methods.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import trimesh

from interact.errors import InteractError
from interact.scene.sdf import Solid

MESH_SUFFIXES = (".ply", ".obj", ".stl", ".off", ".glb", ".gltf")
_MAX_PIECES = 256


UP_AXES = ("z", "-z", "y", "-y", "x", "-x")


def up_rotation(up: str) -> np.ndarray:
    """4x4 rotation taking the file's up axis (one of `UP_AXES`) onto +Z."""
    up = str(up).lower()
    axis = {"z": [0, 0, 1], "-z": [0, 0, -1], "y": [0, 1, 0], "-y": [0, -1, 0], "x": [1, 0, 0], "-x": [-1, 0, 0]}
    if up not in axis:
        raise InteractError(f"up axis {up!r} is not one of {', '.join(UP_AXES)} (or auto)")
    if up == "y":  # glTF convention: +Y up -> rotate +90 deg about X (glTF's front +Z becomes -Y)
        return trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0])
    if up == "-y":
        return trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])
    if up == "-z":
        return trimesh.transformations.rotation_matrix(np.pi, [1, 0, 0])
    if up in ("x", "-x"):
        return trimesh.transformations.rotation_matrix(-np.sign(axis[up][0]) * np.pi / 2, [0, 1, 0])
    return np.eye(4)


def check_mesh_path(path: Path, context: str) -> Path:
    if not path.exists():
        raise InteractError(f"{context}: mesh file {path} not found; give a path relative to the spec file")
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise InteractError(f"{context}: {path.name} is not a mesh file ({', '.join(MESH_SUFFIXES)})")
    return path


def _load(path: Path, context: str, force: str):
    """trimesh's load, with web glTF (meshopt-compressed, quantized) decoded first; a glTF file is
    read once (trimesh gets the bytes already read). Textures are dropped (vertex and face colours
    stay): nothing here draws them, and trimesh would hash and repack them each time a mesh is
    split into parts or joined (seconds for a textured room)."""
    if path.suffix.lower() in (".glb", ".gltf"):
        from interact.scene.gltf import open_gltf

        loaded = trimesh.load(**open_gltf(path, context), force=force, process=True)
    else:
        loaded = trimesh.load(str(path), force=force, process=True)
    for mesh in loaded.geometry.values() if isinstance(loaded, trimesh.Scene) else [loaded]:
        if getattr(mesh, "visual", None) is not None and mesh.visual.kind == "texture":
            mesh.visual = trimesh.visual.ColorVisuals(mesh=mesh)
    return loaded


def load_mesh(path: Path, context: str) -> trimesh.Trimesh:
    """The whole file as one mesh (a glTF scene's nodes are flattened with their transforms)."""
    try:
        loaded = _load(path, context, "scene" if path.suffix.lower() in (".glb", ".gltf") else "mesh")
    except InteractError:
        raise
    except Exception as exc:  # trimesh raises many kinds
        raise InteractError(f"{context}: cannot read mesh {path} ({type(exc).__name__}: {exc})") from None
    mesh = loaded.dump(concatenate=True) if isinstance(loaded, trimesh.Scene) else loaded
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InteractError(f"{context}: mesh {path} has no triangles")
    return mesh


def gltf_nodes(path: Path, context: str) -> dict[str, trimesh.Trimesh]:
    """Each geometry node of a glTF file, in world (file) coordinates, keyed by node name."""
    try:
        scene = _load(path, context, "scene")
    except InteractError:
        raise
    except Exception as exc:
        raise InteractError(f"{context}: cannot read {path} ({type(exc).__name__}: {exc})") from None
    out = {}
    for node in scene.graph.nodes_geometry:
        T, geom = scene.graph[node]
        m = scene.geometry[geom].copy()
        m.apply_transform(T)
        out[node] = m
    out["__parents__"] = dict(scene.graph.transforms.parents)
    return out


def node_mesh(nodes: dict, name: str, context: str) -> tuple[trimesh.Trimesh, set]:
    """Geometry of glTF node `name` and of every node below it; returns (mesh, node names used)."""
    parents = nodes["__parents__"]
    names = [n for n in nodes if n != "__parents__"]

    def under(n):
        while n is not None:
            if n == name:
                return True
            n = parents.get(n)
        return False

    used = {n for n in names if under(n)}
    if not used:
        known = sorted(set(names) | set(parents))
        raise InteractError(f"{context}: glTF node {name!r} not found (nodes: {', '.join(known)})")
    return trimesh.util.concatenate([nodes[n] for n in sorted(used)]), used


WALK_IN = (2.0, 1.8)   # metres: a mesh at least this wide (both horizontal sides) and tall can be walked into


def clean(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """A copy with coincident vertices merged and duplicated or degenerate faces dropped."""
    m = mesh.copy()
    m.merge_vertices()
    m.update_faces(m.unique_faces())
    m.update_faces(m.nondegenerate_faces())
    m.remove_unreferenced_vertices()
    return m


def join(meshes) -> trimesh.Trimesh:
    """The meshes' geometry as one mesh (vertices and faces in order, no materials): what
    `trimesh.util.concatenate` gives less the visuals, whose textures it would hash and pack (seconds
    for a textured room)."""
    meshes = list(meshes)
    offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
    vertices = np.concatenate([np.asarray(m.vertices, float).reshape(-1, 3) for m in meshes]) if meshes else np.zeros((0, 3))
    faces = np.concatenate([np.asarray(m.faces, np.int64).reshape(-1, 3) + o for m, o in zip(meshes, offsets)]) \
        if meshes else np.zeros((0, 3), np.int64)
    return trimesh.Trimesh(vertices, faces, process=False)


def walk_in(mesh: trimesh.Trimesh) -> bool:
    """A room, shelter or hall: people go inside it, so its inside is mostly air."""
    ext = mesh.extents
    return bool(min(ext[0], ext[1]) >= WALK_IN[0] and ext[2] >= WALK_IN[1])


def pieces(mesh: trimesh.Trimesh) -> list[trimesh.Trimesh]:
    """The connected pieces of `mesh` (faces joined by shared edges); trimesh's own split can take
    gigabytes on a mesh of many open pieces."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    adj = mesh.face_adjacency
    n = len(mesh.faces)
    count, label = connected_components(coo_matrix((np.ones(len(adj)), (adj[:, 0], adj[:, 1])), shape=(n, n)),
                                        directed=False)
    if count == 1:
        return [mesh]
    order = np.argsort(label, kind="stable")
    groups = np.split(order, np.flatnonzero(np.diff(label[order])) + 1)
    out = []
    for g in groups:   # trimesh's submesh can take gigabytes too
        used, faces = np.unique(mesh.faces[g], return_inverse=True)
        out.append(trimesh.Trimesh(mesh.vertices[used], faces.reshape(-1, 3), process=False))
    return out


def to_solids(mesh: trimesh.Trimesh, label: str, method: str = "auto") -> tuple[list[Solid], str]:
    """Solids for `mesh` and the inside method used (`interact.scene.sdf.INSIDE_METHODS`).

    `auto`: a walk-in mesh (`walk_in`) is flood-filled; a mesh whose pieces are (or, their small
    holes filled, become) watertight is split into closed pieces (ray parity, so overlapping pieces
    get the right sign); anything else (open pieces, soups, mixed normals) uses winding numbers.
    """
    if method not in ("auto", "closed", "winding", "flood", "unsigned"):
        raise InteractError(f"{label}: inside method {method!r} is not one of auto, closed, winding, flood, unsigned")
    mesh = clean(mesh)
    if method == "auto" and walk_in(mesh):
        method = "flood"
    if method in ("auto", "closed"):
        closed = mesh.copy()
        if not closed.is_watertight:
            trimesh.repair.fill_holes(closed)
        parts = pieces(closed) if closed.body_count <= _MAX_PIECES else [closed]
        if len(parts) and all(p.is_watertight for p in parts):
            for p in parts:
                if p.volume < 0:
                    p.invert()
            return [Solid(p, method="closed") for p in parts], "closed"
        if method == "closed":
            warnings.warn(f"{label}: the mesh is not closed; its inside comes from winding numbers instead",
                          stacklevel=3)
        method = "winding"
    if method == "winding":
        with np.errstate(all="ignore"):   # open pieces have no volume to orient by; |w| takes either way
            trimesh.repair.fix_normals(mesh, multibody=True)
    return [Solid(mesh, method=method)], method
