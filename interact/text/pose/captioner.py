"""Rule captions of a pose from its posecodes: what the body does, in words.

    describe(joints)            -> [(posecode id, text, truth)] of the posecodes that hold (pose 0)
    caption(joints, seed=0, touches=None) -> one sentence per pose (str for one pose, list for a batch)
    caption_body(model, joints, vertices)  -> the sentence for one posed body, its self-contacts read off its mesh

Captions vary (templates, synonyms, order, which facts are mentioned) with the seed, and merge a
left/right pair into one plural phrase ("both knees are bent"). Given the self-contacts of each
pose (`text.pose.touches.detect` on its mesh), a caption also says where the hands rest and names
the library action the pose performs ("A person is saluting, ..."), when one holds. The same
phrases double as the report's "what the body does".
"""

from __future__ import annotations

import random

import torch

from interact.text.pose import posecodes as pc

HOLD = 0.5

# sided phrases: id pattern -> (phrasings with {s}, phrasings when both sides hold)
SIDED: dict[str, tuple[list[str], list[str]]] = {
    "{s}_knee_straight": (["the {s} leg is straight", "{s} leg straight", "the {s} knee is straight"],
                          ["both legs are straight", "legs straight", "the legs are extended"]),
    "{s}_knee_bent": (["the {s} knee is bent", "{s} leg bent at the knee", "a bent {s} knee"],
                      ["both knees are bent", "knees bent", "the legs are bent"]),
    "{s}_knee_right_angle": (["the {s} knee is bent at a right angle", "{s} knee bent at ninety degrees"],
                             ["both knees are bent at right angles", "knees at ninety degrees"]),
    "{s}_knee_fully_bent": (["the {s} knee is fully bent", "{s} leg tightly folded"],
                            ["both knees are fully bent", "legs tightly folded"]),
    "{s}_elbow_straight": (["the {s} arm is straight", "{s} elbow straight", "a straight {s} arm"],
                           ["both arms are straight", "arms straight", "the elbows are extended"]),
    "{s}_elbow_bent": (["the {s} elbow is bent", "{s} arm bent at the elbow", "a bent {s} arm"],
                       ["both elbows are bent", "arms bent", "elbows bent"]),
    "{s}_elbow_right_angle": (["the {s} elbow is bent at a right angle", "{s} elbow at ninety degrees"],
                              ["both elbows are bent at right angles", "elbows at ninety degrees"]),
    "{s}_hip_straight": (["the {s} hip is extended"], ["the hips are extended"]),
    "{s}_hip_bent": (["the {s} hip is flexed", "the {s} thigh is raised toward the chest"],
                     ["the hips are flexed", "both thighs are drawn up toward the torso"]),
    "{s}_hip_right_angle": (["the {s} thigh is at a right angle to the torso"],
                            ["the thighs are at right angles to the torso", "the hips are bent at ninety degrees"]),
    "{s}_hand_above_head": (["the {s} hand is above the head", "{s} hand raised over the head", "the {s} hand is lifted above the head"],
                            ["both hands are above the head", "hands raised over the head", "the hands are up above the head"]),
    "{s}_hand_shoulder_height": (["the {s} hand is at shoulder height", "{s} hand level with the shoulder"],
                                 ["both hands are at shoulder height", "hands level with the shoulders"]),
    "{s}_hand_low": (["the {s} hand is down low, below the hips", "{s} hand held low"],
                     ["both hands are down below the hips", "hands held low"]),
    "{s}_hand_in_front": (["the {s} hand is in front of the body", "{s} hand held out in front", "the {s} hand reaches forward"],
                          ["both hands are in front of the body", "hands held out in front"]),
    "{s}_hand_behind": (["the {s} hand is behind the back", "{s} hand behind the body"],
                        ["both hands are behind the back", "hands behind the back"]),
    "{s}_hand_to_side": (["the {s} hand is out to the side", "{s} hand held out sideways"],
                         ["both hands are out to the sides", "hands held out sideways"]),
    "{s}_hand_across": (["the {s} hand crosses over to the other side of the body", "{s} hand reaching across the body"],
                        ["both hands cross over the body", "hands crossed over"]),
    "{s}_hand_near_face": (["the {s} hand is near the face", "{s} hand close to the face", "the {s} hand is by the head"],
                           ["both hands are near the face", "hands close to the face"]),
    "{s}_hand_on_hip": (["the {s} hand is on the hip", "{s} hand resting on the hip"],
                        ["both hands are on the hips", "hands on the hips"]),
    "{s}_hand_on_knee": (["the {s} hand is on the knee", "{s} hand resting on the knee"],
                         ["both hands are on the knees", "hands resting on the knees"]),
    "{s}_hand_near_foot": (["the {s} hand touches the foot", "{s} hand down by the foot"],
                           ["both hands touch the feet", "hands down at the feet"]),
    "{s}_arm_up": (["the {s} arm points up", "{s} arm raised upward", "the {s} arm reaches up"],
                   ["both arms point up", "arms raised upward", "the arms reach up"]),
    "{s}_arm_down": (["the {s} arm hangs down", "{s} arm down by the side", "the {s} arm is lowered"],
                     ["both arms hang down", "arms down by the sides", "the arms are lowered"]),
    "{s}_arm_horizontal": (["the {s} arm is horizontal", "{s} arm held level"],
                           ["both arms are horizontal", "arms held level"]),
    "{s}_arm_forward": (["the {s} arm points forward", "{s} arm stretched out in front", "the {s} arm reaches forward"],
                        ["both arms point forward", "arms stretched out in front"]),
    "{s}_arm_sideways": (["the {s} arm is stretched out to the side", "{s} arm extended sideways"],
                         ["both arms are stretched out to the sides", "arms extended sideways", "arms out wide"]),
    "{s}_thigh_horizontal": (["the {s} thigh is horizontal", "{s} thigh parallel to the ground"],
                             ["both thighs are horizontal", "thighs parallel to the ground"]),
    "{s}_thigh_vertical": (["the {s} thigh is vertical"], ["the thighs are vertical"]),
    "{s}_shin_vertical": (["the {s} shin is vertical", "{s} lower leg upright"], ["the shins are vertical", "lower legs upright"]),
    "{s}_shin_horizontal": (["the {s} shin is horizontal", "{s} shin flat along the ground"],
                            ["both shins are horizontal", "shins flat along the ground"]),
    "{s}_foot_raised": (["the {s} foot is raised off the ground", "{s} foot lifted", "the {s} foot is in the air"],
                        ["both feet are off the ground", "feet lifted"]),
    "{s}_knee_raised": (["the {s} knee is raised to hip height", "{s} knee lifted high"],
                        ["both knees are raised high", "knees lifted high"]),
    "{s}_foot_forward": (["the {s} foot is in front", "{s} foot stepped forward"], ["both feet are forward"]),
    "{s}_foot_back": (["the {s} foot is behind", "{s} foot placed back"], ["both feet are back"]),
    "{s}_foot_on_ground": (["the {s} foot is on the ground", "{s} foot planted"],
                           ["both feet are on the ground", "feet planted on the floor"]),
    "{s}_knee_on_ground": (["the {s} knee is on the ground", "{s} knee down on the floor"],
                           ["both knees are on the ground", "knees down on the floor"]),
    "{s}_hand_on_ground": (["the {s} hand is on the ground", "{s} hand touching the floor"],
                           ["both hands are on the ground", "hands on the floor"]),
    "{s}_knee_off_ground": (["the {s} knee is off the ground"], ["the knees are off the ground"]),
    "{s}_leg_raised": (["the {s} leg is raised", "{s} leg lifted up", "raising the {s} leg"],
                       ["both legs are raised"]),
    "{s}_arm_raised": (["the {s} arm is raised above the head", "{s} arm held high overhead", "raising the {s} arm"],
                       ["both arms are raised above the head", "arms held high overhead"]),
    "pointing_{s}": (["pointing forward with the {s} arm", "the {s} arm points straight ahead", "the {s} arm is pointing ahead"],
                     ["pointing forward with both arms", "both arms point straight ahead"]),
    "{s}_hand_on_head": (["the {s} hand rests on the head", "{s} hand on top of the head"],
                         ["both hands rest on the head", "hands on top of the head"]),
}

# postures: how the subject "is" (gerund phrases)
POSTURE_PHRASES: dict[str, list[str]] = {
    "standing": ["standing", "standing upright", "standing up straight"],
    "sitting": ["sitting", "seated", "sitting down"],
    "sitting_on_ground": ["sitting on the ground", "seated on the floor"],
    "kneeling": ["kneeling", "kneeling on both knees", "down on both knees"],
    "squatting": ["squatting", "crouching down low", "in a deep squat"],
    "lying_on_back": ["lying on the back", "lying face up", "lying supine"],
    "lying_on_front": ["lying on the stomach", "lying face down", "lying prone"],
    "lying_on_left_side": ["lying on the left side"],
    "lying_on_right_side": ["lying on the right side"],
    "kneeling_on_left_knee": ["kneeling on the left knee", "down on the left knee"],
    "kneeling_on_right_knee": ["kneeling on the right knee", "down on the right knee"],
    "lunging_left": ["lunging forward on the left leg", "in a lunge with the left leg forward"],
    "lunging_right": ["lunging forward on the right leg", "in a lunge with the right leg forward"],
    "standing_on_left_leg": ["standing on the left leg", "balancing on the left foot"],
    "standing_on_right_leg": ["standing on the right leg", "balancing on the right foot"],
    "all_fours": ["on all fours", "on hands and knees", "crawling on all fours"],
    "bending_forward": ["bending forward", "bent over at the waist", "leaning forward"],
    "t_pose": ["in a T-pose", "holding a T-pose with arms straight out"],
    "arms_spread": ["with arms spread wide", "spreading the arms wide"],
    "arms_crossed": ["with arms crossed", "crossing the arms over the chest"],
    "hands_on_hips": ["with hands on hips", "standing akimbo, hands on the hips"],
    "arms_raised": ["with both arms raised above the head", "reaching up with both arms", "holding both arms up high"],
    "arms_down": ["with arms down by the sides", "arms relaxed at the sides"],
    "hands_on_knees": ["with hands on the knees", "resting the hands on the knees"],
    "touching_toes": ["touching the toes", "reaching down to the feet"],
}

# plain phrases of the remaining unsided posecodes
PLAIN: dict[str, list[str]] = {
    "hands_together": ["the hands are together", "hands touching each other", "the hands are joined"],
    "hands_shoulder_width": ["the hands are shoulder-width apart"],
    "hands_spread_wide": ["the hands are spread wide apart", "the hands are far apart"],
    "hands_wide": ["the hands are held wide apart", "the hands are well apart"],
    "feet_together": ["the feet are together", "feet side by side, close together"],
    "feet_shoulder_width": ["the feet are shoulder-width apart", "feet hip-width apart"],
    "feet_wide_apart": ["the feet are wide apart", "legs spread wide", "a wide stance"],
    "knees_together": ["the knees are together", "knees touching"],
    "knees_apart": ["the knees are apart", "knees spread"],
    "torso_vertical": ["the torso is upright", "the back is straight and vertical"],
    "torso_horizontal": ["the torso is horizontal", "the body is level with the ground"],
    "torso_lean_forward": ["the torso leans forward", "the upper body tilts forward"],
    "torso_lean_back": ["the torso leans back", "the upper body tilts backward"],
    "facing_up": ["the chest faces the ceiling"],
    "facing_down": ["the chest faces the floor"],
    "pelvis_on_ground": ["the buttocks are on the ground", "the hips rest on the floor"],
    "head_on_ground": ["the head is on the ground"],
    "pelvis_high": ["the hips are high"],
    "pelvis_low": ["the hips are low, close to the ground", "the hips are dropped low"],
}

# how often a fact that holds is worth mentioning (the obvious ones rarely)
QUIET = {
    "thigh_vertical": 0.05, "shin_vertical": 0.1, "knee_off_ground": 0.02, "hip_straight": 0.05, "pelvis_high": 0.02,
    "torso_vertical": 0.15, "facing_up": 0.2, "facing_down": 0.2, "foot_on_ground": 0.2, "knee_straight": 0.3,
    "elbow_straight": 0.3, "arm_down": 0.3, "arms_down": 0.3, "hand_low": 0.2, "hand_shoulder_height": 0.4,
    "arm_horizontal": 0.4,
}

SUBJECTS = ["A person", "Someone", "The person", "A figure", "The body", "A human"]


def _phrase_table() -> dict[str, tuple[list[str], list[str] | None, str | None]]:
    """id -> (phrasings, phrasings for both sides, the pair key) for every posecode."""
    table = {}
    for pat, (one, both) in SIDED.items():
        for s in pc.SIDES:
            table[pat.format(s=s)] = ([t.format(s=s) for t in one], both, pat)
    for k, v in POSTURE_PHRASES.items():
        if k not in table:
            table[k] = (v, None, None)
    for k, v in PLAIN.items():
        table[k] = (v, None, None)
    for k in pc.IDS:
        if k not in table:
            table[k] = ([pc.POSECODES[k].text], None, None)
    return table


TABLE = _phrase_table()


def _salience(id: str) -> float:
    for key, w in QUIET.items():
        if id.endswith(key):
            return w
    return 1.0


def _truths(joints) -> torch.Tensor:
    with torch.no_grad():
        return pc.truth(joints)


def describe(joints, threshold: float = HOLD, index: int = 0) -> list[tuple[str, str, float]]:
    """The posecodes that hold for pose `index`, most certain first: (id, canonical text, truth)."""
    t = _truths(joints)[index]
    out = [(pc.IDS[i], TABLE[pc.IDS[i]][0][0], float(t[i])) for i in range(len(pc.IDS)) if t[i] > threshold]
    out.sort(key=lambda r: (pc.POSECODES[r[0]].kind != "posture", -r[2]))
    return out


def performed_actions(held: dict[str, float], touches) -> list[tuple[str, str]]:
    """(action name, acting side) of every library action whose posecodes hold and whose touches
    are all among `touches`, the most specific first (most requirements)."""
    from interact.text.pose.actions import SIDES, load

    touched = set(map(tuple, touches))
    found = []
    for a in load().values():
        sides = SIDES if any("{" in x for x in a.posecodes + tuple(t for pair in a.touches for t in pair)) else (a.side,)
        for s in sides:
            ids, need = a.resolve(s)
            if (ids or need) and all(i in held for i in ids) and all(t in touched for t in need):
                found.append((len(ids) + 2 * len(need), a.name, s))
                break
    found.sort(key=lambda r: -r[0])
    return [(name, s) for _, name, s in found]


def _touch_facts(touches, rng: random.Random) -> list[str]:
    from interact.text.pose.touches import both_phrases, phrases, region

    seen, touched = set(), []
    for t in map(tuple, touches):   # closest first: one touch per region of the body
        if region(*t) not in seen:
            seen.add(region(*t))
            touched.append(t)
    out, done, kept = [], set(), set(touched)
    for part, surf in touched:
        if (part, surf) in done:
            continue
        done.add((part, surf))
        side = part.split("_", 1)[0]
        if side in ("left", "right") and surf.startswith(side + "_"):   # each hand on its own knee: "both"
            other = "right" if side == "left" else "left"
            twin = (other + part[len(side):], other + surf[len(side):])
            if twin in kept:
                done.add(twin)
                out.append(rng.choice(both_phrases(part[len(side) + 1:], surf[len(side) + 1:])))
                continue
        out.append(rng.choice(phrases(part, surf)))
    return out


def _action_head(name: str, subject: str, rng: random.Random, phrasings: dict[str, list[str]] | None) -> str:
    from interact.text.pose.actions import load

    options = (phrasings or {}).get(name) or list(load()[name].phrases)
    phrase = rng.choice(options)
    first = phrase.split(" ", 1)[0]
    if first.endswith("ing") or first in ("in", "on", "a", "an"):
        return f"{subject} is {phrase}"
    return f"{subject} poses, {phrase}"


def _caption_one(held: dict[str, float], rng: random.Random, max_facts: int, touches=None,
                 phrasings: dict[str, list[str]] | None = None) -> str:
    actions = performed_actions(held, touches) if touches is not None else []
    touch_facts = _touch_facts(touches or (), rng)
    postures = [k for k in held if pc.POSECODES[k].kind == "posture"]
    covered = set()
    body_postures, facts_p = [], []
    for k in postures:
        if k in covered:
            continue
        one, both, pat = TABLE[k]
        phrase = None
        if pat is not None:
            pair = [pat.format(s=s) for s in pc.SIDES]
            if all(p in held for p in pair):
                covered.update(pair)
                phrase = rng.choice(both)
        if phrase is None:
            covered.add(k)
            phrase = rng.choice(one)
        whole = pc.POSECODES[k].group in ("posture", "posture_torso")
        (body_postures if whole else facts_p).append(phrase)
    rest = []
    for k in held:
        if k in covered or pc.POSECODES[k].kind == "posture":
            continue
        one, both, pat = TABLE[k]
        if pat is not None:
            pair = [pat.format(s=s) for s in pc.SIDES]
            if all(p in held for p in pair):
                covered.update(pair)
                if rng.random() < _salience(k):
                    rest.append(rng.choice(both))
                continue
        covered.add(k)
        if rng.random() < _salience(k):
            rest.append(rng.choice(one))
    rng.shuffle(rest)
    rng.shuffle(touch_facts)
    facts = list(dict.fromkeys(touch_facts[:2] + facts_p + rest))  # no phrase twice; touches are telling
    facts = facts[: max(1, max_facts)] if facts else []
    subject = rng.choice(SUBJECTS)
    if actions and rng.random() < 0.85:
        head = _action_head(actions[0][0], subject, rng, phrasings)
        if body_postures and rng.random() < 0.5:
            head += f" while {rng.choice(body_postures)}"
    elif body_postures:
        head = f"{subject} is {' and '.join(body_postures[:2])}"
    elif facts:
        head = f"{subject} poses"
    else:
        return f"{subject} stands in a neutral pose."
    if not facts:
        return head + "."
    facts = [f[5:] if f.startswith("with ") else f for f in facts]
    joiner = rng.choice([", ", "; "])
    if len(facts) > 1:
        tail = joiner.join(facts[:-1]) + " and " + facts[-1]
    else:
        tail = facts[0]
    first = tail.split(" ", 1)[0]
    connectors = [", "] if (first.endswith("ing") or first in ("in", "on")) else [", ", ": "]
    return f"{head}{rng.choice(connectors) or ', '}{tail}."


def caption(joints, seed: int | None = 0, max_facts: int = 5, threshold: float = HOLD, touches=None,
            phrasings: dict[str, list[str]] | None = None):
    """A sentence describing each pose (str for one pose, list of str for a batch).

    `touches`: per pose, the (part, surface) self-contacts that hold (`touches.detect`); with them
    the caption says where the hands rest and names a library action the pose performs.
    `phrasings`: action name -> phrasings to name it by (default: the library's own)."""
    single = torch.as_tensor(joints).dim() == 2 or torch.as_tensor(joints).shape[0] == 1
    t = _truths(joints)
    out = []
    for b in range(t.shape[0]):
        rng = random.Random(None if seed is None else seed * 1000003 + b)
        held = {pc.IDS[i]: float(t[b, i]) for i in torch.nonzero(t[b] > threshold).flatten().tolist()}
        out.append(_caption_one(held, rng, max_facts, None if touches is None else touches[b], phrasings))
    return out[0] if single else out


def caption_body(model, joints, vertices, seed: int | None = 0) -> str:
    """What one posed body does (`joints` (J,3) or (1,J,3), `vertices` of `model`'s mesh), with the
    self-contacts its mesh shows and the action they make: the report's "what the body does"."""
    from interact.text.pose.touches import detect

    joints = torch.as_tensor(joints).reshape(1, -1, 3)[:, :22]
    return str(caption(joints, seed=seed, touches=detect(model, torch.as_tensor(vertices).reshape(1, -1, 3))))
