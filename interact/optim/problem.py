"""From (intent, scene, body) to tensors the objective needs: contact targets, grids, text score."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from interact.body.parts_vocab import base_name, sided
from interact.body.self_contact import SelfContact, surface
from interact.body.subset import even_subset
from interact.errors import InteractError
from interact.text.language.tuning import STANDING_LIKE, SUPPORT_POSTURE

SUPPORT_ORDER = ["buttocks", "back", "upper_back", "belly", "chest", "knee", "shin", "sole", "foot", "heel"]
PRONE_PARTS = ("belly", "chest", "face")
HAND_PARTS = ("hand", "fingers", "fingertips", "palm", "thumb")
# a contact's body part -> its limb -> the joints the pose prior leaves to the prompt when a
# contact places that limb
LIMB_JOINTS = {"arm": ("collar", "shoulder", "elbow"), "leg": ("hip", "knee", "ankle")}
LIMB_OF = {**{p: "arm" for p in ("hand", "palm", "fingers", "fingertips", "thumb", "wrist", "forearm", "elbow",
                                 "upper_arm", "arm", "shoulder")},
           **{p: "leg" for p in ("sole", "foot", "heel", "toes", "knee", "shin", "thigh", "leg")}}
# relations made from the side a part's normal points to (sit ON the seat, fingers touch the keys
# from above: not against the seat's side or the keys' front edge)
SIDED_KINDS = ("on", "touching")


@dataclass
class ContactTarget:
    """One body part (one side) that must touch one object part."""

    body_part: str            # sided name, e.g. "left_hand"
    relation: object          # the parsed Relation it comes from
    object_part: str          # "piano.keys"
    vertex_ids: np.ndarray    # full-mesh vertex ids of the body part
    grid: object              # SDFGrid of the object part alone
    normal: torch.Tensor | None   # preferred contact normal (world, unit), for SIDED_KINDS contacts
    top: float | None         # the part's extent along the normal (its support plane)
    centroid: np.ndarray      # (3,) centre of the part's surface
    bounds: np.ndarray        # (2,3) part bounds
    groups: list | None = None  # vertex ids of each piece that must touch on its own (each fingertip)
    palm: tuple | None = None   # (palm ids, back-of-hand ids): a hand touching a face turns its palm to it
    alternative: tuple | None = None  # (group, option): one of a group's options must touch, whichever
                                      # is nearer (kneeling on either knee)

    @property
    def is_support(self) -> bool:
        return base_name(self.body_part) in SUPPORT_POSTURE and self.relation.kind == "on"


@dataclass
class TouchTarget:
    """A body part that must rest on (or, `apart`, stay off) another surface of the same body."""

    contact: object           # the parsed SelfContact
    ids: np.ndarray           # full-mesh vertex ids of the moving part
    surface_ids: np.ndarray   # ... of the surface it rests on
    sample: np.ndarray        # a few of `ids`, spread out (the coarse stages' contact term)
    surface_sample: np.ndarray

    @property
    def name(self) -> str:
        return f"{self.contact.body_part} {'off' if self.contact.apart else 'on'} {self.contact.surface}"


TOUCH_SAMPLE = 40   # vertices of each side of a self-contact the optimiser compares


class Problem:
    """Everything fixed during one optimisation: the body, the scene's grids, the targets, the text."""

    def __init__(self, intent, scene, body, device="cpu"):
        self.intent = intent
        self.scene = scene
        self.body = body
        self.device = torch.device(device)
        self.scene_grid = scene.sdf_grid(device)
        self.targets: list[ContactTarget] = []
        parts = body.parts
        self.touches = self._touches(intent, body)
        self.text = intent.pose_score   # the parser's, rules included; None when nothing is asked of the pose
        self.align = None
        if self.text is not None:
            phrases = list(self.text.phrases) or [c for _, c in self.text.rules]
            # secondary term: the wordless pose encoder (OOHMG-style), smoothed over noisy copies
            from interact.text.pose.alignment import AlignmentModel
            from interact.text.encoder import encode

            self.align = AlignmentModel.load().to(self.device)
            self.align_text = torch.as_tensor(encode([", ".join(phrases)])[0], device=self.device)
        # a foot resting on the body (a tree pose, an ankle on a knee) is not on the floor
        lifted = {t.contact.body_part.split("_", 1)[0] for t in self.touches if not t.contact.apart
                  and base_name(t.contact.body_part) in ("foot", "sole", "heel", "toes")}
        said = [(rel, None) for rel in intent.relations] + [(rel, rel.alternative) for rel in intent.implied]
        for rel, alternative in said:
            mesh = scene.part_mesh(rel.object_part)
            normal = scene.part_normal(rel.object_part)
            top = None
            if normal is not None:
                top = float((np.asarray(mesh.vertices) @ normal).max())
                normal = torch.as_tensor(normal, dtype=torch.float32, device=self.device)
            for bp in sided(rel.body_part):
                if base_name(bp) in ("sole", "foot", "heel") and bp.split("_", 1)[0] in lifted:
                    continue
                if bp not in parts:
                    raise InteractError(f"body part {bp!r} is not defined for this body model")
                self.targets.append(ContactTarget(
                    body_part=bp, relation=rel, object_part=rel.object_part, vertex_ids=parts[bp],
                    grid=scene.part_grid(rel.object_part, device),
                    normal=normal if rel.kind in SIDED_KINDS else None, top=top if rel.kind in SIDED_KINDS else None,
                    centroid=np.asarray(mesh.centroid), bounds=np.asarray(mesh.bounds),
                    groups=self._groups(body, bp, parts[bp], flat=self._floorlike(mesh, normal)),
                    palm=self._palm(body, bp) if rel.kind in SIDED_KINDS and normal is not None else None,
                    alternative=alternative))
        self.posture = intent.posture or self._posture_from_support()
        self.self_contact = SelfContact(body, self.device, [(t.ids, t.surface_ids) for t in self.touches
                                                            if not t.contact.apart])
        self.placed_joints = self._placed_joints()
        self.hand_contact = any(base_name(t.body_part) in HAND_PARTS for t in self.targets)
        self.fingertip_contact = any(t.groups is not None and base_name(t.body_part) == "fingertips" for t in self.targets)
        self.palm_ids = np.concatenate([np.concatenate(t.palm) for t in self.targets if t.palm is not None] or
                                       [np.zeros(0, dtype=np.int64)])
        sole_ids = [parts["left_sole"], parts["right_sole"]]
        self.sole_ids = np.concatenate(sole_ids)
        # what a body on its feet balances over; kneeling, also the knees, shins and feet
        kneeling = [parts[f"{s}_{p}"] for p in ("knee", "shin", "foot") for s in ("left", "right")]
        self.base_ids = np.unique(np.concatenate(sole_ids + (kneeling if self.posture == "kneeling" else [])))
        self.touch_ids = np.concatenate([np.concatenate([t.sample, t.surface_sample]) for t in self.touches] or
                                        [np.zeros(0, dtype=np.int64)])
        # the upright rule gives way when the text asks for the torso off vertical ("bending forward")
        from interact.text.pose.posecodes import TORSO_OFF_VERTICAL

        self.torso_free = self.text is not None and any(
            not s.negated and set(s.ids) & TORSO_OFF_VERTICAL for s in self.text.posecodes)

    def _placed_joints(self) -> tuple[str, ...]:
        """Joints of the limbs the prompt's contacts place: named ones and those of a posture off
        the feet, not the feet of a body standing or walking on them (the stance of most of the
        clips) nor those assumed. The pose prior, learnt from everyday motion, says nothing of
        them: it would fight a contact whose pose is rare in its clips (a kneeling knee on the
        floor, hands spread along a paddle, fingertips on keys)."""
        on_feet = self.posture in STANDING_LIKE
        limbs = {(t.body_part.split("_", 1)[0], LIMB_OF[base_name(t.body_part)]) for t in self.targets
                 if t.relation.source != "implied" and base_name(t.body_part) in LIMB_OF
                 and t.body_part.startswith(("left_", "right_"))
                 and not (on_feet and base_name(t.body_part) in ("sole", "foot", "heel", "toes"))}
        placed = {f"{side}_{j}" for side, limb in limbs for j in LIMB_JOINTS[limb]}
        if any(t.relation.source != "implied" and t.relation.kind == "against"
               and base_name(t.body_part) in ("back", "upper_back", "lower_back")
               for t in self.targets):   # a back against a backrest or wall sets the spine's curve
            placed |= {"spine1", "spine2", "spine3"}
        return tuple(sorted(placed))

    @staticmethod
    def _touches(intent, body) -> list[TouchTarget]:
        """The prompt's self-contacts as vertex sets of this body (a part the model lacks is an error)."""
        out = []
        v = body.v_template.cpu().numpy()
        for c in getattr(intent, "self_contacts", []):
            try:
                ids, other = surface(body, c.body_part), surface(body, c.surface)
            except KeyError as exc:
                raise InteractError(f"self-contact '{c.body_part} on {c.surface}': the body model has no "
                                    f"part {exc.args[0]!r}") from None
            if len(ids) == 0 or len(other) == 0:
                raise InteractError(f"self-contact '{c.body_part} on {c.surface}': no vertices on this body model")
            sample = ids[even_subset(v[ids], TOUCH_SAMPLE)]
            other_sample = other[even_subset(v[other], TOUCH_SAMPLE)]
            out.append(TouchTarget(c, np.asarray(ids), np.asarray(other), sample, other_sample))
        return out

    @staticmethod
    def _floorlike(mesh, normal) -> bool:
        """An upward face at least a foot long each way (a floor, a step, a seat to stand on), not a pedal."""
        if normal is None or float(normal[2]) < 0.9:
            return False
        lo, hi = np.asarray(mesh.bounds)
        return bool(np.all(hi[:2] - lo[:2] >= 0.25))

    @staticmethod
    def _groups(body, body_part: str, ids: np.ndarray, flat: bool = False) -> list | None:
        """Fingertips touch one by one ("fingers on the keys" is every finger, not the one that
        happens to be nearest): the part's vertices grouped by the joint that drives them most.
        The thumb may rest elsewhere (it sits apart, below the others: on a keyboard, a space bar,
        a mouse's side). A sole on a floor-like face (`flat`) touches with the heel and with the
        ball of the foot, so a standing foot is flat, not on tiptoe. None for other parts, and for
        a model without finger joints."""
        if flat and base_name(body_part) == "sole":   # the rear and the front third (the model faces +Z)
            fwd = body.v_template.cpu().numpy()[ids, 2]
            lo, hi = fwd.min(), fwd.max()
            return [ids[fwd <= lo + (hi - lo) / 3], ids[fwd >= hi - (hi - lo) / 3]]
        if base_name(body_part) != "fingertips":
            return None
        dominant = body.dominant_joint[ids]
        groups = [ids[dominant == j] for j in np.unique(dominant) if "thumb" not in body.joint_names[j]]
        return groups if len(groups) > 1 else None

    @staticmethod
    def _palm(body, body_part: str, k: int = 12) -> tuple | None:
        """Vertices that give a hand's palm direction (palm centre minus back of the hand), for a
        hand part touching a face: hands on keys or on a table rest palm down, not on their edge.
        Chosen on the rest mesh (palms face -Y there); None for other parts."""
        side = body_part.split("_", 1)[0]
        if base_name(body_part) not in HAND_PARTS or side not in ("left", "right"):
            return None
        parts = body.parts
        v = body.v_template.cpu().numpy()
        palm = parts[f"{side}_palm"]
        core = np.setdiff1d(parts[f"{side}_hand"], np.concatenate([parts[f"{side}_fingers"], parts[f"{side}_thumb"], palm]))
        if len(palm) < k or len(core) < k:
            return None
        centre = v[palm].mean(0)
        palm = palm[np.argsort(np.linalg.norm(v[palm] - centre, axis=1))[:k]]
        top = np.array([centre[0], v[core, 1].max(), centre[2]])   # the back of the hand, above the palm's centre
        back = core[np.argsort(np.linalg.norm(v[core] - top, axis=1))[:k]]
        return palm, back

    def _posture_from_support(self) -> str:
        for t in self.targets:
            if t.is_support:
                return SUPPORT_POSTURE[base_name(t.body_part)]
        return "standing"

    @property
    def support(self) -> ContactTarget | None:
        """The target that carries the body's weight (seat, mattress, floor...), if any."""
        ranked = sorted((t for t in self.targets if t.is_support), key=lambda t: SUPPORT_ORDER.index(base_name(t.body_part)))
        return ranked[0] if ranked else None

    @property
    def support_on_floor(self) -> bool:
        """No support target, or the floor itself carries the body."""
        return self.support is None or self.scene.owner(self.support.object_part).type == "floor"

    @property
    def prone(self) -> bool:
        """Lying face down: the front of the trunk is what rests on the support."""
        s = self.support
        return s is not None and base_name(s.body_part) in PRONE_PARTS
