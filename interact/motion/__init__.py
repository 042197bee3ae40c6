"""Text to motion in a scene: steps -> key states -> walks, transitions, cycles -> one optimised
trajectory -> files (AMASS-layout npz, BVH, animated glTF) and a report.

    from interact.motion import animate
    motion = animate("walks to the bench and sits down", "bench")
    motion.save("out/bench_motion")
"""

from interact import lazy_exports

_EXPORTS = {
    "animate": "interact.motion.animate", "Motion": "interact.motion.animate",
    "split_steps": "interact.motion.steps", "verb_table": "interact.motion.steps",
    "read_npz": "interact.motion.amass", "write_bvh": "interact.motion.export_bvh",
    "read_bvh": "interact.motion.export_bvh", "write_glb": "interact.motion.export_gltf",
}
__all__ = sorted(_EXPORTS)


__getattr__ = lazy_exports(__name__, _EXPORTS)
