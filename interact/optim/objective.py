"""Objective terms, each (B,) over a batch of candidate bodies, reported separately.

- contact: each target's k closest body-part vertices onto the object part (through the part's
  SDF, PROX-style; of a group of options, kneeling on either knee, the cheapest option's), and
  for "on" contacts the body part's lowest point not below the part's support plane along its
  normal (sit ON the seat, not against its side);
- penetration: PROX's sum of |sdf| over vertices inside the scene (all objects and the floor),
  with a small margin, normalised by the vertex count;
- floating: the body's closest vertex to the scene must touch it;
- on_surface: an "on" support's lowest point does not sink below its plane, and a seated pelvis
  lies over its seat's footprint, SEAT_MARGIN inside (not off the edge of a plank);
- balance: on the feet (standing, walking, leaning, squatting) or knees, the centre of mass
  (segment masses at human density, `body.mass`) lies inside the support polygon of the soles
  (kneeling: and knees, shins, feet) that touch down, with a margin (16 directions of the
  polygon's support function);
- palm: a hand touching a part's face turns its palm to it (hands on keys rest palm down);
- limits / pose_reg / hand_reg: anatomical joint limits and regularisers;
- prior: how unlike real people the body pose is (a mixture learnt from CMU motion capture),
  over the limbs the prompt's contacts leave free (its marginal without the limbs they place,
  `Problem.placed_joints`);
- self_penetration: overlap of the capsules along the limbs and trunk (a hand through a thigh);
- self-contacts (in `contact`): a body part onto another surface of the body (a hand on the
  forehead, a foot on the other knee) by the soft closest distance of their vertices, or kept
  `apart` when the prompt says so; touching is not passing through, so self-penetration stays;
- text: the pose-text score of the prompt's pose phrases (posecodes matched by meaning), and
  alignment: the wordless pose encoder's cosine to the phrases (smoothed over noisy copies; a
  small secondary weight, since alone it can be gamed).
"""

from __future__ import annotations

import numpy as np
import torch

from interact.body.mass import vertex_masses
from interact.body.prior import joint_limits, limit_penalty, pose_prior
from interact.body.rotations import rot6d_to_matrix
from interact.body.parts_vocab import base_name, family
from interact.body.self_contact import soft_closest
from interact.optim.problem import HAND_PARTS
from interact.text.language.tuning import STANDING_LIKE

BALANCED = STANDING_LIKE + ("kneeling",)   # postures that balance over what they stand or kneel on
BALANCE_MARGIN = 0.04      # metres: the centre of mass keeps this far inside the feet's support polygon
SOLE_DOWN = 0.01           # metres: soles within this of the lowest sole point carry the body
SEAT_MARGIN = 0.03         # metres: a seated pelvis keeps this far inside its seat's footprint
_ANGLES = torch.arange(16) * (2 * np.pi / 16)
DIRECTIONS = torch.stack([torch.cos(_ANGLES), torch.sin(_ANGLES)], 1)   # (16, 2) unit directions
# Share of a body part's vertices that must touch: large for the parts that bear weight (a
# foot flat on the floor, buttocks on a seat, a back on a mattress), small for reaching parts.
CONTACT_SHARE = {"sole": 0.4, "buttocks": 0.3, "back": 0.3, "upper_back": 0.3, "lower_back": 0.3,
                 "fingertips": 0.6}
# metres: the penetration margin of the body parts a contact asks for. Below zero: skin gives a
# millimetre, and a margin above the surface would fight the contact's pull toward it (fingers
# bounce off the keys and hover a centimetre above them)
TOUCH_MARGIN = -0.001
BENEATH = 0.01   # metres: a contact on a part's face has the part this far beneath it
UPRIGHT = ("standing", "walking", "sitting", "kneeling", "riding")
PALM_COS = 0.77      # a hand on a face turns its palm to it, within about 40 degrees
PALM_LIFT = 0.035    # metres: fingertips on a face keep the palm this close (fingers curved, not on end)
HANDS_APART = 0.15   # metres between the palms of two hands on one face (side by side, not stacked)
PALM_PER_METRE = 10.0  # the palm term's cost per metre of palm too high or hands too close
TOUCH_GAP = 0.004    # metres: a self-contact is met when its surfaces come this close (skin on skin)
APART = 0.06         # metres: parts the prompt keeps apart ("not touching the face") stay this far
# families of the surfaces a hand is brought to, not they to the hand (the head, the trunk, the hips)
STILL = frozenset({"head", "forehead", "eyes", "mouth", "chin", "crown", "ear", "front", "back", "seat", "hip"})


def softmin(x: torch.Tensor, tau: float, dim: int = -1) -> torch.Tensor:
    return torch.logsumexp(x / -tau, dim=dim) * -tau


def contact_queries(t, pts: torch.Tensor) -> list:
    """The SDF lookups `contact_distance` needs: target `t`'s part at the points and, for a part
    with a contact normal, at the points moved BENEATH along it."""
    if t.normal is None or t.is_support:
        return [(t.grid, pts)]
    return [(t.grid, pts), (t.grid, pts - BENEATH * t.normal)]


def contact_distance(t, pts: torch.Tensor, values: list | None = None) -> torch.Tensor:
    """(B, n) how far points are from touching target `t`'s object part: |SDF|, and for a part
    with a contact normal, also how far the part is from lying just beneath each point (so a
    fingertip on the keys' front edge is not touching them: on the face, not its edge).
    `values`: the lookups of `contact_queries`, when already made."""
    values = lookup(contact_queries(t, pts)) if values is None else values
    d = values[0].abs()
    if len(values) > 1:
        d = d + torch.relu(values[1] + 0.5 * BENEATH)
    return d


def lookup(queries: list) -> list[torch.Tensor]:
    """SDF values of (grid, (B, n, 3) points) queries, each grid evaluated once on all its points."""
    by_grid = {}
    for k, (grid, pts) in enumerate(queries):
        by_grid.setdefault(id(grid), (grid, []))[1].append(k)
    out = [None] * len(queries)
    for grid, ks in by_grid.values():
        values = grid(torch.cat([queries[k][1] for k in ks], 1))
        for k, v in zip(ks, values.split([queries[k][1].shape[1] for k in ks], 1)):
            out[k] = v
    return out


class Objective:
    """Evaluates the terms for one stage's vertex subset (a term of weight 0 is not computed)."""

    def __init__(self, problem, config, vertex_ids: np.ndarray | None):
        self.p = problem
        self.cfg = config
        self.w = config.weights
        dev = problem.device
        n_all = problem.body.num_vertices
        self.vertex_ids = vertex_ids
        position = np.full(n_all, -1)
        position[np.arange(n_all) if vertex_ids is None else vertex_ids] = np.arange(
            n_all if vertex_ids is None else len(vertex_ids))
        self.targets = []
        for t in problem.targets:
            local = position[t.vertex_ids]
            keep = local >= 0
            self.targets.append((t, torch.as_tensor(local[keep], device=dev), self._group_index(t, keep, dev)))
        self.touches = [(t, *(torch.as_tensor(position[ids], device=dev) for ids in self._touch_ids(t, vertex_ids)))
                        for t in problem.touches]
        self.seats = [self._footprint(problem.scene.part_mesh(t.object_part), dev) for t in problem.targets
                      if t.relation.kind == "on" and base_name(t.body_part) in ("buttocks", "pelvis")
                      and t.normal is not None and float(t.normal[2]) > 0.9]
        self.palms = [(t, *(torch.as_tensor(position[ids], device=dev) for ids in t.palm))
                      for t in problem.targets if t.palm is not None and (position[np.concatenate(t.palm)] >= 0).all()]
        # every vertex the contact and palm terms read, as one gather (one scatter backward, not one each)
        self.kept = [x for x in self.targets if len(x[1])]
        index = [local for _, local, _ in self.kept] + [ids for _, palm, back in self.palms for ids in (palm, back)]
        self.gather = torch.cat(index) if index else None
        self.gather_sizes = [len(i) for i in index]
        # the penetration margin keeps a few millimetres of air, except for the parts meant to
        # touch: those may press a millimetre in (a hand's fingers on keys, not above them)
        touching = [t.vertex_ids for t in problem.targets]
        touching += [problem.body.parts[t.body_part.split("_", 1)[0] + "_hand"] for t in problem.targets
                     if base_name(t.body_part) in HAND_PARTS and t.body_part.startswith(("left_", "right_"))]
        margin = np.full(n_all, config.penetration_margin, dtype=np.float32)
        margin[np.concatenate(touching) if touching else []] = TOUCH_MARGIN
        self.margin = torch.as_tensor(margin if vertex_ids is None else margin[vertex_ids], device=dev)
        base = position[problem.base_ids]
        self.base = torch.as_tensor(base[base >= 0], device=dev)
        self.mass = None      # (V',) mass shares summing to 1: only a body on its feet or knees needs them
        if problem.posture in BALANCED and len(self.base):
            mass = vertex_masses(problem.body, vertex_ids)
            self.mass = torch.as_tensor(mass / mass.sum(), dtype=torch.float32, device=dev)
        self.directions = DIRECTIONS.to(dev)
        self._weights: dict = {}   # (term names, dtype) -> their weights, as `total` reads them
        self.limits = joint_limits(dev)
        self.prior = pose_prior(str(dev), problem.placed_joints) if self.w.prior > 0 else None
        # the torso stays near vertical for upright postures and for a back leaning against something
        back_lean = any(t.relation.kind == "against" and base_name(t.body_part) in ("back", "upper_back", "lower_back")
                        for t in problem.targets)
        self.upright = (problem.posture in UPRIGHT and not problem.torso_free) or back_lean
        self.upright_cos = 0.93 if problem.posture in ("sitting", "riding", "kneeling") or back_lean else 0.97  # ~22 / ~14 deg

    @staticmethod
    def _touch_ids(t, vertex_ids):
        """The self-contact's vertices this stage sees: the spread-out samples on coarse stages, a
        denser share of each side on the full mesh."""
        if vertex_ids is None:
            return t.ids[:: max(1, len(t.ids) // 200)], t.surface_ids[:: max(1, len(t.surface_ids) // 200)]
        return t.sample, t.surface_sample

    def touch_distance(self, verts: torch.Tensor) -> torch.Tensor:
        """(B,) the self-contacts' cost: each part's soft closest distance to its surface beyond
        TOUCH_GAP, or within APART for parts kept apart."""
        cost = verts.new_zeros(verts.shape[0])
        for t, a, b in self.touches:
            surface = verts[:, b]
            if not t.contact.apart and family(t.contact.body_part) == "hand" and family(t.contact.surface) in STILL:
                surface = surface.detach()   # the hand goes to the chin; the head does not tip to the hand
            near = soft_closest(verts[:, a], surface)
            cost = cost + (torch.relu(APART - near) if t.contact.apart else torch.relu(near - TOUCH_GAP))
        return cost

    @staticmethod
    def _group_index(t, keep: np.ndarray, dev):
        """(G, m) positions of each group's vertices among the target's kept ones, padded by
        repeating a group's last, or None when the target has no groups."""
        if t.groups is None:
            return None
        at = np.full(int(t.vertex_ids.max()) + 1, -1)
        at[t.vertex_ids[keep]] = np.arange(int(keep.sum()))
        groups = [g for g in (at[ids][at[ids] >= 0] for ids in t.groups) if len(g)]
        if len(groups) < 2:
            return None
        m = max(len(g) for g in groups)
        return torch.as_tensor(np.stack([np.pad(g, (0, m - len(g)), mode="edge") for g in groups]), device=dev)

    def terms(self, verts: torch.Tensor, joints: torch.Tensor, params: dict, seed_pose: torch.Tensor,
              relaxed_hands: torch.Tensor | None, with_joint_terms: bool = True) -> dict[str, torch.Tensor]:
        """Every term, or without `joint_terms` (computed by the second process)."""
        B = verts.shape[0]
        zero = verts.new_zeros(B)
        d_scene = self.p.scene_grid(verts, sparse_grad=True)   # (B, n): read near surfaces and at the closest
        terms = {"penetration": torch.relu(self.margin - d_scene).sum(1) * (100.0 / verts.shape[1])}
        contact, on_surface = zero, zero
        options = {}   # group -> option -> (B,) cost: one option of each group touches, the cheapest
        kept = self.kept
        pieces = verts[:, self.gather].split(self.gather_sizes, 1) if self.gather_sizes else []
        targets = [(t, local, groups, pts) for (t, local, groups), pts in zip(kept, pieces)]
        palm_pts = pieces[len(kept):]
        centres = [palm_pts[2 * k].mean(1) for k in range(len(self.palms))]
        queries = [contact_queries(t, pts) for t, _, _, pts in targets]
        palm_queries = [(t.grid, c[:, None]) for (t, _, _), c in zip(self.palms, centres) if t.groups is not None]
        values = lookup([q for qs in queries for q in qs] + palm_queries)   # each grid once, on all its points
        at = 0
        for (t, local, groups, pts), qs in zip(targets, queries):
            d = contact_distance(t, pts, values[at:at + len(qs)])
            at += len(qs)
            fingers = groups is not None and base_name(t.body_part) == "fingertips"
            if groups is not None:  # every group touches, each a contact of its own (a mean pulled each
                cost = softmin(d[:, groups], tau=0.003).sum(1)   # fingertip a quarter as hard: they hovered)
            if not fingers:        # a share of the part touches (a flat sole: that, and heel and ball)
                k = max(2, int(len(local) * CONTACT_SHARE.get(base_name(t.body_part), 0.1)))
                share = d.topk(k, dim=1, largest=False).values.mean(1)
                cost = share if groups is None else cost + share
            if t.alternative is None:
                contact = contact + cost
            else:
                group, option = t.alternative
                costs = options.setdefault(group, {})
                costs[option] = costs.get(option, zero) + cost
            if t.normal is not None and t.relation.kind == "on":   # a support: nothing of it sinks below
                low = softmin(pts @ t.normal, tau=0.005)
                on_surface = on_surface + torch.relu(t.top - low) ** 2
        for costs in options.values():
            contact = contact + torch.stack(list(costs.values())).amin(0)
        if self.touches:
            contact = contact + self.touch_distance(verts)
        terms["contact"] = contact
        palm = zero
        for k, ((t, _, _), centre) in enumerate(zip(self.palms, centres)):
            facing = centre - palm_pts[2 * k + 1].mean(1)
            cos = (facing @ t.normal) / facing.norm(dim=-1).clamp_min(1e-6)
            palm = palm + torch.relu(cos + PALM_COS) ** 2
            if t.groups is not None:  # fingertips on a face: the palm hovers over it, fingers curved, not on end
                palm = palm + PALM_PER_METRE * torch.relu(values[at][:, 0] - PALM_LIFT)
                at += 1
        # both hands on one face sit side by side, not stacked (a hand on the other's back)
        by_face = {}
        for (t, _, _), centre in zip(self.palms, centres):
            by_face.setdefault(t.object_part, []).append(centre)
        for pair in by_face.values():
            if len(pair) == 2:
                palm = palm + PALM_PER_METRE * torch.relu(HANDS_APART - (pair[0] - pair[1]).norm(dim=-1))
        terms["palm"] = palm
        for normals, offsets in self.seats:   # a seated pelvis lies over its seat, not off an edge
            outside = (joints[:, 0, :2] @ normals.T + offsets).amax(1)
            on_surface = on_surface + torch.relu(outside) ** 2
        terms["on_surface"] = on_surface
        # the true closest vertex: a soft minimum over thousands of vertices lies centimetres below
        # it, which hid a body floating 3-4 cm above the floor
        terms["floating"] = torch.relu(d_scene.amin(1)) ** 2
        # gravity: the body's potential energy (mean vertex height); what no contact holds up
        # rests on whatever is below it. Strongest lying down, where nothing else keeps limbs down.
        gravity = verts.mean(1)[:, 2]
        terms["gravity"] = gravity * 5.0 if self.p.posture == "lying" else gravity
        if self.mass is not None:
            terms["balance"] = self.balance(verts)
        else:
            terms["balance"] = zero
        if self.upright:  # torso near vertical unless the text says otherwise
            spine = joints[:, 12] - joints[:, 0]
            cos = spine[:, 2] / spine.norm(dim=-1).clamp_min(1e-6)
            terms["upright"] = torch.relu(self.upright_cos - cos) ** 2
        else:
            terms["upright"] = zero
        if with_joint_terms:
            terms.update(self.joint_terms(joints, params, seed_pose, relaxed_hands))
        return terms

    def joint_terms(self, joints: torch.Tensor, params: dict, seed_pose: torch.Tensor,
                    relaxed_hands: torch.Tensor | None, copies: tuple | None = None) -> dict[str, torch.Tensor]:
        """The terms of `joint_terms.NAMES`: they read only the joints and the pose. `copies`: the
        pose encoder's noisy copies already posed (`joint_terms.Joints`), else it poses its own."""
        body_pose = params["body_pose"]
        zero = body_pose.new_zeros(body_pose.shape[0])
        terms = {"self_penetration": self.p.self_contact(joints) if self.w.self_penetration else zero,
                 "limits": limit_penalty(body_pose, self.limits),
                 "pose_reg": ((body_pose - seed_pose) ** 2).sum(1),
                 "prior": self.prior(body_pose) if self.prior is not None else zero,
                 "hand_reg": zero,
                 "text": self.p.text.loss(joints) if self.p.text is not None and self.w.text else zero,
                 "alignment": zero}
        if relaxed_hands is not None and "hands" in params:
            terms["hand_reg"] = ((params["hands"] - relaxed_hands) ** 2).sum(1)
        if self.p.align is not None and self.w.alignment:
            if copies is None:
                score = self.p.align.score(body_pose, self.p.align_text, global_orient=rot6d_to_matrix(params["orient6d"]),
                                           copies=self.cfg.alignment_copies)
            else:
                score = self.p.align.score_posed(*copies, self.p.align_text, self.cfg.alignment_copies)
            terms["alignment"] = 1.0 - score
        return terms

    @staticmethod
    def _footprint(mesh, dev) -> tuple[torch.Tensor, torch.Tensor]:
        """(E,2) outward edge normals and (E,) offsets of a seat's horizontal convex hull, shrunk by
        SEAT_MARGIN (at most a quarter of its narrowest width): n.p + d > 0 is outside."""
        from scipy.spatial import ConvexHull

        xy = np.asarray(mesh.vertices)[:, :2]
        eq = ConvexHull(xy).equations
        width = float(min(np.ptp(xy @ eq[k, :2]) for k in range(len(eq))))
        margin = min(SEAT_MARGIN, 0.25 * width)
        return (torch.as_tensor(eq[:, :2], dtype=torch.float32, device=dev),
                torch.as_tensor(eq[:, 2] + margin, dtype=torch.float32, device=dev))

    def balance(self, verts: torch.Tensor) -> torch.Tensor:
        """(B,) squared distance by which the centre of mass, over the floor, lies outside the support
        polygon of the soles (kneeling: also knees, shins and feet) that touch down (shrunk by
        `BALANCE_MARGIN`), summed over 16 directions of the polygon's support function (an outer
        16-gon: exact for a polygon's extreme points)."""
        com = (self.mass[None, :, None] * verts[..., :2]).sum(1)                        # (B, 2)
        base = verts[:, self.base]                                                       # (B, S, 3)
        down = base[..., 2] <= base[..., 2].amin(1, keepdim=True) + SOLE_DOWN            # (B, S)
        reach = base[..., :2] @ self.directions.T                                        # (B, S, 16)
        reach = reach.masked_fill(~down[..., None], -1e3).amax(1)                        # (B, 16)
        return (torch.relu(com @ self.directions.T - reach + BALANCE_MARGIN) ** 2).sum(1)

    def total(self, terms: dict[str, torch.Tensor]) -> torch.Tensor:
        """(B,) the weighted sum of the (B,) terms: one product with the weights, not one a term."""
        values = torch.stack(list(terms.values()), 1)
        key = (tuple(terms), values.dtype)
        if key not in self._weights:
            self._weights[key] = torch.tensor([float(getattr(self.w, n)) for n in key[0]], dtype=values.dtype,
                                              device=values.device)
        return values @ self._weights[key]
