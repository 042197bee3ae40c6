"""BVH with the body model's own skeleton: every joint of the model, offsets from its rest
joints (shape included), the root's position and each joint's rotation per frame.

Frame: the world frame as `motion.npz` (metres, +Z up); the root joint's channels are the
pelvis's world position and the `global_orient` rotation, so a reader's forward kinematics
gives the model's posed joints. Rotations are intrinsic Z, Y, X Euler angles in degrees
(`Zrotation Yrotation Xrotation`: R = Rz Ry Rx), hand joints with the model's hand mean.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from scipy.spatial.transform import Rotation

from interact.errors import InteractError


def local_rotations(body, params: dict) -> np.ndarray:
    """(T, J, 3) axis-angle local rotations of every joint (hand means applied)."""
    T = len(params["transl"])
    batch = {k: torch.as_tensor(np.asarray(v), dtype=torch.float32) for k, v in params.items() if k != "transl"}
    with torch.no_grad():
        return body.full_pose(batch, T).numpy()


def rest_joints(body) -> np.ndarray:
    return body.shaped().J_rest[0].numpy().astype(np.float64)


def write_bvh(path, body, params: dict, fps: int) -> Path:
    rest = rest_joints(body)
    parents = np.asarray(body.parents)
    names = list(body.joint_names)
    children = {j: [c for c in range(len(parents)) if parents[c] == j] for j in range(len(parents))}
    lines = ["HIERARCHY"]

    def emit(j: int, depth: int) -> None:
        pad = "  " * depth
        off = np.zeros(3) if parents[j] < 0 else rest[j] - rest[parents[j]]
        kind = "ROOT" if parents[j] < 0 else "JOINT"
        lines.append(f"{pad}{kind} {names[j]}")
        lines.append(f"{pad}{{")
        lines.append(f"{pad}  OFFSET {off[0]:.6f} {off[1]:.6f} {off[2]:.6f}")
        if parents[j] < 0:
            lines.append(f"{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation")
        else:
            lines.append(f"{pad}  CHANNELS 3 Zrotation Yrotation Xrotation")
        if children[j]:
            for c in children[j]:
                emit(c, depth + 1)
        else:
            end = 0.5 * off if np.linalg.norm(off) > 1e-6 else np.array([0.0, 0.05, 0.0])
            lines.append(f"{pad}  End Site")
            lines.append(f"{pad}  {{")
            lines.append(f"{pad}    OFFSET {end[0]:.6f} {end[1]:.6f} {end[2]:.6f}")
            lines.append(f"{pad}  }}")
        lines.append(f"{pad}}}")

    order = []

    def visit(j):
        order.append(j)
        for c in children[j]:
            visit(c)

    root = int(np.where(parents < 0)[0][0])
    emit(root, 0)
    visit(root)
    rots = local_rotations(body, params)
    T = rots.shape[0]
    euler = Rotation.from_rotvec(rots.reshape(-1, 3)).as_euler("ZYX", degrees=True).reshape(T, -1, 3)
    pos = rest[root][None] + np.asarray(params["transl"], np.float64)
    lines += ["MOTION", f"Frames: {T}", f"Frame Time: {1.0 / fps:.8f}"]
    for t in range(T):
        vals = [*pos[t]] + [a for j in order for a in euler[t, j]]
        lines.append(" ".join(f"{v:.6f}" for v in vals))
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def read_bvh(path) -> dict:
    """Parse a BVH file: names, parents, offsets, per-frame channels; `positions` (T, J, 3) by
    forward kinematics (any rotation channel order)."""
    text = Path(path).read_text().split()
    if not text or text[0] != "HIERARCHY":
        raise InteractError(f"{path} is not a BVH file (no HIERARCHY)")
    names, parents, offsets, channels = [], [], [], []
    stack, i, current = [], 1, None
    while text[i] != "MOTION":
        tok = text[i]
        if tok in ("ROOT", "JOINT"):
            names.append(text[i + 1])
            parents.append(stack[-1] if stack else -1)
            offsets.append(None)
            channels.append([])
            current = len(names) - 1
            i += 2
        elif tok == "End":
            current = None
            i += 2
        elif tok == "{":
            stack.append(current)
            i += 1
        elif tok == "}":
            stack.pop()
            i += 1
        elif tok == "OFFSET":
            if current is not None:
                offsets[current] = np.array([float(x) for x in text[i + 1:i + 4]])
            i += 4
        elif tok == "CHANNELS":
            n = int(text[i + 1])
            channels[current] = text[i + 2:i + 2 + n]
            i += 2 + n
        else:
            raise InteractError(f"{path}: unexpected token {tok!r} in the BVH hierarchy")
    T = int(text[i + 2])
    dt = float(text[i + 5])
    values = np.array([float(x) for x in text[i + 6:]]).reshape(T, -1)
    parents = [p if p is not None else -1 for p in parents]
    J = len(names)
    positions = np.zeros((T, J, 3))
    world = [None] * J
    col = 0
    for j in range(J):
        ch = channels[j]
        v = values[:, col:col + len(ch)]
        col += len(ch)
        pos = np.tile(offsets[j], (T, 1))
        R = Rotation.identity(T)
        for c, name in enumerate(ch):
            if name.endswith("position"):
                pos[:, "XYZ".index(name[0])] = offsets[j]["XYZ".index(name[0])] + v[:, c]
            else:
                R = R * Rotation.from_euler(name[0].lower(), v[:, c:c + 1], degrees=True)
        if parents[j] < 0:
            world[j] = (R, pos)
            positions[:, j] = pos
        else:
            Rp, pp = world[parents[j]]
            p = pp + Rp.apply(pos)
            world[j] = (Rp * R, p)
            positions[:, j] = p
    return {"names": names, "parents": parents, "offsets": np.array(offsets), "channels": channels,
            "frame_time": dt, "positions": positions}
