"""The body as an articulated rigid-body model, built from the body model itself (any SMPL, SMPL+H,
SMPL-X file or the open default body).

- Segments: one per SMPL body joint (pelvis, hips, knees, ..., wrists: 22). Joints beyond the 22
  (fingers, SMPL's hand joints, SMPL-X jaw and eyes) are fixed at their posed angles and belong to
  the segment of their nearest body-joint ancestor, so a hand is one rigid piece, fingers as posed.
- Geometry: each segment's collision shape is the convex hull of the posed vertices it drives
  (dominant skinning weight), expressed in the segment's joint frame.
- Mass: the closed rest mesh is voxelised; each interior voxel belongs to the segment of its
  nearest vertex; mass, centre of mass and inertia per segment follow at human density, so the
  total is density x the mesh's volume.
- Joints: the optimiser's per-axis anatomical limits (`interact.body.prior.joint_limits`) on three
  hinges per joint (x, y, z in the joint frame: a ball joint that can carry per-axis limits; the
  pose's angles are Euler XYZ of the local rotation); the pelvis is free.
- Torque limits: an adult's peak isometric joint torques (per axis), scaled by body mass / 75 kg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from interact.body.mass import DENSITY, mass_properties, segment_of_joint
from interact.body.skeleton import NUM_BODY_JOINTS, SMPL_BODY_JOINTS
from interact.errors import InteractError

REFERENCE_MASS = 75.0     # kg, the body the torque table below describes
LIMIT_SLACK = 0.035       # rad (2 degrees) past the optimiser's soft limits before a pose is reported beyond them
# Peak isometric torques of an adult (N m, per axis), after Anderson et al. 2007 and the joint
# strength tables used in OpenSim's full-body models, rounded.
TORQUE_LIMITS = {
    "hip": 200.0, "knee": 200.0, "ankle": 150.0, "foot": 30.0,
    "spine1": 250.0, "spine2": 200.0, "spine3": 200.0, "neck": 60.0, "head": 30.0,
    "collar": 80.0, "shoulder": 90.0, "elbow": 70.0, "wrist": 15.0,
}


@dataclass
class Segment:
    """One rigid segment: driven by body joint `joint`, child of segment `parent` (-1: the root)."""

    name: str
    joint: int
    parent: int
    offset: np.ndarray        # (3,) rest position of the joint relative to the parent's joint (model frame)
    hull: np.ndarray          # (H, 3) convex hull vertices in the joint frame (posed geometry)
    mass: float               # kg
    com: np.ndarray           # (3,) centre of mass in the joint frame
    inertia: np.ndarray       # (3, 3) about the centre of mass, joint frame
    volume: float             # m^3 of body volume assigned to this segment
    limits: np.ndarray | None  # (3, 2) radians per hinge axis (None for the root)
    torque: float             # N m per axis (0 for the root)


@dataclass
class PhysicsBody:
    """An articulated body ready to write as MJCF, with its starting state (the pose to hold)."""

    segments: list[Segment]
    q0: np.ndarray            # (S-1, 3) Euler XYZ angles of each non-root segment's joint (the pose)
    root_pos: np.ndarray      # (3,) world position of the pelvis joint
    root_quat: np.ndarray     # (4,) world orientation of the pelvis, w x y z
    mesh_volume: float        # m^3 of the closed rest mesh
    vertex_segment: np.ndarray  # (V,) segment index of each vertex
    widened: list             # hinge axes whose (Euler) limit was widened to admit the pose (names)
    beyond: list              # joint axes the pose takes beyond the optimiser's own (axis-angle) limits

    @property
    def mass(self) -> float:
        return float(sum(s.mass for s in self.segments))

    def segments_of(self, vertex_ids) -> list[int]:
        """Segments holding at least 10% of these vertices (a body part's segments)."""
        seg = self.vertex_segment[np.asarray(vertex_ids)]
        counts = np.bincount(seg, minlength=len(self.segments))
        return [int(i) for i in np.nonzero(counts >= max(1, 0.1 * len(seg)))[0]]


def torque_limit(name: str, mass: float) -> float:
    base = name.split("_", 1)[1] if name.startswith(("left_", "right_")) else name
    return TORQUE_LIMITS[base] * mass / REFERENCE_MASS


def build_body(model, params: dict, density: float = DENSITY) -> PhysicsBody:
    """An articulated `PhysicsBody` of `model` (a `BodyModel`) posed by smplx-style `params` (one body)."""
    import torch
    from scipy.spatial import ConvexHull
    from scipy.spatial.transform import Rotation

    from interact.body.prior import joint_limits

    if model.num_joints <= NUM_BODY_JOINTS:
        raise InteractError(f"body model {model.name} has {model.num_joints} joints; the simulator needs the "
                            f"{NUM_BODY_JOINTS + 1} SMPL body joints")
    p = {k: torch.as_tensor(np.asarray(v), dtype=torch.float32).reshape(1, -1) for k, v in params.items()}
    with torch.no_grad():
        out = model(**p)
        betas = p.get("betas")
        shaped = model.shaped(betas, p.get("expression"))
    verts = out.vertices[0].double().numpy()
    joints = out.joints[0].double().numpy()
    R = out.rotations[0].double().numpy()
    local = out.rotmats[0].double().numpy()
    v_rest = shaped.v_rest[0].double().numpy()
    J_rest = shaped.J_rest[0].double().numpy()

    seg_of = segment_of_joint(model.parents)
    vertex_segment = seg_of[model.dominant_joint]
    masses = mass_properties(v_rest.astype(np.float32), np.asarray(model.faces), vertex_segment, density)
    limits = joint_limits().double().numpy()
    body_mass = sum(v[0] for k, v in masses.items() if k != "volume")

    segments, q0, widened, beyond = [], [], [], []
    for s, name in enumerate(SMPL_BODY_JOINTS):
        ids = np.nonzero(vertex_segment == s)[0]
        if len(ids) < 4:
            raise InteractError(f"body model {model.name}: joint {name} drives only {len(ids)} vertices; "
                                "its skinning weights cannot make a segment")
        pts = (verts[ids] - joints[s]) @ R[s]          # posed vertices in the joint's frame
        hull = pts[ConvexHull(pts).vertices]
        mass, com, inertia, volume = masses.get(s, (0.0, None, None, 0.0))
        if mass <= 0:
            raise InteractError(f"body model {model.name}: segment {name} encloses no volume; the mesh must be closed")
        parent = -1 if s == 0 else int(model.parents[s])
        lim = None
        if s > 0:
            angles = Rotation.from_matrix(local[s]).as_euler("XYZ")
            lim = limits[s - 1].copy()
            rotvec = Rotation.from_matrix(local[s]).as_rotvec()
            for a in range(3):
                if not lim[a, 0] <= angles[a] <= lim[a, 1]:
                    widened.append(f"{name}_{'xyz'[a]}")
                    lim[a] = (min(lim[a, 0], angles[a] - 1e-3), max(lim[a, 1], angles[a] + 1e-3))
                if not limits[s - 1, a, 0] - LIMIT_SLACK <= rotvec[a] <= limits[s - 1, a, 1] + LIMIT_SLACK:
                    beyond.append(f"{name}_{'xyz'[a]}")
            q0.append(angles)
        segments.append(Segment(
            name=name, joint=s, parent=parent,
            offset=J_rest[s] - (J_rest[parent] if parent >= 0 else 0.0), hull=hull,
            mass=mass, com=com - J_rest[s], inertia=inertia, volume=volume, limits=lim,
            torque=0.0 if s == 0 else torque_limit(name, body_mass)))
    quat = Rotation.from_matrix(R[0]).as_quat()  # x y z w
    return PhysicsBody(segments=segments, q0=np.asarray(q0), root_pos=joints[0],
                       root_quat=np.array([quat[3], quat[0], quat[1], quat[2]]),
                       mesh_volume=masses["volume"], vertex_segment=vertex_segment, widened=widened,
                       beyond=beyond)
