"""The action library (`actions.yaml`): poses named by what the person does, as data.

An action composes posecodes (with "{s}" the acting side, "{o}" the other) and touches (a body
part resting on another body surface). `ACTIONS[name].resolve(side)` gives the posecode ids and
touches for one acting side.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from interact import io
from interact.body.parts_vocab import OTHER, PART_NAMES, SIDES
from interact.body.self_contact import HEAD_REGIONS
from interact.errors import InteractError
from interact.scene.affordance import POSTURES

LIBRARY = Path(__file__).resolve().parent / "actions.yaml"
# posecodes that state a whole-body posture: (id prefix, posture)
POSTURE_OF_CODES = (("standing", "standing"), ("lunging_", "standing"), ("kneeling", "kneeling"), ("lying_", "lying"),
                    ("sitting", "sitting"), ("squatting", "squatting"))


def surface_names() -> set[str]:
    """Every name a touch may rest on: body-part groups, head regions, hips."""
    names = set(PART_NAMES)
    for r in HEAD_REGIONS:
        names |= {f"{s}_{r}" for s in SIDES} if r == "ear" else {r}
    return names | {"left_hip", "right_hip"}


@dataclass(frozen=True)
class Action:
    name: str
    phrases: tuple[str, ...]
    posecodes: tuple[str, ...] = ()
    touches: tuple[tuple[str, str], ...] = ()
    side: str = "right"
    posture: str | None = None
    holds: str | None = None

    @property
    def body_posture(self) -> str | None:
        """The whole-body posture the action takes: its own, or the one its posecodes state."""
        if self.posture:
            return self.posture
        for prefix, posture in POSTURE_OF_CODES:
            if any(p.startswith(prefix) for p in self.posecodes):
                return posture
        return None

    def resolve(self, side: str | None = None) -> tuple[tuple[str, ...], tuple[tuple[str, str], ...]]:
        """(posecode ids, touches) with the acting side `side` (the action's own when None)."""
        s = side if side in SIDES else self.side
        fill = lambda t: t.format(s=s, o=OTHER[s])  # noqa: E731
        return tuple(fill(p) for p in self.posecodes), tuple((fill(a), fill(b)) for a, b in self.touches)


def _entry(name: str, raw: dict) -> Action:
    where = f"{LIBRARY.name}: action {name!r}"
    if not isinstance(raw, dict) or not raw.get("phrases"):
        raise InteractError(f"{where} needs a list of phrases")
    touches = []
    for t in raw.get("touches", []) or []:
        parts = str(t).split()
        if len(parts) != 2:
            raise InteractError(f"{where}: touch {t!r} must be 'BODY_PART SURFACE'")
        touches.append((parts[0], parts[1]))
    side = raw.get("side", "right")
    posture = raw.get("posture")
    if side not in SIDES or (posture is not None and posture not in POSTURES):
        raise InteractError(f"{where}: side must be left/right and posture one of {', '.join(POSTURES)}")
    return Action(name, tuple(raw["phrases"]), tuple(raw.get("posecodes", []) or []), tuple(touches), side, posture,
                  raw.get("holds"))


@lru_cache(maxsize=1)
def load() -> dict[str, Action]:
    """name -> Action, read from the library file (checked: ids and surfaces exist)."""
    from interact.text.pose.posecodes import POSECODES

    raw = io.read_yaml(LIBRARY, "action library") or {}
    out = {name: _entry(name, entry) for name, entry in raw.items()}
    surfaces = surface_names()
    for a in out.values():
        for s in SIDES:
            ids, touches = a.resolve(s)
            bad = [i for i in ids if i not in POSECODES] + [x for t in touches for x in t if x not in surfaces]
            if bad:
                raise InteractError(f"{LIBRARY.name}: action {a.name!r} names unknown posecodes or surfaces: {bad}")
    return out
