"""`SDFGrid`: a differentiable scene (or part) SDF in torch, the minimum over terms.

Terms: voxel grids in their object's frame (trilinear as `grid_sample` with `align_corners=True`
reads them, so the samples sit on the grid box's corners as in PROX; looked up as two bilinear
lookups of the grid's z slices stacked in one image, `_trilinear`), exact boxes (walls) and
planes (the floor). Only the points inside a grid's box are looked up: outside it a grid term is the
distance to the object's bounding box (read off the grid's faces: the least value on each face
is how far that face lies from the object). That is a lower bound of the true distance, exact
for a box-shaped object, keeps growing away from the object and never hides a penetration
behind a clamp; and a body mostly lies outside most objects' boxes, so most lookups are skipped.
Gradients flow to the query points; the grids themselves are constants.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

from interact.scene.sdf import VoxelGrid


class SDFGrid:
    """Callable: points (..., 3) world metres -> signed distance (...), negative inside.

    `SDFGrid(grids=[(VoxelGrid, R, t)], boxes=[(center, half, R)], planes=[(normal, offset)])`,
    with R the object-to-world rotation (3,3) and t the object position: a world point p is looked
    up at R^T (p - t). A plane term is `normal . p - offset`.
    """

    def __init__(self, grids=(), boxes=(), planes=(), device="cpu", dtype=torch.float32):
        self.device = torch.device(device)
        self.dtype = dtype
        self._grids = [self._grid_entry(g, R, t) for g, R, t in grids]
        self._boxes = [tuple(torch.as_tensor(np.asarray(a, float), dtype=dtype, device=self.device)
                             for a in (c, h, R)) for c, h, R in boxes]
        self._planes = [(torch.as_tensor(np.asarray(n, float), dtype=dtype, device=self.device), float(o))
                        for n, o in planes]
        if not (self._grids or self._boxes or self._planes):
            raise ValueError("an SDFGrid needs at least one term")

    # ---------------------------------------------------------------- evaluation
    def __call__(self, points: torch.Tensor, sparse_grad: bool = False) -> torch.Tensor:
        """`sparse_grad`: the caller's loss has a gradient at a few of the points only (a
        penetration term's points near surfaces, a closest-point term's one a row); it is then
        worked out at those points alone, in the backward pass."""
        if torch.is_grad_enabled() and points.requires_grad:
            return (_SparseSDF if sparse_grad else _SDF).apply(points, self)
        return self._evaluate(_planes(points, self.dtype), False)[0].reshape(points.shape[:-1])

    def _evaluate(self, pt: torch.Tensor, grad: bool):
        """(N,) values at points given as coordinate planes (3, N) and, with `grad`, their (3, N)
        gradient: each term on the planes (element-wise over whole rows, which the CPU runs
        several times faster than over (N, 3) rows), the gradient kept of the term that is the
        minimum."""
        out = g = None
        for term in [(self._grid_term, e) for e in self._grids] + [(self._box_term, b) for b in self._boxes] + \
                [(self._plane_term, q) for q in self._planes]:
            v, gv = term[0](pt, term[1], grad)
            if out is None:
                out, g = v, gv
                continue
            if grad:
                take = (v < out).to(v.dtype)
                g = torch.addcmul(g, take, gv - g)
            out = torch.minimum(out, v)
        return out, g

    @staticmethod
    def _grid_term(pt, e, grad):
        """Trilinear lookup for the points inside the grid box, the distance to the object's bounds
        for the rest."""
        u = torch.addmm(e["b"], e["At"], pt)                # normalised grid coordinates, [-1, 1] on the box
        inside = (u.abs().amax(0) <= 1.0).nonzero().squeeze(1)
        if len(inside) == u.shape[1]:   # all inside (a contact's points on its part): no bound to work out
            v, g_in = _trilinear(u, e, grad)
            return v, (e["A"] @ g_in if grad else None)
        # metric offset from the object's bounds (`clamp` with tensor bounds is several times slower)
        d = (u - u.clamp_max(e["hi"]).clamp_min_(e["lo"])).mul_(e["half"])
        out = d.square().sum(0).sqrt_()
        gu = d.mul_(out.clamp_min(1e-12).reciprocal()).mul_(e["half"]) if grad else None   # d|offset|/du
        if len(inside):
            v, g_in = _trilinear(u[:, inside], e, grad)
            out.index_copy_(0, inside, v)
            if grad:
                gu.index_copy_(1, inside, g_in)
        return out, (e["A"] @ gu if grad else None)

    @staticmethod
    def _box_term(pt, box, grad):
        """Exact signed distance to an oriented box (centre c, half extents h, rotation R)."""
        c, h, R = box
        q = R.T @ (pt - c[:, None])
        e = q.abs() - h[:, None]
        ec = e.clamp_min(0.0)
        outside = torch.addcmul(torch.addcmul(ec[0] * ec[0], ec[1], ec[1]), ec[2], ec[2]).sqrt_()
        inner = torch.maximum(torch.maximum(e[0], e[1]), e[2])
        out = outside + inner.clamp_max(0.0)
        if not grad:
            return out, None
        # outside: the offset's direction; inside: the nearest face (ties: measure zero)
        g_in = (e == inner).to(q.dtype).mul_((outside <= 0).to(q.dtype))
        gq = ec.mul_(outside.clamp_min(1e-12).reciprocal()).add_(g_in).mul_(q.sign())
        return out, R @ gq

    @staticmethod
    def _plane_term(pt, plane, grad):
        n, o = plane
        out = (n[:, None] * pt).sum(0) - o
        return out, (n[:, None].expand(3, pt.shape[1]) if grad else None)

    def _grid_entry(self, g: VoxelGrid, R, t) -> dict:
        """Fold pose and normalisation into one affine map: u = p @ A + b lands in [-1, 1]^3 on the box."""
        R, t = np.asarray(R, float), np.asarray(t, float)
        lo, hi = np.asarray(g.origin, float), np.asarray(g.upper, float)
        scale = 2.0 / (hi - lo)
        A = R * scale[None, :]                      # world -> local (p - t) @ R, then normalise
        b = (-(t @ R) - lo) * scale - 1.0
        # the object's bounds in normalised coordinates: each face moved in by its least value
        v = np.asarray(g.values)
        faces_lo = np.array([v[0].min(), v[:, 0].min(), v[:, :, 0].min()])
        faces_hi = np.array([v[-1].min(), v[:, -1].min(), v[:, :, -1].min()])
        lo_in = np.minimum(-1.0 + np.clip(faces_lo, 0.0, None) * scale, 0.0)
        hi_in = np.maximum(1.0 - np.clip(faces_hi, 0.0, None) * scale, lo_in)
        as_t = lambda a: torch.as_tensor(a, dtype=self.dtype, device=self.device)  # noqa: E731
        return dict(A=as_t(A), At=as_t(A.T), b=as_t(b)[:, None], half=as_t(1.0 / scale)[:, None],
                    lo=as_t(lo_in)[:, None], hi=as_t(hi_in)[:, None], spacing=np.asarray(g.spacing, float),
                    **_atlas(v, self.dtype, self.device))

    def numpy(self, points: np.ndarray, chunk: int = 1_000_000) -> np.ndarray:
        """Evaluate on a numpy array (N,3) or (...,3) without gradients; returns float32 numpy."""
        pts = np.asarray(points, np.float32)
        flat = pts.reshape(-1, 3)
        out = np.empty(len(flat), np.float32)
        with torch.no_grad():
            for a in range(0, len(flat), chunk):
                out[a:a + chunk] = self(torch.from_numpy(flat[a:a + chunk]).to(self.device)).cpu().numpy()
        return out.reshape(pts.shape[:-1])

    # ---------------------------------------------------------------- housekeeping
    def to(self, device) -> "SDFGrid":
        """A copy on `device` (grids moved once)."""
        new = object.__new__(SDFGrid)
        new.device, new.dtype = torch.device(device), self.dtype
        new._grids = [{k: (v.to(device) if torch.is_tensor(v) else v) for k, v in g.items()} for g in self._grids]
        new._boxes = [tuple(a.to(device) for a in b) for b in self._boxes]
        new._planes = [(n.to(device), o) for n, o in self._planes]
        return new

    @property
    def num_terms(self) -> dict:
        return {"grids": len(self._grids), "boxes": len(self._boxes), "planes": len(self._planes)}

    @property
    def voxel_size(self) -> float | None:
        """The coarsest voxel edge among the grid terms (None when there are only analytic terms)."""
        return max((float(g["spacing"].max()) for g in self._grids), default=None)

    @property
    def nbytes(self) -> int:
        return sum(g["atlas"].numel() * g["atlas"].element_size() for g in self._grids)

    def __repr__(self) -> str:
        t = self.num_terms
        return (f"SDFGrid(grids={t['grids']}, boxes={t['boxes']}, planes={t['planes']}, "
                f"{self.nbytes / 2**20:.1f} MiB, device={self.device})")


def _atlas(values: np.ndarray, dtype, device) -> dict:
    """A voxel grid's (nx, ny, nz) samples as one image of its z slices stacked (each slice's last
    row repeated below it), for `_trilinear`: two bilinear lookups of that image are the CPU's
    fast 2-D kernel, where one trilinear lookup of the volume is its several times slower 3-D one."""
    vol = np.transpose(values, (2, 1, 0))                                    # [z, y, x]
    vol = np.concatenate([vol, vol[-1:]], 0) if vol.shape[0] == 1 else vol   # two slices to blend at least
    vol = np.concatenate([vol, vol[:, -1:]], 1)                              # a row of margin per slice
    D, H1, W = vol.shape
    rows = D * H1 - 1
    per_slice = 2.0 * H1 / rows        # normalised rows from one slice to the next
    cy = (H1 - 2) / rows               # normalised rows per normalised y within a slice
    as_t = lambda a: torch.as_tensor(a, dtype=dtype, device=device)  # noqa: E731
    return dict(atlas=as_t(np.ascontiguousarray(vol.reshape(1, 1, D * H1, W))),
                # u (normalised grid coordinates) -> x as is, the row within slice 0, the z index
                tri_a=as_t([[1.0], [cy], [0.5 * (D - 1)]]), tri_b=as_t([[0.0], [cy - 1.0], [0.5 * (D - 1)]]),
                tri_step=as_t([[[0.0, 0.0]], [[0.0, per_slice]]]), tri=(D - 2, per_slice, cy, 0.5 * (D - 1)))


def _trilinear(u: torch.Tensor, e: dict, grad: bool):
    """Trilinear values at (3, n) normalised coordinates inside a grid (`grid_sample` of the volume,
    align_corners=True) from its slice atlas, and with `grad` their (3, n) gradient in u. A point
    blends its two slices' bilinear values by its height between them; the slices' rows lie in
    one image, so a point's row there is its slice's offset plus its row within the slice."""
    top, per_slice, cy, half_z = e["tri"]
    w = torch.addcmul(e["tri_b"], u, e["tri_a"])
    z = w[2]
    z0 = z.floor().clamp_(0, top)
    fz = z - z0
    xy = torch.stack([w[0], torch.add(w[1], z0, alpha=per_slice)], -1)     # in slice z0
    grid = (xy + e["tri_step"]).view(1, 1, -1, 2)                          # in slices z0 and z0 + 1
    s = F.grid_sample(e["atlas"], grid, mode="bilinear", padding_mode="border", align_corners=True).view(2, -1)
    out = torch.lerp(s[0], s[1], fz)
    if not grad:
        return out, None
    _, g = torch.ops.aten.grid_sampler_2d_backward(s.new_ones(1, 1, 1, grid.shape[2]), e["atlas"], grid, 0, 1, True,
                                                   [False, True])
    g = g.view(2, -1, 2)
    gxy = torch.lerp(g[0], g[1], fz[:, None])
    return out, torch.stack([gxy[:, 0], gxy[:, 1] * cy, (s[1] - s[0]) * half_z])


def _planes(points: torch.Tensor, dtype) -> torch.Tensor:
    """(..., 3) points as (3, N) coordinate planes, in one copy whatever their layout (the body's
    vertices are a transposed view of planes already)."""
    return points.detach().movedim(-1, 0).reshape(3, -1).to(dtype).contiguous()


class _SDF(torch.autograd.Function):
    """The SDF's values, with the gradient worked out alongside them (one pass, no graph of the
    terms and their minimum)."""

    @staticmethod
    def forward(ctx, points, sdf):
        out, g = sdf._evaluate(_planes(points, sdf.dtype), True)
        ctx.save_for_backward(g)
        ctx.shape = points.shape
        return out.reshape(points.shape[:-1])

    @staticmethod
    def backward(ctx, go):
        (g,) = ctx.saved_tensors
        return (g * go.reshape(-1)).T.reshape(ctx.shape), None


class _SparseSDF(torch.autograd.Function):
    """The SDF's values; the gradient is worked out in the backward pass, at the points whose
    output gradient is not zero."""

    @staticmethod
    def forward(ctx, points, sdf):
        pt = _planes(points, sdf.dtype)
        ctx.save_for_backward(pt)
        ctx.sdf, ctx.shape = sdf, points.shape
        return sdf._evaluate(pt, False)[0].reshape(points.shape[:-1])

    @staticmethod
    def backward(ctx, go):
        (pt,) = ctx.saved_tensors
        go = go.reshape(-1)
        hit = go.nonzero().squeeze(1)
        grad = pt.new_zeros(pt.shape[1], 3)
        if len(hit):
            grad.index_copy_(0, hit, (ctx.sdf._evaluate(pt[:, hit], True)[1] * go[hit]).T)
        return grad.reshape(ctx.shape), None


def voxel_grid_term(grid: VoxelGrid):
    """A world-frame grid term (identity pose), e.g. a loaded PROX grid."""
    return (grid, np.eye(3), np.zeros(3))
