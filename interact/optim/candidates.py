"""Initial candidates: placements sampled from the requested contacts' object parts, orientations
facing what the hands must reach (or the object's usual facing), and seed postures.

World placement of a body: `R = Rz(yaw) @ Rx(+90 deg)` turns SMPL's +Y-up frame to +Z up with the
body facing world -Y at yaw 0; forward at yaw psi is (sin psi, -cos psi, 0). Lying bodies use
`Rz(yaw)` alone (face up, head toward Rz(yaw) +Y).
"""

from __future__ import annotations

import math

import numpy as np
import torch

from interact.body.prior import relaxed_hand, seed_pose
from interact.body.rotations import matrix_to_rot6d, rotation_about
from interact.body.parts_vocab import base_name
from interact.optim.problem import HAND_PARTS

BACK_PARTS = ("back", "upper_back", "lower_back", "buttocks")   # what leans back against a wall or backrest


def yaw_facing(direction: np.ndarray) -> float:
    """Yaw that makes an upright body face the horizontal `direction`."""
    return math.atan2(direction[0], -direction[1])


def world_rotation(yaw: float, lying: bool, prone: bool = False, device="cpu") -> torch.Tensor:
    """Upright: Rz(yaw) Rx(90). Lying face up: Rz(yaw). Face down: Rz(yaw) Ry(180)."""
    R = rotation_about("z", yaw, device=device)
    if lying:
        return R @ rotation_about("y", math.pi, device=device) if prone else R
    return R @ rotation_about("x", math.pi / 2, device=device)


def _facing(problem, support_xy: np.ndarray) -> np.ndarray | None:
    """Direction the body should face: toward the parts the hands must reach, else the support
    object's usual facing, else None (free)."""
    leaning = [t for t in problem.targets if t.relation.kind == "against"]
    backs = [t for t in leaning if base_name(t.body_part) in BACK_PARTS]
    if backs:  # back against a wall or backrest: face away from it
        obj = problem.scene.owner(backs[0].object_part)
        if obj.type == "wall" or problem.support_on_floor:
            f = np.asarray(obj.front, dtype=float)
            return f / max(np.linalg.norm(f), 1e-6)
    reach = [t for t in problem.targets if base_name(t.body_part) in HAND_PARTS
             and (problem.support is None or t.object_part != problem.support.object_part)]
    if reach:
        c = np.mean([t.centroid for t in reach], axis=0)
        d = c[:2] - support_xy
        if np.linalg.norm(d) > 0.05:
            return np.array([d[0], d[1], 0.0]) / np.linalg.norm(d)
    s = problem.support
    if s is not None:
        obj = problem.scene.owner(s.object_part)
        if obj.type != "floor":
            f = np.asarray(obj.facing, dtype=float)
            if np.linalg.norm(f[:2]) > 1e-6:
                return f / np.linalg.norm(f)
    return None


def _support_points(problem, rng, n: int) -> tuple[np.ndarray, float]:
    """(n, 2) xy positions for the body's support and the support surface height."""
    s = problem.support
    reach = [t for t in problem.targets if base_name(t.body_part) in HAND_PARTS or t.relation.kind == "against"]
    if problem.support_on_floor:
        z = problem.scene.floor_height or 0.0
        if reach:  # stand in front of what the hands must reach (or the back lean against)
            t = reach[0]
            obj = problem.scene.owner(t.object_part)
            front = np.asarray(obj.front, dtype=float)[:2]
            front = front / max(np.linalg.norm(front), 1e-6)
            half = 0.5 * (t.bounds[1, :2] - t.bounds[0, :2])
            gap = 0.12 if base_name(t.body_part) in BACK_PARTS else 0.35
            dist = abs(front @ half) + gap
            side = np.array([-front[1], front[0]])
            width = abs(side @ half)
            # spots along the part's face, kept where a standing body has room (other objects)
            spots = t.centroid[:2] + front * dist + np.outer(np.linspace(-width, width, 41), side)
            room = _clearance(problem, spots, exclude=obj.name, z=z)
            good = spots[room >= min(0.2, room.max())]
            centre_spot = spots[np.argmin(np.abs(np.linspace(-1, 1, 41)))]
            base = good[np.argmin(np.linalg.norm(good - centre_spot, axis=1))]
        else:
            others = [o for o in problem.scene.objects if o.type not in ("floor", "wall")]
            base = np.zeros(2) if not others else _free_spot(problem)
        return base + rng.normal(scale=0.08, size=(n, 2)), z
    lo, hi = s.bounds[0], s.bounds[1]
    centre = 0.5 * (lo + hi)
    span = 0.5 * (hi - lo)
    xy = centre[:2] + rng.uniform(-0.35, 0.35, size=(n, 2)) * span[:2]
    feet_down = any(t.object_part == "floor.surface" and base_name(t.body_part) in ("sole", "foot")
                    for t in problem.targets)
    if base_name(s.body_part) == "buttocks" and feet_down:  # feet on the floor: sit near the front edge
        f = np.asarray(problem.scene.owner(s.object_part).facing, dtype=float)[:2]
        if np.linalg.norm(f) > 1e-6:
            f = f / np.linalg.norm(f)
            edge = max(abs(f @ span[:2]) - 0.15, 0.0)
            along = (xy - centre[:2]) @ f              # keep the sideways spread, move toward the edge
            xy = xy + np.outer(edge - along, f)
    top = s.top if s.top is not None else hi[2]
    return xy, top


def _clearance(problem, xy: np.ndarray, exclude: str, z: float) -> np.ndarray:
    """Free space (metres) around a standing body at floor points `xy`: the smallest distance to
    any object but `exclude`, the floor and walls, at shin, hip and chest height."""
    heights = (0.3, 0.9, 1.3)
    pts = np.concatenate([np.column_stack([xy, np.full(len(xy), z + h)]) for h in heights])
    room = np.full(len(pts), 10.0)
    for o in problem.scene.objects:
        if o.name != exclude and o.type not in ("floor", "wall"):
            room = np.minimum(room, problem.scene.part_sdf(o.name, pts))
    return room.reshape(len(heights), -1).min(0)


def _free_spot(problem) -> np.ndarray:
    """A floor point away from the scene's objects (for prompts with no object interaction)."""
    b = problem.scene.bounds
    grid = np.stack(np.meshgrid(np.linspace(b[0, 0] - 1, b[1, 0] + 1, 15),
                                np.linspace(b[0, 1] - 1, b[1, 1] + 1, 15)), -1).reshape(-1, 2)
    pts = np.concatenate([grid, np.full((len(grid), 1), 0.9)], 1)
    d = problem.scene.sdf(pts)
    return grid[int(np.argmax(np.minimum(d, 1.0) - 0.05 * np.linalg.norm(grid - grid.mean(0), axis=1)))]


def initial_candidates(problem, n: int, seed: int) -> dict[str, torch.Tensor]:
    """n candidates: transl (n,3), orient6d (n,6), body_pose (n,63), hands (n,90) and the seed
    pose each is regularised toward."""
    rng = np.random.default_rng(seed)
    dev = problem.device
    posture = problem.posture
    lying = posture == "lying"
    xy, z_support = _support_points(problem, rng, n)
    on_floor = problem.support is not None and problem.support_on_floor
    base_pose = seed_pose("sitting_floor" if posture == "sitting" and on_floor else posture, dev)
    seeds = base_pose[None].repeat(n, 1)
    seeds[1:] += torch.as_tensor(rng.normal(scale=0.08, size=(n - 1, 63)), dtype=torch.float32, device=dev)
    facing = _facing(problem, xy.mean(0))
    yaws = []
    for i in range(n):
        if lying:
            s = problem.support
            ext = s.bounds[1, :2] - s.bounds[0, :2] if s is not None else np.array([0.0, 1.0])
            along = 0.0 if ext[1] >= ext[0] else math.pi / 2   # head along the long side
            yaws.append(along + (math.pi if i % 2 else 0.0) + rng.normal(scale=0.05))
        elif facing is not None:
            yaws.append(yaw_facing(facing) + rng.normal(scale=0.15))
        else:
            yaws.append(2 * math.pi * i / n + rng.normal(scale=0.05))
    R = torch.stack([world_rotation(y, lying, problem.prone, dev) for y in yaws])
    body = problem.body
    hands = None
    if body.kind != "smpl":
        hands = torch.cat([relaxed_hand(side="left", device=dev), relaxed_hand(side="right", device=dev)])[None].repeat(n, 1)
    # Place: run the seed bodies at the origin, then move their support part onto the target.
    with torch.no_grad():
        verts = pose_bodies(body.shaped(), R, seeds, hands, torch.zeros(n, 3, device=dev)).vertices
        s = problem.support
        ids = s.vertex_ids if s is not None else problem.sole_ids
        part = verts[:, torch.as_tensor(ids, device=dev)]
        low = (verts if s is None else part)[..., 2].min(1).values
        centre_xy = part[..., :2].mean(1)
    transl = torch.zeros(n, 3, device=dev)
    transl[:, :2] = torch.as_tensor(xy, dtype=torch.float32, device=dev) - centre_xy
    transl[:, 2] = z_support - low + 0.01
    params = {"transl": transl, "orient6d": matrix_to_rot6d(R), "body_pose": seeds.clone()}
    if hands is not None:
        params["hands"] = hands.clone()
    return params, seeds, hands


BODY_JOINTS = 22   # the root and the 21 joints of `body_pose`; the model's other joints follow them


def pose_bodies(shaped, R_root: torch.Tensor, body_pose: torch.Tensor, hands: torch.Tensor | None,
                transl: torch.Tensor, still: torch.Tensor | None = None):
    """Pose a batch with a world root rotation matrix (the optimiser's 6D-parameterised root).
    `still`: the (B, J - BODY_JOINTS, 3, 3) rotations of the joints after the body's, when they
    do not move (`still_rotations`), so only the body's are converted each time."""
    from interact.body.rotations import axis_angle_to_matrix

    if still is not None:
        rot = axis_angle_to_matrix(body_pose.reshape(body_pose.shape[0], BODY_JOINTS - 1, 3))
        return shaped.pose_rotmats(torch.cat([R_root[:, None], rot, still], 1), transl)
    model = shaped.model
    B = body_pose.shape[0]
    p = {"body_pose": body_pose}
    if hands is not None:
        p["left_hand_pose"], p["right_hand_pose"] = hands[:, :45], hands[:, 45:]
    rot = axis_angle_to_matrix(model.full_pose(p, B))
    rot = torch.cat([R_root[:, None], rot[:, 1:]], 1)
    return shaped.pose_rotmats(rot, transl)


def still_rotations(model, body_pose: torch.Tensor, hands: torch.Tensor | None) -> torch.Tensor | None:
    """The rotations of the joints after the body's (fingers, jaw, eyes) for `pose_bodies`, when
    `body_pose` holds the body's 21 joints alone (None otherwise)."""
    from interact.body.rotations import axis_angle_to_matrix

    if body_pose.shape[1] != 3 * (BODY_JOINTS - 1) or model.num_joints <= BODY_JOINTS:
        return None
    p = {"body_pose": body_pose.detach()}
    if hands is not None:
        p["left_hand_pose"], p["right_hand_pose"] = hands[:, :45].detach(), hands[:, 45:].detach()
    with torch.no_grad():
        return axis_angle_to_matrix(model.full_pose(p, body_pose.shape[0]))[:, BODY_JOINTS:]
