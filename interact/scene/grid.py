"""`SDFGrid`: a differentiable scene (or part) SDF in torch, the minimum over terms.

Terms: voxel grids in their object's frame (trilinear, `grid_sample` with `align_corners=True`,
so the samples sit on the grid box's corners as in PROX), exact boxes (walls) and planes (the
floor). Only the points inside a grid's box are looked up: outside it a grid term is the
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

# PyTorch's CPU reductions over a last dimension of 3 are several times slower than the same
# arithmetic on the three columns, and these run over every body vertex each iteration.
def _norm3(v: torch.Tensor) -> torch.Tensor:
    s = v * v
    return (s[:, 0] + s[:, 1] + s[:, 2]).sqrt_()


def _max3(v: torch.Tensor) -> torch.Tensor:
    return torch.maximum(torch.maximum(v[:, 0], v[:, 1]), v[:, 2])


def _apply(p: torch.Tensor, A: torch.Tensor) -> torch.Tensor:
    """(N,3) @ (3,3), through the batched kernel (faster than a plain mm with an inner size of 3)."""
    return (p[None] @ A)[0]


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
    def __call__(self, points: torch.Tensor) -> torch.Tensor:
        shape = points.shape[:-1]
        p = points.reshape(-1, 3).to(self.dtype)
        vals = [_GridTerm.apply(p, g["vol"], g["A"], g["b"], g["half"], g["lo"], g["hi"]) for g in self._grids]
        vals += [_BoxTerm.apply(p, c, h, R) for c, h, R in self._boxes]
        vals += [_apply(p, n[:, None])[:, 0] - o for n, o in self._planes]
        out = vals[0]
        for v in vals[1:]:
            out = torch.minimum(out, v)
        return out.reshape(shape)

    def _grid_entry(self, g: VoxelGrid, R, t) -> dict:
        """Fold pose and normalisation into one affine map: u = p @ A + b lands in [-1, 1]^3 on the box."""
        R, t = np.asarray(R, float), np.asarray(t, float)
        lo, hi = np.asarray(g.origin, float), np.asarray(g.upper, float)
        scale = 2.0 / (hi - lo)
        A = R * scale[None, :]                      # world -> local (p - t) @ R, then normalise
        b = (-(t @ R) - lo) * scale - 1.0
        # stored [z, y, x] so that grid_sample's (x, y, z) coordinates index it directly
        vol = torch.as_tensor(np.ascontiguousarray(np.transpose(g.values, (2, 1, 0))), dtype=self.dtype)
        # the object's bounds in normalised coordinates: each face moved in by its least value
        v = np.asarray(g.values)
        faces_lo = np.array([v[0].min(), v[:, 0].min(), v[:, :, 0].min()])
        faces_hi = np.array([v[-1].min(), v[:, -1].min(), v[:, :, -1].min()])
        lo_in = np.minimum(-1.0 + np.clip(faces_lo, 0.0, None) * scale, 0.0)
        hi_in = np.maximum(1.0 - np.clip(faces_hi, 0.0, None) * scale, lo_in)
        as_t = lambda a: torch.as_tensor(a, dtype=self.dtype, device=self.device)  # noqa: E731
        return dict(vol=vol[None, None].to(self.device), A=as_t(A), b=as_t(b), half=as_t(1.0 / scale),
                    lo=as_t(lo_in), hi=as_t(hi_in), spacing=np.asarray(g.spacing, float))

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
        return sum(g["vol"].numel() * g["vol"].element_size() for g in self._grids)

    def __repr__(self) -> str:
        t = self.num_terms
        return (f"SDFGrid(grids={t['grids']}, boxes={t['boxes']}, planes={t['planes']}, "
                f"{self.nbytes / 2**20:.1f} MiB, device={self.device})")


class _GridTerm(torch.autograd.Function):
    """Trilinear lookup for the points inside the grid box, distance to the object's bounds for
    the rest, with a hand-written backward (the gradient autograd would give, in fewer passes)."""

    @staticmethod
    def forward(ctx, p, vol, A, b, half, lo, hi):
        u = _apply(p, A).add_(b)                      # normalised grid coordinates, [-1, 1] on the box
        inside = (_max3(u.abs()) <= 1.0).nonzero().squeeze(1)
        d = (u - torch.maximum(torch.minimum(u, hi), lo)).mul_(half)   # metric offset from the bounds
        out = _norm3(d)
        grid = u[inside].view(1, -1, 1, 1, 3)
        if len(inside):
            v = F.grid_sample(vol, grid, mode="bilinear", padding_mode="border", align_corners=True).view(-1)
            out = out.index_copy(0, inside, v)
        ctx.save_for_backward(vol, grid, inside, d, out, A, half)
        return out

    @staticmethod
    def backward(ctx, go):
        vol, grid, inside, d, out, A, half = ctx.saved_tensors
        # outside the box: d|offset|/du = offset * half / |offset|
        gu = d * ((go / out.clamp_min(1e-12)).unsqueeze(-1) * half)
        if len(inside):
            _, g_in = torch.ops.aten.grid_sampler_3d_backward(go[inside].reshape(1, 1, -1, 1, 1), vol, grid, 0, 1,
                                                              True, [False, True])
            gu = gu.index_copy(0, inside, g_in.view(-1, 3))
        return _apply(gu, A.t()), None, None, None, None, None, None


class _BoxTerm(torch.autograd.Function):
    """Exact signed distance to an oriented box (centre c, half extents h, rotation R)."""

    @staticmethod
    def forward(ctx, p, c, h, R):
        q = _apply(p - c, R)
        e = q.abs() - h
        ec = e.clamp_min(0.0)
        outside = _norm3(ec)
        inner = _max3(e)
        ctx.save_for_backward(q, e, ec, outside, inner, R)
        return outside + inner.clamp_max(0.0)

    @staticmethod
    def backward(ctx, go):
        q, e, ec, outside, inner, R = ctx.saved_tensors
        out = (outside > 0)[:, None]
        g_out = ec / outside.clamp_min(1e-12)[:, None]
        g_in = (e == inner[:, None]).to(q.dtype)         # the face nearest inside (ties: measure zero)
        gq = torch.where(out, g_out, g_in).mul_(torch.sign(q)).mul_(go[:, None])
        return _apply(gq, R.t()), None, None, None


def voxel_grid_term(grid: VoxelGrid):
    """A world-frame grid term (identity pose), e.g. a loaded PROX grid."""
    return (grid, np.eye(3), np.zeros(3))
