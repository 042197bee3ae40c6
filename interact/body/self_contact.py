"""Self-penetration: the body as chains of spheres along its limbs and trunk.

Every segment (thigh, shin, upper arm, forearm, hand, trunk pieces, head) carries a row of
spheres between its two joints, their radius measured on the model's own rest mesh (the typical distance
of the segment's skin to its axis), so it works for any loaded model file. Spheres of segments
that meet at a joint, or one joint apart (thigh and trunk at the hip), are never compared; for
the rest, overlap is penetration (a hand through a thigh, an arm through the chest). Cost: one
(S x S) distance matrix per body, about a hundred spheres.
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
    """`SelfContact(model)(joints)` -> (B,) sum of squared sphere overlaps (metres^2)."""

    def __init__(self, model, device="cpu"):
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
        dominant = model.weights.argmax(1).cpu().numpy()
        radii = [self._radius(verts[dominant == a], J[a], J[b]) for a, b in segs]
        # spheres no farther apart than their radius: their union follows the capsule within 13%
        counts = [int(np.ceil(np.linalg.norm(J[b] - J[a]) / r)) + 1 for (a, b), r in zip(segs, radii)]
        seg_of = np.repeat(np.arange(len(segs)), counts)
        t = np.concatenate([np.linspace(0.0, 1.0, n) for n in counts])
        hops = _hops(np.asarray(model.parents))
        near = np.array([[min(hops[x, y] for x in segs[i] for y in segs[j]) for j in range(len(segs))]
                         for i in range(len(segs))])
        pair = np.triu(near[seg_of][:, seg_of] >= MIN_HOPS, 1)
        r = np.asarray(radii)[seg_of]
        self.segments = segs
        self.radii = np.asarray(radii)
        self.A = torch.as_tensor(np.array([segs[k][0] for k in seg_of]), device=device)
        self.B = torch.as_tensor(np.array([segs[k][1] for k in seg_of]), device=device)
        self.t = torch.as_tensor(t, dtype=torch.float32, device=device)[None, :, None]
        # overlap counts where two compared spheres are nearer than their radii's sum; 0 elsewhere
        self.reach = torch.as_tensor(np.where(pair, r[:, None] + r[None, :], 0.0), dtype=torch.float32,
                                     device=device)

    @staticmethod
    def _radius(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        axis = b - a
        length = float(np.linalg.norm(axis))
        if len(pts) == 0 or length < 1e-6:
            return 0.02
        axis = axis / length
        rel = pts - a
        along = rel @ axis
        keep = (along > 0.0) & (along < length)
        rel = rel[keep] if keep.sum() >= 8 else rel
        dist = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
        return float(np.percentile(dist, RADIUS_PERCENTILE)) * RADIUS_SCALE

    def centres(self, joints: torch.Tensor) -> torch.Tensor:
        """(B, S, 3) sphere centres."""
        a, b = joints[:, self.A], joints[:, self.B]
        return a + (b - a) * self.t

    def overlap(self, joints: torch.Tensor) -> torch.Tensor:
        """(B, S, S) overlap in metres of every compared sphere pair (0 when apart or not compared)."""
        c = self.centres(joints)
        return torch.relu(self.reach - torch.cdist(c, c))

    def __call__(self, joints: torch.Tensor) -> torch.Tensor:
        return self.overlap(joints).square().sum((1, 2))
