"""The primary text score: prompt phrases -> selected posecodes -> a differentiable pose loss.

Rules read what embeddings cannot: the side ("left", "right", "both", plurals), negation ("not",
"without") and counts ("one knee"). What a phrase means is matched by MiniLM similarity against
a vocabulary written the way people word prompts, many phrasings per concept, with the side
words removed from both. A concept is selected when its similarity clears `min_similarity`; a
runner-up within `margin` is kept too unless it contradicts the winner; contradictions on one
limb (posecodes of one exclusive group, or postures sharing a limb) keep the strongest.

    ts = TextScore.from_phrases(["kneeling on one knee", "pointing forward with the right arm"])
    ts.posecodes          # [SelectedPosecode(id, phrase, matched, similarity, negated, ids, mode)]
    ts.loss(joints)       # (B,) differentiable, lower is better
    ts.score(joints)      # (B,) in [0, 1]: mean soft truth of the selected posecodes
    ts.check(joints)      # [{'id', 'phrase', 'matched', 'similarity', 'holds', 'truth', 'value', ...}]
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
import torch

from interact.text.pose import posecodes as pc
from interact.text.words import negates

# concept -> (mapping, default side, phrasings). mapping: a posecode id, or a pattern with {s}
# (optionally "pattern|both-id": the id used when both sides are meant).
CONCEPTS: dict[str, tuple[str, str, list[str]]] = {
    "raise_arm": ("{s}_arm_raised|arms_raised", "any", [
        "raising the hand above the head", "hand above the head", "hands up over the head", "arm raised",
        "raising the arm", "arms up", "hands up", "reaching up", "reaching toward the ceiling", "reaching for the sky",
        "lifting the arm over the head", "holding the hand up in the air", "arm stretched up high", "hands in the air",
        "stretching upward", "throwing the hands up", "arms raised overhead", "hand raised high",
    ]),
    "arm_sideways": ("{s}_arm_sideways|arms_spread", "any", [
        "arms spread wide", "arms stretched out to the sides", "spreading the arms wide", "arms wide open",
        "arms outstretched", "holding the arms out wide", "opening the arms wide", "arm stretched out to the side",
        "extending the arm sideways", "arm out to the side", "wings spread", "arms open for a hug",
    ]),
    "t_pose": ("t_pose", "both", [
        "T-pose", "T pose", "in a T-pose", "arms straight out horizontally like the letter T",
        "arms straight out to the sides at shoulder height", "arms apart at the level of the shoulders",
        "arms stretched out sideways at shoulder level", "arms held out horizontally to both sides",
    ]),
    "arms_shoulder_height": ("{s}_hand_shoulder_height", "any", [
        "arms at shoulder height", "hands at the height of the shoulders", "arms held at shoulder level",
        "arm raised to shoulder height", "hands level with the shoulders", "lifting the arms to shoulder height",
    ]),
    "squatting": ("squatting", "both", [
        "squatting", "squatting down", "crouching down low", "crouching", "in a deep squat", "crouched low",
        "hunkering down", "doing a squat", "squat with knees bent and heels down", "sitting on the heels in a crouch",
    ]),
    "kneel_one": ("kneeling_on_{s}_knee|kneeling", "any", [
        "kneeling on one knee", "down on one knee", "on one knee", "kneeling on the left knee", "one knee down", "kneeling with one knee on the ground",
        "proposing on one knee", "genuflecting", "taking a knee", "kneeling on the knee", "one knee on the floor",
    ]),
    "kneeling": ("kneeling", "both", [
        "kneeling", "kneeling down", "kneeling on both knees", "on the knees", "down on the knees", "kneel",
    ]),
    "pointing": ("pointing_{s}", "any", [
        "pointing forward", "pointing at something in front", "pointing straight ahead", "pointing with the arm",
        "pointing the finger forward", "aiming the arm forward", "pointing ahead", "pointing at the horizon",
    ]),
    "arm_forward": ("{s}_arm_forward", "any", [
        "arm stretched out in front", "reaching forward", "reaching out in front", "arms held out in front",
        "extending the arm forward", "reaching ahead", "arm out in front like a zombie",
    ]),
    "stand_one_leg": ("standing_on_{s}_leg", "any", [
        "standing on one leg", "balancing on one foot", "standing on one foot", "on one leg", "balancing on the leg",
        "standing on the leg", "flamingo pose", "balancing on a single leg",
    ]),
    "leg_raised": ("{s}_leg_raised", "any", [
        "raising the leg", "lifting the leg", "leg raised", "leg up in the air", "lifting the foot off the ground",
        "kicking the leg up", "foot raised", "leg lifted high", "foot lifted off the ground", "foot off the ground",
        "leg held up", "foot in the air",
    ]),
    "knee_raised": ("{s}_knee_raised", "any", [
        "raising the knee", "knee up to the chest", "lifting the knee high", "high knee", "knee raised",
    ]),
    "sitting": ("sitting", "both", [
        "sitting", "sitting down", "seated", "sitting on a chair", "sit", "taking a seat", "perched on a seat",
        "sitting upright on a stool",
    ]),
    "sitting_ground": ("sitting_on_ground", "both", ["sitting on the floor", "sitting on the ground"]),
    "standing": ("standing", "both", [
        "standing", "standing up", "standing upright", "standing straight", "upright stance", "stand tall",
    ]),
    "walking": ("{s}_foot_forward", "any", [
        "walking", "walking forward", "striding", "mid-stride", "taking a step", "stepping forward", "strolling",
        "walking along", "pacing", "one foot in front of the other",
    ]),
    "lying_back": ("lying_on_back", "both", [
        "lying on the back", "lying down face up", "lying supine", "resting on the back", "lying flat on the back",
        "lying down", "lying face up looking at the sky",
    ]),
    "lying_front": ("lying_on_front", "both", [
        "lying on the stomach", "lying face down", "lying prone", "lying on the belly", "lying flat on the front",
    ]),
    "lying_side": ("lying_on_{s}_side", "any", ["lying on the side", "lying on one side", "resting on the side"]),
    "all_fours": ("all_fours", "both", [
        "on all fours", "on hands and knees", "crawling", "on the hands and knees like a dog", "crawling on the floor",
    ]),
    "lunging": ("lunging_{s}", "any", [
        "lunging", "doing a lunge", "lunging forward", "stepping forward into a lunge", "in a lunge",
        "lunge with the leg forward", "fencing lunge",
    ]),
    "bending_forward": ("bending_forward", "both", [
        "bending forward", "bending over", "bent over at the waist", "bending down",
        "stooping", "folding forward at the hips", "bending the upper body down", "bent forward at the hips",
    ]),
    "bowing": ("bowing", "both", [
        "bowing", "bows", "takes a bow", "bowing forward", "a slight bow", "bowing the upper body",
        "leaning forward", "tilting the upper body forward", "inclining the torso forward", "leaning the torso forward",
    ]),
    "deep_bow": ("deep_bow", "both", [
        "a deep bow", "takes a deep bow", "bowing deeply", "bowing low", "deep bow from the waist",
        "upper body bent forward until it is horizontal", "torso parallel to the ground",
    ]),
    "handstand": ("handstand", "both", [
        "handstand", "doing a handstand", "standing on the hands", "upside down on the hands", "performs a handstand",
    ]),
    "headstand": ("headstand", "both", ["headstand", "doing a headstand", "standing on the head", "upside down on the head"]),
    "side_lunge": ("side_lunge_{s}", "any", [
        "side lunge", "lunge to the side", "lateral lunge", "wide lunge to the side", "lunging sideways",
        "a wide lunge to one side", "stepping out to the side into a lunge",
    ]),
    "arms_crossed": ("arms_crossed", "both", [
        "arms crossed", "crossing the arms", "arms folded across the chest", "folding the arms", "with crossed arms",
    ]),
    "hand_on_hip": ("{s}_hand_on_hip|hands_on_hips", "any", [
        "hands on hips", "hand on the hip", "akimbo", "hands resting on the waist", "hand on the waist",
        "hands placed on the hips", "hand resting on the hip",
    ]),
    "hands_together": ("hands_together", "both", [
        "hands together", "hands joined", "palms together", "praying hands", "holding the hands together",
        "clasping the hands",
    ]),
    "feet_wide": ("feet_wide_apart", "both", [
        "feet wide apart", "legs spread wide", "wide stance", "standing with legs apart", "straddling", "legs apart",
    ]),
    "feet_shoulder": ("feet_shoulder_width", "both", ["feet shoulder-width apart", "feet hip-width apart"]),
    "feet_together": ("feet_together", "both", ["feet together", "legs together", "feet side by side", "heels together"]),
    "hand_near_face": ("{s}_hand_near_face", "any", [
        "hand on the face", "touching the face", "hand near the face", "hand by the cheek",
        "hand to the forehead",
    ]),
    "hand_on_head": ("{s}_hand_on_head", "any", [
        "hand on the head", "hands on top of the head", "hand resting on the head",
    ]),
    "hand_behind": ("{s}_hand_behind", "any", ["hands behind the back", "hand behind the back", "arms behind the back"]),
    "arm_down": ("{s}_arm_down|arms_down", "any", [
        "arms down", "arms at the sides", "arms hanging down", "arms relaxed by the sides", "hands by the sides",
        "arm hanging loosely", "arm lowered", "lets the hands hang down", "hands hanging down", "letting the arms hang",
        "arms down along the body", "arms resting along the body", "arms by the side of the body",
    ]),
    "knee_bent": ("{s}_knee_bent", "any", ["knees bent", "bending the knee", "bent legs", "flexing the knees", "knee bent"]),
    "knee_straight": ("{s}_knee_straight", "any", [
        "legs straight", "straight legs", "knees locked", "extending the leg", "leg straight", "straightening the leg",
        "stretches out the legs", "legs stretched out", "stretching the legs out in front", "extending both legs",
        "legs extended", "leg stretched out",
    ]),
    "knee_right_angle": ("{s}_knee_right_angle", "any", ["knee bent at a right angle", "knee at ninety degrees"]),
    "elbow_bent": ("{s}_elbow_bent", "any", ["elbow bent", "bending the arm", "bent arms", "flexing the elbow", "arm bent"]),
    "elbow_straight": ("{s}_elbow_straight", "any", [
        "arm straight", "straight arms", "elbow locked", "extending the arm fully", "straightening the arm",
    ]),
    "elbow_right_angle": ("{s}_elbow_right_angle", "any", ["elbow at ninety degrees", "arm bent at a right angle"]),
    "torso_upright": ("torso_vertical", "both", ["upright torso", "back straight", "keeping the back straight", "torso upright"]),
    "lean_back": ("torso_lean_back", "both", ["leaning back", "leaning backwards", "arching backwards", "reclining"]),
    "hand_in_front": ("{s}_hand_in_front", "any", ["hand in front of the body", "holding the hands out in front"]),
    "hands_on_knees": ("{s}_hand_on_knee|hands_on_knees", "any", ["hands on knees", "hands resting on the knees", "hand on the knee"]),
    "hands_on_thighs": ("{s}_hand_on_thigh|hands_on_thighs", "any", [
        "hands on the thighs", "hands resting on the thighs", "hand on the thigh", "palms on the thighs",
        "hands placed on the upper legs",
    ]),
    "foot_forward": ("{s}_foot_forward", "any", ["foot forward", "stepping forward", "one foot in front of the other", "taking a step"]),
    "hand_on_ground": ("{s}_hand_on_ground", "any", [
        "hand on the floor", "touching the ground with the hand", "hands on the ground", "palms flat on the floor",
    ]),
    "arm_horizontal": ("{s}_arm_horizontal", "any", ["arm held level", "arm horizontal", "arm parallel to the floor"]),
    "legs_crossed": ("{s}_leg_crossed", "any", [
        "crossing the leg over the other", "crosses the leg over the other", "leg crossed over the other leg",
    ]),
    # understood, and not about the joints the posecodes measure: the gaze, the face, the manner
    "not_about_the_pose": ("", "both", [
        "looking forward", "looking straight ahead", "looking up front", "looking upfront", "eyes facing forward",
        "the head facing forward", "smiling", "looking happy", "calmly", "slowly", "in a neutral way",
    ]),
}

# modifier word -> {posecode: the posecode it becomes} ("{s}": either side)
MODIFIERS = {
    "wide": {"hands_shoulder_width": "hands_wide", "hands_together": "hands_shoulder_width",
             "feet_shoulder_width": "feet_wide_apart", "feet_together": "feet_shoulder_width"},
    "spread": {"hands_shoulder_width": "hands_wide", "feet_shoulder_width": "feet_wide_apart"},
    "fully": {"{s}_knee_bent": "{s}_knee_fully_bent", "{s}_knee_right_angle": "{s}_knee_fully_bent",
              "{s}_hip_bent": "{s}_hip_right_angle"},
    "deep": {"{s}_knee_bent": "{s}_knee_fully_bent", "bowing": "deep_bow"},
    "straight": {"{s}_knee_bent": "{s}_knee_straight", "{s}_elbow_bent": "{s}_elbow_straight",
                 "{s}_hip_bent": "{s}_hip_straight"},
    "high": {"{s}_hand_shoulder_height": "{s}_hand_above_head", "{s}_foot_raised": "{s}_leg_raised"},
    "low": {"{s}_hand_shoulder_height": "{s}_hand_low", "pelvis_high": "pelvis_low"},
    "slightly": {"{s}_knee_fully_bent": "{s}_knee_bent", "{s}_elbow_right_angle": "{s}_elbow_bent",
                 "hands_spread_wide": "hands_shoulder_width", "feet_wide_apart": "feet_shoulder_width",
                 "torso_lean_forward": "torso_vertical"},
}
ACTION = "action:"   # vocabulary names of the action library's phrasings

SIDE_WORDS = {"left": "left", "right": "right", "both": "both", "each": "both", "two": "both"}
ONE_WORDS = {"one", "single"}
PLURALS = {"hands", "arms", "feet", "legs", "knees", "elbows", "thighs", "shins", "wrists", "fists", "palms", "hips"}
SIDED_MARGIN = 0.1
_SPLIT = re.compile(r"\s*(?:,|;|\bwhile\b|\bwith\b|\band\b|\bwhilst\b)\s*")


@dataclass
class SelectedPosecode:
    """A posecode the prompt asks for."""

    id: str  # the posecode, or "left_x|right_x" with mode "any"
    phrase: str  # the prompt phrase (clause) it came from
    matched: str  # the vocabulary phrasing it matched
    similarity: float
    negated: bool = False
    ids: tuple[str, ...] = ()
    mode: str = "all"  # "all": every id must hold; "any": either side may
    concept: str = ""


@dataclass
class ActionMatch:
    """An action of the library a clause names, with its acting side and what it asks for."""

    action: str
    clause: str
    matched: str
    similarity: float
    side: str
    posecodes: tuple[str, ...] = ()
    touches: tuple[tuple[str, str], ...] = ()
    posture: str | None = None
    holds: str | None = None


@dataclass
class TextScore:
    posecodes: list[SelectedPosecode] = field(default_factory=list)
    unmatched: list[str] = field(default_factory=list)  # phrases no concept matched (reported, not dropped)
    actions: list[ActionMatch] = field(default_factory=list)
    # what it was built from: the phrases, each clause's similarities, the actions allowed, the
    # matches before `_resolve` and the rules' (posecode id, clause) pairs
    phrases: tuple[str, ...] = ()
    allowed: frozenset | None = None
    matched: list[SelectedPosecode] = field(default_factory=list, repr=False)
    read: tuple[tuple[str, dict], ...] = field(default=(), repr=False)
    rules: tuple[tuple[str, str], ...] = ()
    min_similarity: float = 0.5
    margin: float = 0.03

    # ---- construction -----------------------------------------------------------------------
    @classmethod
    def from_phrases(cls, phrases: list[str] | str, min_similarity: float = 0.5, margin: float = 0.03,
                     extra: list[tuple[str, str]] = (), allowed: set[str] | None = None) -> "TextScore":
        """Select posecodes for the phrases (concepts and actions, by meaning); `extra`: (posecode id,
        clause) pairs asked for by rules (a modifier such as "held wide"); `allowed`: the library
        actions that may be chosen (None: all; the parser passes the ones it accepted)."""
        if isinstance(phrases, str):
            phrases = [phrases]
        read = tuple((clause, _sims(_neutral(clause)[0])) for phrase in phrases for clause in _clauses(phrase))
        return cls(phrases=tuple(phrases), read=read, min_similarity=min_similarity, margin=margin,
                   rules=tuple(extra)).allowing(allowed)

    def allowing(self, allowed: set[str] | None) -> "TextScore":
        """This score with only the library actions `allowed` chosen (None: all), as
        `from_phrases(..., allowed=allowed)` selects them; the phrases are not matched again."""
        matched, unmatched, actions = [], [], []
        for clause, sims in self.read:
            got = _match_clause(clause, sims, self.min_similarity, self.margin, actions, allowed)
            if got:
                matched += got
            elif got is None and not (actions and actions[-1].clause == clause):
                unmatched.append(clause)
        return replace(self, unmatched=unmatched, actions=actions, matched=matched,
                       allowed=None if allowed is None else frozenset(allowed)).with_rules(self.rules)

    def with_rules(self, extra: list[tuple[str, str]]) -> "TextScore":
        """This score with the posecodes rules ask for, `extra` (posecode id, clause) pairs, as
        `from_phrases(..., extra=extra)` selects them; the phrases are not matched again."""
        rules = [SelectedPosecode(pid, clause, "(rule)", 1.0, False, (pid,), "all", "rule") for pid, clause in extra]
        return replace(self, posecodes=_resolve(self.matched + rules), unmatched=list(self.unmatched),
                       actions=list(self.actions), rules=tuple(extra))

    @property
    def touches(self) -> list[tuple[str, str, str]]:
        """(body part, surface, clause) of every matched action's touches."""
        return [(a, b, m.clause) for m in self.actions for a, b in m.touches]

    # ---- scoring ------------------------------------------------------------------------------
    @staticmethod
    def _loss(F_, sel: SelectedPosecode):
        losses = [pc.loss(F_, i, sel.negated) for i in sel.ids]
        if sel.mode == "any":  # either side: the better side (ties go to the right side, deterministically)
            return torch.minimum(losses[0], losses[1] - 1e-3)
        return losses[0] if len(losses) == 1 else sum(losses)

    def _term(self, F_, sel: SelectedPosecode):
        ev = pc.evaluate(F_, sel.ids)
        truths = [ev[i].truth for i in sel.ids]
        if sel.negated:
            truths = [1 - t for t in truths]
        if sel.mode == "any":
            truth = torch.maximum(truths[0], truths[1])
        else:
            truth = truths[0]
            for t in truths[1:]:
                truth = truth * t
        return truth, ev

    def loss(self, joints: torch.Tensor) -> torch.Tensor:
        """(B,) sum of the selected posecodes' losses (0 when all clearly hold)."""
        F_ = pc.Features(joints)
        if not self.posecodes:
            return torch.zeros(F_.B, dtype=F_.j.dtype, device=F_.j.device)
        return torch.stack([self._loss(F_, s) for s in self.posecodes]).sum(0)

    def score(self, joints: torch.Tensor) -> torch.Tensor:
        """(B,) mean soft truth of the selected posecodes, in [0, 1] (1 when nothing was asked)."""
        F_ = pc.Features(joints)
        if not self.posecodes:
            return torch.ones(F_.B, dtype=F_.j.dtype, device=F_.j.device)
        return torch.stack([self._term(F_, s)[0] for s in self.posecodes], 0).mean(0)

    def check(self, joints: torch.Tensor, index: int = 0) -> list[dict]:
        """Per selected posecode, whether it holds for pose `index` (the report's verification)."""
        F_ = pc.Features(joints)
        rows = []
        with torch.no_grad():
            for sel in self.posecodes:
                truth, ev = self._term(F_, sel)
                t = float(truth[index])
                rows.append(dict(
                    id=sel.id, phrase=sel.phrase, matched=sel.matched, similarity=round(sel.similarity, 3),
                    negated=sel.negated, holds=t > 0.5, truth=round(t, 3),
                    value={i: round(float(ev[i].value[index]), 3) for i in sel.ids},
                    text=("not " if sel.negated else "") + " / ".join(pc.POSECODES[i].text for i in sel.ids),
                ))
        return rows


# ---- rules ------------------------------------------------------------------------------------
def _words(text: str) -> list[str]:
    return re.findall(r"[a-z']+|-", text.lower().replace("-", " "))


def _clauses(phrase: str) -> list[str]:
    """Split a phrase into clauses when every part reads better on its own than the whole."""
    parts = [p for p in _SPLIT.split(phrase.strip().strip(".")) if p and len(_words(p)) > 0]
    if len(parts) <= 1:
        return [phrase.strip().strip(".")]
    whole = _best(_neutral(phrase)[0])[1]
    part_sims = [_best(_neutral(p)[0])[1] for p in parts]
    if min(part_sims) > whole + 0.02 or np.mean(part_sims) > whole + 0.08:
        return parts
    return [phrase.strip().strip(".")]


def _neutral(clause: str) -> tuple[str, str | None, bool]:
    """(clause without side/negation words, side or None, negated). The side is the first side
    word's, or the one after "with" (the instrument)."""
    words = _words(clause)
    side, negated, keep = None, False, []
    # the instrument's side acts: "gripping the left shoulder with the right hand" is a right-handed action
    instrument = next((SIDE_WORDS[w] for i, w in enumerate(words) if w in SIDE_WORDS and "with" in words[max(0, i - 2):i]),
                      None)
    for i, w in enumerate(words):
        if w in SIDE_WORDS:
            s = SIDE_WORDS[w]
            side = side or instrument or s
            continue
        if negates(w):
            negated = True
            continue
        keep.append(w)
    if side is None:
        if any(w in PLURALS for w in words) and not any(w in ONE_WORDS for w in words):
            side = "plural"
        elif any(w in ONE_WORDS for w in words):
            side = "one"
    text = " ".join(keep) or clause
    return text, side, negated


@lru_cache(maxsize=1)
def _vocab():
    from interact.text.encoder import encode

    from interact.text.pose.actions import load

    names, texts = [], []
    for name, (_, _, phr) in CONCEPTS.items():
        for t in phr:
            names.append(name)
            texts.append(" ".join(_words(t)))
    for name, action in load().items():
        for t in action.phrases:
            names.append(ACTION + name)
            texts.append(" ".join(_words(t)))
    emb = np.asarray(encode(texts), dtype=np.float32)
    return names, texts, emb


def _sims(text: str) -> dict[str, tuple[float, str]]:
    """concept -> (best similarity, best phrasing) for one side-neutral clause."""
    from interact.text.encoder import encode

    names, texts, emb = _vocab()
    e = np.asarray(encode([text]), dtype=np.float32)[0]
    s = emb @ e
    out: dict[str, tuple[float, str]] = {}
    for n, t, v in zip(names, texts, s):
        if n not in out or v > out[n][0]:
            out[n] = (float(v), t)
    return out


def _best(text: str) -> tuple[str, float]:
    sims = _sims(text)
    name = max(sims, key=lambda k: sims[k][0])
    return name, sims[name][0]


def _expand(concept: str, side: str | None) -> tuple[tuple[str, ...], str, str]:
    """Posecode ids, mode and a display id for a concept read with a side."""
    mapping, default, _ = CONCEPTS[concept]
    pattern, _, both_id = mapping.partition("|")
    if "{s}" not in pattern:
        return (pattern,), "all", pattern
    if side in ("left", "right"):
        i = pattern.format(s=side)
        return (i,), "all", i
    if side == "plural" or side == "both" or (side is None and default == "both"):
        if both_id:
            return (both_id,), "all", both_id
        ids = tuple(pattern.format(s=s) for s in pc.SIDES)
        return ids, "all", "+".join(ids)
    ids = tuple(pattern.format(s=s) for s in pc.SIDES)
    return ids, "any", "|".join(ids)


def _is_sided(name: str) -> bool:
    return not name.startswith(ACTION) and "{s}" in CONCEPTS[name][0]


def _match_clause(clause: str, sims: dict, min_similarity: float, margin: float,
                  actions: list[ActionMatch] | None = None, allowed: set[str] | None = None) -> list[SelectedPosecode] | None:
    """The posecodes a clause asks for ([] when it is understood and asks for none), None when
    nothing matches it; `sims`: its side-neutral words' `_sims`."""
    _, side, negated = _neutral(clause)
    if allowed is not None:
        sims = {k: v for k, v in sims.items() if not k.startswith(ACTION) or k[len(ACTION):] in allowed}
    ranked = sorted(sims, key=lambda k: -sims[k][0])
    if side in ("left", "right"):
        # a side word asks for a one-sided concept: prefer one close behind an unsided winner
        sided = [k for k in ranked if _is_sided(k)]
        if sided and not _is_sided(ranked[0]) and not ranked[0].startswith(ACTION) \
                and sims[sided[0]][0] >= sims[ranked[0]][0] - SIDED_MARGIN:
            ranked.remove(sided[0])
            ranked.insert(0, sided[0])
    best = ranked[0]
    if sims[best][0] < min_similarity:
        return None
    if best.startswith(ACTION):   # an action: its posecodes and touches, nothing else from this clause
        if negated:
            return None
        got = _action(best[len(ACTION):], clause, sims[best], side)
        if actions is not None and not any((a.action, a.side) == (got.action, got.side) for a in actions):
            actions.append(got)
        return [SelectedPosecode(i, clause, got.matched, got.similarity, False, (i,), "all", best) for i in got.posecodes]
    ranked = [k for k in ranked if not k.startswith(ACTION)]
    out = []
    for name in ranked:
        sim, phr = sims[name]
        if name != best and (sim < sims[best][0] - margin or sim < min_similarity):
            break
        if not CONCEPTS[name][0]:   # understood, nothing to measure
            if name == best:
                return out
            continue
        ids, mode, disp = _expand(name, side)
        if any(_modified(i, clause) != i for i in ids):
            ids = tuple(_modified(i, clause) for i in ids)
            disp = ("|" if mode == "any" else "+").join(ids)
        sel = SelectedPosecode(disp, clause, phr, sim, negated, ids, mode, name)
        if out and any(_conflict(sel, o) for o in out):
            continue
        out.append(sel)
    return out


def best_action(clause: str) -> ActionMatch | None:
    """The library action nearest a clause (whatever its similarity), read with the clause's side."""
    text, side, negated = _neutral(clause)
    sims = {k: v for k, v in _sims(text).items() if k.startswith(ACTION)}
    if not sims or negated:
        return None
    name = max(sims, key=lambda k: sims[k][0])
    return _action(name[len(ACTION):], clause, sims[name], side)


def nearest_actions(clause: str, k: int = 3) -> list[tuple[str, float]]:
    """The `k` library actions nearest a clause by meaning: [(name, similarity)], best first."""
    sims = {n[len(ACTION):]: v[0] for n, v in _sims(_neutral(clause)[0]).items() if n.startswith(ACTION)}
    return sorted(sims.items(), key=lambda kv: -kv[1])[:k]


def _action(name: str, clause: str, sim: tuple[float, str], side: str | None) -> ActionMatch:
    from interact.text.pose.actions import load

    a = load()[name]
    acting = side if side in ("left", "right") else a.side
    ids, touches = a.resolve(acting)
    ids = tuple(_modified(i, clause) for i in ids)
    return ActionMatch(name, clause, sim[1], sim[0], acting, ids, touches, a.posture, a.holds)


def _modified(pid: str, clause: str) -> str:
    """The posecode a modifier word of the clause turns `pid` into ("fully bent", "held wide")."""
    words = set(_words(clause))
    for word, table in MODIFIERS.items():
        if word in words:
            for s in pc.SIDES:
                for a, b in table.items():
                    if pid == a.format(s=s):
                        return b.format(s=s)
    return pid


def _conflict(a: SelectedPosecode, b: SelectedPosecode) -> bool:
    if a.negated or b.negated:  # "not X" only contradicts "X"
        return set(a.ids) == set(b.ids) and a.negated != b.negated
    for i in a.ids:
        for j in b.ids:
            if i == j and a.negated != b.negated:
                return True
            if pc.conflicts(i, j):
                return True
            pi, pj = pc.POSECODES[i], pc.POSECODES[j]
            if i != j and pi.kind == pj.kind == "posture" and set(pi.limbs) & set(pj.limbs):
                return True
    return False


def _overrides(a: SelectedPosecode, b: SelectedPosecode) -> bool:
    """True when `b` is a posture one of whose parts `a` (not a posture) contradicts."""
    if a is b or a.negated or b.negated:
        return False
    if any(pc.POSECODES[i].kind == "posture" for i in a.ids):
        return False
    parts = [t for i in b.ids if pc.POSECODES[i].kind == "posture" for t in pc.POSECODES[i].terms if isinstance(t, str)]
    return any(pc.conflicts(i, t) for i in a.ids for t in parts)


def _resolve(selected: list[SelectedPosecode]) -> list[SelectedPosecode]:
    """Drop duplicates and, of contradicting posecodes, keep the one matched most strongly."""
    keep: list[SelectedPosecode] = []
    for sel in sorted(selected, key=lambda s: -s.similarity):
        if any(k.ids == sel.ids and k.negated == sel.negated for k in keep):
            continue
        if any(_conflict(sel, k) for k in keep):
            continue
        keep.append(sel)
    # a statement about one joint overrides what a posture implies for it: "sits down and stretches
    # out both legs" keeps the straight knees, not sitting's bent ones
    keep = [k for k in keep if not any(_overrides(o, k) for o in keep)]
    order = {id(s): n for n, s in enumerate(selected)}
    return sorted(keep, key=lambda s: order[id(s)])
