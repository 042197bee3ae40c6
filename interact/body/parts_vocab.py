"""Names of the body-part vertex groups every loaded model has (see `interact.body.parts`).

Sided parts exist as `left_X` and `right_X`; the plural group names cover both sides.
"""

SIDES = ("left", "right")
OTHER = {"left": "right", "right": "left"}   # a side -> the other side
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


# body parts that touch things alike: an explicit part and an affordance part of one family refer
# to the same contact ("hands on the keys" and play's "fingertips on keys").
FAMILIES = {
    "hand": ("hand", "palm", "fingers", "fingertips", "thumb", "wrist"),
    "arm": ("arm", "forearm", "elbow", "upper_arm", "shoulder"),
    "foot": ("foot", "sole", "heel", "toes"),
    "leg": ("leg", "thigh", "knee", "shin"),
    "seat": ("buttocks", "pelvis"),
    "back": ("back", "upper_back", "lower_back"),
    "front": ("chest", "belly"),
    "head": ("head", "face", "neck"),
}
FAMILY_OF = {b: fam for fam, bases in FAMILIES.items() for b in bases}

# base part -> the part it lies within (for "hands on the keys" taking play's "fingertips")
INSIDE = {
    "fingertips": "fingers", "fingers": "hand", "thumb": "hand", "palm": "hand", "wrist": "arm", "hand": "arm",
    "forearm": "arm", "upper_arm": "arm", "elbow": "arm", "sole": "foot", "heel": "foot", "toes": "foot",
    "thigh": "leg", "knee": "leg", "shin": "leg", "upper_back": "back", "lower_back": "back",
}
_PLURAL_OF = {base: plural for plural, base in PLURAL.items()}


def split_part(name: str) -> tuple[str, str, bool]:
    """A part name -> (base, side in {"left", "right", "both", "center"}, plural)."""
    for side in ("left", "right"):
        if name.startswith(side + "_"):
            return name[len(side) + 1:], side, False
    if name in PLURAL:
        return PLURAL[name], "both", True
    return name, "center", False


def make_part(base: str, side: str) -> str:
    """The part name of a base part on a side ("both" gives the plural group: hand -> hands)."""
    if base not in SIDED and base not in COMPOUND:
        return base
    name = _PLURAL_OF.get(base, base) if side == "both" else f"{side}_{base}"
    return name if name in PART_NAMES else _PLURAL_OF.get(base, base)


def family(name: str) -> str:
    """The family of a part name's base ("left_fingertips" -> "hand")."""
    base = split_part(name)[0]
    return FAMILY_OF.get(base, base)


def within(part: str, whole: str) -> bool:
    """Whether base part `part` is `whole` or inside it (fingertips within fingers within hand)."""
    while part:
        if part == whole:
            return True
        part = INSIDE.get(part, "")
    return False


def sides_of(side: str) -> set[str]:
    """{"left", "right"} for "both", else {side}."""
    return {"left", "right"} if side == "both" else {side}


def overlaps(a: str, b: str) -> bool:
    """Whether two part names share a family and a side ("hands" and "right_fingertips")."""
    (ba, sa, _), (bb, sb, _) = split_part(a), split_part(b)
    return FAMILY_OF.get(ba, ba) == FAMILY_OF.get(bb, bb) and bool(sides_of(sa) & sides_of(sb))
