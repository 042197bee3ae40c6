"""Self-contacts read off posed meshes: which body part rests on which body surface.

    detect(model, vertices)            -> [[(part, surface), ...] per pose] of the CANDIDATES that touch
                                          (a list of hand, foot and knee rests, and every action's touches)
    phrases(part, surface)             -> caption phrasings ("the right hand is on the chin")

The captioner mentions them, so the learned pose-text model is trained on captions that say where
the hands rest, and the report's "what the body does" says it too. Each surface is an even sample
of its vertices (`body.self_contact.surface`); a touch holds when the two samples come within
`tolerances.TOUCH_SAMPLES` of each other, which on the full mesh is the report's 2 cm contact tolerance.
"""

from __future__ import annotations

import numpy as np
import torch

from interact import tolerances as tol
from interact.body.parts_vocab import OTHER, SIDES
from interact.body.self_contact import surface, surface_gap
from interact.text.pose.actions import load

PART_SAMPLE, SURFACE_SAMPLE = 60, 160

# the surfaces a hand rests on, as (surface, needs the hand's own side "s" / the other side "o" / none)
_HAND_ON = ("head", "forehead", "eyes", "mouth", "chin", "{s}_ear", "neck", "chest", "belly", "{o}_shoulder",
            "{s}_hip", "{s}_thigh", "{s}_knee", "{o}_knee", "{s}_shin", "{s}_foot", "lower_back", "{o}_elbow")


def _candidates() -> tuple[tuple[str, str], ...]:
    out = []
    for s in SIDES:
        f = lambda t: t.format(s=s, o=OTHER[s])  # noqa: E731
        out += [(f"{s}_hand", f(t)) for t in _HAND_ON]
        out += [(f"{s}_foot", f("{o}_knee")), (f"{s}_foot", f("{o}_thigh")), (f"{s}_knee", "chest"),
                (f"{s}_thigh", f("{o}_knee"))]
    out.append(("left_palm", "right_palm"))
    for a in load().values():   # every touch an action needs, so actions can be named
        for s in SIDES:
            out += list(a.resolve(s)[1])
    return tuple(dict.fromkeys(out))


CANDIDATES = _candidates()

def _words(name: str) -> str:
    side, _, base = name.partition("_") if name.startswith(SIDES) else ("", "", name)
    return f"{side} {base.replace('_', ' ')}".strip()


def phrases(part: str, surface: str) -> list[str]:
    """Caption phrasings of one touch."""
    if (part, surface) == ("left_palm", "right_palm"):
        return ["the palms are pressed together", "palms together", "the palms touch each other"]
    p, s = _words(part), _words(surface)
    if part.endswith("_hand"):
        return [f"the {p} is on the {s}", f"{p} resting on the {s}", f"the {p} touches the {s}"]
    if part.endswith("_knee"):
        return [f"the {p} is drawn to the {s}", f"{p} pulled up to the {s}"]
    if part.endswith("_thigh"):
        return [f"the {p} rests on the {s}", f"the {p} is crossed over the {s}"]
    return [f"the {p} rests on the {s}", f"{p} resting on the {s}"]


def both_phrases(part_base: str, surface_base: str) -> list[str]:
    """When both sides touch alike ("both hands are on the knees")."""
    s = surface_base.replace("_", " ")
    plural = {"knee": "knees", "thigh": "thighs", "hip": "hips", "shin": "shins", "foot": "feet", "ear": "ears",
              "shoulder": "shoulders", "elbow": "elbows"}.get(surface_base, s)
    if part_base == "hand":
        return [f"both hands are on the {plural}", f"hands resting on the {plural}", f"the hands touch the {plural}"]
    return [f"both {part_base}s rest on the {plural}"]


class _Samples:
    """Even vertex samples of every candidate's two surfaces, cached per model."""

    def __init__(self, model, pairs):
        from interact.body.subset import even_subset

        v = model.v_template.cpu().numpy()
        self.pairs = tuple(pairs)
        cache: dict[tuple[str, int], np.ndarray] = {}

        def sample(name, n):
            if (name, n) not in cache:
                ids = surface(model, name)
                cache[(name, n)] = ids[even_subset(v[ids], n)]
            return cache[(name, n)]

        self.a = [torch.as_tensor(sample(p, PART_SAMPLE)) for p, _ in self.pairs]
        self.b = [torch.as_tensor(sample(s, SURFACE_SAMPLE)) for _, s in self.pairs]
        # the same as (pairs, n) rows, a short sample repeating its last vertex (the closest distance
        # is the same), so that one `surface_gap` serves every pair; a pair with a surface this
        # model does not have (an unusual segmentation) never touches
        self.rows_a, self.rows_b = _rows(self.a), _rows(self.b)
        self.missing = torch.tensor([not (len(a) and len(b)) for a, b in zip(self.a, self.b)], dtype=torch.bool)


def _rows(samples: list) -> torch.Tensor:
    n = max((len(ids) for ids in samples), default=0)
    return torch.stack([torch.cat([ids, ids[-1:].expand(n - len(ids))]) if len(ids) else torch.zeros(n, dtype=torch.long)
                        for ids in samples]) if samples else torch.zeros(0, 0, dtype=torch.long)


def gaps(model, vertices: torch.Tensor, pairs=CANDIDATES) -> torch.Tensor:
    """(B, len(pairs)) closest distance between the two sampled surfaces of each pair (metres)."""
    key = tuple(pairs)
    cache = model.__dict__.setdefault("_touch_samples", {})
    if key not in cache:
        cache[key] = _Samples(model, key)
    smp = cache[key]
    V = torch.as_tensor(vertices).float()
    with torch.no_grad():
        g = surface_gap(V[None] if V.dim() == 2 else V, smp.rows_a, smp.rows_b)
    return g.masked_fill(smp.missing.to(g.device), float("inf"))


def detect(model, vertices: torch.Tensor, pairs=CANDIDATES, within: float = tol.TOUCH_SAMPLES) -> list[list[tuple[str, str]]]:
    """Per pose, the pairs whose surfaces touch (within `within`), closest first."""
    g = gaps(model, vertices, pairs)
    out = []
    for row in g:
        hit = torch.nonzero(row <= within).flatten()
        out.append([pairs[k] for k in hit[torch.argsort(row[hit])].tolist()])
    return out


_HEAD = {"head", "face", "forehead", "eyes", "mouth", "chin", "crown", "ear"}
_LEG = {"hip", "thigh", "knee", "shin"}


def region(part: str, surface: str) -> tuple[str, str]:
    """The (part, body region) a touch falls in: a caption names one touch per region, the closest
    (a hand on the chin is also near the mouth)."""
    side, _, base = surface.partition("_") if surface.startswith(SIDES) else ("", "", surface)
    if base in _HEAD:
        return part, "head"
    if base in _LEG:
        return part, f"{side}_leg"
    if base in ("chest", "belly"):
        return part, "front"
    if base in ("hand", "palm"):
        return "hands", "hands"
    return part, surface
