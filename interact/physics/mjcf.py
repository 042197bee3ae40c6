"""MJCF (MuJoCo's model format) for a `PhysicsBody` in a scene's static geometry.

Body geoms collide with the scene only (contype 1 / conaffinity 0 against the scene's 0 / 1), not
with each other. Each hinge has a position actuator holding the pose: stiffness = the joint's
torque limit / `saturation_angle` (the limit is reached at that error), damping = stiffness x
`damping_time`, force clamped to the torque limit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from interact.physics.body_model import PhysicsBody
from interact.physics.scene_model import SceneGeom

AXES = "xyz"


@dataclass
class ModelSettings:
    timestep: float = 0.002          # s
    friction: float = 0.8            # sliding friction, skin and clothes on wood or fabric
    saturation_angle: float = 0.1    # rad (6 degrees): error at which a joint's torque reaches its limit
    damping_time: float = 0.1        # s: damping = stiffness x this
    armature: float = 0.01           # kg m^2 per hinge: rotor-like inertia that keeps light segments stable
    servo_time: float = 0.01         # s: each hinge gets armature >= stiffness x this^2, so no servo is faster
                                     # than ~1/this rad/s (a light foot on a stiff ankle chattered at 2 ms steps)
    max_hull_vertices: int = 64


def _f(values) -> str:
    return " ".join(f"{float(v):.6g}" for v in np.ravel(values))


def model_xml(body: PhysicsBody, geoms: list[SceneGeom], s: ModelSettings) -> str:
    """The whole model: assets (hulls), the world (scene geoms and the body tree) and actuators."""
    assets, world, actuators = [], [], []
    for i, seg in enumerate(body.segments):
        assets.append(f'<mesh name="seg{i}" vertex="{_f(seg.hull)}" maxhullvert="{s.max_hull_vertices}"/>')
    for k, g in enumerate(geoms):
        attrs = f'name="scene{k}" pos="{_f(g.pos)}" quat="{_f(g.quat)}" contype="0" conaffinity="1"'
        if g.kind == "plane":
            world.append(f'<geom type="plane" size="0 0 1" {attrs}/>')
        elif g.kind == "box":
            world.append(f'<geom type="box" size="{_f(np.maximum(g.size, 1e-4))}" {attrs}/>')
        else:
            assets.append(f'<mesh name="piece{k}" vertex="{_f(g.vertices)}" maxhullvert="{s.max_hull_vertices}"/>')
            world.append(f'<geom type="mesh" mesh="piece{k}" {attrs}/>')

    children: dict[int, list[int]] = {}
    for i, seg in enumerate(body.segments):
        children.setdefault(seg.parent, []).append(i)

    def emit(i: int, depth: int) -> list[str]:
        seg = body.segments[i]
        pad = "  " * depth
        if seg.parent < 0:
            head = f'<body name="{seg.name}" pos="{_f(body.root_pos)}" quat="{_f(body.root_quat)}">'
            joints = [f'{pad}  <freejoint name="root"/>']
        else:
            head = f'<body name="{seg.name}" pos="{_f(seg.offset)}">'
            joints = []
            kp = seg.torque / s.saturation_angle
            for a in range(3):
                jn = f"{seg.name}_{AXES[a]}"
                axis = np.eye(3)[a]
                joints.append(f'{pad}  <joint name="{jn}" type="hinge" axis="{_f(axis)}" '
                              f'range="{_f(seg.limits[a])}" limited="true" '
                              f'armature="{max(s.armature, kp * s.servo_time ** 2):.6g}"/>')
                actuators.append(f'<position name="{jn}" joint="{jn}" kp="{kp:.6g}" kv="{kp * s.damping_time:.6g}" '
                                 f'forcerange="{-seg.torque:.6g} {seg.torque:.6g}" forcelimited="true"/>')
        I = seg.inertia
        lines = [pad + head, *joints,
                 f'{pad}  <inertial pos="{_f(seg.com)}" mass="{seg.mass:.6g}" '
                 f'fullinertia="{_f([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]])}"/>',
                 f'{pad}  <geom name="body{i}" type="mesh" mesh="seg{i}" contype="1" conaffinity="0"/>']
        for c in children.get(i, []):
            lines += emit(c, depth + 1)
        lines.append(pad + "</body>")
        return lines

    tree = emit(children[-1][0], 2)
    return "\n".join([
        '<mujoco model="interact">',
        '  <compiler angle="radian" inertiafromgeom="false"/>',
        f'  <option timestep="{s.timestep:.6g}" integrator="implicitfast" gravity="0 0 -9.81"/>',
        '  <default>',
        f'    <geom friction="{s.friction:.6g} 0.01 0.001" condim="3" density="0"/>',
        f'    <joint armature="{s.armature:.6g}" damping="0.2"/>',
        '  </default>',
        '  <asset>', *("    " + a for a in assets), '  </asset>',
        '  <worldbody>', *("    " + w for w in world), *tree, '  </worldbody>',
        '  <actuator>', *("    " + a for a in actuators), '  </actuator>',
        '</mujoco>'])
