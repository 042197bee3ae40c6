"""Body-part vertex groups (hands, fingertips, soles, buttocks, back...) for ANY loaded model.

Groups come from the skinning weights (which joint drives a vertex) and the rest-pose geometry
(normals, heights, distances to joints, scaled by stature), never from a table of vertex ids tied
to one topology. The names are `interact.body.parts_vocab.PART_NAMES`.
"""

from __future__ import annotations

import numpy as np

from interact.body.parts_vocab import COMPOUND, PLURAL

FORWARD, UP = 2, 1  # SMPL frame: +Z forward, +Y up, +X the body's left


def _vertex_normals(v: np.ndarray, faces: np.ndarray) -> np.ndarray:
    fn = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]])
    n = np.zeros_like(v)
    for k in range(3):
        np.add.at(n, faces[:, k], fn)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def body_parts(model) -> dict[str, np.ndarray]:
    """Vertex-id groups for `model` (a `BodyModel`) in its rest pose at zero shape."""
    v = model.data.v_template.astype(np.float64)
    J = model.data.J_regressor.astype(np.float64) @ v
    names = list(model.joint_names)
    idx = {n: i for i, n in enumerate(names)}
    normals = _vertex_normals(v, model.faces)
    dominant = model.dominant_joint
    scale = (v[:, UP].max() - v[:, UP].min()) / 1.7
    fwd, up = normals[:, FORWARD], normals[:, UP]

    def driven_by(*joint_names) -> np.ndarray:
        ids = [idx[n] for n in joint_names if n in idx]
        return np.isin(dominant, ids)

    def near(joint: str, radius: float) -> np.ndarray:
        return np.linalg.norm(v - J[idx[joint]], axis=1) < radius * scale

    parts: dict[str, np.ndarray] = {}
    head = driven_by("head", "jaw", "left_eye_smplhf", "right_eye_smplhf")
    parts["head"] = head
    parts["face"] = head & (fwd > 0.3) & (v[:, FORWARD] > J[idx["head"], FORWARD])
    parts["neck"] = driven_by("neck")
    torso = driven_by("spine1", "spine2", "spine3")
    mid = J[idx["spine2"], UP]
    parts["chest"] = torso & (fwd > 0.3) & (v[:, UP] >= mid)
    parts["belly"] = torso & (fwd > 0.3) & (v[:, UP] < mid)
    back = (torso | driven_by("pelvis")) & (fwd < -0.3) & (v[:, UP] > J[idx["pelvis"], UP])
    parts["back"] = back
    parts["upper_back"] = back & (v[:, UP] >= mid)
    parts["lower_back"] = back & (v[:, UP] < mid)
    parts["pelvis"] = driven_by("pelvis")
    hip_y = 0.5 * (J[idx["left_hip"], UP] + J[idx["right_hip"], UP])
    parts["buttocks"] = (
        driven_by("pelvis", "left_hip", "right_hip") & (fwd < -0.3)
        & (v[:, UP] > hip_y - 0.15 * scale) & (v[:, UP] < J[idx["pelvis"], UP] + 0.03 * scale)
    )

    has_fingers = "left_index1" in idx
    for side in ("left", "right"):
        s = lambda n: f"{side}_{n}"  # noqa: E731
        parts[s("thigh")] = driven_by(s("hip"))
        parts[s("knee")] = near(s("knee"), 0.07)
        parts[s("shin")] = driven_by(s("knee"))
        foot = driven_by(s("ankle"), s("foot"))
        parts[s("foot")] = foot
        foot_low = v[foot, UP].min() if foot.any() else J[idx[s("ankle")], UP]
        sole = foot & (up < -0.5) & (v[:, UP] < foot_low + 0.03 * scale)
        parts[s("sole")] = sole
        parts[s("heel")] = foot & (v[:, UP] < J[idx[s("ankle")], UP]) & (v[:, FORWARD] < J[idx[s("ankle")], FORWARD])
        parts[s("toes")] = driven_by(s("foot"))
        parts[s("shoulder")] = driven_by(s("collar")) | near(s("shoulder"), 0.06)
        parts[s("upper_arm")] = driven_by(s("shoulder"))
        parts[s("elbow")] = near(s("elbow"), 0.05)
        parts[s("forearm")] = driven_by(s("elbow"))
        parts[s("wrist")] = near(s("wrist"), 0.04)
        finger_joints = [n for n in names if n.startswith(f"{side}_") and n[len(side) + 1:-1] in
                         ("index", "middle", "ring", "pinky", "thumb")]
        hand = driven_by(s("wrist"), s("hand"), *finger_joints)
        parts[s("hand")] = hand
        axis = J[idx[s("wrist")]] - J[idx[s("elbow")]]
        axis /= np.linalg.norm(axis)
        along = (v - J[idx[s("wrist")]]) @ axis  # distance past the wrist along the forearm
        if has_fingers:
            parts[s("fingers")] = driven_by(*finger_joints)
            parts[s("thumb")] = driven_by(*[n for n in finger_joints if "thumb" in n])
            tips = np.zeros(len(v), dtype=bool)
            for finger in ("index", "middle", "ring", "pinky", "thumb"):
                j2, j3 = idx[s(f"{finger}2")], idx[s(f"{finger}3")]
                d = J[j3] - J[j2]
                d /= np.linalg.norm(d)
                on3 = dominant == j3
                proj = (v - J[j3]) @ d
                if on3.any():
                    tips |= on3 & (proj > 0.5 * proj[on3].max())
            parts[s("fingertips")] = tips
        else:  # SMPL: one hand joint; fingers are the hand's far part, tips its end
            reach = along[hand].max() if hand.any() else 0.0
            parts[s("fingers")] = hand & (along > 0.45 * reach)
            parts[s("fingertips")] = hand & (along > reach - 0.025 * scale)
            parts[s("thumb")] = hand & (v[:, FORWARD] > J[idx[s("wrist")], FORWARD] + 0.02 * scale) & (along > 0.1 * reach)
        parts[s("palm")] = hand & (up < -0.5) & ~parts[s("fingers")]

    for side in ("left", "right"):
        for compound, members in COMPOUND.items():
            parts[f"{side}_{compound}"] = np.any([parts[f"{side}_{m}"] for m in members], axis=0)
    for plural, single in PLURAL.items():
        parts[plural] = parts[f"left_{single}"] | parts[f"right_{single}"]

    out = {}
    for name, mask in parts.items():
        ids = np.nonzero(mask)[0]
        if len(ids) == 0:  # odd topology: fall back to the vertices nearest the part's joint
            ids = _nearest_to_joint(name, v, J, idx)
        out[name] = ids.astype(np.int64)
    return out


def _nearest_to_joint(name: str, v: np.ndarray, J: np.ndarray, idx: dict) -> np.ndarray:
    side = name.split("_")[0] if name.split("_")[0] in ("left", "right") else None
    base = name[len(side) + 1:] if side else name
    joint_for = {"fingertips": "wrist", "fingers": "wrist", "thumb": "wrist", "palm": "wrist", "hand": "wrist",
                 "sole": "ankle", "heel": "ankle", "toes": "foot", "buttocks": "pelvis", "face": "head"}
    joint = joint_for.get(base, base)
    key = f"{side}_{joint}" if side else joint
    if key not in idx:
        key = "pelvis"
    return np.argsort(np.linalg.norm(v - J[idx[key]], axis=1))[:20]

