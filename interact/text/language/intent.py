"""What a prompt asks for: `Intent` (posture, relations, affordances, pose phrases, leftovers)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace


@dataclass
class Relation:
    """A requested contact: `body_part` (parts_vocab name) `kind` `object_part` ("piano.keys")."""

    body_part: str
    object_part: str
    kind: str = "on"
    clause: str = ""
    score: float = 1.0
    source: str = "explicit"   # "explicit" (named in words), "affordance", or "posture" (support)


@dataclass
class Implied(Relation):
    """A contact the prompt implies without saying it (a standing body's soles on the floor);
    `alternative`: (group, option) when one option of a group must touch, whichever is nearer
    (kneeling on either knee)."""

    alternative: tuple[int, int] | None = None


@dataclass
class SelfContact:
    """A body part resting on another part of the same body: `body_part` (a sided part name) on
    `surface` (an `interact.body.self_contact.surface` name: a part, a head region, a hip);
    `apart`: the prompt says they must not touch ("not touching the face")."""

    body_part: str
    surface: str
    apart: bool = False
    clause: str = ""
    source: str = "explicit"   # "explicit" (named in words) or "action" (from the action library)


@dataclass
class Intent:
    """What a prompt asks for, in terms the optimiser and the report use."""

    prompt: str
    posture: str | None = None
    relations: list[Relation] = field(default_factory=list)
    affordances: list[tuple[str, str]] = field(default_factory=list)   # (object, action)
    pose_phrases: list[str] = field(default_factory=list)
    unknown: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    self_contacts: list[SelfContact] = field(default_factory=list)
    actions: list[dict] = field(default_factory=list)       # {action, clause, matched, similarity, side}
    props: list[str] = field(default_factory=list)          # hand-held objects the scene does not have
    suggestions: dict[str, list[str]] = field(default_factory=dict)   # not understood -> nearest actions
    posecodes: list[dict] = field(default_factory=list)     # {id, clause}: asked by a rule ("held wide")
    pose_score: object = field(default=None, repr=False, compare=False)   # the pose phrases' TextScore
    clauses: list[dict] = field(default_factory=list)       # {clause, read_as}: how each clause was read
    missing: list[dict] = field(default_factory=list)       # {named, clause, reason}: an object the scene lacks
    implied: list[Implied] = field(default_factory=list)    # contacts the posture implies, beside `relations`

    def to_dict(self) -> dict:
        d = asdict(replace(self, pose_score=None))   # the score is not data: not copied
        del d["pose_score"]
        d["affordances"] = [{"object": o, "action": a} for o, a in self.affordances]
        for r in d["relations"] + d["implied"]:
            r["score"] = round(float(r["score"]), 4)
        return d

    def relation_set(self) -> set[tuple[str, str]]:
        """{(body_part, object_part)}: handy for checks."""
        return {(r.body_part, r.object_part) for r in self.relations}
