"""Self-contacts in words: "hands on the knees", "covering the eyes with both hands", "right foot
on the left knee", "not touching the face". Rules over a clause's body-part mentions:

- the subject is the part after "with" ("gripping the shoulder with the right hand": the
  instrument, which links it to the surface), else the first part that moves (a hand, foot,
  knee, elbow...), else the first; the surface is the next other part, and it must be linked to
  the subject by "with", a preposition ("on", "to", "behind"...) or a touching verb ("covering",
  "scratching"...), so "on hands and knees" touches nothing;
- "the back of the neck", "the top of the head": the region is the part that follows;
- one part and a touching verb: the hands do it ("scratching the head", "covering the eyes");
- plural hands with "together" ("palms pressed together"): one hand on the other;
- sides: the words' own; "other"/"opposite" or a part of the same limb ("foot on the knee",
  "hand on the elbow") takes the other side; both subjects on a plural surface pair up by side
  ("hands on the knees": each hand on its own knee); no side word: the right, or both for plurals;
- "in front of", "near", "at the height of": where, not a touch;
- negation, or "away from" / "off" between the two: the parts must stay apart.
"""

from __future__ import annotations

from interact.body.parts_vocab import COMPOUND, OTHER, SIDED
from interact.text.language.clauses import Mention
from interact.text.language.vocab import APART
from interact.text.language.intent import SelfContact

MOVERS = {"hand", "palm", "fingers", "fingertips", "thumb", "wrist", "forearm", "elbow", "foot", "sole", "heel", "toes",
          "knee", "shin"}
ARM = {"hand", "palm", "fingers", "fingertips", "thumb", "wrist", "forearm", "elbow", "upper_arm", "shoulder", "arm"}
LEG = {"foot", "sole", "heel", "toes", "shin", "knee", "thigh", "leg"}
HANDS = {"hand", "palm", "fingers", "fingertips", "thumb"}
SIDED_SURFACES = {"ear"}
LINKS = frozenset({"on", "onto", "upon", "to", "against", "over", "behind", "around", "across", "under", "at", "into",
                   "toward", "towards", "touching", "between"})
TOUCH_VERBS = frozenset("""cover covers covering touch touches touching scratch scratches scratching rub rubs rubbing
    hold holds holding cup cups cupping clutch clutches clutching stroke strokes stroking pat pats patting tap taps
    tapping massage massages massaging hug hugs hugging clasp clasps clasping grab grabs grabbing grasp grasps
    grasping cradle cradles cradling press presses pressing pressed resting rests grip grips gripping gripped
    squeeze squeezes squeezing slap slaps slapping lay lays laying place places placing placed put puts putting
    prop props propping propped shield shields shielding tuck tucks tucking wrap wraps wrapping""".split())
PLACES = frozenset({"front", "near", "next", "above", "below", "beside", "beyond", "past",
                    "height", "level", "high", "low", "apart"})   # "arms at the height of the shoulders": a level
LEVELS = frozenset({"level", "height", "high", "low", "width", "wide"})   # "at shoulder level", "the shoulders' height"
OF = frozenset({"of", "the", "his", "her", "their", "my", "your"})
TOGETHER = frozenset({"together", "clasped", "joined", "interlaced", "interlocked"})
BOTH_HANDED = frozenset({"covering", "hugging", "cupping", "clasping", "cradling", "holding"})


def _subject_sides(m: Mention) -> list[str]:
    if m.side in ("left", "right"):
        return [m.side]
    if m.side == "both" or (m.plural and m.side != "one"):
        return ["left", "right"]
    return ["right"]


def _name(base: str, side: str | None) -> str:
    if base == "pelvis" and side:   # "hands on the hips"
        return f"{side}_hip"
    if side and (base in SIDED or base in COMPOUND or base in SIDED_SURFACES):
        return f"{side}_{base}"
    return base


def _surface_side(subject: Mention, surface: Mention, side: str, tokens: list[str]) -> str | None:
    if surface.side in ("left", "right"):
        return surface.side
    before = tokens[max(0, surface.start - 3):surface.start]
    if "other" in before or "opposite" in before:
        return OTHER[side]
    same_limb = (subject.base in ARM and surface.base in ARM) or (subject.base in LEG and surface.base in LEG)
    if same_limb and not (surface.plural and subject.side in ("both", "") and subject.plural):
        return OTHER[side]
    return side


def read(tokens: list[str], bodies: list[Mention], negated: bool, clause: str) -> list[SelfContact]:
    """The self-contacts a clause with no scene object asks for (empty when none)."""
    words = set(tokens)
    verb = bool(words & TOUCH_VERBS)
    # "the back of the neck": a part named as a region of the next one is that one
    bodies = [b for k, b in enumerate(bodies) if not (
        k + 1 < len(bodies) and "of" in tokens[b.end:bodies[k + 1].start]
        and set(tokens[b.end:bodies[k + 1].start]) <= OF)]
    if not bodies:
        return []
    m = bodies[0]
    if m.base in HANDS and (m.plural or m.side == "both") and words & TOGETHER:
        return [SelfContact(f"left_{m.base}", f"right_{m.base}", negated, clause)]
    if len(bodies) == 1:
        if not verb or m.base in HANDS:
            return []
        plural_hands = m.plural or bool(words & BOTH_HANDED) and m.base not in SIDED
        hand = Mention("body", -1, -1, 1.0, "hands" if plural_hands else "hand", base="hand", plural=plural_hands,
                       side="both" if plural_hands else "")
        subject, surface = hand, m
    else:
        with_ = [b for b in bodies if "with" in tokens[max(0, b.start - 3):b.start]]
        subject = with_[0] if with_ else next((b for b in bodies if b.base in MOVERS), bodies[0])
        rest = [b for b in bodies if b is not subject]
        after = [b for b in rest if b.start > subject.start]
        surface = after[0] if after else rest[0]
        lo, hi = sorted((subject.end, surface.start)) if surface.start > subject.start else (surface.end, subject.start)
        between = set(tokens[lo:hi])
        if between & APART:   # "the hands away from the face"
            negated = True
        elif between & PLACES or set(tokens[surface.end:surface.end + 1]) & LEVELS:   # "in front of the chest",
            return []                                                                 # "at shoulder level": where
        linked = bool(between & LINKS) or subject in with_ or bool(between & APART)
        if not (linked or verb) or subject.base == surface.base and not (linked and surface.side):
            return []
    out = []
    for side in _subject_sides(subject):
        s_side = _surface_side(subject, surface, side, tokens) if (
            surface.base in SIDED or surface.base in COMPOUND or surface.base in SIDED_SURFACES
            or surface.base == "pelvis") else None
        body_part = _name(subject.base, side) if subject.base in SIDED or subject.base in COMPOUND else subject.base
        out.append(SelfContact(body_part, _name(surface.base, s_side), negated, clause))
    return out

