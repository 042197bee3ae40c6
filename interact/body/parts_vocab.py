"""Names of the body-part vertex groups every loaded model has (see `interact.body.parts`).

Sided parts exist as `left_X` and `right_X`; the plural group names cover both sides.
"""

SIDED = (
    "hand", "palm", "fingers", "fingertips", "thumb", "wrist", "forearm", "elbow", "upper_arm",
    "shoulder", "thigh", "knee", "shin", "foot", "sole", "heel", "toes",
)
CENTRAL = ("head", "face", "neck", "chest", "belly", "back", "upper_back", "lower_back", "pelvis", "buttocks")
PLURAL = {
    "hands": "hand", "palms": "palm", "fingers": "fingers", "fingertips": "fingertips",
    "thumbs": "thumb", "wrists": "wrist", "forearms": "forearm", "elbows": "elbow",
    "upper_arms": "upper_arm", "arms": "arm", "shoulders": "shoulder", "thighs": "thigh",
    "knees": "knee", "shins": "shin", "legs": "leg", "feet": "foot", "soles": "sole",
    "heels": "heel", "toes": "toes",
}
# Sided compound groups: an arm is upper_arm+forearm+hand, a leg thigh+shin+foot.
COMPOUND = {"arm": ("upper_arm", "elbow", "forearm", "wrist", "hand"), "leg": ("thigh", "knee", "shin", "foot")}

PART_NAMES = tuple(
    list(CENTRAL)
    + [f"{s}_{p}" for p in SIDED + tuple(COMPOUND) for s in ("left", "right")]
    + sorted(PLURAL)
)


def sided(body_part: str) -> list[str]:
    """A plural group name -> the sided part names that must each make contact ("hands" ->
    left_hand, right_hand); any other name -> itself."""
    if body_part in PLURAL:
        single = PLURAL[body_part]
        return [f"left_{single}", f"right_{single}"]
    return [body_part]


def base_name(part: str) -> str:
    """`left_hand` -> `hand`; an unsided name is its own base."""
    return part.split("_", 1)[1] if part.startswith(("left_", "right_")) else part
