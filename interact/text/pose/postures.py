"""Whole-body postures as data: conjunctions of posecodes and extra comparisons.

A row is (id, caption text, terms, exclusive group, limbs). A term is a posecode id (its clauses
join the conjunction) or a comparison (quantity, side, ">" | "<", threshold) on a quantity of
`features.QUANTITIES` (metres scale with the body). "{s}" is the row's side, "{o}" the other.
"""

from __future__ import annotations

LEGS = ("torso", "left_leg", "right_leg")
ARMS = ("left_arm", "right_arm")


def both(*ids: str) -> tuple[str, ...]:
    """Each id for the left then the right side: both("{}_knee_bent") -> left_..., right_..."""
    return tuple(i.format(s) for i in ids for s in ("left", "right"))


def per_side(*terms) -> tuple:
    """The terms for the left side, then for the right ("{x}" stands for the side)."""
    out = []
    for s in ("left", "right"):
        out += [t.replace("{x}", s) if isinstance(t, str) else (t[0], s, t[2], t[3]) for t in terms]
    return tuple(out)


_PELVIS_DOWN = ("pelvis_height", None, "<", 0.32)   # joints sit inside the body: lying on a side puts it ~0.2 m up

CENTRAL_POSTURES = (
    ("standing", "standing", ("torso_vertical", "pelvis_high"), "posture", ("torso",)),
    ("sitting", "sitting", (("torso_up", None, ">", 0.7),) + both("{}_thigh_horizontal") + both("{}_hip_right_angle")
     + both("{}_knee_bent"), "posture", LEGS),
    ("sitting_on_ground", "sitting on the ground", (("torso_up", None, ">", 0.6), "pelvis_on_ground")
     + both("{}_thigh_horizontal"), "posture", LEGS),
    ("kneeling", "kneeling", (("torso_up", None, ">", 0.75),) + both("{}_knee_on_ground") + both("{}_shin_horizontal"),
     "posture", LEGS),
    ("squatting", "squatting", (("torso_up", None, ">", 0.3), "pelvis_low") + per_side(
        ("knee_angle", "{x}", "<", 75.0), ("hip_angle", "{x}", "<", 85.0), "{x}_foot_on_ground", "{x}_knee_off_ground"),
     "posture", LEGS),
    ("lying_on_back", "lying on the back", ("torso_horizontal", "facing_up", _PELVIS_DOWN), "posture", LEGS),
    ("lying_on_front", "lying on the stomach", ("torso_horizontal", "facing_down", _PELVIS_DOWN), "posture", LEGS),
)

SIDED_POSTURES = (
    ("lying_on_{s}_side", "lying on the {s} side", ("torso_horizontal", _PELVIS_DOWN, ("side_down", "{s}", ">", 0.7)),
     "posture", LEGS),
    ("kneeling_on_{s}_knee", "kneeling on the {s} knee", (
        ("torso_up", None, ">", 0.75), "{s}_knee_on_ground", "{s}_shin_horizontal", "{o}_foot_on_ground",
        "{o}_knee_right_angle", "{o}_knee_off_ground", "{o}_thigh_horizontal"), "posture", LEGS),
    ("lunging_{s}", "lunging forward on the {s} leg", (
        ("torso_up", None, ">", 0.75), ("knee_angle", "{o}", ">", 130.0), "{s}_knee_right_angle", "{s}_foot_forward",
        "{o}_foot_back", "{s}_foot_on_ground", "{o}_knee_off_ground"), "posture", LEGS),
    ("{s}_leg_raised", "the {s} leg is raised", (("foot_height", "{s}", ">", 0.30), "{o}_foot_on_ground"),
     "{s}_leg_raise", ("{s}_leg",)),
    ("standing_on_{s}_leg", "standing on the {s} leg", (
        "torso_vertical", "pelvis_high", "{s}_foot_on_ground", "{s}_knee_straight", ("foot_height", "{o}", ">", 0.20)),
     "posture", ("torso", "{s}_leg")),
    ("{s}_arm_raised", "the {s} arm is raised above the head", ("{s}_hand_above_head", "{s}_arm_up"),
     "{s}_arm_pose", ("{s}_arm",)),
    ("pointing_{s}", "pointing forward with the {s} arm", ("{s}_arm_forward", "{s}_elbow_straight", "{s}_arm_horizontal"),
     "{s}_arm_pose", ("{s}_arm",)),
    ("side_lunge_{s}", "in a side lunge onto the {s} leg", (
        ("torso_up", None, ">", 0.6), ("feet_apart", None, ">", 0.85), ("knee_angle", "{s}", "<", 125.0),
        ("knee_angle", "{o}", ">", 150.0), "{s}_foot_on_ground", "{o}_foot_on_ground"), "posture", LEGS),
    ("{s}_leg_crossed", "the {s} leg is crossed over the {o}", (
        ("knee_over_other", "{s}", ">", 0.04), ("knees_apart", None, "<", 0.22)), "{s}_leg_cross", ("{s}_leg",)),
    ("{s}_hand_on_head", "the {s} hand rests on the head", (("wrist_to_crown", "{s}", "<", 0.16),),
     "{s}_arm_pose", ("{s}_arm",)),
)

TRAILING_POSTURES = (
    ("all_fours", "on all fours", ("torso_horizontal", "facing_down") + both("{}_hand_on_ground")
     + both("{}_knee_on_ground"), "posture", LEGS),
    ("bending_forward", "bending forward", ("torso_lean_forward", ("torso_up", None, "<", 0.8)) + per_side(
        ("hip_angle", "{x}", "<", 135.0), ("knee_angle", "{x}", ">", 140.0)), "posture_torso", ("torso",)),
    ("bowing", "bowing", (("torso_up", None, "<", 0.94), ("torso_up", None, ">", 0.45), ("torso_lean", None, ">", 0.3))
     + per_side(("knee_angle", "{x}", ">", 140.0)), "posture_torso", ("torso",)),
    ("deep_bow", "bowing deeply, the upper body level", (("torso_up", None, "<", 0.6), ("torso_up", None, ">", -0.25),
     ("torso_lean", None, ">", 0.75)) + per_side(("knee_angle", "{x}", ">", 140.0)), "posture_torso", ("torso",)),
    ("handstand", "in a handstand", (("torso_up", None, "<", -0.75),) + both("{}_hand_on_ground")
     + per_side(("foot_height", "{x}", ">", 1.0)), "posture", LEGS + ARMS),
    ("headstand", "in a headstand", (("torso_up", None, "<", -0.75), "head_on_ground")
     + per_side(("foot_height", "{x}", ">", 0.9)), "posture", LEGS),
    ("t_pose", "in a T-pose, arms straight out to the sides", both("{}_arm_sideways") + both("{}_arm_horizontal")
     + both("{}_elbow_straight"), "arms_pose", ARMS),
    ("arms_spread", "arms spread wide", ("hands_spread_wide",) + both("{}_hand_to_side"), "arms_pose", ARMS),
    ("arms_crossed", "arms crossed over the chest", per_side(
        ("wrist_to_other_elbow", "{x}", "<", 0.16), "{x}_hand_across", ("wrist_over_neck", "{x}", "<", 0.0),
        ("wrist_over_spine1", "{x}", ">", 0.0), ("wrist_ahead_of_chest", "{x}", ">", 0.05)), "arms_pose", ARMS),
    ("hands_on_hips", "hands on the hips", both("{}_hand_on_hip") + both("{}_elbow_bent"), "arms_pose", ARMS),
    ("arms_raised", "both arms raised above the head", both("{}_hand_above_head") + both("{}_arm_up"), "arms_pose", ARMS),
    ("arms_down", "arms hanging down by the sides", both("{}_arm_down"), "arms_pose", ARMS),
    ("hands_on_knees", "hands on the knees", both("{}_hand_on_knee"), "arms_pose", ARMS),
    ("hands_on_thighs", "hands on the thighs", both("{}_hand_on_thigh"), "arms_pose", ARMS),
    ("touching_toes", "touching the toes", both("{}_hand_near_foot"), "arms_pose", ARMS + ("torso",)),
)
