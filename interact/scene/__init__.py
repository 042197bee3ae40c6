"""Scenes: an object library with named parts and affordances, user meshes, and signed distances.

    from interact.scene import Scene
    scene = Scene.load("piano_room")          # a built-in name, a YAML spec, a mesh file, a PROX SDF
    scene.part_names()                        # ['piano.body', 'piano.keys', ..., 'floor.surface']
    scene.part_mesh("bench.seat")             # trimesh, world frame (metres, +Z up)
    scene.sdf(points)                         # numpy, negative inside
    grid = scene.sdf_grid().to("cuda")        # torch, differentiable in the points
    d = grid(points_tensor)                   # (..., 3) -> (...)

Heavy dependencies (torch, open3d) load on first use, not at import.
"""

from interact import lazy_exports
from interact.scene.affordance import CONTACT_KINDS, POSTURES, Affordance, Contact

__all__ = [
    "Scene", "SceneObject", "SDFGrid", "VoxelGrid", "Affordance", "Contact", "CONTACT_KINDS", "POSTURES",
    "builtin_names", "object_types", "load_prox_sdf", "save_prox_sdf", "cache_dir",
]

_LAZY = {
    "Scene": "interact.scene.scene", "SceneObject": "interact.scene.scene", "builtin_names": "interact.scene.scene",
    "SDFGrid": "interact.scene.grid", "VoxelGrid": "interact.scene.sdf", "cache_dir": "interact.scene.sdf",
    "object_types": "interact.scene.library", "load_prox_sdf": "interact.scene.prox",
    "save_prox_sdf": "interact.scene.prox",
}


__getattr__ = lazy_exports(__name__, _LAZY)
