"""Physics check: would the body stay where it was put? A MuJoCo model of the body (built from the
body model: one convex segment per body joint, masses from the mesh's volume, the optimiser's joint
limits, human torque limits) in the scene's static geometry, holding its pose under gravity.

    from interact.physics import simulate
    sim = simulate(body_model, params, scene, relations)   # sim.report (simulation.json), sim.frames

Heavy dependencies (mujoco, coacd, torch) load on first use.
"""

from interact import lazy_exports

_EXPORTS = {
    "simulate": "interact.physics.simulate", "Settings": "interact.physics.simulate",
    "Simulation": "interact.physics.simulate", "build_body": "interact.physics.body_model",
    "PhysicsBody": "interact.physics.body_model", "scene_geoms": "interact.physics.scene_model",
}
__all__ = sorted(_EXPORTS)


__getattr__ = lazy_exports(__name__, _EXPORTS)
