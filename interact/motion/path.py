"""Paths on the walkable floor: a height map of the scene's tops (rays cast down), the cells a
body can stand in (no step up or down of more than a stair's rise within a body's radius), an
8-connected A* planner over them, shortcuts along clear lines, and circles and lines that keep
to free floor.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from interact.errors import InteractError

ROOMY = 1.5       # metres of clearance beyond which a region is roomy enough for any walk (then size decides)
CELL = 0.05          # metres per grid cell
BODY_RADIUS = 0.32  # clearance a walking body needs around its centre line at chest and head height
FOOT_REACH = 0.28    # no higher top than a stair's rise within this distance of a walker's centre line
LEDGE = 0.1          # no drop of more than a stair's rise this close to a walker's centre line
MARGIN = 0.25        # extra room a path keeps from obstacles where it can
MAX_RISE = 0.22      # the highest step a walker takes (a stair's rise)
HEADROOM = 2.1       # rays start this far above the floor: ceilings and lamps above do not block


@dataclass
class FloorMap:
    """Support heights on a grid and which cells a walking body may stand in."""

    origin: np.ndarray     # (2,) xy of cell (0, 0)
    height: np.ndarray     # (nx, ny) top surface z under each cell (-inf where nothing is)
    free: np.ndarray       # (nx, ny) bool: a body may stand here
    cell: float = CELL

    @property
    def clearance(self) -> np.ndarray:
        """(nx, ny) metres from each free cell to the nearest cell that is not free (the floor
        ends at the map's edge)."""
        if getattr(self, "_clearance", None) is None:
            from scipy.ndimage import distance_transform_edt

            self._clearance = distance_transform_edt(np.pad(self.free, 1))[1:-1, 1:-1] * self.cell
        return self._clearance

    @property
    def main(self) -> np.ndarray:
        """(nx, ny) bool: the roomiest connected region of free cells (where walks can go): the
        one with the most clearance, then the largest (a floor that runs on outside a room's
        walls leaves a narrow ring larger than the room)."""
        if getattr(self, "_main", None) is None:
            from scipy.ndimage import label
            from scipy.ndimage import maximum as region_max

            lab, n = label(self.free, structure=np.ones((3, 3)))
            if not n:
                self._main = self.free.copy()
            else:
                sizes = np.bincount(lab.ravel())[1:]
                room = np.round(np.asarray(region_max(self.clearance, lab, np.arange(1, n + 1))), 1)
                best = max(range(n), key=lambda k: (min(room[k], ROOMY), sizes[k]))
                self._main = lab == 1 + best
        return self._main

    def in_main(self, xy) -> bool:
        i, j = self.index(xy)
        return bool(self.main[i, j]) and self.is_free(np.asarray(xy))[0]

    def nearest_main(self, xy) -> np.ndarray:
        """The cell centre of the main free region closest to `xy`."""
        pts = self.point(np.argwhere(self.main))
        if len(pts) == 0:
            raise InteractError("the scene has no free floor to walk on")
        return pts[np.argmin(np.linalg.norm(pts - np.asarray(xy)[None], axis=1))]

    def clearance_at(self, xy: np.ndarray) -> np.ndarray:
        xy = np.atleast_2d(xy)
        idx = np.clip(np.round((xy - self.origin) / self.cell).astype(int), 0, np.array(self.free.shape) - 1)
        return self.clearance[idx[:, 0], idx[:, 1]]

    def index(self, xy) -> tuple[int, int]:
        i = np.clip(np.round((np.asarray(xy) - self.origin) / self.cell).astype(int), 0, np.array(self.free.shape) - 1)
        return int(i[0]), int(i[1])

    def point(self, ij) -> np.ndarray:
        return self.origin + np.asarray(ij, float) * self.cell

    def height_at(self, xy: np.ndarray) -> np.ndarray:
        """Support z at points (N, 2) (nearest cell)."""
        xy = np.atleast_2d(xy)
        idx = np.clip(np.round((xy - self.origin) / self.cell).astype(int), 0, np.array(self.free.shape) - 1)
        return self.height[idx[:, 0], idx[:, 1]]

    def is_free(self, xy: np.ndarray) -> np.ndarray:
        xy = np.atleast_2d(xy)
        idx = np.round((xy - self.origin) / self.cell).astype(int)
        inside = np.all((idx >= 0) & (idx < np.array(self.free.shape)), axis=1)
        idx = np.clip(idx, 0, np.array(self.free.shape) - 1)
        return inside & self.free[idx[:, 0], idx[:, 1]]

    def nearest_free(self, xy) -> np.ndarray:
        """The free cell centre closest to `xy`."""
        ij = np.argwhere(self.free)
        if len(ij) == 0:
            raise InteractError("the scene has no free floor to walk on")
        pts = self.point(ij)
        return pts[np.argmin(np.linalg.norm(pts - np.asarray(xy)[None], axis=1))]


def floor_map(scene, cell: float = CELL, radius: float = BODY_RADIUS) -> FloorMap:
    """Cast rays down over the scene's floor and mark the cells a body may stand in."""
    import open3d as o3d

    floor = [o for o in scene.objects if o.type == "floor"]
    z0 = scene.floor_height or 0.0
    if floor:
        b = floor[0].parts[next(iter(floor[0].parts))].bounds
        lo, hi = b[0, :2], b[1, :2]
    else:
        b = scene.bounds
        lo, hi = b[0, :2] - 1.0, b[1, :2] + 1.0
    nx, ny = int((hi[0] - lo[0]) / cell) + 1, int((hi[1] - lo[1]) / cell) + 1
    gx, gy = np.meshgrid(lo[0] + cell * np.arange(nx), lo[1] + cell * np.arange(ny), indexing="ij")
    mesh = scene.mesh()
    rs = o3d.t.geometry.RaycastingScene()
    rs.add_triangles(o3d.core.Tensor(np.asarray(mesh.vertices, np.float32)),
                     o3d.core.Tensor(np.asarray(mesh.faces, np.uint32)))
    n = nx * ny
    rays = np.zeros((n, 6), np.float32)
    rays[:, 0], rays[:, 1], rays[:, 2] = gx.ravel(), gy.ravel(), z0 + HEADROOM
    rays[:, 5] = -1.0
    t = rs.cast_rays(o3d.core.Tensor(rays))["t_hit"].numpy()
    height = np.where(np.isfinite(t), z0 + HEADROOM - t, -np.inf).reshape(nx, ny)
    # a cell is free when everything within a stride's reach is no more than a stair's rise above
    # it and no ledge is next to it, and the air at hip, chest and head height is clear for the body
    from scipy.ndimage import maximum_filter, minimum_filter

    def disc(radius):
        r = max(1, int(round(radius / cell)))
        yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
        return xx ** 2 + yy ** 2 <= r * r

    finite = np.where(np.isfinite(height), height, -10.0)
    hmax = maximum_filter(finite, footprint=disc(FOOT_REACH), mode="nearest")
    near_max = maximum_filter(finite, footprint=disc(LEDGE), mode="nearest")   # what a foot stands on here
    near_min = minimum_filter(finite, footprint=disc(LEDGE), mode="nearest")
    free = np.isfinite(height) & (hmax - near_max < MAX_RISE) & (near_max - near_min < MAX_RISE)
    above = np.concatenate([np.column_stack([gx.ravel(), gy.ravel(), finite.ravel() + dz]) for dz in (0.6, 0.9, 1.4)])
    free &= scene.sdf(above, exact=True).reshape(3, nx, ny).min(0) > radius
    r = max(1, int(round(radius / cell)))
    # keep a margin from the floor's edge
    edge = np.zeros_like(free)
    edge[r:-r, r:-r] = True
    return FloorMap(origin=np.array([lo[0], lo[1]]), height=height, free=free & edge, cell=cell)


def plan(fm: FloorMap, start, goal) -> np.ndarray:
    """Shortest 8-connected path (M, 2) from `start` to `goal` over free cells, cut short along
    clear lines and rounded at corners. Start and goal snap to the nearest free cell."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    s = fm.index(start if fm.in_main(start) else fm.nearest_main(start))
    g = fm.index(goal if fm.in_main(goal) else fm.nearest_main(goal))
    free, h = fm.free, fm.height
    # prefer paths with room to spare: a step within MARGIN of an obstacle costs up to 3x
    penalty = 1.0 + 2.0 * np.clip(1.0 - fm.clearance / MARGIN, 0.0, 1.0)
    nx, ny = free.shape
    moves = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)]
    dist = {s: 0.0}
    came = {}
    heap = [(0.0, s)]
    while heap:
        _, cur = heapq.heappop(heap)
        if cur == g:
            break
        for dx, dy in moves:
            nb = (cur[0] + dx, cur[1] + dy)
            if not (0 <= nb[0] < nx and 0 <= nb[1] < ny) or not free[nb]:
                continue
            if abs(h[nb] - h[cur]) > MAX_RISE:
                continue
            d = dist[cur] + math.hypot(dx, dy) * penalty[nb] + 2.0 * abs(h[nb] - h[cur]) / fm.cell
            if d < dist.get(nb, math.inf):
                dist[nb] = d
                came[nb] = cur
                heapq.heappush(heap, (d + math.hypot(g[0] - nb[0], g[1] - nb[1]), nb))
    if g not in dist:
        raise InteractError("no walkable path on the floor reaches the target; it is boxed in by objects")
    cells = [g]
    while cells[-1] != s:
        cells.append(came[cells[-1]])
    pts = fm.point(np.array(cells[::-1]))
    pts = _shortcut(fm, pts)
    pts[0], pts[-1] = (start if fm.in_main(start) else pts[0]), (goal if fm.in_main(goal) else pts[-1])
    return _round_corners(pts)


def _clear(fm: FloorMap, a: np.ndarray, b: np.ndarray) -> bool:
    n = max(2, int(np.linalg.norm(b - a) / (0.5 * fm.cell)))
    line = a + np.linspace(0, 1, n)[:, None] * (b - a)
    if not fm.is_free(line).all():
        return False
    room = min(MARGIN, float(fm.clearance_at(np.stack([a, b])).min()))   # no shortcut closer to obstacles
    if fm.clearance_at(line).min() < room - 1e-6:
        return False
    z = fm.height_at(line)
    return bool(np.all(np.abs(np.diff(z)) <= MAX_RISE))


def _shortcut(fm: FloorMap, pts: np.ndarray) -> np.ndarray:
    out, i = [pts[0]], 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1 and not _clear(fm, pts[i], pts[j]):
            j -= 1
        out.append(pts[j])
        i = j
    return np.array(out)


def _round_corners(pts: np.ndarray, iters: int = 2) -> np.ndarray:
    """Chaikin corner cutting (end points kept)."""
    for _ in range(iters):
        if len(pts) < 3:
            break
        q = [pts[0]]
        for a, b in zip(pts[:-1], pts[1:]):
            q += [0.75 * a + 0.25 * b, 0.25 * a + 0.75 * b]
        q.append(pts[-1])
        pts = np.array(q)
    return pts


def circle(fm: FloorMap, start, heading: float, clockwise: bool, radius: float | None = None,
           n: int = 64, sweep: float = 1.0) -> np.ndarray:
    """A full circle (n+1, 2) through `start`, tangent to `heading` (radians, from +X), turning
    right when `clockwise` (seen from above); `sweep` < 1: that part of it (an arc). Tries radii
    from 1.5 m (or `radius`) within 1-3 m, then other headings, until the whole circle is on free floor."""
    start = np.asarray(start, float)
    n = max(8, int(round(n * sweep)))
    radii = [radius] if radius else [1.5, 1.25, 1.0, 1.75, 2.0, 2.5, 3.0]
    headings = [heading + k * math.pi / 4 for k in (0, 1, -1, 2, -2, 3, -3, 4)]
    sign = -1.0 if clockwise else 1.0
    for r in radii:
        for hd in headings:
            f = np.array([math.cos(hd), math.sin(hd)])
            left = np.array([-f[1], f[0]])
            centre = start + sign * r * left
            a0 = math.atan2(*(start - centre)[::-1])
            ang = a0 + sign * np.linspace(0, 2 * math.pi * sweep, n + 1)
            pts = centre + r * np.stack([np.cos(ang), np.sin(ang)], 1)
            line = np.concatenate([np.linspace(pts[i], pts[i + 1], 4) for i in range(n)])
            if fm.is_free(line).all():
                return pts
    raise InteractError("no free floor for a circle of radius 1-3 m around the body; use a larger scene "
                        "(e.g. empty_room)", arg="scene")


def line(fm: FloorMap, start, heading: float, distance: float | None) -> np.ndarray:
    """A straight walk of `distance` metres (default 2.5) along `heading`, cut where the floor ends."""
    d = distance or 2.5
    f = np.array([math.cos(heading), math.sin(heading)])
    pts = np.asarray(start, float) + np.linspace(0, d, max(2, int(d / 0.05)))[:, None] * f
    ok = fm.is_free(pts)
    stop = len(pts) if ok.all() else int(np.argmin(ok))
    if stop < 2:
        raise InteractError("no free floor ahead of the body to walk along")
    return pts[[0, stop - 1]]
