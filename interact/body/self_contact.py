"""Self-penetration: the body as tapered capsules along its limbs and trunk.

Every segment (thigh, shin, upper arm, forearm, hand, trunk pieces, head) is a capsule between
its two joints whose radius runs linearly from one end to the other, each end's radius measured on
the model's own rest mesh (the typical distance to the axis of the segment's skin near that end),
so it works for any loaded model file: the upper trunk narrows to the neck instead of bulging
round it up to the chin. Segments that meet at a joint, or one joint apart (thigh and trunk at
the hip), are never compared; for the rest, two capsules overlapping is penetration (a hand
through a thigh, an arm through the chest). Cost: the closest distance of about 50 pairs of
segments per body, in closed form.
"""

from __future__ import annotations

import numpy as np
import torch

# segments as (from joint, to joint) names; "{s}" is left/right. Hands end at the middle finger's
# first joint, or SMPL's single hand joint.
LIMBS = [("{s}_hip", "{s}_knee"), ("{s}_knee", "{s}_ankle"), ("{s}_shoulder", "{s}_elbow"),
         ("{s}_elbow", "{s}_wrist"), ("{s}_wrist", "{s}_hand")]
TRUNK = [("pelvis", "spine2"), ("spine2", "neck"), ("neck", "head")]
RADIUS_PERCENTILE = 25   # of the skin-to-axis distances: the trunk is wider than deep; take the depth
RADIUS_SCALE = 0.85      # a little slack, so that skin resting on skin (hands on thighs) is no overlap
END_BAND = 0.3           # an end's radius is measured on the skin within this share of the length of it
MIN_HOPS = 3             # segments whose nearest joints are fewer tree steps apart are not compared


def _hops(parents: np.ndarray) -> np.ndarray:
    """(J, J) number of tree edges between joints."""
    J = len(parents)
    up = [[j] for j in range(J)]
    for j in range(J):
        p = parents[j]
        while p >= 0:
            up[j].append(int(p))
            p = parents[p]
    depth = {j: {a: k for k, a in enumerate(up[j])} for j in range(J)}
    out = np.zeros((J, J), dtype=np.int64)
    for a in range(J):
        for b in range(J):
            common = next(x for x in up[a] if x in depth[b])
            out[a, b] = depth[a][common] + depth[b][common]
    return out


class SelfContact:
    """`SelfContact(model)(joints)` -> (B,) sum of squared capsule overlaps (metres^2)."""

    def __init__(self, model, device="cpu", touching=()):
        """`touching`: (vertex ids, vertex ids) of surfaces asked to touch (a hand on the chin): the
        capsules that carry them are not compared, since skin on skin inside a capsule's radius
        (the chin within the head's) is no penetration."""
        names = list(model.joint_names)
        index = {n: i for i, n in enumerate(names)}
        hand_end = "{s}_middle1" if "left_middle1" in index else "{s}_hand"
        segs = []
        for a, b in LIMBS:
            b = hand_end if b == "{s}_hand" else b
            for side in ("left", "right"):
                segs.append((a.format(s=side), b.format(s=side)))
        segs += TRUNK
        segs = [(index[a], index[b]) for a, b in segs if a in index and b in index]
        with torch.no_grad():
            rest = model.shaped()
            verts = rest.v_rest[0].cpu().numpy()
            J = rest.J_rest[0].cpu().numpy()
        dominant = model.dominant_joint
        parents = np.asarray(model.parents)
        # the joints each segment carries: its two ends and those between them (spine1 in the lower trunk)
        chains = [self._chain(parents, a, b) for a, b in segs]
        radii = np.array([self._radii(verts[np.isin(dominant, chain)], J[a], J[b])
                          for (a, b), chain in zip(segs, chains)])
        hops = _hops(parents)
        near = np.array([[min(hops[x, y] for x in segs[i] for y in segs[j]) for j in range(len(segs))]
                         for i in range(len(segs))])
        compared = near >= MIN_HOPS
        for a_ids, b_ids in touching:
            owners = [np.array([bool(set(chain) & set(dominant[ids].tolist())) for chain in chains])
                      for ids in (a_ids, b_ids)]
            compared &= ~(np.outer(owners[0], owners[1]) | np.outer(owners[1], owners[0]))
        i, j = np.nonzero(np.triu(compared, 1))
        ends = np.asarray(segs)
        self.segments = segs
        self.radii = radii   # (S, 2): each segment's radius at its first and its second joint
        self.pairs = list(zip(i.tolist(), j.tolist()))
        as_index = lambda a: torch.as_tensor(a, device=device)  # noqa: E731
        self.p0, self.p1, self.q0, self.q1 = (as_index(x) for x in (ends[i, 0], ends[i, 1], ends[j, 0], ends[j, 1]))
        f32 = dict(dtype=torch.float32, device=device)
        self.r_p = torch.as_tensor(radii[i], **f32)
        self.r_q = torch.as_tensor(radii[j], **f32)

    @staticmethod
    def _chain(parents: np.ndarray, a: int, b: int) -> list[int]:
        """Joints from `b` up the tree to `a`, both included (just the two when `b` is not below `a`)."""
        out, j = [b], int(parents[b])
        while j >= 0 and j != a:
            out.append(j)
            j = int(parents[j])
        return out + [a] if j == a else [a, b]

    @staticmethod
    def _radii(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
        """The radius at `a` and at `b`: a low percentile of the skin-to-axis distances of the points
        beside the segment within END_BAND of its length of that end (of all of them where too few)."""
        axis = b - a
        length = float(np.linalg.norm(axis))
        if len(pts) == 0 or length < 1e-6:
            return 0.02, 0.02
        axis = axis / length
        rel = pts - a
        along = (rel @ axis) / length
        dist = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
        beside = (along > 0.0) & (along < 1.0)
        whole = dist[beside] if beside.sum() >= 8 else dist
        out = []
        for band in (beside & (along < END_BAND), beside & (along > 1.0 - END_BAND)):
            d = dist[band] if band.sum() >= 8 else whole
            out.append(float(np.percentile(d, RADIUS_PERCENTILE)) * RADIUS_SCALE)
        return out[0], out[1]

    def _closest(self, joints: torch.Tensor):
        """Closest points of the axes of every compared pair of segments: (B, P) distances and the
        parameters along each (the unconstrained solution, clamped, then each re-solved for the
        other and clamped)."""
        p0, q0 = joints[:, self.p0], joints[:, self.q0]
        u, v = joints[:, self.p1] - p0, joints[:, self.q1] - q0
        w = p0 - q0
        dot = lambda x, y: (x * y).sum(-1)  # noqa: E731
        a, b, c, d, e = dot(u, u), dot(u, v), dot(v, v), dot(u, w), dot(v, w)
        a, c = a.clamp_min(1e-12), c.clamp_min(1e-12)
        s = ((b * e - c * d) / (a * c - b * b).clamp_min(1e-12)).clamp(0.0, 1.0)
        t = ((b * s + e) / c).clamp(0.0, 1.0)
        s = ((b * t - d) / a).clamp(0.0, 1.0)
        gap = w + s[..., None] * u - t[..., None] * v
        return dot(gap, gap).add(1e-12).sqrt(), s, t

    def distances(self, joints: torch.Tensor) -> torch.Tensor:
        """(B, P) closest distance between the axes of every compared pair of segments."""
        return self._closest(joints)[0]

    def overlap(self, joints: torch.Tensor) -> torch.Tensor:
        """(B, P) overlap in metres of every compared pair of capsules (0 when apart): their radii
        at the axes' closest points, summed, less the distance."""
        dist, s, t = self._closest(joints)
        reach = torch.lerp(self.r_p[:, 0], self.r_p[:, 1], s) + torch.lerp(self.r_q[:, 0], self.r_q[:, 1], t)
        return torch.relu(reach - dist)

    def __call__(self, joints: torch.Tensor) -> torch.Tensor:
        return self.overlap(joints).square().sum(1)


# ---------------------------------------------------------------------------------------------
# surfaces one body part rests on (a hand on the forehead, a foot on the other knee)

# regions of the head, in the head group's rest box (SMPL frame: +Y up, +Z forward, +X the body's
# left): (height band as a fraction of the box, front only, lateral band as a fraction of the half-width)
HEAD_REGIONS = {
    "crown": ((0.85, 1.01), False, None),
    "forehead": ((0.68, 0.86), True, (0.0, 0.7)),
    "eyes": ((0.50, 0.68), True, (0.0, 0.75)),
    "mouth": ((0.16, 0.34), True, (0.0, 0.4)),
    "chin": ((-0.01, 0.18), True, (0.0, 0.5)),
    "ear": ((0.38, 0.66), False, (0.78, 1.01)),   # sided; in the middle of the head's depth
}
FRONT_DEPTH = 0.35   # "front": the front 35% of the head's depth
EAR_DEPTH = (0.25, 0.65)   # an ear: this band of the head's depth (from the back)


def _head_region(v: np.ndarray, ids: np.ndarray, name: str, side: str | None) -> np.ndarray:
    p = v[ids]
    lo, hi = p.min(0), p.max(0)
    u = (p[:, 1] - lo[1]) / max(hi[1] - lo[1], 1e-6)
    centre_x, half = 0.5 * (lo[0] + hi[0]), max(0.5 * (hi[0] - lo[0]), 1e-6)
    lateral = (p[:, 0] - centre_x) / half
    (a, b), front, band = HEAD_REGIONS[name]
    keep = (u >= a) & (u < b)
    depth = (p[:, 2] - lo[2]) / max(hi[2] - lo[2], 1e-6)
    if front:
        keep &= depth > 1.0 - FRONT_DEPTH
    if name == "ear":
        keep &= (depth >= EAR_DEPTH[0]) & (depth < EAR_DEPTH[1])
    if band is not None:
        lat = lateral if side == "left" else -lateral if side == "right" else np.abs(lateral)
        keep &= (lat >= band[0]) & (lat < band[1])
    return ids[keep]


def surface(model, name: str) -> np.ndarray:
    """Vertex ids of a body surface a part can rest on: any body-part group of the model
    (`left_knee`, `chest`...), a region of the head (`forehead`, `eyes`, `mouth`, `chin`, `crown`,
    `left_ear`), or a hip (`left_hip`: the side of the pelvis). Cached per model."""
    cache = model.__dict__.setdefault("_surface_cache", {})
    if name in cache:
        return cache[name]
    parts = model.parts
    side, _, base = name.partition("_") if name.startswith(("left_", "right_")) else (None, "", name)
    v = model.v_template.cpu().numpy()
    if name in parts:
        ids = np.asarray(parts[name])
    elif base in HEAD_REGIONS:
        ids = _head_region(v, np.asarray(parts["head"]), base, side)
    elif base == "hip" and side:
        pelvis = np.asarray(parts["pelvis"])
        x = v[pelvis, 0] * (1.0 if side == "left" else -1.0)
        ids = pelvis[x > 0.75 * x.max()]
    else:
        raise KeyError(name)
    cache[name] = ids
    return ids


def surface_gap(vertices, a_ids, b_ids, chunk: int = 512) -> torch.Tensor:
    """The distance between two surfaces of posed bodies: (B,) the closest approach of the vertices
    `a_ids` to the vertices `b_ids` of each body in `vertices` (B, V, 3), every vertex of one against
    every vertex of the other (`b_ids` in chunks); () for one body (V, 3). Several pairs at once:
    `a_ids` (P, n) and `b_ids` (P, m), a pair a row (a short surface repeating one of its vertices),
    give (B, P). The self-contact measure that verification, suite checks and captions read (a hand
    on the forehead: 0.01 m)."""
    V = vertices if torch.is_tensor(vertices) else torch.as_tensor(vertices)
    one = V.dim() == 2
    V = V[None] if one else V
    a_ids, b_ids = torch.as_tensor(a_ids, device=V.device), torch.as_tensor(b_ids, device=V.device)
    pairs = a_ids.dim() == 2
    a_ids, b_ids = (a_ids, b_ids) if pairs else (a_ids[None], b_ids[None])
    a = V[:, a_ids].flatten(0, 1)                                     # (B * P, n, 3)
    best = None
    for k in range(0, b_ids.shape[1], chunk):
        d = torch.cdist(a, V[:, b_ids[:, k:k + chunk]].flatten(0, 1)).flatten(1).amin(1)
        best = d if best is None else torch.minimum(best, d)
    best = best.view(V.shape[0], -1) if pairs else best
    return best[0] if one else best


def touching(vertices, a_ids, b_ids, within: float) -> tuple[np.ndarray, np.ndarray]:
    """The vertices of two surfaces of one posed body (`vertices` (V, 3)) that lie within `within` of
    the other surface: (ids of `a_ids`, ids of `b_ids`)."""
    V = torch.as_tensor(vertices)
    a_ids, b_ids = np.asarray(a_ids), np.asarray(b_ids)
    d = torch.cdist(V[torch.as_tensor(a_ids)], V[torch.as_tensor(b_ids)])
    return a_ids[(d.amin(1) <= within).numpy()], b_ids[(d.amin(0) <= within).numpy()]


def pairwise_distances(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """(..., n, m) distances between point sets (..., n, 3) and (..., m, 3), written out: for the
    small sets of a self-contact this is far faster than `torch.cdist` forward and backward."""
    return (a[..., :, None, :] - b[..., None, :, :]).pow(2).sum(-1).add(1e-12).sqrt()


def soft_closest(a: torch.Tensor, b: torch.Tensor, tau: float = 0.004) -> torch.Tensor:
    """(...,) a soft minimum (temperature `tau` metres) of the distances between two point sets."""
    d = pairwise_distances(a, b).flatten(-2)
    return -tau * torch.logsumexp(-d / tau, dim=-1)

