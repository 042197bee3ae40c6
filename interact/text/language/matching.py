"""Matching a clause's words and embedding against the vocabularies: mentions of body parts and
scene parts, affordances, postures, contact kinds, and the scene part a body part means."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from interact.body.parts_vocab import COMPOUND, FAMILY_OF, SIDED, make_part, split_part, within
from interact.scene.affordance import Affordance
from interact.text.language import vocab as V
from interact.text.language.clauses import Fragment, Mention, fragments, idiom, ngrams, side_before
from interact.text.language.intent import Relation
from interact.text.language.lexicon import scene_vocab, vocab
from interact.text.language.tuning import FLOOR_PENALTY, POSTURE_BONUS, T_BODY, T_KIND, T_MISSING, T_NAME, T_OBJECT, TIE


class Matcher:
    """Similarity look-ups of one scene's parse (the vocabularies are cached across parses)."""

    def __init__(self, scene, encoder):
        self.encode = encoder.encode
        self.v = vocab(self.encode)
        self.s = scene_vocab(scene, self.encode)
        self.scene = scene
        self.scene_name = getattr(scene, "name", None) or "the scene"

    # -- mentions -----------------------------------------------------------------------------
    def find_mentions(self, frags: list[Fragment]) -> None:
        grams = [(f, i, j, t) for f in frags for i, j, t in ngrams(f.tokens)]
        if not grams:
            return
        E = self.encode([t for *_, t in grams])
        body = E @ self.v.body_emb.T
        names = E @ self.s.name_emb.T if len(self.s.names) else np.zeros((len(grams), 1), np.float32) - 1
        common = E @ self.v.common_emb.T
        cands: dict[int, list[Mention]] = {}
        for g, (f, i, j, text) in enumerate(grams):
            bi, ni, ci = int(body[g].argmax()), int(names[g].argmax()), int(common[g].argmax())
            bs, ns, cs = float(body[g, bi]), float(names[g, ni]) if len(self.s.names) else -1.0, float(common[g, ci])
            m = None
            # a lone -ing word is a verb, not a thing (unless it is a common thing's name: "railing") ...
            verb = j - i == 1 and text.endswith("ing") and cs < 0.95
            # a word that names a body part and a part of the scene alike ("legs") is the body's
            if bs >= T_BODY and bs >= ns - TIE and not verb:
                _, base, plural = self.v.body[bi]
                m = Mention("body", i, j, bs, text, base=base, plural=plural, side=side_before(f.tokens, i))
            elif ns >= T_OBJECT and ns > bs and not (verb and ns < 0.9):   # ... unless nearly a name: "railing"
                _, level, target = self.s.names[ni]
                m = Mention("scene", i, j, ns, text, target=target, level=level)
            word = self.v.common[ci]
            if j - i <= 2 and cs >= T_MISSING and ns < T_NAME and cs > max(ns, bs) + 0.1 and not verb \
                    and word not in self.s.scene_words and not set(text.split()) <= self.s.scene_words:
                m = Mention("prop" if word in V.PROPS else "missing", i, j, cs, text, target=word)
            if m:
                cands.setdefault(id(f), []).append(m)
        for f in frags:
            chosen: list[Mention] = []
            order = lambda m: -(m.score + 0.03 * (m.end - m.start))  # noqa: E731
            for m in sorted(cands.get(id(f), []), key=order):
                if all(m.end <= c.start or m.start >= c.end for c in chosen):
                    chosen.append(m)
            f.mentions = [m for m in sorted(chosen, key=lambda m: m.start) if not idiom(f.tokens, m)]

    # -- clauses ------------------------------------------------------------------------------
    def clauses(self, prompt: str) -> list[tuple[str, list[str], list[Mention]]]:
        frags = fragments(prompt, self.s.name_words)
        self.find_mentions(frags)
        # merge fragments that are only body parts (or only side words) into a neighbour
        merged: list[list[Fragment]] = []
        pending: list[Fragment] = []
        for k, f in enumerate(frags):
            content = f.content_tokens()
            body = [m for m in f.mentions if m.kind == "body"]
            covered = {t for m in body for t in range(m.start, m.end)}
            body_only = len(body) <= 1 and all(i in covered for i in content)
            if body_only and f.connector == "with" and merged:
                merged[-1].append(f)
            elif body_only and k + 1 < len(frags):
                pending.append(f)
            elif body_only and merged:
                merged[-1].append(f)
            else:
                merged.append(pending + [f])
                pending = []
        if pending:
            merged.append(pending)
        out = []
        for group in merged:
            text = prompt[group[0].start:group[-1].end]
            tokens, mentions = [], []
            for k, f in enumerate(group):
                if k and f.connector == "with":   # the split word is kept: "... the shin with the right hand"
                    tokens.append("with")
                off = len(tokens)
                tokens += f.tokens
                mentions += [replace(m, start=m.start + off, end=m.end + off) for m in f.mentions]
            out.append((text, tokens, mentions))
        return out

    # -- matching functions -----------------------------------------------------------------------
    def match_affordance(self, emb, objects: set[str], posture: str | None = None,
                         facing: str | None = None, exclude: frozenset = frozenset()) -> tuple[float, int, float]:
        """(best affordance similarity, index, best non-contact similarity), restricted to
        the named objects when any and never on the `exclude`d ones; affordances of a `posture` the
        clause states get a bonus; a `facing` ("up": lying on the back, "down": on the front) keeps
        only affordances of that posture that rest the facing side of the trunk."""
        if not self.s.aff_texts:
            return -1.0, -1, -1.0
        raw = self.s.aff_emb @ emb
        sims = raw - self.s.aff_penalty
        if not objects:
            sims = sims - FLOOR_PENALTY * self.s.floor_furniture
        if posture:
            sims = sims + POSTURE_BONUS * np.array([self.s.affordances[i].posture == posture
                                                    for _, i in self.s.aff_texts], np.float32)
        other = {"up": "front", "down": "back"}.get(facing or "")

        def allowed(a: Affordance) -> bool:
            if (objects and a.object not in objects) or a.object in exclude:
                return False
            return not other or (other not in self.s.aff_families[self.s.affordances.index(a)]
                                 and (posture is None or a.posture == posture))

        idx = [k for k, (_, i) in enumerate(self.s.aff_texts) if allowed(self.s.affordances[i])]
        if not idx:
            return -1.0, -1, -1.0
        k = max(idx, key=lambda k: sims[k])
        nidx = [k for k, (_, o) in enumerate(self.s.null_texts) if not objects or o in objects]
        null = float((self.s.null_emb[nidx] @ emb).max()) if nidx else -1.0
        return float(raw[k]), self.s.aff_texts[k][1], null

    def sibling_for(self, base: str, parts: list[str], default: str) -> str:
        """Of sibling object parts (a left and a right railing), the one an affordance puts a body
        part of `base`'s family on, else `default`."""
        fam = FAMILY_OF.get(base, base)
        for a in self.s.affordances:
            for c in a.contacts:
                b = split_part(c.body_part)[0]
                if c.object_part in parts and FAMILY_OF.get(b, b) == fam:
                    return c.object_part
        return default

    def affordance_with(self, relations: list[Relation], emb) -> int:
        """The best-matching affordance (index, -1 if none) one of whose contacts is one of these
        explicit relations (same body-part family on the same object part)."""
        def key(body_part, object_part):
            base = split_part(body_part)[0]
            return FAMILY_OF.get(base, base), object_part

        keys = {key(r.body_part, r.object_part) for r in relations}
        cands = {i for i, a in enumerate(self.s.affordances)
                 if any(key(c.body_part, c.object_part) in keys for c in a.contacts)}
        if not cands:
            return -1
        sims = self.s.aff_emb @ emb - self.s.aff_penalty
        return max(cands, key=lambda i: max(sims[k] for k, (_, j) in enumerate(self.s.aff_texts) if j == i))

    def lead_words(self, tokens: list[str], start: int) -> str:
        """The words before the preposition that introduces the mention at `start` ("standing" in
        "standing in front of the piano"), or "" when there are none."""
        preps = V.CONTACT_PREPOSITIONS | V.LOCATIVE_PREPOSITIONS
        cut = next((k for k in range(start) if tokens[k] in preps), start)
        words = [t for t in tokens[:cut] if t not in V.STOPWORDS]
        return " ".join(words) if words and cut < len(tokens) else ""

    def posture_of(self, emb) -> tuple[str | None, float]:
        """The posture a clause states and its similarity; (None, s) when a whole-body pose that is
        none of POSTURES ("on all fours") fits best."""
        sims = self.v.posture_emb @ emb
        k = int(sims.argmax())
        p = self.v.posture[k][1]
        return (None, 0.0) if p == "_none" else (p, float(sims[k]))

    def kind_of(self, tokens: list[str]) -> str | None:
        if "against" in tokens:
            return "against"
        words = [t for t in tokens if t not in V.STOPWORDS]
        if not words:
            return None
        sims = self.encode(words) @ self.v.kind_emb.T
        w, k = np.unravel_index(int(sims.argmax()), sims.shape)
        return self.v.kind[k][1] if sims[w, k] >= T_KIND else None

    def resolve_part(self, mention: Mention, base: str, posture: str | None = None) -> str:
        """The scene part a scene mention means for a body part of `base`'s family; the contacts of
        an affordance with the clause's `posture` come first ("lying on his back on the bench": the
        seat, not the backrest that sitting leans on)."""
        if mention.level == "part":
            return mention.target
        obj = mention.target
        fam = FAMILY_OF.get(base, base)
        affs = sorted((a for a in self.s.affordances if a.object == obj), key=lambda a: a.posture != posture)
        contacts = [c for a in affs for c in a.contacts]
        for c in contacts:
            b, _, _ = split_part(c.body_part)
            if FAMILY_OF.get(b, b) == fam:
                return c.object_part
        if contacts:
            return contacts[0].object_part
        own = [p for p in self.s.parts if p.startswith(obj + ".")]
        return own[0] if own else f"{obj}.surface"

    def sided(self, m: Mention, part: str, warnings, clause, tokens,
              plural_object: bool = True) -> list[tuple[str, str, str | None]]:
        """[(object part, body part, affordance kind)]: both-sided body parts on an object part that
        has left/right siblings ("hands on the grips") become one relation per side; on one of them
        ("both hands on the railing") they take the sibling an affordance puts that body part on."""
        body_part, kind = self.body_part_for(m, part, warnings, clause, tokens)
        base, side, _ = split_part(body_part)
        obj, _, name = part.partition(".")
        for s in ("left", "right"):
            for pre, post in ((f"{s}_", ""), ("", f"_{s}")):
                if name.startswith(pre) and name.endswith(post) and (pre or post):
                    stem = name[len(pre):len(name) - len(post)]
                    pair = {t: f"{obj}.{t}_{stem}" if pre else f"{obj}.{stem}_{t}" for t in ("left", "right")}
                    if side == "both" and all(p in self.s.parts for p in pair.values()):
                        if not plural_object:
                            return [(self.sibling_for(base, list(pair.values()), part), body_part, kind)]
                        return [(pair[t], make_part(base, t), kind) for t in ("left", "right")]
                    if side in ("left", "right") and pair.get(side) in self.s.parts:
                        return [(pair[side], body_part, kind)]
        return [(part, body_part, kind)]

    def body_part_for(self, m: Mention, object_part: str, warnings: list[str], clause: str,
                      tokens: list[str]) -> tuple[str, str | None]:
        """The parts_vocab name for a body mention on `object_part`, and the affordance kind there."""
        base = m.base
        side = m.side
        if side in ("", "one"):
            if m.plural and side == "":
                side = "both"
            elif base in SIDED or base in COMPOUND:
                warnings.append(f"'{clause}': no side given for '{m.text}', using the right one")
                side = "right"
            else:
                side = "center"
        kind = None
        fam = FAMILY_OF.get(base, base)
        for a in self.s.affordances:
            for c in a.contacts:
                if c.object_part != object_part:
                    continue
                b, cs, _ = split_part(c.body_part)
                if FAMILY_OF.get(b, b) == fam and (cs in ("both", "center") or side == "both" or cs == side):
                    if within(b, base):   # "hands" take the affordance's finer "fingertips"; "palms" stay
                        base = b
                    kind = c.kind
                    break
            if kind:
                break
        if base == "foot" and "flat" in tokens:
            base = "sole"
        return make_part(base, side if side != "center" else "both"), kind
