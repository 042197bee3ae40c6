"""Clauses of a prompt: splitting into fragments, word n-grams, and the word rules (sides, idioms,
facing, prepositions) that embeddings cannot read."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from interact.body.parts_vocab import SIDED
from interact.text.language import vocab as V

SPLIT = re.compile(r"[,;.!?:()]+|\b(and|while|whilst|with|then|but|whereas|plus)\b", re.IGNORECASE)
WORD = re.compile(r"[^\W_]+(?:'[^\W_]+)?")


@dataclass
class Mention:
    kind: str          # "body" | "scene" | "missing"
    start: int         # token span in the clause
    end: int
    score: float
    text: str
    base: str = ""     # body: base part
    plural: bool = False
    side: str = ""     # body: left/right/both/one/""
    target: str = ""   # scene: object name or full part name; missing: the word
    level: str = ""    # scene: "object" | "part"


@dataclass
class Fragment:
    start: int       # char span in the prompt
    end: int
    connector: str   # the word before it ("with", "and", "" ...)
    tokens: list[str]
    mentions: list[Mention] = field(default_factory=list)

    def content_tokens(self) -> list[int]:
        return [i for i, t in enumerate(self.tokens) if t not in V.STOPWORDS]


# single-word body-part names: an -ing verb right after one has that part for subject ("hands resting")
BODY_NOUNS = frozenset(w for sing, plur in V.BODY_WORDS.values() for w in sing + plur if " " not in w)


def _verb_starts(piece: str, keep: set[str]) -> list[int]:
    """Char offsets in `piece` where a second -ing verb starts a new clause ("standing next to the
    bike holding the handlebar"): an -ing word after a content word, not one of the scene's words,
    and not right after a body part, whose verb it is ("both hands resting on its top")."""
    words = list(WORD.finditer(piece.lower()))
    return [w.start() for k, w in enumerate(words)
            if k > 0 and w.group().endswith("ing") and len(w.group()) > 5 and w.group() not in keep
            and words[k - 1].group() not in V.STOPWORDS and words[k - 1].group() not in V.NEGATION
            and words[k - 1].group() not in BODY_NOUNS]


def fragments(prompt: str, keep: set[str] = frozenset()) -> list[Fragment]:
    out, pos, connector = [], 0, ""
    for m in list(SPLIT.finditer(prompt)) + [None]:
        end = m.start() if m else len(prompt)
        cuts = [pos + c for c in _verb_starts(prompt[pos:end], keep)]
        for a, b in zip([pos] + cuts, cuts + [end]):
            piece = prompt[a:b]
            tokens = WORD.findall(piece.lower())
            if tokens:
                lead = len(piece) - len(piece.lstrip())
                out.append(Fragment(a + lead, a + len(piece.rstrip()), connector, tokens))
                connector = ""
        if m:
            connector = (m.group(1) or "").lower() or ","
            pos = m.end()
    return out


def ngrams(tokens: list[str], nmax: int = 4):
    for n in range(1, nmax + 1):
        for i in range(len(tokens) - n + 1):
            w = tokens[i:i + n]
            if w[0] in V.STOPWORDS or w[-1] in V.STOPWORDS or any(t in V.NEGATION for t in w):
                continue
            if n > 1 and any(t in {"and", "while", "with"} for t in w):
                continue
            yield i, i + n, " ".join(w)


def side_before(tokens: list[str], start: int) -> str:
    for t in reversed(tokens[max(0, start - 3):start]):
        if t in V.SIDE_LEFT:
            return "left"
        if t in V.SIDE_RIGHT:
            return "right"
        if t in V.BOTH:
            return "both"
        if t in V.ONE:
            return "one"
    return ""


def idiom(tokens: list[str], m: Mention) -> bool:
    """A body word that names no contact: "lying face down" (which way the body faces), "on foot",
    "by hand" (a bare singular sided part right after a preposition)."""
    if m.kind != "body":
        return False
    if m.base in V.ORIENTED_PARTS and m.end < len(tokens) and tokens[m.end] in V.ORIENTATION_WORDS:
        return True
    if m.base == "back" and m.start > 0 and (tokens[m.start - 1] in V.POSTURE_VERBS
                                             or tokens[m.start - 1].endswith("ing")):
        return True   # "leaning back", "sit back": an adverb
    return (not m.plural and m.end - m.start == 1 and m.base in SIDED and m.start > 0
            and tokens[m.start - 1] in V.IDIOM_PREPOSITIONS)


def facing_of(tokens: list[str]) -> str | None:
    """ "up" (lying on the back) or "down" (on the front) when the words say which way the body faces:
    "face down", "belly up", "back down"."""
    for a, b in zip(tokens, tokens[1:]):
        if a in V.ORIENTED_PARTS and b in V.ORIENTATION_WORDS:
            up = b.startswith("up")
            return ("down" if up else "up") if a == "back" else ("up" if up else "down")
    return None


def preposition(tokens: list[str], start: int, reach: int = 6) -> str:
    """How the words before a mention at `start` relate the body to it: "contact" ("on the bridge",
    "on the seat of the bike"), "place" ("at the piano", "next to the bike"), "apart" ("lifted off
    the ground", "clear of the floor") or ""."""
    for t in reversed(tokens[max(0, start - reach):start]):
        if t in V.SEPARATING_PREPOSITIONS:
            return "apart"
        if t in V.CONTACT_PREPOSITIONS:
            return "contact"
        if t in V.LOCATIVE_PREPOSITIONS:
            return "place"
    return ""
