"""Embedded vocabularies: the scene-independent one (body parts, postures, kinds, common objects)
and each scene's (object and part names, affordance phrases, non-contact phrases), cached."""

from __future__ import annotations

import numpy as np

from interact.body.parts_vocab import family
from interact.scene.affordance import POSTURES, Affordance
from interact.text.language import vocab as V
from interact.text.language.clauses import WORD
from interact.text.language.tuning import GENERATED_PENALTY, POSTURE_VERB, SUPPORT_FAMILY


class FloorOnly:
    """The scene used when none is given: a floor, nothing else."""

    name = "the default scene (a bare floor)"

    class _Obj:
        name = "floor"
        type = "floor"

    objects = [_Obj()]
    affordances: list = []

    def part_names(self):
        return ["floor.surface"]

    def owner(self, part):
        return self.objects[0]


def as_words(s: str) -> str:
    return s.replace("_", " ").replace(".", " ").strip()


class SceneVocab:
    """Texts that stand for a scene's objects, parts and affordances, with their embeddings."""

    def __init__(self, scene, encode):
        self.scene = scene
        self.parts = list(scene.part_names())
        self.objects = {o.name: getattr(o, "type", o.name) for o in scene.objects}
        affs = []
        for a in scene.affordances:
            if any("." not in c.object_part for c in a.contacts):
                a = a.qualified(a.object)
            affs.append(a)
        self.affordances: list[Affordance] = affs
        # object and part texts
        self.names: list[tuple[str, str, str]] = []   # (text, level, target)
        obj_words: dict[str, list[str]] = {}
        for name, typ in self.objects.items():
            ws = [as_words(name)]
            if as_words(typ) not in ws:
                ws.append(as_words(typ))
            for t in (name, typ):
                ws += [w for w in V.OBJECT_ALIASES.get(t, ()) if w not in ws]
            obj_words[name] = ws
            self.names += [(w, "object", name) for w in ws]
        bare = {}
        for p in self.parts:
            obj, _, part = p.partition(".")
            bare.setdefault(as_words(part), []).append(p)
            for w in obj_words.get(obj, [as_words(obj)])[:2]:
                self.names += [(f"{w} {as_words(part)}", "part", p), (f"{as_words(part)} of the {w}", "part", p)]
        self.names += [(w, "part", ps[0]) for w, ps in bare.items() if len(ps) == 1 and w != "surface"]
        for w, ps in bare.items():   # "paddle" for a boat's shaft, "keyboard" for a piano's keys
            for alias in V.PART_ALIASES.get(w.replace(" ", "_"), ()):
                if len(ps) == 1:
                    self.names.append((alias, "part", ps[0]))
                for p in ps:
                    obj = p.partition(".")[0]
                    self.names += [(f"{ow} {alias}", "part", p) for ow in obj_words.get(obj, [as_words(obj)])[:2]]
        self.obj_words = obj_words
        # every word the scene uses for itself (names, parts, affordance phrases): a common object
        # named here is the scene's own ("keyboard" for a piano that declares "fingers on the keyboard")
        texts = [t for t, _, _ in self.names] + [ph for a in affs for ph in a.phrases]
        self.scene_words = {w for t in texts for w in WORD.findall(t.lower())}
        self.name_words = {w for t, _, _ in self.names for w in WORD.findall(t.lower())}
        # affordance texts: declared phrases + action/posture templates
        self.aff_texts: list[tuple[str, int]] = []
        self.aff_gen: list[bool] = []   # generated (not declared) texts rank a little lower
        for i, a in enumerate(affs):
            typ = self.objects.get(a.object, a.object)
            ow = list(dict.fromkeys([as_words(a.object), as_words(typ)] + list(V.OBJECT_ALIASES.get(typ, ()))))
            gen = []
            fams = {family(c.body_part) for c in a.contacts}
            supported = a.posture and (SUPPORT_FAMILY.get(a.posture) in fams or a.posture in ("lying", "leaning"))
            # posture templates ("seated on the boat") stand for the object's plain posture affordance
            # ("sit"), not for one that adds to it ("paddle", "sit_back", "lie_front")
            verb = POSTURE_VERB.get(a.posture)
            plain = [b.action for b in affs if b.object == a.object and b.posture == a.posture]
            supported = supported and (a.action == verb or (verb not in plain and a.action.startswith(f"{verb}_")))
            for w in ow[:4]:
                gen += [f"{as_words(a.action)} the {w}", f"{as_words(a.action)} on the {w}"]
                if supported:
                    gen += [f"{syn} on the {w}" for syn in V.POSTURE_WORDS.get(a.posture, ())[:3]]
            self.aff_texts += [(t, i) for t in dict.fromkeys(a.phrases)]
            self.aff_gen += [t not in a.phrases for t in dict.fromkeys(a.phrases)]
            extra = [t for t in dict.fromkeys(gen) if t not in a.phrases]
            self.aff_texts += [(t, i) for t in extra]
            self.aff_gen += [True] * len(extra)
        self.null_texts: list[tuple[str, str]] = [
            (tpl.format(w), name) for name, ws in obj_words.items() for w in ws[:1] for tpl in V.NON_CONTACT_TEMPLATES
        ]
        self.name_emb = encode([t for t, _, _ in self.names])
        self.aff_emb = encode([t for t, _ in self.aff_texts]) if self.aff_texts else np.zeros((0, 384), np.float32)
        self.aff_penalty = GENERATED_PENALTY * np.array(self.aff_gen, np.float32)
        self.aff_families = [{family(c.body_part)
                              for c in a.contacts} for a in affs]
        # floor affordances of postures people usually take on furniture (sitting, lying, leaning)
        self.floor_furniture = np.array([
            self.objects.get(affs[i].object) == "floor" and affs[i].posture in ("sitting", "lying", "leaning")
            and any(o != "floor" for o in self.objects.values()) for _, i in self.aff_texts], np.float32)
        self.null_emb = encode([t for t, _ in self.null_texts]) if self.null_texts else np.zeros((0, 384), np.float32)

    def object_of(self, target: str) -> str:
        return target.partition(".")[0]


class Vocab:
    """Scene-independent vocabulary embeddings (body parts, postures, kinds, common objects)."""

    def __init__(self, encode):
        self.body: list[tuple[str, str, bool]] = [
            (t, base, plural) for base, (sing, plur) in V.BODY_WORDS.items()
            for plural, ts in ((False, sing), (True, plur)) for t in ts
        ]
        self.body_emb = encode([t for t, _, _ in self.body])
        self.posture: list[tuple[str, str]] = [(t, p) for p, ts in V.POSTURE_WORDS.items() if p in POSTURES for t in ts]
        self.posture += [(t, "_none") for t in V.OTHER_POSES]
        self.posture_emb = encode([t for t, _ in self.posture])
        self.kind: list[tuple[str, str]] = [(t, k) for k, ts in V.KIND_WORDS.items() for t in ts]
        self.kind_emb = encode([t for t, _ in self.kind])
        self.common = list(V.COMMON_OBJECTS)
        self.common_emb = encode(self.common)
        self.pose_ref = [t for t, _ in self.posture] + list(V.POSE_REFERENCE)
        self.pose_emb = encode(self.pose_ref)


_VOCAB: Vocab | None = None
_SCENE_VOCABS: dict[tuple, SceneVocab] = {}


def _scene_key(scene) -> tuple:
    affs = tuple((a.object, a.action, a.contacts, a.posture, a.phrases) for a in scene.affordances)
    objs = tuple((o.name, getattr(o, "type", "")) for o in scene.objects)
    return (objs, tuple(scene.part_names()), affs)


def vocab(encode) -> Vocab:
    """The scene-independent vocabulary, embedded once per process."""
    global _VOCAB
    if _VOCAB is None:
        _VOCAB = Vocab(encode)
    return _VOCAB


def scene_vocab(scene, encode) -> SceneVocab:
    """A scene's vocabulary, embedded once per distinct scene content."""
    key = _scene_key(scene)
    if key not in _SCENE_VOCABS:
        _SCENE_VOCABS[key] = SceneVocab(scene, encode)
    return _SCENE_VOCABS[key]
