"""A motion sentence -> steps: "rises from a laying position and walks in a clockwise circle,
and then lays back down" -> [rise (from lying), walk (clockwise circle), lie down].

The sentence is cut at "then", "and", commas and semicolons; a piece that names no verb of the
table joins the step before it ("waves the left hand and the right hand" stays one wave). Each
step keeps its count ("four jumping jacks", "three times", "repeatedly"), side ("left hand"),
the object it names (matched on the scene's object names and types, else through the public
text parser), a path shape ("clockwise circle", "straight line", "2 metres"), a direction
("backwards", "to the left", "pushed from behind": forward), a goal ("goes back to the starting
position", "comes back": where the motion began) and a length in steps ("takes two steps").
"again" / "once more" repeats the step before; "back and forth" walks there and back.

`read_clauses(text)` says, clause by clause, what each was read as and what was not understood.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from interact import io
from interact.errors import InteractError

TABLE = Path(__file__).with_name("verbs.yaml")
NUMBERS = {"one": 1, "once": 1, "a": 1, "an": 1, "two": 2, "twice": 2, "three": 3, "thrice": 3, "four": 4,
           "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10}
REPEATED = ("repeatedly", "several times", "a few times", "again and again", "over and over", "multiple times",
            "many times")
FEW = {"a couple of": 2, "a couple": 2, "a few": 3, "some": 3, "several": 4, "a number of": 4}
# words a clause may add to the step before it without a verb of its own ("... forward", "slowly",
# "with the left foot first"): a clause of only these (and stopwords) is understood as a modifier
MODIFIER_WORDS = frozenset("""forward forwards backward backwards back sideways left right straight ahead around round
    circle circles clockwise counterclockwise anticlockwise counter slowly slow quickly quick fast faster slower fastly
    normal normally medium speed pace pacing briskly carefully steadily gently calmly casually again once twice
    more more another further other starting start starting with foot feet leg legs hand hands arm arms first then
    after that afterwards finally line direction position starting place original initial way path same distance
    meters metres meter metre steps step times time half quarter degrees angle small large big short long little
    while doing in the a an of to his her its their with and on at from into by up down is are was be being it
    this that there here himself herself itself slightly very really bit continues continue keeps keep still forth fro
    slows slowing decelerates decelerating accelerates accelerating speeds speeding gets becomes ends ending where
    started radius approximately approximatly about roughly around m cm centimeters centimetres full whole
    opposite original origin firmly abruptly suddenly briefly shortly moment for over flat ground floor""".split())
# words for object types that their type name does not cover
ALIASES = {"bike": ("bicycle", "cycle"), "stairs": ("staircase", "steps", "stairway", "stair"),
           "floor": ("ground", "floor"), "sofa": ("couch", "settee"), "bed": ("mattress",),
           "piano_bench": ("stool",)}
SEPARATORS = re.compile(r"\s*[;.]\s+|\s*,\s*(?:and\s+)?(?:then\s+)?|\s+and\s+then\s+|\s+then\s+|\s+and\s+|\s+before\s+")
AGAIN = re.compile(r"^(?:(?:and|then)\s+)*(?:does it\s+|it\s+)?(?:again|once more|once again|one more time)$")
SUBJECT = re.compile(r"^(?:the|a|an)\s+(?:person|man|woman|human|figure|guy|girl|boy|someone)\s+|^(?:he|she|they|someone|somebody)\s+")
# "a kneeling person stands up": the participle before the subject is the state the motion starts in
STARTING = re.compile(r"^(?:the|a|an)\s+([a-z]+ing)\s+(?:person|man|woman|human|figure|guy|girl|boy|subject)\s+")
# "a step to the left and then one to the right": a clause with no verb but a direction repeats the verb before
ELLIPSIS = re.compile(r"^(?:(?:and|then)\s+)*(?:one|another(?: one)?|once more|again)?\s*(?:step\s+)?"
                      r"(?:to (?:the |his |her |its )?(?:left|right)|back(?:wards?)?|forwards?|sideways)\b")


@lru_cache(maxsize=1)
def verb_table() -> dict:
    """The motion verb table (interact/motion/verbs.yaml), validated."""
    table = io.read_yaml(TABLE, "verb table")
    for name, entry in table.items():
        if entry.get("kind") not in ("locomotion", "state", "cycle", "turn"):
            raise InteractError(f"{TABLE}: verb {name!r} has kind {entry.get('kind')!r}; "
                                "use locomotion, state, cycle or turn")
        if entry["kind"] == "cycle" and not entry.get("keys"):
            raise InteractError(f"{TABLE}: cycle verb {name!r} needs `keys`")
    return table


@dataclass
class Step:
    """One step of a motion."""

    text: str
    verb: str                  # key of the verb table
    entry: dict = field(repr=False)
    count: int = 1
    side: str | None = None    # "left" / "right" for one-sided verbs
    object: str | None = None  # scene object name the step names (or inherits)
    start: str | None = None   # verb whose state the motion starts in ("from a laying position")
    shape: str | None = None   # "circle", "line", "in_place"
    clockwise: bool = True
    distance: float | None = None   # metres (line) or radius (circle)
    direction: str | None = None    # locomotion: "backward", "left", "right" (the body keeps its facing)
    goal: str | None = None         # locomotion: "start" (back where the motion began)
    strides: int | None = None      # locomotion: its length in steps ("takes two steps")
    degrees: float | None = None    # turn: how far (+ left, - right)
    sweep: float = 1.0              # circle: the part of a full circle ("a quarter circle": 0.25)

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in ("text", "verb", "count", "side", "object", "start", "shape",
                                              "clockwise", "distance", "direction", "goal", "strides", "degrees", "sweep")}


@lru_cache(maxsize=2)
def _phrases(key: str = "phrases") -> list[tuple[re.Pattern, str]]:
    """(whole-word pattern, verb) pairs, longest phrase first."""
    pairs = sorted({(p.lower(), v) for v, e in verb_table().items() for p in e.get(key, [])}, key=lambda pv: (-len(pv[0]), pv))
    return [(re.compile(rf"\b{re.escape(p)}\b"), v) for p, v in pairs]


def find_verbs(text: str) -> list[tuple[int, int, str]]:
    """Non-overlapping verb mentions (start, end, verb) in `text`, in order; a table's `weak`
    words count only where the text names no other verb."""
    for key in ("phrases", "weak"):
        found, taken = [], []
        for pattern, verb in _phrases(key):
            for m in pattern.finditer(text):
                if any(m.start() < e and s < m.end() for s, e in taken):
                    continue
                taken.append((m.start(), m.end()))
                found.append((m.start(), m.end(), verb))
        if found:
            return sorted(found)
    return []


def split_steps(text: str, scene=None) -> list[Step]:
    """Cut a motion sentence into `Step`s (see the module docstring)."""
    if not isinstance(text, str) or not text.strip():
        raise InteractError("the motion text is empty; say what the body does, e.g. 'walks to the bench "
                            "and sits down'", arg="text")
    groups: list[str] = []
    start_state = None
    lead = STARTING.match(re.sub(r"\s+", " ", text.lower().strip()))
    lead_verbs = find_verbs(lead.group(1)) if lead else []
    if lead_verbs:
        start_state = lead_verbs[0][2]
    for piece in _pieces(text):
        verbs = find_verbs(piece)
        before = find_verbs(groups[-1]) if groups and not verbs and ELLIPSIS.match(piece) else []
        if before:
            a, b, _ = before[0]
            groups.append(groups[-1][a:b] + " " + piece)
        elif (verbs or not groups) and not AGAIN.match(piece):
            groups.append(piece)
        else:
            groups[-1] += " and " + piece
    steps = []
    for g in groups:
        verbs = find_verbs(g)
        if not verbs:
            continue
        start, end, verb = verbs[0]
        s = Step(text=g, verb=verb, entry=verb_table()[verb])
        for v in s.entry.get("variants", []):    # "claps above the head": the verb's other keys
            if re.search(v["when"], g):
                s.entry = {**s.entry, "keys": v["keys"]}
                break
        rest = g[:start] + " " + g[end:]
        s.count = _count(g, s.entry)
        s.side = _side(rest, s.entry)
        s.object = _object(rest, scene)
        if s.object is None and s.entry.get("climb") and scene is not None:   # "walks upstairs": the stairs
            s.object = next((o.name for o in scene.objects if o.type == "stairs"), None)
        s.start = _start(rest, verbs[1:])
        s.shape, s.clockwise, s.distance = _shape(rest)
        if s.shape == "in_place" and s.entry["kind"] == "locomotion":
            alt = "in_place_jog" if verb in ("jog", "run") else None
            if alt:
                s.verb, s.entry = alt, verb_table()[alt]
        if s.entry["kind"] == "locomotion":
            _way(s, g, rest, steps)
            if s.shape == "circle":
                s.sweep = next((f for w, f in (("three quarter", 0.75), ("quarter", 0.25), ("half", 0.5), ("semi", 0.5))
                                if w in g), 1.0)
        elif s.entry["kind"] == "turn":
            s.degrees = _turn_degrees(g)
        elif s.entry.get("travels"):     # "jumps forward": the cycle lands further on
            m = re.search(r"\b(forwards?|ahead|backwards?|back|sideways)\b|\bto (?:the |his |her |its )?(left|right)\b", rest)
            if m:
                w = m.group(1) or m.group(2)
                s.direction = {"forwards": "forward", "ahead": "forward", "backwards": "backward", "back": "backward",
                               "sideways": "left"}.get(w, w)
        steps.append(s)
        if re.search(r"\band (?:again|once more|once again|one more time)$", g):   # "jumps and again"
            steps.append(_copy(s))
        if s.entry["kind"] == "locomotion" and re.search(r"\bback.and.forth\b|\bto.and.fro\b|\bforth.and.back\b", g):
            s.direction, s.goal = None, None
            back = _copy(s)
            back.goal, back.strides, back.shape = "start", None, None
            reps = max(1, s.count)
            steps.append(back)
            for _ in range(reps - 1):
                steps += [_copy(s), _copy(back)]
    if steps and start_state and steps[0].start is None and start_state != "stand_up":
        steps[0].start = start_state
    if not steps:
        known = ", ".join(sorted(verb_table()))
        raise InteractError(f"no motion verb in {text!r}; say what the body does with one of: {known}")
    for prev, s in zip(steps, steps[1:]):   # "walks to the bench and sits down": sits on the bench
        if s.object is None and prev.object is not None and prev.object != "floor":
            s.object = prev.object
    return steps


def _pieces(text: str) -> list[str]:
    """The sentence's clauses, lower case, without a leading subject ("the person ...")."""
    clean = re.sub(r"\s+", " ", text.lower().strip()).rstrip(".!")
    clean = re.sub(r"\b(back) and (forth)\b|\b(forth) and (back)\b|\b(to) and (fro)\b", r"\1\3\5-and-\2\4\6", clean)
    return [SUBJECT.sub("", STARTING.sub("", p.strip())) for p in SEPARATORS.split(clean) if p and p.strip()]


def read_clauses(text: str) -> list[dict]:
    """Each clause of a motion sentence and what it was read as: a step's verb, a modifier of the
    step before ("slowly", "to the left"), a repetition ("again"), or not understood."""
    out = []
    for piece in _pieces(text):
        verbs = find_verbs(piece)
        if verbs:
            read = "step: " + verbs[0][2]
        elif AGAIN.match(piece) or ELLIPSIS.match(piece) and out and out[-1]["understood"]:
            read = "repeat the step before"
        elif set(re.findall(r"[a-z]+", piece)) <= MODIFIER_WORDS | set(NUMBERS):
            read = "modifier of the step before"
        else:
            read = None
        out.append({"clause": piece, "read_as": read, "understood": read is not None})
    return out


def _copy(s: Step) -> Step:
    from dataclasses import replace

    return replace(s)


def _way(s: Step, text: str, rest: str, before: list[Step]) -> None:
    """A locomotion step's direction, goal and length in steps."""
    if s.entry.get("push"):
        m = re.search(r"\bfrom (?:the |his |her |its )?(behind|back|front|left|right)\b", rest)
        pushed = {"behind": None, "back": None, "front": "backward", "left": "right", "right": "left"}
        if m:
            s.direction = pushed[m.group(1)]
        elif re.search(r"\bback(?:wards?)?\b", rest):
            s.direction = "backward"
        elif re.search(r"\bsideways\b", rest):
            s.direction = "left"
        else:
            m = re.search(r"\bto (?:the |his |her |its )?(left|right)\b|\b(left|right)wards?\b", rest)
            s.direction = (m.group(1) or m.group(2)) if m else None
    elif re.search(r"\bbackwards?\b|\bin reverse\b|\breversing\b|\bback(?:s|ing) (?:off|away)\b|\bretreat", text) or (
            re.search(r"\bback\b", text) and re.search(r"\bsteps?\b|\bstepping\b", text)
            and not re.search(r"\bback to\b", text)):
        s.direction = "backward"
    elif re.search(r"\bback\b|\breturns?\b|\breturning\b|\bstart(?:ing)? (?:position|point|place)\b", text) and (
            before or re.search(r"\bback to\b|\bstart", text)):
        s.goal = "start"
    else:
        m = re.search(r"\bsideways(?: to the (left|right))?\b|\bto (?:the |his |her |its )?(left|right)\b"
                      r"|\b(left|right)wards?\b|^(?:[a-z]+ ){1,3}?(left|right)\b(?! (?:foot|leg|hand|arm|knee))", rest.strip())
        if m and not re.search(r"\bstarting with\b|\bcircle\b|\bturn", text):
            s.direction = next((g for g in m.groups() if g), "left")
    m = re.search(r"\b(\d+|" + "|".join(NUMBERS) + "|" + "|".join(FEW) + r")\s+(?:more |other |further |small |big |"
                  r"large |short |long |quick |slow )?(?:steps?|strides?|paces?)\b", text)
    if m:
        w = m.group(1)
        s.strides = int(w) if w.isdigit() else NUMBERS.get(w) or FEW.get(w)
    elif re.search(r"\b(?:a|one) step\b", text):
        s.strides = 1
    if s.direction and s.shape == "line" and not s.distance:
        s.shape = None


def _turn_degrees(text: str) -> float:
    """How far a turn goes: "around" 180, "to the left" +90, "right" -90, "90 degrees", "a quarter turn"."""
    m = re.search(r"(\d+)\s*(?:degrees?|°)", text)
    sign = -1.0 if re.search(r"\bright\b|\bclockwise\b", text) and not re.search(r"counter|anti", text) else 1.0
    if m:
        return sign * float(m.group(1))
    if re.search(r"\bquarter\b", text):
        return sign * 90.0
    if re.search(r"\bhalf\b|\baround\b|\bround\b", text):
        return 180.0
    if re.search(r"\bleft\b|\bright\b", text):
        return sign * 90.0
    return 180.0


def _count(text: str, entry: dict) -> int:
    m = re.search(r"\b(\d+|" + "|".join(NUMBERS) + r")\s+(?:times?\b|[a-z]+)", text)
    if m and entry["kind"] == "cycle":
        word = m.group(1)
        n = int(word) if word.isdigit() else NUMBERS[word]
        if word in ("a", "an") and not re.search(r"\b(?:a|an)\s+(?:times?|jumping|lunge|jump|wave|clap)", text):
            n = None
        if n:
            return max(1, min(n, 50))
    if re.search(r"\btwice\b", text):
        return 2
    if re.search(r"\bonce\b(?! (?:more|again))", text) or re.search(r"\b(?:one|a single) time\b", text):
        return 1
    m = re.search(r"\b(\d+|" + "|".join(NUMBERS) + r")\s+times\b", text)
    if m:
        return max(1, min(int(m.group(1)) if m.group(1).isdigit() else NUMBERS[m.group(1)], 50))
    if any(r in text for r in REPEATED):
        return max(int(entry.get("count", 1)), 4)
    return int(entry.get("count", 1))


def _side(text: str, entry: dict) -> str | None:
    if not entry.get("side"):
        return None
    if re.search(r"\b(?:both|two|its two|his two|her two) (?:hands|arms|feet|legs)\b|\bhands\b|\barms\b", text):
        return "both"
    m = re.search(r"\b(left|right)\b", text)
    return m.group(1) if m else entry["side"]


def _object(text: str, scene) -> str | None:
    """The scene object a step names: by object name or type (or an alias), else by the text parser."""
    if scene is None:
        return None
    words = set(re.findall(r"[a-z_]+", text))
    words |= {w[:-1] for w in words if w.endswith("s")}
    best = None
    for o in scene.objects:
        names = {o.name.lower(), o.type.lower(), *o.name.lower().split("_"), *ALIASES.get(o.type, ())}
        if o.type == "piano_bench":
            names.discard("piano")
        if names & words:
            pos = min(text.find(n) for n in names & words)
            if best is None or pos < best[0]:
                best = (pos, o.name)
    if best is not None:
        return best[1]
    noun = re.search(r"\b(?:to|onto|on|from|off|at|up|into|the)\s+(?:the\s+)?([a-z]+)", text)
    if noun:
        from interact.text import parse

        intent = parse(text, scene)
        objs = [scene.owner(r.object_part).name for r in intent.relations if r.source == "explicit"]
        objs = [o for o in objs if scene.object(o).type != "floor"]
        if objs:
            return objs[0]
    return None


def _start(text: str, later: list) -> str | None:
    """'from a laying position' / 'from sitting' -> the verb whose state the motion starts in."""
    m = re.search(r"\bfrom\b(.*)", text)
    if not m:
        return None
    verbs = find_verbs(m.group(1))
    return verbs[0][2] if verbs else None


def _shape(text: str) -> tuple[str | None, bool, float | None]:
    clockwise = not re.search(r"\b(?:counter|anti)[- ]?clockwise\b|\bto (?:the |its |his |her )?left\b|\bleftwards?\b", text)
    dist = None
    m = re.search(r"(\d+(?:\.\d+)?)\s*(?:m\b|metres?|meters?)", text)
    if m:
        dist = float(m.group(1))
    if re.search(r"\bcircles?\b|\bround\b|\bloop\b", text):
        if m and re.search(r"radius", text):
            return "circle", clockwise, dist
        return "circle", clockwise, None if dist is None else dist / 2
    if re.search(r"\bin place\b|\bon the spot\b", text):
        return "in_place", True, None
    if re.search(r"\bstraight\b|\bline\b|\bforward\b|\bahead\b", text) or dist is not None:
        return "line", True, dist
    return None, True, None
