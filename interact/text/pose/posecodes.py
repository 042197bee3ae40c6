"""Posecodes: smooth, differentiable facts about a pose, computed from its joints (after PoseScript).

Each posecode is a row of a table: a quantity of the pose (`features.QUANTITIES`) and one or two
comparisons with thresholds (metres scale with the body). Whole-body postures (`postures.py`)
are rows too: conjunctions of posecodes and extra comparisons. A posecode's clauses are logits;
its soft truth is the product of their sigmoids, its loss the sum of their softplus(-logit)
(log-barrier, zero gradient once comfortably true).

    truth(joints)                  -> (B, N) soft truths in [0, 1], columns in `IDS` order
    evaluate(joints, ids)          -> {id: PosecodeValue(value, truth, loss)}
    POSECODES[id]                  -> Posecode(id, kind, side, group, text, terms, limbs)

To add a posecode, add a row to `ELEMENTARY` (or `postures.POSTURES`); a new measurement goes
into `features.QUANTITIES`.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F

from interact.text.pose.features import OTHER, SIDES, Features, quantity, threshold

# (id, kind, exclusive group, caption text, limb, quantity, comparisons). "{s}" rows exist for
# each side ("{o}" is the other side); a comparison is (">" or "<", threshold).
SIDED_ROWS = (
    # joint angles
    ("{s}_knee_straight", "angle", "{s}_knee_angle", "the {s} leg is straight", "{s}_leg", "knee_angle", ((">", 155.0),)),
    ("{s}_knee_bent", "angle", "{s}_knee_angle", "the {s} knee is bent", "{s}_leg", "knee_angle", (("<", 135.0),)),
    ("{s}_knee_right_angle", "angle", "{s}_knee_angle", "the {s} knee is bent at a right angle", "{s}_leg", "knee_angle",
     ((">", 70.0), ("<", 110.0))),
    ("{s}_knee_fully_bent", "angle", "{s}_knee_angle", "the {s} knee is fully bent", "{s}_leg", "knee_angle", (("<", 60.0),)),
    ("{s}_elbow_straight", "angle", "{s}_elbow_angle", "the {s} arm is straight", "{s}_arm", "elbow_angle", ((">", 155.0),)),
    ("{s}_elbow_bent", "angle", "{s}_elbow_angle", "the {s} elbow is bent", "{s}_arm", "elbow_angle", (("<", 135.0),)),
    ("{s}_elbow_right_angle", "angle", "{s}_elbow_angle", "the {s} elbow is bent at a right angle", "{s}_arm", "elbow_angle",
     ((">", 70.0), ("<", 110.0))),
    ("{s}_hip_straight", "angle", "{s}_hip_angle", "the {s} hip is straight", "{s}_leg", "hip_angle", ((">", 155.0),)),
    ("{s}_hip_bent", "angle", "{s}_hip_angle", "the {s} hip is flexed", "{s}_leg", "hip_angle", (("<", 135.0),)),
    ("{s}_hip_right_angle", "angle", "{s}_hip_angle", "the {s} thigh is at a right angle to the torso", "{s}_leg",
     "hip_angle", ((">", 65.0), ("<", 115.0))),
    # where the hand is
    ("{s}_hand_above_head", "position", "{s}_hand_height", "the {s} hand is above the head", "{s}_arm", "wrist_over_head",
     ((">", 0.08),)),
    ("{s}_hand_shoulder_height", "position", "{s}_hand_height", "the {s} hand is at shoulder height", "{s}_arm",
     "wrist_over_shoulder", ((">", -0.12), ("<", 0.12))),
    ("{s}_hand_low", "position", "{s}_hand_height", "the {s} hand is down low, below the hips", "{s}_arm",
     "wrist_over_pelvis", (("<", -0.05),)),
    ("{s}_hand_in_front", "position", "{s}_hand_depth", "the {s} hand is in front of the body", "{s}_arm",
     "wrist_ahead_of_chest", ((">", 0.30),)),
    ("{s}_hand_behind", "position", "{s}_hand_depth", "the {s} hand is behind the back", "{s}_arm", "wrist_ahead_of_belly",
     (("<", -0.10),)),
    ("{s}_hand_to_side", "position", "{s}_hand_lateral", "the {s} hand is out to the side", "{s}_arm", "wrist_outward",
     ((">", 0.35),)),
    ("{s}_hand_across", "position", "{s}_hand_lateral", "the {s} hand crosses to the {o} side of the body", "{s}_arm",
     "wrist_across", (("<", -0.05),)),
    ("{s}_hand_near_face", "position", "{s}_hand_place", "the {s} hand is near the face", "{s}_arm", "wrist_to_head",
     (("<", 0.20),)),
    ("{s}_hand_on_hip", "position", "{s}_hand_place", "the {s} hand is on the hip", "{s}_arm", "wrist_to_hip", (("<", 0.12),)),
    ("{s}_hand_on_knee", "position", "{s}_hand_place", "the {s} hand is on the {s} knee", "{s}_arm", "wrist_to_knee",
     (("<", 0.14),)),
    ("{s}_hand_on_thigh", "position", "{s}_hand_place", "the {s} hand is on the {s} thigh", "{s}_arm", "wrist_to_thigh",
     (("<", 0.14),)),
    ("{s}_hand_near_foot", "position", "{s}_hand_place", "the {s} hand touches the {s} foot", "{s}_arm", "wrist_to_ankle",
     (("<", 0.25),)),
    ("{s}_hand_at_chest", "position", "{s}_hand_place", "the {s} hand is in front of the chest", "{s}_arm",
     "wrist_to_chest_front", (("<", 0.12),)),
    # arm directions
    ("{s}_arm_up", "orientation", "{s}_arm_dir", "the {s} arm points up", "{s}_arm", "arm_up", ((">", 0.75),)),
    ("{s}_arm_down", "orientation", "{s}_arm_dir", "the {s} arm hangs down", "{s}_arm", "arm_up", (("<", -0.8),)),
    ("{s}_arm_horizontal", "orientation", "{s}_arm_elev", "the {s} arm is horizontal", "{s}_arm", "arm_up",
     ((">", -0.3), ("<", 0.3))),
    ("{s}_arm_forward", "orientation", "{s}_arm_dir", "the {s} arm points forward", "{s}_arm", "arm_forward", ((">", 0.8),)),
    ("{s}_arm_sideways", "orientation", "{s}_arm_dir", "the {s} arm is stretched out to the side", "{s}_arm", "arm_outward",
     ((">", 0.8),)),
    # leg directions and positions
    ("{s}_thigh_horizontal", "orientation", "{s}_thigh_dir", "the {s} thigh is horizontal", "{s}_leg", "thigh_up",
     ((">", -0.35), ("<", 0.35))),
    ("{s}_thigh_vertical", "orientation", "{s}_thigh_dir", "the {s} thigh is vertical", "{s}_leg", "thigh_up", (("<", -0.85),)),
    ("{s}_shin_vertical", "orientation", "{s}_shin_dir", "the {s} shin is vertical", "{s}_leg", "shin_up", (("<", -0.85),)),
    ("{s}_shin_horizontal", "orientation", "{s}_shin_dir", "the {s} shin is horizontal", "{s}_leg", "shin_up",
     ((">", -0.4), ("<", 0.4))),
    ("{s}_foot_raised", "position", "{s}_foot_height", "the {s} foot is raised off the ground", "{s}_leg", "foot_height",
     ((">", 0.15),)),
    ("{s}_knee_raised", "position", "{s}_knee_height", "the {s} knee is raised to hip height", "{s}_leg", "knee_over_hip",
     ((">", -0.12),)),
    ("{s}_foot_forward", "position", "{s}_foot_depth", "the {s} foot is in front", "{s}_leg", "ankle_ahead", ((">", 0.25),)),
    ("{s}_foot_back", "position", "{s}_foot_depth", "the {s} foot is behind", "{s}_leg", "ankle_ahead", (("<", -0.20),)),
    # ground contact
    ("{s}_foot_on_ground", "contact", "{s}_foot_ground", "the {s} foot is on the ground", "{s}_leg", "foot_height",
     (("<", 0.10),)),
    ("{s}_knee_on_ground", "contact", "{s}_knee_ground", "the {s} knee is on the ground", "{s}_leg", "knee_height",
     (("<", 0.14),)),
    ("{s}_hand_on_ground", "contact", "{s}_hand_ground", "the {s} hand is on the ground", "{s}_arm", "wrist_height",
     (("<", 0.10),)),
    ("{s}_knee_off_ground", "contact", "{s}_knee_ground", "the {s} knee is off the ground", "{s}_leg", "knee_height",
     ((">", 0.25),)),
)

# two-sided and central rows: (id, kind, side, group, text, limb, quantity, comparisons)
CENTRAL_ROWS = (
    ("hands_together", "distance", "both", "hands_dist", "the hands are together", None, "hands_apart", (("<", 0.15),)),
    ("hands_shoulder_width", "distance", "both", "hands_dist", "the hands are shoulder-width apart", None, "hands_apart",
     ((">", 0.28), ("<", 0.5))),
    ("hands_spread_wide", "distance", "both", "hands_dist", "the hands are spread wide apart", None, "hands_apart",
     ((">", 1.1),)),
    ("hands_wide", "distance", "both", "hands_dist", "the hands are held wide apart", None, "hands_apart",
     ((">", 0.6),)),
    ("feet_together", "distance", "both", "feet_dist", "the feet are together", None, "feet_apart", (("<", 0.14),)),
    ("feet_shoulder_width", "distance", "both", "feet_dist", "the feet are shoulder-width apart", None, "feet_apart",
     ((">", 0.26), ("<", 0.48))),
    ("feet_wide_apart", "distance", "both", "feet_dist", "the feet are wide apart", None, "feet_apart", ((">", 0.6),)),
    ("knees_together", "distance", "both", "knees_dist", "the knees are together", None, "knees_apart", (("<", 0.12),)),
    ("knees_apart", "distance", "both", "knees_dist", "the knees are apart", None, "knees_apart", ((">", 0.42),)),
    ("torso_vertical", "orientation", None, "torso_dir", "the torso is upright", "torso", "torso_up", ((">", 0.88),)),
    ("torso_horizontal", "orientation", None, "torso_dir", "the torso is horizontal", "torso", "torso_up",
     ((">", -0.4), ("<", 0.4))),
    ("torso_lean_forward", "orientation", None, "torso_lean", "the torso leans forward", "torso", "torso_lean", ((">", 0.5),)),
    ("torso_lean_back", "orientation", None, "torso_lean", "the torso leans back", "torso", "torso_lean", (("<", -0.3),)),
    ("facing_up", "orientation", None, "facing", "the chest faces up", "torso", "chest_up", ((">", 0.7),)),
    ("facing_down", "orientation", None, "facing", "the chest faces down", "torso", "chest_up", (("<", -0.7),)),
    ("head_upright", "orientation", None, "head_dir", "the head is upright", "head", "head_up", ((">", 0.9),)),
    ("pelvis_on_ground", "contact", None, "pelvis_ground", "the buttocks are on the ground", "torso", "pelvis_height",
     (("<", 0.14),)),
    ("head_on_ground", "contact", None, "head_ground", "the head is on the ground", "torso", "head_height", (("<", 0.15),)),
    ("pelvis_high", "position", None, "pelvis_height", "the hips are high", "torso", "pelvis_height", ((">", 0.80),)),
    ("pelvis_low", "position", None, "pelvis_height", "the hips are low", "torso", "pelvis_height", (("<", 0.55),)),
)


@dataclass(frozen=True)
class Posecode:
    """One fact about a pose. `group`: posecodes sharing a group (and side) exclude each other.
    `terms`: posecode ids whose clauses it includes, and comparisons (quantity, side, op, threshold)."""

    id: str
    kind: str  # angle | distance | position | orientation | contact | posture
    side: str | None
    group: str | None
    text: str  # canonical caption phrase
    terms: tuple
    limbs: tuple[str, ...] = ()


@dataclass
class PosecodeValue:
    value: torch.Tensor  # (B,) the measured quantity (degrees, metres, cosine, or the truth itself)
    truth: torch.Tensor  # (B,) soft truth in [0, 1]
    loss: torch.Tensor  # (B,) sum of softplus(-logit) over clauses; 0 when clearly true


def _fill(text: str | None, side: str | None) -> str | None:
    return text if text is None or side is None else text.format(s=side, o=OTHER[side])


def _build() -> dict[str, Posecode]:
    from interact.text.pose.postures import CENTRAL_POSTURES, SIDED_POSTURES, TRAILING_POSTURES

    out: dict[str, Posecode] = {}

    def add(code: Posecode) -> None:
        out[code.id] = code

    def elementary(id, kind, side, group, text, limb, q, comps, s=None):
        terms = tuple((q, s, op, t) for op, t in comps)
        add(Posecode(_fill(id, s), kind, side, _fill(group, s), _fill(text, s), terms, (_fill(limb, s),) if limb else ()))

    def posture(row, s=None):
        id, text, terms, group, limbs = row
        filled = tuple(_fill(t, s) if isinstance(t, str) else (t[0], _fill(t[1], s), t[2], t[3]) for t in terms)
        add(Posecode(_fill(id, s), "posture", s, _fill(group, s), _fill(text, s), filled, tuple(_fill(x, s) for x in limbs)))

    for s in SIDES:
        for id, kind, group, text, limb, q, comps in SIDED_ROWS:
            elementary(id, kind, s, group, text, limb, q, comps, s)
    for id, kind, side, group, text, limb, q, comps in CENTRAL_ROWS:
        elementary(id, kind, side, group, text, limb, q, comps)
    for row in CENTRAL_POSTURES:
        posture(row)
    for s in SIDES:
        for row in SIDED_POSTURES:
            posture(row, s)
    for row in TRAILING_POSTURES:
        posture(row)
    return out


POSECODES: dict[str, Posecode] = _build()
IDS: tuple[str, ...] = tuple(POSECODES)
INDEX = {k: i for i, k in enumerate(IDS)}


# ============================== evaluation ===============================================
def _logit(F_: Features, term) -> torch.Tensor:
    name, side, op, t = term
    v = quantity(F_, name, side)
    thr, tau = threshold(F_, name, t)
    return (v - thr) / tau if op == ">" else (thr - v) / tau


def _compute(F_: Features, id: str) -> tuple[torch.Tensor, list[torch.Tensor]]:
    code = POSECODES[id]
    cl: list[torch.Tensor] = []
    for term in code.terms:
        cl += clauses(F_, term) if isinstance(term, str) else [_logit(F_, term)]
    if code.kind == "posture":
        return _truth_of(cl), cl
    name, side = code.terms[0][:2]
    return quantity(F_, name, side), cl


def clauses(F_: Features, id: str) -> list[torch.Tensor]:
    """The clause logits of a posecode (memoised per Features)."""
    return F_.memo(id, lambda: _compute(F_, id))[1]


def _value(F_: Features, id: str) -> torch.Tensor:
    return F_.memo(id, lambda: _compute(F_, id))[0]


def _softplus_sum(cl: list[torch.Tensor]) -> torch.Tensor:
    """sum of softplus(-logit) over clauses, as one op on the stacked logits."""
    return F.softplus(-cl[0]) if len(cl) == 1 else F.softplus(-torch.stack(cl)).sum(0)


def _truth_of(cl: list[torch.Tensor]) -> torch.Tensor:
    t = torch.sigmoid(cl[0])
    for c in cl[1:]:
        t = t * torch.sigmoid(c)
    return t


def features(joints: torch.Tensor) -> Features:
    return Features(joints)


def evaluate(joints: torch.Tensor | Features, ids=None) -> dict[str, PosecodeValue]:
    """Value, soft truth and loss of the given posecodes (all by default)."""
    F_ = joints if isinstance(joints, Features) else Features(joints)
    out = {}
    for i in ids or IDS:
        if i not in POSECODES:
            from interact.errors import InteractError

            raise InteractError(f"unknown posecode {i!r}: see interact.text.pose.posecodes.IDS")
        cl = clauses(F_, i)
        out[i] = PosecodeValue(_value(F_, i), _truth_of(cl), _softplus_sum(cl))
    return out


def truth(joints: torch.Tensor | Features, ids=None) -> torch.Tensor:
    """(B, N) soft truths, columns in `ids` (default `IDS`) order."""
    ev = evaluate(joints, ids)
    return torch.stack([ev[i].truth for i in (ids or IDS)], -1)


def loss(joints: torch.Tensor | Features, id: str, negate: bool = False) -> torch.Tensor:
    """(B,) differentiable loss of one posecode; with `negate`, the loss of it NOT holding."""
    F_ = joints if isinstance(joints, Features) else Features(joints)
    cl = clauses(F_, id)
    if not negate:
        return _softplus_sum(cl)
    # not(all clauses) = -log(1 - prod sigmoid)
    log_t = -_softplus_sum(cl)                    # log sigmoid(c) = -softplus(-c)
    return -torch.log1p(-log_t.exp().clamp(max=1 - 1e-6))


def conflicts(a: str, b: str) -> bool:
    """True when two posecodes cannot both hold (same exclusive group)."""
    pa, pb = POSECODES[a], POSECODES[b]
    return a != b and pa.group is not None and pa.group == pb.group


# posecodes that need the torso away from vertical: the optimiser's upright rule gives way to them
TORSO_OFF_VERTICAL = frozenset({
    "torso_horizontal", "torso_lean_forward", "torso_lean_back", "facing_up", "facing_down", "bending_forward",
    "all_fours", "bowing", "deep_bow", "handstand", "headstand", "lying_on_back", "lying_on_front", "lying_on_left_side", "lying_on_right_side",
})

# an "on the ground" quantity -> the body part that rests on the floor
GROUND_PARTS = {"knee_height": "knee", "foot_height": "sole", "wrist_height": "hand"}


def ground_contacts(posecode: str) -> list[str]:
    """Sided body parts a posecode puts on the ground: its "on the ground" contact terms, through
    the posecodes it includes ("kneeling_on_left_knee" -> left_knee, right_sole)."""
    code = POSECODES[posecode]
    out = []
    for term in code.terms:
        if isinstance(term, str):
            out += [p for p in ground_contacts(term) if p not in out]
        elif code.kind == "contact" and term[2] == "<" and term[0] in GROUND_PARTS and term[1]:
            out.append(f"{term[1]}_{GROUND_PARTS[term[0]]}")
    return out
