"""Prompts into an `Intent`: posture, body-part <-> object-part relations, pose phrases, leftovers.

Open vocabulary by MiniLM similarity: a prompt is split into clauses; the word n-grams of each
clause are matched against the body-part vocabulary and the scene's object and part names; each
clause is matched against the scene's affordance phrases (plus "looking at the X"-style phrases
that touch nothing, so a clause that merely names an object does not become a contact) and
against posture phrasings. Sides (left/right/both/one) and negation are rules. Rules of the
result:

- a clause naming a body part and a scene part ("hands on the piano keys") is a relation; the
  body part takes the affordance's finer part of the same family ("hands" -> "fingertips");
- a clause matching an affordance ("perched on the bench") brings its contacts and posture;
- explicit relations override affordance relations on the same body-part family and side;
- a clause naming no object ("sitting") brings weak contacts: another clause's affordance on the
  same body part wins ("sitting and paddling a boat": the boat's seat, not the floor);
- prepositions are rules: "on / in / across / along ..." say the clause touches what it names (an
  affordance need only beat the non-contact phrases), "at / next to / in front of ..." only say
  where ("sitting at the piano": the bench, not the piano's `play`);
- words that name a body part but no contact are idioms: "face down" / "belly up" (which way the
  body faces; it rules out affordances resting the other side), "on foot", "by hand";
- a posture that needs support gets it: standing-like -> soles on the floor, sitting -> a seat
  (or the floor), lying -> a bed/seat (or the floor), except for a limb the prompt leaves open
  ("on one leg", "on one knee"); relations never name an absent object;
- everything else is a pose phrase (for the pose-text score) or `unknown`, never dropped, and a
  prompt naming an object the scene lacks gets a warning.

The parse runs in named steps: each clause is read (`_read_clause`) and handed to the first
step that takes it (`_CLAUSE_STEPS`); then the posture is chosen, affordances waiting on it are
settled, relations are merged, the posture's support is added, the pose score is made and the
contacts the result implies without words are found (`Intent.implied`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from interact.body.parts_vocab import base_name, family, overlaps, sided, split_part
from interact.body.self_contact import HEAD_REGIONS
from interact.errors import InteractError
from interact.text.words import negates
from interact.text.language import tuning as T
from interact.text.language import vocab as V
from interact.text.language.clauses import WORD, Mention, facing_of, preposition
from interact.text.language import self_touch
from interact.text.language.intent import Implied, Intent, Relation, SelfContact
from interact.text.language.lexicon import FloorOnly, as_words
from interact.text.language.matching import Matcher
from interact.text.pose.actions import load as ACTIONS
from interact.text.pose.posecodes import ground_contacts
from interact.text.pose.score import TextScore, best_action, nearest_actions

WIDE = frozenset({"wide", "widely", "spread", "apart"})


@dataclass
class _Clause:
    """One clause as read: its words, mentions, embedding and the posture it states."""

    text: str
    tokens: list[str]
    emb: object
    bodies: list[Mention]
    objs: list[Mention]
    missing: list[Mention]
    negated: bool
    posture: str | None
    p_score: float
    facing: str | None
    props: list[Mention] = field(default_factory=list)
    touches: bool = False   # the clause asks for a self-contact


@dataclass
class _State:
    """What the clauses have asked for so far."""

    intent: Intent
    explicit: list[Relation] = field(default_factory=list)
    from_aff: list[tuple[bool, tuple[str, str], Relation]] = field(default_factory=list)   # (weak, affordance, relation)
    stated: list[tuple[float, str, str]] = field(default_factory=list)   # (score, posture, clause)
    implied: list[str] = field(default_factory=list)
    tentative: list[tuple[tuple[str, str], str | None, list[Relation]]] = field(default_factory=list)
    unnamed: list[str] = field(default_factory=list)   # absent objects a posture was stated on ("sitting on the chair")
    previous: set[str] = field(default_factory=set)    # objects the last clause named
    before: set[str] = field(default_factory=set)      # ... and the one before it (for the clause now read)
    all_places: set[str] = field(default_factory=set)  # objects named only as where the body is ("at the table")
    wide: list[str] = field(default_factory=list)       # clauses with a spreading word ("held wide")
    codes: set[str] = field(default_factory=set)        # posecodes the pose phrases select


# ---------------------------------------------------------------------------------------------
# reading a clause

def _read_clause(p: Matcher, text: str, tokens: list[str], mentions: list[Mention], emb) -> _Clause:
    """The clause's mentions by kind, its negation, facing and the posture it states."""
    bodies = [m for m in mentions if m.kind == "body"]
    objs = [m for m in mentions if m.kind == "scene"]
    posture, p_score = p.posture_of(emb)
    if objs and not bodies:   # "standing in front of the piano": the posture is in the words before the place
        lead = p.lead_words(tokens, objs[0].start)
        if lead:
            p2, s2 = p.posture_of(p.encode([lead])[0])
            if p2 is not None and s2 > p_score:
                posture, p_score = p2, s2
    if len(bodies) >= 2 and not objs:   # "hands on the knees": a body-body contact states no posture
        p_score = 0.0
    return _Clause(text, tokens, emb, bodies, objs, [m for m in mentions if m.kind == "missing"],
                   any(map(negates, tokens)), posture, p_score, facing_of(tokens),
                   [m for m in mentions if m.kind == "prop"])


def _take_affordance(p: Matcher, st: _State, i: int, score: float, clause: str, bodies=(), strict: bool = False,
                     weak: bool = False) -> None:
    """Take affordance i's contacts; `strict`: only if its posture fits the final one; `weak`:
    matched by a clause that names no object ("sitting"), so any other affordance's contacts on
    the same body part win ("sitting and paddling the boat": the boat's seat, not the floor)."""
    a = p.s.affordances[i]
    one = {family(b.base) for b in bodies if b.side == "one" or strict}
    one |= {T.LIMB.get(f, f) for f in one}
    sided = {(T.LIMB.get(family(b.base)), b.side) for b in bodies if b.side in ("left", "right")}
    rels = []
    for c in a.contacts:
        fam = family(c.body_part)
        cside = split_part(c.body_part)[1]
        if fam in one or T.LIMB.get(fam) in one:   # "kneeling on one knee": which one is the pose score's
            continue
        limb = T.LIMB.get(fam)
        if any(lb == limb and cside != side for lb, side in sided):   # "standing on the right leg"
            continue
        rels.append(Relation(c.body_part, c.object_part, c.kind, clause, score, "affordance"))
    if strict:
        st.tentative.append(((a.object, a.action), a.posture, rels))
        return
    if (a.object, a.action) not in st.intent.affordances:
        st.intent.affordances.append((a.object, a.action))
    st.from_aff.extend((weak, (a.object, a.action), r) for r in rels)
    if a.posture:
        st.implied.append(a.posture)


# ---------------------------------------------------------------------------------------------
# clause steps: each takes the clause (returns True) or leaves it to the next

def _note_props(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "holding a phone to the ear": a hand-held object is a prop, never looked for in the scene."""
    for m in c.props:
        note = f"{m.target}: held object, not in the scene"
        if note not in st.intent.props:
            st.intent.props.append(note)
            st.intent.warnings.append(note)
    return False


def _action_naming_things(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "standing in the yoga tree pose": an action of the library explains words that would
    otherwise name a missing object."""
    if not c.missing or c.objs:
        return False
    a = best_action(c.text)
    if a is None or a.similarity < T.T_ACTION:
        return False
    st.intent.pose_phrases.append(c.text)
    if c.p_score >= T.T_POSTURE:
        st.stated.append((c.p_score, c.posture, c.text))
    return True


def _self_contact(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "hands on the knees", "covering the eyes with both hands": body part on body part (the
    clause is read on, for its pose phrase)."""
    if c.objs or c.missing:
        return False
    found = self_touch.read(c.tokens, c.bodies, c.negated, c.text)
    c.touches = bool(found)
    st.intent.self_contacts += found
    return False


def _warn_missing(p: Matcher, st: _State, c: _Clause) -> bool:
    """A clause naming an object the scene lacks: the object is missing (and the clause is read on)."""
    have = _have(p)
    for m in c.missing:
        _note_missing(st.intent, m.target, c.text, f"{p.scene_name} has no {m.target} (it has: {have})",
                      f"the prompt names '{m.target}' ('{c.text}') but {p.scene_name} has no such object "
                      f"(it has: {have}); that clause makes no contact")
    return False


def _negated(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "not touching the piano" is not supported (reported); "not bending" is a pose phrase."""
    if not c.negated:
        return False
    if c.objs or c.missing:
        st.intent.unknown.append(c.text)
        st.intent.warnings.append(f"'{c.text}': negated contacts are not supported; ignored")
    else:
        st.intent.pose_phrases.append(c.text)
    return True


def _names_missing_object(p: Matcher, st: _State, c: _Clause) -> bool:
    """A clause about an absent object makes no contact with it. A posture it states still holds,
    on what the scene gives for that posture ("sitting on the chair" where there is only a bench:
    the bench; the chair stays missing). A clause with neither a posture nor a body part ("playing
    the guitar") is not understood."""
    if not c.missing:
        return False
    if c.p_score >= T.T_POSTURE:
        st.stated.append((c.p_score, c.posture, c.text))
        st.unnamed += [m.text for m in c.missing]
    elif not c.bodies:
        st.intent.unknown.append(c.text)
    return True


def _remember_objects(p: Matcher, st: _State, c: _Clause) -> bool:
    """The objects this clause names become the ones a following bare verb acts on."""
    named = {p.s.object_of(m.target) for m in c.objs}
    st.before, st.previous = st.previous, named or st.previous
    return False


def _body_on_body(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "hands on the knees": body on body, for the pose score."""
    if len(c.bodies) >= 2 and not c.objs:
        st.intent.pose_phrases.append(c.text)
        return True
    return False


def _kept_apart(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "the right foot lifted off the ground": a body part kept from what it names is a pose phrase,
    no contact."""
    if not (c.bodies and c.objs) or any(preposition(c.tokens, o.start) != "apart" for o in c.objs):
        return False
    st.intent.pose_phrases.append(c.text)
    return True


def _explicit_contact(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "hands on the piano keys": a relation per subject body part, plus the affordance it belongs to."""
    if not (c.bodies and c.objs):
        return False
    n_explicit = len(st.explicit)
    subjects = [b for b in c.bodies if b.start < c.objs[0].start] or [b for b in c.bodies if b.start > c.objs[-1].start]
    for b in subjects:
        after = [o for o in c.objs if o.start > b.start] or c.objs
        o = after[0]
        part = p.resolve_part(o, b.base, c.posture if c.p_score >= T.T_POSTURE else None)
        said_kind = p.kind_of(c.tokens)
        for part, body_part, aff_kind in p.sided(b, part, st.intent.warnings, c.text, c.tokens,
                                                 plural_object=o.text.endswith("s")):
            kind = said_kind or aff_kind or "on"
            st.explicit.append(Relation(body_part, part, kind, c.text, min(b.score, o.score), "explicit"))
    named = {p.s.object_of(m.target) for m in c.objs}
    s, i, null = p.match_affordance(c.emb, named, facing=c.facing)
    if s >= T.T_AFF_EXPLICIT and s >= null + T.MARGIN:
        _take_affordance(p, st, i, s, c.text, c.bodies, strict=True)
    else:   # "holding the paddle with both hands": the affordance whose contact this is
        i = p.affordance_with(st.explicit[n_explicit:], c.emb)
        if i >= 0:
            _take_affordance(p, st, i, s, c.text, c.bodies, strict=True)
    # "feet on the floor" is near "on his feet": no posture; "both hands resting on its top": the
    # hands rest, not the body (a clause whose subject is a body part states no body posture)
    content = [k for k, t in enumerate(c.tokens) if t not in V.STOPWORDS]
    part_subject = bool(content) and any(b.start <= content[0] < b.end for b in c.bodies)
    if c.p_score >= T.T_POSTURE_EXPLICIT and not part_subject:
        st.stated.append((c.p_score, c.posture, c.text))
    return True


def _affordance(p: Matcher, st: _State, c: _Clause) -> bool:
    """ "perched on the bench", "sitting", "sits at the piano and plays": an affordance's contacts
    (not for a clause about the body itself: "hugging the knees")."""
    if c.touches and not c.objs:
        return False
    named = {p.s.object_of(m.target) for m in c.objs}
    preps = [preposition(c.tokens, o.start) for o in c.objs]
    # "walking on a bridge": a contact preposition says the clause touches what it names, so an
    # affordance only has to beat the non-contact phrases ("walking towards the bridge")
    margin = 0.0 if "contact" in preps else T.MARGIN
    # "sitting at the piano": a posture at a place; the place is not what the body rests on
    at_place = bool(c.objs) and c.p_score >= T.T_POSTURE and all(x == "place" for x in preps)
    where = set() if at_place else named
    places = frozenset(named) if at_place else frozenset()   # not what the body rests on
    st.all_places |= places
    if "contact" in preps and "place" in preps:   # "sitting on the ground next to the bench": the ground
        where = {p.s.object_of(o.target) for o, x in zip(c.objs, preps) if x != "place"}
    said = c.posture if c.p_score >= T.T_POSTURE else None
    s, i, null, thr = -1.0, -1, -1.0, T.T_AFF_OBJ
    if not c.objs and not c.bodies and st.before:
        # "sits at the piano and plays", "sitting on the couch, leaning back": a bare verb acts on
        # the previous clause's object first
        s, i, null = p.match_affordance(c.emb, st.before, said, c.facing)
        where = st.before
    other_pose = not c.objs and c.posture is None and float((p.v.posture_emb @ c.emb).max()) >= T.T_POSTURE
    if not (i >= 0 and s >= thr and s >= null + margin) and not other_pose:   # "on all fours": no kneel
        s, i, null = p.match_affordance(c.emb, where if c.objs else set(), said, c.facing, places)
        thr = T.T_AFF_OBJ if (where and c.objs) else T.T_AFF
        where = where if c.objs else set()
    if not (i >= 0 and s >= thr and s >= null + margin):
        return False
    _take_affordance(p, st, i, s, c.text, c.bodies, weak=not where)
    if c.p_score >= T.T_POSTURE:
        st.stated.append((c.p_score, c.posture, c.text))
    if c.bodies or (not c.objs and c.p_score >= T.T_POSTURE):
        # "squatting", "kneeling on one knee", "standing on the right leg": also a pose to score
        st.intent.pose_phrases.append(c.text)
    return True


def _stated_posture(p: Matcher, st: _State, c: _Clause) -> bool:
    """A clause that states a posture and matches no affordance: the posture, and a pose to score
    (a self-contact's body words state none: "hugging the knees" is no kneeling)."""
    if c.p_score < T.T_POSTURE or c.touches:
        return False
    st.stated.append((c.p_score, c.posture, c.text))
    st.intent.pose_phrases.append(c.text)
    return True


def _pose_or_unknown(p: Matcher, st: _State, c: _Clause) -> bool:
    """The rest: a pose description for the pose-text score, or not understood."""
    pose_like = float((p.v.pose_emb @ c.emb).max())
    if (c.bodies or c.touches or pose_like >= T.T_POSE) and not c.objs:
        st.intent.pose_phrases.append(c.text)
    elif not c.objs and (a := best_action(c.text)) is not None and a.similarity >= T.T_ACTION_OTHER:
        st.intent.pose_phrases.append(c.text)   # "conducting an orchestra": an action of the library
    else:
        st.intent.unknown.append(c.text)
    return True


# what each clause step reads a clause as, for `interact parse`
_READ_AS = {"_action_naming_things": "action", "_negated": "negated pose phrase", "_names_missing_object": "names a missing object",
            "_body_on_body": "pose phrase (body on body)", "_kept_apart": "pose phrase (kept off an object)",
            "_explicit_contact": "contact", "_affordance": "affordance", "_stated_posture": "posture",
            "_pose_or_unknown": "pose phrase"}

_CLAUSE_STEPS = (_note_props, _action_naming_things, _warn_missing, _self_contact, _negated, _names_missing_object,
                 _remember_objects, _body_on_body, _kept_apart, _explicit_contact, _affordance, _stated_posture, _pose_or_unknown)


# ---------------------------------------------------------------------------------------------
# after the clauses

def _find_actions(st: _State) -> TextScore:
    """The pose phrases matched (once: the score is made from these matches) and the library
    actions they name; the actions' postures, and those of whole-body posecodes (a lunge, a bow),
    are implied (a stated one wins)."""
    ts = TextScore.from_phrases(st.intent.pose_phrases)
    st.codes = {i for sel in ts.posecodes if not sel.negated and sel.mode == "all" for i in sel.ids}
    st.implied += [p for p in (ACTIONS()[a.action].body_posture for a in ts.actions) if p]
    st.implied += [posture for sel in ts.posecodes for i in sel.ids for prefix, posture in T.POSECODE_POSTURES
                   if i.startswith(prefix) and not sel.negated]
    return ts


def _accept_actions(st: _State, found: TextScore) -> None:
    """Keep the actions that fit the prompt: their posture goes with the chosen one, and a clause
    that names its own self-contact keeps an action only if it moves the same part ("left foot
    on the right thigh" is not "hand on the thigh"). Their touches become self-contacts, unless
    the clause states its own; the pose score keeps the kept actions only (from the same
    matches), and what is still not understood gets the three nearest actions."""
    intent = st.intent
    explicit = list(intent.self_contacts)
    for a in found.actions:
        posture = ACTIONS()[a.action].body_posture
        if posture and intent.posture and posture != intent.posture \
                and frozenset((posture, intent.posture)) not in T.COMPATIBLE_POSTURES:
            continue
        said = [x for x in explicit if x.clause in a.clause or a.clause in x.clause]
        if said and a.touches and not {family(b) for b, _ in a.touches} & {family(x.body_part) for x in said}:
            continue
        if any(x.apart for x in said):   # "the hands away from the face" is no action that touches it
            continue
        intent.actions.append({"action": a.action, "clause": a.clause, "matched": a.matched,
                               "similarity": round(a.similarity, 4), "side": a.side})
        have = {x.body_part for x in explicit}
        for body_part, surface in ([] if said else a.touches):   # a clause that says its contacts has those
            if body_part not in have and not any((x.body_part, x.surface) == (body_part, surface)
                                                 for x in intent.self_contacts):
                intent.self_contacts.append(SelfContact(body_part, surface, False, a.clause, "action"))
    intent.pose_score = ts = found.allowing({a["action"] for a in intent.actions})
    for clause in intent.unknown + [u for u in ts.unmatched if u not in intent.unknown]:
        near = [name for name, _ in nearest_actions(clause)]
        intent.suggestions[clause] = near
        intent.warnings.append(f"'{clause}' is not understood; nearest known actions: {', '.join(near)}")


def _at_head(surface: str) -> bool:
    """A surface of the head: the head, face and neck, or a region of them (forehead, chin, an ear)."""
    return family(surface) == "head" or base_name(surface) in HEAD_REGIONS


def _pose_score(intent: Intent) -> None:
    """The score the optimiser holds the pose to: the pose phrases' (a walk the words say no more
    of: "walking"), with the posecodes rules ask for ("held wide"; a hand at the head keeps the
    head up); None when nothing is asked of the pose."""
    rules = [(x["id"], x["clause"]) for x in intent.posecodes]
    if any(_at_head(c.surface) and not c.apart for c in intent.self_contacts):
        rules.append(("head_upright", "(a hand goes to the head, the head stays up)"))
    score = intent.pose_score
    if not intent.pose_phrases and intent.posture == "walking":   # the stride is the posture's only mark
        score = TextScore.from_phrases(["walking"], allowed=set())
    intent.pose_score = score.with_rules(rules) if score.phrases or rules else None


def _held_wide(st: _State, relations: list[Relation]) -> None:
    """ "the paddle held wide": a clause with a spreading word, and both hands on one thing, sets
    the hands apart."""
    by_part: dict[str, set[str]] = {}
    for r in relations:
        if family(r.body_part) == "hand":
            by_part.setdefault(r.object_part, set()).update(
                {"left", "right"} if split_part(r.body_part)[1] == "both" else {split_part(r.body_part)[1]})
    if not any(sides >= {"left", "right"} for sides in by_part.values()):
        return
    for clause in st.wide:
        if not any(x["id"] == "hands_wide" for x in st.intent.posecodes):
            st.intent.posecodes.append({"id": "hands_wide", "clause": clause})


def _choose_posture(st: _State) -> None:
    """A stated posture (best score) beats one an affordance implies, except that a stated lean
    takes the sitting or standing its supports imply."""
    intent = st.intent
    if st.stated:
        # near-ties (within TIE) go to the more specific posture, so that 1e-7 differences in
        # embeddings (batch composition) never flip the result
        best = max(sc for sc, _, _ in st.stated)
        close = {x for sc, x, _ in st.stated if sc >= best - T.TIE}
        spec = T.SPECIFICITY
        intent.posture = min(close, key=lambda x: (spec.index(x) if x in spec else len(spec), x))
        # leaning is how, not what: "relaxing on the sofa, leaning back against the backrest" sits
        seated = [x for x in st.implied if x != "leaning" and frozenset((x, "leaning")) in T.COMPATIBLE_POSTURES]
        if intent.posture == "leaning" and seated:
            intent.posture = seated[0]
        others = {x for _, x, _ in st.stated} - {intent.posture}
        others = {x for x in others if frozenset((x, intent.posture)) not in T.COMPATIBLE_POSTURES}
        if others:
            intent.warnings.append(f"the prompt states several postures ({intent.posture}, {', '.join(sorted(others))}); "
                                   f"using {intent.posture}")
    elif st.implied:
        intent.posture = st.implied[0]
    if intent.posture is None:
        intent.posture = next((x for _, x, _ in st.tentative if x), None)


def _settle_tentative(st: _State) -> None:
    """Affordances found beside explicit contacts count when their posture is the chosen one."""
    for key, posture, rels in st.tentative:
        if posture is None or posture == st.intent.posture:
            if key not in st.intent.affordances:
                st.intent.affordances.append(key)
            st.from_aff.extend((False, key, r) for r in rels)


def _merge_relations(st: _State) -> list[Relation]:
    """Explicit words override the affordances' contacts on the same limb; a weak affordance that
    kept no contact is dropped."""
    relations = list(st.explicit)
    kept: dict[tuple[str, str], int] = {}
    for weak, key, r in sorted(st.from_aff, key=lambda x: x[0]):   # stable: strong ones first
        kept.setdefault(key, 0)
        if not any(overlaps(r.body_part, e.body_part) for e in relations):
            relations.append(r)
            kept[key] += 1
    weak_lost = {key for weak, key, _ in st.from_aff if weak and not kept.get(key)}
    st.intent.affordances = [a for a in st.intent.affordances if a not in weak_lost]
    return relations


def _one_foot(p: Matcher, st: _State, relations: list[Relation]) -> list[Relation]:
    """ "balancing on the left foot with the right foot lifted off the ground": the body stands on
    the one sole the pose phrases leave down."""
    if "floor.surface" not in p.s.parts or any(family(r.body_part) in ("foot", "sole", "leg") for r in relations):
        return []
    down = {s for s in ("left", "right") if f"standing_on_{s}_leg" in st.codes}
    down |= {o for s, o in (("left", "right"), ("right", "left")) if f"{s}_leg_raised" in st.codes
             or f"{s}_knee_raised" in st.codes or f"{s}_foot_raised" in st.codes}
    if len(down) != 1:
        return []
    side = down.pop()
    return [Relation(f"{side}_sole", "floor.surface", "on", "(standing on one foot)", 1.0, "posture")]


def _support(p: Matcher, intent: Intent, relations: list[Relation], prompt: str, places=frozenset()) -> list[Relation]:
    """Relations a posture needs and the prompt did not give: standing-like -> soles on the
    floor; sitting / lying / riding -> the best matching affordance with that posture, else the floor."""
    posture = intent.posture
    if posture is None:
        return []
    has_floor = "floor.surface" in p.s.parts
    fams = {family(r.body_part) for r in relations}
    one_limb = re.search(r"\bone (knee|leg|foot)\b", prompt, re.IGNORECASE)
    if posture in T.STANDING_LIKE:
        if "foot" in fams or not has_floor or one_limb:   # "standing on one leg": which is the pose score's
            return []
        return [Relation("soles", "floor.surface", "on", f"({posture})", 1.0, "posture")]
    if posture == "kneeling":
        if "leg" in fams or not has_floor or one_limb:
            return []
        return [Relation("knees", "floor.surface", "on", "(kneeling)", 1.0, "posture")]
    need = {"sitting": "seat", "riding": "seat", "lying": None}.get(posture)
    if (need and need in fams) or (posture == "lying" and fams & {"back", "front", "seat"}):
        return []
    gives = {"sitting": {"seat"}, "riding": {"seat"}, "lying": {"back", "front", "seat"}}[posture]
    front = re.search(r"\b(front|stomach|belly)\b", prompt, re.IGNORECASE) or facing_of(
        WORD.findall(prompt.lower())) == "down"
    if posture == "lying":   # lying face down rests the front, otherwise the back
        gives = {"front"} if front else {"back", "seat"}
    cands = [i for i, a in enumerate(p.s.affordances) if a.posture == posture and gives & {
        family(c.body_part) for c in a.contacts}]
    cands = [i for i in cands if p.s.affordances[i].object not in places] or cands   # "at the table": not on it
    if cands:
        emb = p.encode(prompt)[0]
        sims = p.s.aff_emb @ emb - p.s.aff_penalty - T.FLOOR_PENALTY * p.s.floor_furniture
        best = max(cands, key=lambda i: max(sims[k] for k, (_, j) in enumerate(p.s.aff_texts) if j == i))
        a = p.s.affordances[best]
        if (a.object, a.action) not in intent.affordances:
            intent.affordances.append((a.object, a.action))
        return [Relation(c.body_part, c.object_part, c.kind, f"({posture})", 1.0, "posture")
                for c in a.contacts if not any(overlaps(c.body_part, r.body_part) for r in relations)]
    if not has_floor or posture == "riding":
        return []
    if posture == "sitting":
        return [Relation("buttocks", "floor.surface", "on", "(sitting)", 1.0, "posture")]
    return [Relation("belly" if front else "back", "floor.surface", "on", "(lying)", 1.0, "posture")]


def _implied(scene, intent: Intent) -> list[Implied]:
    """Contacts a person expects without saying them: standing, the soles rest on the floor; off
    the feet with nothing to rest on (kneeling, on all fours), the parts the requested pose puts
    on the ground do (`_on_the_ground`); seated on furniture, the feet rest on the floor, unless
    the prompt places the feet itself, the posture is riding/lying, or the floor in front of the
    seat is out of reach or covered (a boat's hull, a high stool)."""
    if "floor.surface" not in scene.part_names():
        return []
    supports = [r for r in intent.relations if base_name(sided(r.body_part)[0]) in T.SUPPORT_POSTURE and r.kind == "on"]
    if not supports and intent.posture in (None, *T.STANDING_LIKE):
        return [Implied("soles", "floor.surface", "on", "(implied: standing on the floor)", 0.5, "implied")]
    if not supports and intent.posture != "sitting":
        return _on_the_ground(intent)
    if intent.posture != "sitting":
        return []
    feet = {"feet", "soles", "heels", "toes", "left_foot", "right_foot", "left_sole", "right_sole", "legs"}
    if any(r.body_part in feet for r in intent.relations):
        return []
    seat = next((r for r in intent.relations if r.body_part == "buttocks"), None)
    if seat is not None and scene.owner(seat.object_part).type == "floor":
        return []                                   # sitting on the floor itself
    if seat is not None:
        floor = scene.floor_height or 0.0
        mesh = scene.part_mesh(seat.object_part)
        if mesh.bounds[1, 2] - floor > 0.65:      # too high for the feet to reach the floor
            return []
        facing = np.asarray(scene.owner(seat.object_part).facing, dtype=float)
        centre = np.asarray(mesh.centroid)
        probe = np.array([[*(centre[:2] + 0.35 * facing[:2]), floor + 0.01]])
        if scene.sdf(probe)[0] < 0.009:             # the floor is not the nearest surface there
            return []
    return [Implied("soles", "floor.surface", "on", "(implied: seated feet rest on the floor)", 0.5, "implied")]


def _on_the_ground(intent: Intent) -> list[Implied]:
    """Floor contacts of a body off its feet with nothing to rest on: the ground contacts of the
    pose score's posecodes (an "either side" posecode gives a group of options, kneeling on
    either knee), else both knees when kneeling."""
    out, group = [], 0
    for sel in (intent.pose_score.posecodes if intent.pose_score is not None else []):
        if sel.negated:
            continue
        options = [ground_contacts(i) for i in sel.ids] if sel.mode == "any" else [
            [p for i in sel.ids for p in ground_contacts(i)]]
        options = [o for o in options if o]
        for k, parts in enumerate(options):
            alt = (group, k) if len(options) > 1 else None
            out += [Implied(p, "floor.surface", "on", f"(implied: {sel.phrase})", 0.5, "posture", alt) for p in parts
                    if not any(r.body_part == p and r.alternative == alt for r in out)]
        group += len(options) > 1
    if not out and intent.posture == "kneeling":
        out = [Implied("knees", "floor.surface", "on", "(implied: kneeling)", 0.5, "posture")]
    return out


def _note_ambiguous(p: Matcher, intent: Intent, prompt: str) -> None:
    """Warn when a relation's object is one of several of its type the prompt does not tell apart."""
    words = set(WORD.findall(prompt.lower()))
    for obj in dict.fromkeys(r.object_part.partition(".")[0] for r in intent.relations):
        typ = p.s.objects.get(obj)
        same = [o for o, t in p.s.objects.items() if t == typ]
        own = set(WORD.findall(as_words(obj).lower())) - set(WORD.findall(as_words(typ).lower()))
        if len(same) > 1 and not own & words:
            intent.warnings.append(f"'{as_words(typ)}' could be any of {', '.join(same)}: using {obj} "
                                   f"(name it, e.g. '{as_words(same[-1])}', to choose)")


def _parse(p: Matcher, prompt: str) -> Intent:
    st = _State(Intent(prompt=prompt))
    clauses = p.clauses(prompt)
    if not clauses:
        raise InteractError(f"the prompt {prompt!r} has no words: pass a sentence such as 'sitting on the bench'")
    said: dict = {}
    resolved, wording = [], []   # each clause with its references filled in, and the words encoded for it
    for text, tokens, mentions in clauses:
        new = _references(text, tokens, mentions, said)
        if new != text and len(again := p.clauses(new)) == 1:
            (text, tokens, mentions), said_as = again[0], new
        else:
            said_as = text
        _remember(said, tokens, mentions)
        resolved.append((text, tokens, mentions))
        wording.append(said_as)
    named = []   # clauses that name a scene object, with the objects they name
    for (text, tokens, mentions), emb in zip(resolved, p.encode(wording)):
        c = _read_clause(p, text, tokens, mentions, emb)
        _note_unfound_support(p, st, c)
        on = {p.s.object_of(m.target) for m in c.objs if preposition(c.tokens, m.start) == "contact"}
        if on and "floor" not in on:   # "sitting on the counter", not "sitting next to the sofa"
            named.append((c, on))
        if set(tokens) & WIDE:
            st.wide.append(text)
        for step in _CLAUSE_STEPS:
            if step(p, st, c):
                break
        st.intent.clauses.append({"clause": text, "read_as": _READ_AS.get(step.__name__, "pose phrase")
                                  if text not in st.intent.unknown else "not understood"})
    found = _find_actions(st)
    _choose_posture(st)
    _accept_actions(st, found)
    _settle_tentative(st)
    relations = _merge_relations(st)
    _held_wide(st, relations)
    relations += _one_foot(p, st, relations)
    support = _support(p, st.intent, relations, _without(prompt, st.unnamed), st.all_places)
    if st.unnamed and support:
        on = ", ".join(sorted({r.object_part for r in support}))
        st.intent.warnings.append(f"no {' or '.join(st.unnamed)} in {p.scene_name}: {st.intent.posture} on {on} instead")
    relations += support
    seen = set()
    for r in relations:
        key = (r.body_part, r.object_part)
        if key not in seen:
            seen.add(key)
            st.intent.relations.append(r)
    _pose_score(st.intent)
    st.intent.implied = _implied(p.scene, st.intent)
    _note_ambiguous(p, st.intent, prompt)
    for c in st.intent.clauses:   # pose phrases the pose vocabulary does not know
        if c["read_as"] == "pose phrase" and c["clause"] in st.intent.suggestions:
            c["read_as"] = "not understood"
    _note_dropped(st.intent, named)
    return st.intent


PRONOUNS = ("them", "they")   # "it" is more often a thing than a body part


def _references(text: str, tokens: list[str], mentions: list[Mention], said: dict) -> str:
    """A clause with its references filled in from the clauses before: "places them on the back of
    his head" (them: the hands named before), "both arms straight and symmetrically apart at the
    shoulders' level" (the second part is about the arms too). `said`: the last plural body part
    named, and the last clause's subject."""
    words = WORD.findall(text.lower())
    if said.get("plural") and (pron := next((w for w in PRONOUNS if w in words), None)):
        return re.sub(rf"\b{pron}\b", said["plural"], text, count=1, flags=re.IGNORECASE)
    if said.get("subject") is None or _subject(tokens, mentions) or not tokens or tokens[0] in V.STOPWORDS:
        return text
    if tokens[0].endswith("s") and not tokens[0].endswith("ss"):   # "does a backflip": a new predicate
        return text
    if any(m.kind != "body" for m in mentions) or any(t.endswith("ing") or t in V.NEGATION for t in tokens):
        return text
    return f"{said['subject']} {text}"


def _remember(said: dict, tokens: list[str], mentions: list[Mention]) -> None:
    bodies = [m for m in mentions if m.kind == "body"]
    said["subject"] = _subject(tokens, mentions)
    for m in bodies:
        if m.plural or m.side == "both":
            said["plural"] = _phrase(m)


def _subject(tokens: list[str], mentions: list[Mention]) -> str | None:
    """The body part a clause begins with ("both arms straight"), as words."""
    content = [k for k, t in enumerate(tokens) if t not in V.STOPWORDS]
    first = next((m for m in mentions if m.kind == "body"), None)
    return _phrase(first) if first and content and first.start <= content[0] < first.end else None


def _phrase(m: Mention) -> str:
    side = {"left": "the left ", "right": "the right ", "both": "both "}.get(m.side, "the ")
    return side + m.text


def _without(prompt: str, words: list[str]) -> str:
    """The prompt with the words naming absent objects taken out: what the scene's supports are
    ranked against when the object named is not there."""
    for w in words:
        prompt = re.sub(rf"\b{re.escape(w)}\b", " ", prompt, flags=re.IGNORECASE)
    return prompt


def _note_missing(intent: Intent, named: str, clause: str, reason: str, warning: str) -> None:
    """The prompt names `named`, which the scene lacks or cannot give: recorded once in
    `intent.missing`, with the first clause naming it and why; each clause naming it warns once."""
    if all(m["named"] != named for m in intent.missing):
        intent.missing.append({"named": named, "clause": clause, "reason": reason})
    if warning not in intent.warnings:
        intent.warnings.append(warning)


def _have(p: Matcher) -> str:
    return ", ".join(sorted(p.s.objects)) or "nothing"


def _note_unfound_support(p: Matcher, st: _State, c: _Clause) -> None:
    """ "on the kitchen counter" where nothing in the scene is called a counter (a mesh whose top
    was not found): the named support is missing, whatever else the clause matched (a word the
    clause names as an object the scene lacks is `_warn_missing`'s)."""
    from interact.scene.discover import SUPPORT_WORDS

    for word in SUPPORT_WORDS:
        n = len(word)
        at = [i for i in range(len(c.tokens) - n + 1) if tuple(c.tokens[i:i + n]) == word]
        if at and preposition(c.tokens, at[0]) == "contact" and not set(word) & p.s.scene_words:
            named = " ".join(word)
            if all(m.target != named for m in c.missing):
                _note_missing(st.intent, named, c.text, f"no {named} found in {p.scene_name} (it has: {_have(p)})",
                              f"'{c.text}': no {named} found in {p.scene_name}")
            return


def _note_dropped(intent: Intent, named: list) -> None:
    """A clause that names an object the body ends up supported by the floor instead of
    ("sitting on the kitchen counter" on a cabinet with no top to sit on) did not get what it
    asked: the object is missing from the result."""
    on_floor = [r for r in intent.relations if r.source == "posture" and r.object_part == "floor.surface"]
    used = {r.object_part.partition(".")[0] for r in intent.relations if r.source != "posture"}
    if not on_floor:
        return
    for c, objects in named:
        if c.posture in ("sitting", "lying") and c.p_score >= T.T_POSTURE and not objects & used:
            reason = (f"{', '.join(sorted(objects))} has no surface found to be {c.posture} on; the body is "
                      f"{c.posture} on the floor")
            _note_missing(intent, c.objs[0].text, c.text, reason, f"'{c.text}': {reason}")


def parse(prompt: str, scene=None, encoder=None) -> Intent:
    """Parse `prompt` against `scene` (an object with `.affordances`, `.part_names()` and
    `.objects`, or a built-in scene name; None means a bare floor) into an `Intent`."""
    if not isinstance(prompt, str) or not prompt.strip():
        raise InteractError("the prompt is empty: pass a sentence such as 'sitting on the bench'", arg="text")
    if isinstance(scene, str):
        from interact.scene import Scene

        scene = Scene.load(scene)
    if scene is None:
        scene = FloorOnly()
    if encoder is None:
        from interact.text.encoder import get_encoder

        encoder = get_encoder()
    return _parse(Matcher(scene, encoder), prompt.strip())


__all__ = ["Intent", "Relation", "parse"]
