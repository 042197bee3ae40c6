"""Joint names of the SMPL family, in the models' own order."""

from __future__ import annotations

SMPL_BODY_JOINTS = (
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
    "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar",
    "right_collar", "head", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_wrist", "right_wrist",
)  # the 22 joints every SMPL-family model starts with
SMPL_JOINT = {name: i for i, name in enumerate(SMPL_BODY_JOINTS)}  # name -> index, the same in every model
NUM_BODY_JOINTS = 21  # joints in `body_pose` (all but the pelvis)
JOINT_ROTATIONS = ("body_pose", "left_hand_pose", "right_hand_pose")   # the articulation: all but the root

_FINGERS = ("index", "middle", "pinky", "ring", "thumb")  # SMPL-H / MANO order
HAND_JOINTS = {
    side: tuple(f"{side}_{finger}{k}" for finger in _FINGERS for k in (1, 2, 3)) for side in ("left", "right")
}

JOINT_NAMES = {
    "smpl": SMPL_BODY_JOINTS + ("left_hand", "right_hand"),
    "smplh": SMPL_BODY_JOINTS + HAND_JOINTS["left"] + HAND_JOINTS["right"],
    "smplx": SMPL_BODY_JOINTS + ("jaw", "left_eye_smplhf", "right_eye_smplhf") + HAND_JOINTS["left"] + HAND_JOINTS["right"],
}
KIND_BY_NUM_JOINTS = {len(names): kind for kind, names in JOINT_NAMES.items()}  # 24, 52, 55

# Pose parameters per kind: (name, number of joints), in the order they stack into the full pose.
POSE_LAYOUT = {
    "smpl": (("global_orient", 1), ("body_pose", 23)),
    "smplh": (("global_orient", 1), ("body_pose", 21), ("left_hand_pose", 15), ("right_hand_pose", 15)),
    "smplx": (
        ("global_orient", 1), ("body_pose", 21), ("jaw_pose", 1), ("leye_pose", 1), ("reye_pose", 1),
        ("left_hand_pose", 15), ("right_hand_pose", 15),
    ),
}
