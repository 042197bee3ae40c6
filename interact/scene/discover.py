"""Affordances from geometry, for a mesh that comes without parts: support surfaces (seats, sofas,
beds, table and counter tops, perches, steps, the floor), backrests and armrests, walls, and
graspable bars, rails and posts become named parts with affordances and phrases.

Everything is read from the triangles with unreliable normals in mind:
- a support surface is a patch of near-horizontal triangles with free space above it (a ray cast
  up from the surface hits nothing for a while; the underside of a slab fails that test), grouped
  by height and adjacency; its class comes from its height above the floor, its size and what
  rises around it;
- the floor is a large such patch at the bottom with head room above (a room's floor may lie
  above its lowest vertex);
- a backrest is the near-vertical area rising behind a seat, armrests the area beside it;
- walls are large vertical planes of a walk-in mesh; bars are thin, long separate pieces.
Coordinates: the object frame, metres, +Z up.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh

from interact.scene.affordance import Affordance, Contact
from interact.scene.sdf import surface_points

CELL = 0.04            # metres: xy cell of the support-surface map
LAYER = 0.03           # metres: height cell of the support-surface map
HORIZONTAL = 0.975     # |n_z| of a support triangle (about 13 degrees)
VERTICAL = 0.2         # |n_z| below this: a wall-like triangle
HEAD_ROOM = 1.6        # metres above a floor or step
MIN_AREA = 0.04        # m^2: smallest support surface
REACH_UP = 1.0         # metres above a surface in which an odd count of surfaces means it is covered

# class -> words a prompt may use for it (the first is the part's name)
NOUNS = {
    "seat": ("seat", "chair", "stool"),
    "armchair": ("seat", "armchair", "chair", "easy chair"),
    "bench": ("seat", "bench"),
    "sofa": ("seat", "sofa", "couch", "settee"),
    "bed": ("bed", "mattress"),
    "table": ("top", "table", "tabletop", "desk", "side table"),
    "counter": ("counter", "worktop", "countertop", "kitchen counter", "bar", "work surface"),
    "perch": ("perch", "bench", "perch bench", "ledge"),
    "step": ("step", "stairs", "stair", "staircase"),
    "backrest": ("backrest", "back of the chair"),
    "armrest": ("armrest", "arm of the chair"),
    "wall": ("wall",),
    "rail": ("rail", "bar", "railing", "handrail"),
    "post": ("post", "pole"),
    "handle": ("handle", "grip"),
}


# the words for supports, as token tuples, longest first ("kitchen counter" before "counter")
SUPPORT_WORDS = tuple(sorted({tuple(w.split()) for c in ("seat", "armchair", "bench", "sofa", "bed", "table",
                                                          "counter", "step") for w in NOUNS[c] if w != "bar"},
                             key=lambda w: (-len(w), w)))
# kinds of support a prompt may name by any of their words when a mesh has only one of them
FAMILIES = {"seating": ("seat", "armchair", "bench", "sofa"), "top": ("table", "counter"), "bed": ("bed",)}


@dataclass
class Patch:
    """A support surface: its faces, height, area and shape (principal axes in xy)."""

    faces: np.ndarray
    z: float
    area: float
    centre: np.ndarray           # (2,)
    axes: np.ndarray             # (2,2): rows = long axis, short axis (unit xy)
    half: np.ndarray             # (2,) half extents along the axes
    clearance: float
    cls: str = ""
    affords: set = field(default_factory=set)    # "sit", "lie", "work": what a body can do on it
    cells: np.ndarray | None = None              # (K,2) xy centres of its map cells


@dataclass
class Discovery:
    """What `discover` found; part names are bare (the object qualifies them)."""

    parts: dict[str, np.ndarray] = field(default_factory=dict)      # part -> face indices
    classes: dict[str, str] = field(default_factory=dict)           # part -> class (NOUNS key)
    normals: dict[str, np.ndarray | None] = field(default_factory=dict)
    fronts: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)   # part -> (front, facing)
    affordances: list[Affordance] = field(default_factory=list)
    floor: float | None = None       # z of a standing floor found in the mesh
    ground: float = 0.0              # z the mesh stands on: its floor, else where its grounded pieces touch down
    walk_in: bool = False
    facing: np.ndarray | None = None  # the object's usual facing (a chair's), None when it has none

    def summary(self) -> str:
        counts: dict[str, int] = {}
        for c in self.classes.values():
            counts[c] = counts.get(c, 0) + 1
        found = ", ".join(f"{n} {c}{'s' if n > 1 else ''}" for c, n in counts.items()) or "no surfaces"
        if self.floor is not None:
            return found + f"; floor at z = {self.floor:.3f}"
        return found + f"; stands at z = {self.ground:.3f}"


DISCOVERY_VERSION = 6


def cached_discover(mesh: trimesh.Trimesh, walk_in: bool, floor: float | None = None) -> Discovery:
    """`discover` through a disk cache keyed by the mesh's content (beside the SDF cache)."""
    from interact import io

    key = io.content_hash(f"discover-v{DISCOVERY_VERSION}-{walk_in}-{floor}",
                          np.round(np.asarray(mesh.vertices, np.float64) * 1e6).astype(np.int64),
                          np.asarray(mesh.faces, np.int64))
    return _from_arrays(io.cached_npz(io.cache_dir("discover") / f"{key[:40]}.npz",
                                      lambda: _to_arrays(discover(mesh, walk_in, floor)))[0])


def _to_arrays(found: Discovery) -> dict:
    import json

    meta = dict(classes=found.classes, floor=found.floor, ground=found.ground, walk_in=found.walk_in,
                facing=None if found.facing is None else found.facing.tolist(),
                normals={k: None if v is None else np.asarray(v).tolist() for k, v in found.normals.items()},
                fronts={k: [np.asarray(a).tolist(), np.asarray(b).tolist()] for k, (a, b) in found.fronts.items()},
                affordances=[dict(action=a.action, posture=a.posture, phrases=list(a.phrases),
                                  contacts=[[c.body_part, c.object_part, c.kind] for c in a.contacts])
                             for a in found.affordances], parts=list(found.parts))
    return dict(meta=np.array(json.dumps(meta)), **{f"part_{i}": f for i, f in enumerate(found.parts.values())})


def _from_arrays(z) -> Discovery:
    import json

    meta = json.loads(str(z["meta"]))
    out = Discovery(walk_in=bool(meta["walk_in"]), floor=meta["floor"], ground=float(meta["ground"]),
                    facing=None if meta["facing"] is None else np.asarray(meta["facing"], float))
    out.parts = {k: np.asarray(z[f"part_{i}"]) for i, k in enumerate(meta["parts"])}
    out.classes = dict(meta["classes"])
    out.normals = {k: None if v is None else np.asarray(v, float) for k, v in meta["normals"].items()}
    out.fronts = {k: (np.asarray(a, float), np.asarray(b, float)) for k, (a, b) in meta["fronts"].items()}
    out.affordances = [Affordance("", a["action"], tuple(Contact(*c) for c in a["contacts"]), a["posture"],
                                  tuple(a["phrases"])) for a in meta["affordances"]]
    return out


def discover(mesh: trimesh.Trimesh, walk_in: bool, floor: float | None = None) -> Discovery:
    """Parts and affordances of `mesh` (object frame, metres, +Z up); `floor`: the z of its floor
    when the user says (the surfaces there are the floor)."""
    out = Discovery(walk_in=walk_in)
    normals = mesh.face_normals
    o3d_scene = _raycaster(mesh)
    patches = _support_patches(mesh, normals, o3d_scene)
    bottoms = _piece_bottoms(mesh, o3d_scene)
    f = _floor_patch(mesh, patches, bottoms, walk_in) if floor is None else None   # a given floor is taken as is
    if floor is not None:
        out.floor = out.ground = floor
        patches = [p for p in patches if abs(p.z - floor) > 0.03]
    elif f is not None:
        out.floor = out.ground = f.z
        patches = [p for p in patches if p is not f]
    else:
        out.ground = _standing_level(mesh, bottoms)
    floor_z = out.ground
    patches = _join_cushions(patches, floor_z, bottoms)
    taken = np.zeros(len(mesh.faces), bool)
    _classify(patches, floor_z)
    found = []   # (class, patch, (backrest, armrests, facing) or None)
    for p in sorted((p for p in patches if p.cls), key=lambda p: -p.area):
        around = None
        high_seat = p.cls == "table" and "sit" in p.affords
        plank = p.half[1] < 0.225 and p.half[0] >= 2 * p.half[1]
        if p.cls in ("seat", "bench", "sofa", "bed", "perch") or (p.cls == "table" and plank) or high_seat:
            back, arms, facing = _backrest(mesh, normals, p, taken)
            if back is not None and high_seat and not plank:
                # a high seat with a back of its own (not a wall behind a desk): a chair
                if mesh.triangles[back][:, :, 2].max() - p.z <= 1.0:
                    p.cls = "seat"
                else:
                    back = None
            if back is not None:
                around = (back, arms, facing)
                if p.cls == "table":       # a narrow high plank against a wall: a perch bench
                    p.cls = "perch"
                elif p.cls == "seat" and arms:
                    p.cls = "armchair"
            elif p.cls == "sofa":              # a long seat with nothing behind it
                p.cls = "bench"
            elif p.cls == "perch":             # a narrow ledge with nothing to lean on: a sill
                continue
        found.append((p.cls, p, around))
    counts: dict[str, int] = {}
    for cls, _, _ in found:
        counts[NOUNS[cls][0]] = counts.get(NOUNS[cls][0], 0) + 1
    index: dict[str, int] = {}
    seat_facing = None
    placed: dict[str, Patch] = {}
    # a mesh that is one thing answers for any name of its kind ("the round armchair" on an egg chair)
    family = {c: f for f, cs in FAMILIES.items() for c in cs}
    per_family: dict[str, int] = {}
    for cls, _, _ in found:
        per_family[family.get(cls, cls)] = per_family.get(family.get(cls, cls), 0) + 1
    # steps are numbered from the bottom (step_1 the lowest), everything else by size
    found.sort(key=lambda f: (f[0] == "step", f[1].z if f[0] == "step" else -f[1].area))
    for cls, p, around in found:
        base = NOUNS[cls][0]
        numbered = counts[base] > 1
        if not numbered:
            key = base
        else:
            index[base] = index.get(base, 0) + 1
            key = f"{base}_{index[base]}"
        faces = p.faces[~taken[p.faces]]
        if len(faces) == 0:
            continue
        taken[faces] = True
        out.parts[key], out.classes[key], out.normals[key] = faces, cls, np.array([0.0, 0.0, 1.0])
        placed[key] = p
        fam = family.get(cls)
        nouns = _words(cls)
        if not walk_in and fam and per_family[fam] == 1:
            nouns = tuple(dict.fromkeys(nouns + tuple(w for c in FAMILIES[fam] for w in _words(c))))
        out.affordances += _extra_affordances(key, cls, p.affords, nouns)
        if cls == "perch":
            f3 = np.append(around[2] if around else _open_side(o3d_scene, p, floor_z), 0.0)
            out.fronts[key] = (f3, f3)
            if around:
                taken[around[0]] = True    # the wall behind is no one's backrest (it stays in the rest)
            out.affordances += _surface_affordances(key, cls, numbered, nouns)
        elif cls in ("seat", "armchair", "bench", "sofa", "bed"):
            extra = {}
            if around is not None:
                back, arms, facing = around
                back = back[~taken[back]]
                bk = "backrest" if not numbered else f"{key}_backrest"
                if len(back):
                    taken[back] = True
                    out.parts[bk], out.classes[bk], out.normals[bk] = back, "backrest", np.append(facing, 0.0)
                    extra["backrest"] = bk
                for side, faces_a in arms.items():
                    faces_a = faces_a[~taken[faces_a]]
                    if len(faces_a):
                        ak = f"{side}_armrest" if not numbered else f"{key}_{side}_armrest"
                        taken[faces_a] = True
                        out.parts[ak], out.classes[ak], out.normals[ak] = faces_a, "armrest", np.array([0.0, 0.0, 1.0])
                f3 = np.append(facing, 0.0)
                out.fronts[key] = (f3, f3)
                if bk in out.parts:
                    out.fronts[bk] = (f3, f3)
                if seat_facing is None:
                    seat_facing = f3
            out.affordances += _seat_affordances(key, cls, extra, numbered, nouns)
        else:
            if cls in ("table", "counter"):
                front = _open_side(o3d_scene, p, floor_z)
                out.fronts[key] = (np.append(front, 0.0), -np.append(front, 0.0))
            out.affordances += _surface_affordances(key, cls, numbered, nouns)
    out.affordances += _sitting_at(placed, out.classes, walk_in)
    steps = [k for k, c in out.classes.items() if c == "step"]
    out.affordances += _stair_sitting(steps)
    if len(steps) >= 2:   # a flight faces down its steps: who sits or stands on it looks that way
        lo_c, hi_c = (mesh.triangles_center[out.parts[k]].mean(0) for k in (steps[0], steps[-1]))
        down = np.array([lo_c[0] - hi_c[0], lo_c[1] - hi_c[1], 0.0])
        if np.linalg.norm(down) > 1e-6:
            down /= np.linalg.norm(down)
            for k in steps:
                out.fronts[k] = (down, down)
            seat_facing = down if seat_facing is None else seat_facing
    if walk_in:
        for key, faces, normal in _walls(mesh, normals, taken, floor_z, o3d_scene):
            taken[faces] = True
            out.parts[key], out.classes[key], out.normals[key] = faces, "wall", normal
            out.fronts[key] = (normal, normal)
            out.affordances += _wall_affordances(key)
    for key, faces, cls in _bars(mesh, taken, floor_z):
        taken[faces] = True
        out.parts[key], out.classes[key], out.normals[key] = faces, cls, None
        out.affordances += _bar_affordances(key, cls)
    out.facing = None if walk_in else seat_facing
    return out


# ---------------------------------------------------------------------- the floor
def _piece_bottoms(mesh, scene) -> dict:
    """Each connected piece's lowest point and what lies right below it: {'z', 'below' (the face a
    ray cast down from that point hits first, -1 for none), 'gap' (how far down), 'lo' and 'hi'
    (the piece's xy bounds), 'piece' (per face: its piece)}; `scene`: `_raycaster(mesh)`."""
    import open3d as o3d
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    adj = mesh.face_adjacency
    n = len(mesh.faces)
    g = coo_matrix((np.ones(len(adj)), (adj[:, 0], adj[:, 1])), shape=(n, n))
    count, piece = connected_components(g, directed=False)
    tri = mesh.triangles
    low_v = tri[:, :, 2].argmin(1)
    low = tri[np.arange(n), low_v]                       # each face's lowest corner
    order = np.lexsort((low[:, 2], piece))
    first = order[np.searchsorted(piece[order], np.arange(count))]
    points = low[first]
    lo_xy = np.full((count, 2), np.inf)
    hi_xy = np.full((count, 2), -np.inf)
    np.minimum.at(lo_xy, piece, tri[:, :, :2].min(1))
    np.maximum.at(hi_xy, piece, tri[:, :, :2].max(1))
    # down from just above each lowest point: the first face of another piece met (a floor the
    # piece's bottom lies on is met where its own bottom is)
    rays = np.concatenate([points + [0.0, 0.0, 0.01], np.tile([0.0, 0.0, -1.0], (count, 1))], 1)
    hits = scene.list_intersections(o3d.core.Tensor(rays.astype(np.float32)))
    ray = hits["ray_ids"].numpy().astype(np.int64)
    t = hits["t_hit"].numpy().astype(float) - 0.01
    prim = hits["primitive_ids"].numpy().astype(np.int64)
    # another piece that reaches further down (not a neighbour with its bottom at the same height)
    other = (piece[prim] != ray) & (points[piece[prim], 2] < points[ray, 2] - np.maximum(t, 0.0) - 0.01)
    gap, below = np.full(count, np.inf), np.full(count, -1, np.int64)
    order = np.lexsort((t, ray))
    ray, t, prim, other = ray[order], t[order], prim[order], other[order]
    ray, t, prim = ray[other], t[other], prim[other]
    first = np.unique(ray, return_index=True)[1]
    gap[ray[first]], below[ray[first]] = np.maximum(t[first], 0.0), prim[first]
    return dict(z=points[:, 2], below=below, gap=gap, lo=lo_xy, hi=hi_xy, piece=piece)


def _floor_patch(mesh, patches: list[Patch], bottoms: dict, walk_in: bool) -> Patch | None:
    """The floor in the mesh, as people mean it: a large low surface with head room above that the
    other pieces stand on (a room's floor, a slab's top), the one most pieces rest on (the
    largest if none do; higher than 0.2 m above the bottom only in a room); stray geometry below
    it (a leftover cube, a ground plane) is not it."""
    lo, hi = mesh.bounds
    footprint = float(np.prod(hi[:2] - lo[:2]))
    rests = bottoms["below"][bottoms["gap"] <= 0.05]

    def standing(p):
        return int(np.isin(rests, p.faces).sum())
    # near the bottom, or higher up (a slab's top) when something stands on it (not a table's top)
    cands = [(standing(p), p.area, p) for p in patches if p.z <= lo[2] + 1.0 and p.clearance >= HEAD_ROOM
             and p.area >= 0.4 * footprint]
    cands = [c for c in cands if c[2].z <= lo[2] + 0.2 or (walk_in and c[0] > 0)]
    return max(cands, key=lambda c: c[:2])[2] if cands else None


def _standing_level(mesh, bottoms: dict) -> float:
    """Where a mesh with no floor of its own stands: the lowest height at which pieces with nothing
    right below them touch down, passing over a level whose pieces stand apart (in plan) from
    everything higher while more pieces touch down at a higher level, such as a leftover cube
    beside a table and its chairs (wheels, legs and feet stand under what they carry)."""
    grounded = np.flatnonzero(bottoms["gap"] > 0.05)
    if len(grounded) == 0:
        return float(mesh.bounds[0, 2])
    z, lo, hi = bottoms["z"], bottoms["lo"] - 0.02, bottoms["hi"] + 0.02
    order = grounded[np.argsort(z[grounded])]
    level = np.concatenate([[0], np.cumsum(np.diff(z[order]) > 0.03)])
    counts = np.bincount(level)
    for k in range(level[-1] + 1):
        here = order[level == k]
        higher = np.flatnonzero(z > z[here].max() + 0.03)
        if len(higher) == 0 or k == level[-1] or counts[k + 1:].max() <= counts[k]:
            return float(z[here].min())
        overlap = ((lo[here, None] <= hi[None, higher]) & (hi[here, None] >= lo[None, higher])).all(-1)
        if overlap.any():
            return float(z[here].min())
    return float(z[order[0]])


# ---------------------------------------------------------------------- support surfaces
def _raycaster(mesh):
    import open3d as o3d

    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(np.asarray(mesh.vertices, np.float32)),
                        o3d.core.Tensor(np.asarray(mesh.faces, np.uint32)))
    return scene


def _support_patches(mesh, normals, scene) -> list[Patch]:
    """Near-horizontal surfaces with free space above, grouped into patches by height and adjacency
    (`scene`: `_raycaster(mesh)`)."""
    import open3d as o3d
    from scipy import ndimage

    # nobody uses a surface higher up (allowing for a stray piece below the floor)
    low = mesh.triangles[:, :, 2].min(1) <= mesh.bounds[0, 2] + 2.2
    hz = np.flatnonzero((np.abs(normals[:, 2]) >= HORIZONTAL) & low)
    if len(hz) == 0:
        return []
    sub = trimesh.Trimesh(mesh.vertices, mesh.faces[hz], process=False)
    pts, fidx = surface_points(sub, CELL * 0.7)
    fidx = hz[fidx]
    rays = np.concatenate([pts + [0.0, 0.0, 0.004], np.tile([0.0, 0.0, 1.0], (len(pts), 1))], 1).astype(np.float32)
    up = np.empty(len(pts), np.float32)
    crossings = np.zeros(len(pts), np.int64)
    for a in range(0, len(pts), 1_000_000):
        r = o3d.core.Tensor(rays[a:a + 1_000_000])
        up[a:a + 1_000_000] = scene.cast_rays(r)["t_hit"].numpy()
        hits = scene.list_intersections(r)
        near = hits["t_hit"].numpy() < REACH_UP
        crossings[a:a + 1_000_000] = np.bincount(hits["ray_ids"].numpy()[near].astype(np.int64),
                                                 minlength=len(r))
    # free above, and not inside a closed piece resting on it (an odd number of surfaces within reach)
    free = (up >= 0.2) & (crossings % 2 == 0)
    pts, fidx, up = pts[free], fidx[free], np.minimum(up[free], 10.0)
    if len(pts) == 0:
        return []
    lo = pts.min(0)
    ijk = np.floor((pts - lo) / [CELL, CELL, LAYER]).astype(np.int64)
    grid = np.zeros(tuple(ijk.max(0) + 1), bool)
    grid[tuple(ijk.T)] = True
    labels, count = ndimage.label(grid, structure=np.ones((3, 3, 3)))
    lab = labels[tuple(ijk.T)]
    order = np.argsort(lab, kind="stable")
    bounds = np.searchsorted(lab[order], np.arange(1, count + 2))
    total = np.bincount(fidx, minlength=len(mesh.faces))
    cell_key = ijk[:, 0] * (grid.shape[1] + 1) + ijk[:, 1]
    patches = []
    for k in np.flatnonzero(np.diff(bounds) * (CELL * 0.7) ** 2 >= MIN_AREA * 0.5):
        idx = order[bounds[k]:bounds[k + 1]]
        idx = idx[np.argsort(cell_key[idx], kind="stable")]
        _, first = np.unique(cell_key[idx], return_index=True)
        cells = ijk[idx[first], :2]
        room = np.maximum.reduceat(up[idx], first)      # per cell: free above anywhere in it (area-fair)
        height = np.maximum.reduceat(pts[idx, 2], first)
        area = len(cells) * CELL * CELL
        if area < MIN_AREA:
            continue
        xy = (cells + 0.5) * CELL + lo[:2]
        centre, axes, half = _rectangle(xy)
        faces, n = np.unique(fidx[idx], return_counts=True)
        faces = faces[n * 2 >= total[faces]]   # a face most of whose samples lie elsewhere is another patch's
        patches.append(Patch(faces, float(np.median(height)), area, centre, axes, half, float(np.median(room)),
                             cells=xy))
    return patches


def _join_cushions(patches: list[Patch], floor_z: float, bottoms: dict) -> list[Patch]:
    """Seat-high surfaces side by side at one height on one piece of furniture (a sofa's cushions:
    the same piece, or resting on the same frame) become one seat."""
    piece = bottoms["piece"]

    def owner(p):
        own = np.bincount(piece[p.faces]).argmax()
        below = bottoms["below"][own]
        return {own} | ({piece[below]} if below >= 0 and bottoms["gap"][own] <= 0.05 else set())

    def seatlike(p):
        return SIT[0] <= p.z - floor_z <= SIT[1] and p.clearance >= SIT_ROOM and 2 * p.half[1] >= 0.28
    out = list(patches)
    joined = True
    while joined:
        joined = False
        seats = [p for p in out if seatlike(p)]
        for i, a in enumerate(seats):
            for b in seats[i + 1:]:
                if abs(a.z - b.z) > 0.03 or not owner(a) & owner(b):
                    continue
                if _gap(a, b) > 0.25:
                    continue
                out = [p for p in out if p is not a and p is not b] + [_joined(a, b)]
                joined = True
                break
            if joined:
                break
    return out


def _gap(a: Patch, b: Patch) -> float:
    """Distance in plan between the nearest cells of two patches."""
    from scipy.spatial import cKDTree

    return float(cKDTree(b.cells).query(a.cells, k=1)[0].min())


def _joined(a: Patch, b: Patch) -> Patch:
    xy = np.concatenate([a.cells, b.cells])
    centre, axes, half = _rectangle(xy)
    # the gaps between cushions count as seat: the area is the rectangle's, less what is not near a cell
    return Patch(np.concatenate([a.faces, b.faces]), (a.z * a.area + b.z * b.area) / (a.area + b.area),
                 max(a.area + b.area, 0.4 * 4 * half[0] * half[1]), centre, axes, half,
                 min(a.clearance, b.clearance), cells=xy)


def _rectangle(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(centre, axes, half extents) of the smallest rectangle around the map cells centred at `xy`
    (each cell counted whole); `axes` as `_rectangle_axes`."""
    centre = xy.mean(0)
    axes = _rectangle_axes(xy)
    proj = (xy - centre) @ axes.T
    half = (proj.max(0) - proj.min(0)) / 2 + CELL / 2
    return centre + axes.T @ ((proj.max(0) + proj.min(0)) / 2), axes, half


def _rectangle_axes(xy: np.ndarray) -> np.ndarray:
    """(2,2) unit rows, long side then short side, of the smallest rectangle around points `xy`
    (principal axes mislead on a square: a king bed's would run corner to corner)."""
    if len(xy) < 3 or np.ptp(xy, 0).min() < 1e-9:
        return np.eye(2) if len(xy) < 3 or np.ptp(xy[:, 0]) >= np.ptp(xy[:, 1]) else np.eye(2)[::-1]
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = xy[ConvexHull(xy).vertices]
    except QhullError:
        return np.eye(2)
    edges = np.diff(np.vstack([hull, hull[:1]]), axis=0)
    angles = np.unique(np.mod(np.arctan2(edges[:, 1], edges[:, 0]), np.pi / 2).round(6))
    best, best_area = np.eye(2), np.inf
    for a in angles:
        R = np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
        proj = hull @ R.T
        ext = np.ptp(proj, 0)
        if ext[0] * ext[1] < best_area - 1e-9:
            best_area = ext[0] * ext[1]
            best = R if ext[0] >= ext[1] else R[::-1]
    return best


SIT = (0.25, 0.75)     # metres: seat heights a seated body's feet reach the floor from (a high chair at 0.66)
SIT_ROOM = 0.7         # metres of room above a seat to sit up
LIE = (1.7, 0.6)       # metres: length and width a lying body needs
WORK = (0.6, 1.25)     # metres: heights of a top a standing or seated body's hands rest on


def _affords(p: Patch, h: float) -> set[str]:
    """What a body can do on a surface `h` above the floor, from its size and the room above it."""
    length, width = 2 * p.half[0], 2 * p.half[1]
    fill = p.area / max(length * width, 1e-9)     # a ring (a baseboard's top round a room) is not a seat
    out = set()
    if SIT[0] <= h <= SIT[1] and width >= 0.28 and length >= 0.3 and p.clearance >= SIT_ROOM and fill >= 0.4:
        out.add("sit")
    if length >= LIE[0] and width >= LIE[1] and p.clearance >= 0.4 and 0.15 <= h <= 1.0 and fill >= 0.4:
        out.add("lie")
    if WORK[0] <= h <= WORK[1] and width >= 0.25 and p.area >= 0.1 and fill >= 0.25:
        out.add("work")
    return out


def _classify(patches: list[Patch], floor_z: float) -> None:
    """Set each patch's class (what it is called) and what it affords, from its height above the
    floor, its size, the room above it and its neighbours; one surface may afford several things
    (a high chair's seat is also a top for the hands)."""
    steps = [p for p in patches if 0.08 <= p.z - floor_z <= 1.5 and p.clearance >= HEAD_ROOM
             and 0.1 <= p.half[1] <= 0.4]   # a tread is 0.2-0.8 m deep
    steps.sort(key=lambda p: p.z)
    flight = set()
    for a, b in zip(steps, steps[1:]):   # a flight: rises of 10-25 cm between neighbouring treads, each further on
        d = np.linalg.norm(a.centre - b.centre)
        if 0.08 <= b.z - a.z <= 0.26 and 0.15 <= d <= 0.3 + a.half[1] + b.half[1]:
            flight |= {id(a), id(b)}
    for p in patches:
        h, length, width = p.z - floor_z, 2 * p.half[0], 2 * p.half[1]
        p.affords = _affords(p, h)
        if id(p) in flight:
            p.cls = "step"
        elif h < 0.08 or h > 1.4 or p.clearance < 0.3 or p.area < 0.25 * length * width:
            p.cls = ""
        elif h < 0.25:
            p.cls = "step" if width >= 0.2 and p.clearance >= HEAD_ROOM else ("bed" if "lie" in p.affords else "")
        elif "lie" in p.affords and width >= 0.85 and length <= 2.6 and h <= 0.7:
            p.cls = "bed"
        elif "sit" in p.affords and h <= 0.65:
            p.cls = "sofa" if length >= 1.2 and width >= 0.4 else "bench" if length >= 1.0 else "seat"
        elif h <= 1.1 and width < 0.25 and length >= 0.5:
            p.cls = "perch"
        elif "work" in p.affords or (h > 0.65 and width >= 0.25 and p.area >= 0.1):
            p.cls = "counter" if h >= 0.82 and length >= 1.0 else "table"
        elif "sit" in p.affords:
            p.cls = "seat"
        else:
            p.cls = ""


def _open_side(scene, p: Patch, floor_z: float) -> np.ndarray:
    """The horizontal direction (unit xy) from a surface to the side with room to stand: a long side
    with at least 0.6 m free in front of it at shin, hip and chest height (the freest), else the
    freest side."""
    import open3d as o3d

    free = []
    dirs = (p.axes[1], -p.axes[1], p.axes[0], -p.axes[0])      # long sides first
    for d in dirs:
        reach = abs(d @ p.axes[0]) * p.half[0] + abs(d @ p.axes[1]) * p.half[1]
        xy = p.centre + d * (reach + 0.03)
        rays = [[xy[0], xy[1], floor_z + h, d[0], d[1], 0.0] for h in (0.3, 0.9, 1.3)]
        t = scene.cast_rays(o3d.core.Tensor(np.asarray(rays, np.float32)))["t_hit"].numpy()
        free.append(float(np.minimum(t, 10.0).min()))
    best = int(np.argmax(free[:2])) if max(free[:2]) >= 0.6 else int(np.argmax(free))
    return dirs[best] / np.linalg.norm(dirs[best])


# ---------------------------------------------------------------------- around a seat
def _backrest(mesh, normals, p: Patch, taken) -> tuple[np.ndarray | None, dict, np.ndarray | None]:
    """(backrest faces, {'left'|'right': armrest faces}, facing xy) of a seat; (None, {}, None)
    when nothing rises behind it."""
    c = mesh.triangles_center
    area = mesh.area_faces
    rel = c[:, :2] - p.centre
    local = rel @ p.axes.T                  # along long, short axes
    dz = c[:, 2] - p.z
    vert = (np.abs(normals[:, 2]) < 0.5) & ~taken
    band = (dz > 0.08) & (dz < 0.9)
    best, best_area, best_d = None, 0.0, None
    low = (dz > 0.08) & (dz < 0.4)
    for ax in ((1,) if p.half[0] > 1.5 * p.half[1] else (0, 1)):    # a long seat's back is along a long side
        for sgn in (1.0, -1.0):
            other = 1 - ax
            behind = (sgn * local[:, ax] >= p.half[ax] - 0.12) & (sgn * local[:, ax] <= p.half[ax] + 0.15)
            along = np.abs(local[:, other]) <= p.half[other] + 0.05
            sel = vert & band & behind & along
            if area[sel & low].sum() < 0.01:      # a backrest rises from the seat, not high above it
                continue
            a = float(area[sel].sum())
            if a > best_area:
                best, best_area, best_d = sel, a, sgn * p.axes[ax]
    if best is None or best_area < max(0.03, 0.04 * _width_across(p, best_d)):
        return None, {}, None
    facing = -best_d
    lateral = np.array([-facing[1], facing[0]])     # the sitter's left
    arms = {}
    lat = rel @ lateral
    fwd = rel @ facing
    reach_lat = abs(lateral @ p.axes[0]) * p.half[0] + abs(lateral @ p.axes[1]) * p.half[1]
    reach_fwd = abs(facing @ p.axes[0]) * p.half[0] + abs(facing @ p.axes[1]) * p.half[1]
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        sel = (~taken & ~best & (sgn * lat >= reach_lat - 0.1) & (sgn * lat <= reach_lat + 0.25)
               & (np.abs(fwd) <= reach_fwd + 0.05) & (dz > 0.1) & (dz < 0.45))
        if area[sel].sum() >= 0.02:
            arms[side] = np.flatnonzero(sel)
    return np.flatnonzero(best), arms, facing


def _width_across(p: Patch, d: np.ndarray) -> float:
    side = np.array([-d[1], d[0]])
    return float(2 * (abs(side @ p.axes[0]) * p.half[0] + abs(side @ p.axes[1]) * p.half[1]))


# ---------------------------------------------------------------------- walls and bars
def _walls(mesh, normals, taken, floor_z: float, scene, most: int = 8):
    """Large vertical planes (at least 2 m^2 and 1.5 m tall) with room in front of them (not the
    outer layer of a thick wall): [(name, faces, normal into the room)]."""
    import open3d as o3d

    vert = np.flatnonzero((np.abs(normals[:, 2]) < VERTICAL) & ~taken)
    if len(vert) == 0:
        return []
    n = normals[vert, :2] / np.maximum(np.linalg.norm(normals[vert, :2], axis=1, keepdims=True), 1e-9)
    # one direction bin per 5 degrees of normal (either way round); distance along the bin's own
    # direction, so that normals either side of 0/180 degrees measure the same way
    theta_bin = np.round(np.mod(np.arctan2(n[:, 1], n[:, 0]), np.pi) / np.radians(5)).astype(np.int64) % 36
    theta = theta_bin * np.radians(5)
    canon = np.stack([np.cos(theta), np.sin(theta)], 1)
    c = mesh.triangles_center[vert]
    rho = np.sum(canon * c[:, :2], 1)
    key = np.stack([theta_bin, np.round(rho / 0.05)], 1).astype(np.int64)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.ravel()
    area = np.bincount(inv, weights=mesh.area_faces[vert], minlength=len(uniq))
    centre = mesh.bounds.mean(0)[:2]
    out = []
    for g in np.argsort(-area):
        if area[g] < 2.0 or len(out) >= most:
            break
        faces = vert[inv == g]
        zs = mesh.triangles[faces][:, :, 2]
        if zs.max() - max(zs.min(), floor_z) < 1.5:
            continue
        nrm = canon[inv == g][0]
        mid = np.average(c[inv == g], axis=0, weights=mesh.area_faces[faces])
        inward = nrm if (centre - mid[:2]) @ nrm >= 0 else -nrm
        start = np.array([mid[0] + 0.02 * inward[0], mid[1] + 0.02 * inward[1], floor_z + 1.0])
        ray = np.concatenate([start, [inward[0], inward[1], 0.0]])[None].astype(np.float32)
        if float(scene.cast_rays(o3d.core.Tensor(ray))["t_hit"].numpy()[0]) < 0.3:
            continue
        out.append((f"wall_{len(out) + 1}", faces, np.append(inward, 0.0)))
    return out


def _bars(mesh, taken, floor_z: float, most: int = 12):
    """Thin, long separate pieces within reach: [(name, faces, 'rail' | 'post' | 'handle')]."""
    from scipy.sparse.csgraph import connected_components

    free = np.flatnonzero(~taken)
    if len(free) == 0 or len(free) > 400_000:
        return []
    adj = mesh.face_adjacency
    keep = ~taken[adj[:, 0]] & ~taken[adj[:, 1]]
    import scipy.sparse as sp

    a = adj[keep]
    g = sp.coo_matrix((np.ones(len(a)), (a[:, 0], a[:, 1])), shape=(len(mesh.faces),) * 2)
    _, comp = connected_components(g, directed=False)
    out, counts = [], {}
    verts = mesh.vertices
    for label in np.unique(comp[free]):
        faces = free[comp[free] == label]
        if len(faces) < 4 or len(faces) > 5000:
            continue
        pts = verts[np.unique(mesh.faces[faces])]
        centre = pts.mean(0)
        _, s, vt = np.linalg.svd(pts - centre, full_matrices=False)
        proj = (pts - centre) @ vt.T
        ext = proj.max(0) - proj.min(0)
        if ext[0] < 0.25 or ext[1] > 0.07:
            continue
        if pts[:, 2].max() < floor_z + 0.6 or pts[:, 2].min() > floor_z + 2.0:   # out of a standing hand's reach
            continue
        cls = "post" if abs(vt[0, 2]) > 0.8 else ("handle" if ext[0] < 0.4 else "rail")
        counts[cls] = counts.get(cls, 0) + 1
        out.append((f"{cls}_{counts[cls]}", faces, cls))
        if len(out) >= most:
            break
    return out


# ---------------------------------------------------------------------- affordances
def _words(cls: str) -> tuple[str, ...]:
    return NOUNS[cls][1:] if len(NOUNS[cls]) > 1 else NOUNS[cls]


def _aff(action, contacts, posture, templates, nouns) -> Affordance:
    phrases = tuple(dict.fromkeys(t.format(n=n) for t in templates for n in nouns))
    return Affordance("", action, tuple(Contact(b, p, k) for b, p, k in contacts), posture, phrases)


def _act(verb: str, key: str, numbered: bool) -> str:
    return f"{verb}_{key}" if numbered else verb


def _seat_affordances(key: str, cls: str, extra: dict, numbered: bool, nouns=None) -> list[Affordance]:
    nouns = nouns or _words(cls)
    out = []
    if cls == "bed":
        out.append(_aff(_act("lie", key, numbered), [("back", key, "on")], "lying",
                        ["lying on the {n}", "lie on the {n}", "lying in {n}", "sleeping in the {n}"], nouns))
        out.append(_aff(_act("lie_front", key, numbered), [("belly", key, "on")], "lying",
                        ["lying face down on the {n}", "lying on the stomach on the {n}"], nouns))
        out.append(_aff(_act("sit", key, numbered), [("buttocks", key, "on")], "sitting",
                        ["sitting on the edge of the {n}", "sitting on the {n}"], nouns))
        return out
    out.append(_aff(_act("sit", key, numbered), [("buttocks", key, "on")], "sitting",
                    ["sitting on the {n}", "sit on the {n}", "seated on the {n}", "sitting in the {n}"], nouns))
    if "backrest" in extra:
        contacts = [("buttocks", key, "on"), ("back", extra["backrest"], "against")]
        out.append(_aff(_act("sit_back", key, numbered), contacts,
                        "sitting", ["leaning back in the {n}", "sitting back in the {n}", "curled up in the {n}",
                                    "sitting with the back against the backrest of the {n}"], nouns))
    if cls in ("sofa", "bench"):
        out.append(_aff(_act("lie", key, numbered), [("back", key, "on")], "lying",
                        ["lying on the {n}", "stretched out on the {n}"], nouns))
    out.append(_aff(_act("stand_on", key, numbered), [("left_sole", key, "on"), ("right_sole", key, "on")], "standing",
                    ["standing on the {n}", "stand on the {n}"], nouns))
    return out


def _extra_affordances(key: str, cls: str, affords: set, nouns) -> list[Affordance]:
    """What a surface affords beyond its class: lying on a long table or counter, hands on a high
    seat (its class's own affordances come from `_seat_affordances` / `_surface_affordances`); their
    actions always carry the part's name, so they never clash with another part's."""
    out = []
    if "lie" in affords and cls not in ("bed", "sofa", "bench"):
        out.append(_aff(_act("lie", key, True), [("back", key, "on")], "lying",
                        ["lying on the {n}", "lie on the {n}", "stretched out on the {n}"], nouns))
    if "work" in affords and cls in ("seat", "armchair", "bench", "sofa", "bed"):
        out += [a for a in _surface_affordances(key, "table", True, nouns) if a.posture == "standing"]
    return out


def _surface_affordances(key: str, cls: str, numbered: bool, nouns=None) -> list[Affordance]:
    nouns = nouns or _words(cls)
    if cls == "step":
        return [_aff(_act("stand", key, numbered), [("left_sole", key, "on"), ("right_sole", key, "on")], "standing",
                     ["standing on the {n}", "stand on the {n}"], nouns)]
    if cls == "perch":
        return [_aff(_act("perch", key, numbered), [("buttocks", key, "on")], "sitting",
                     ["perched on the {n}", "leaning on the {n}", "sitting on the {n}", "resting on the {n}"], nouns)]
    return [_aff(_act("lean", key, numbered), [("left_hand", key, "on"), ("right_hand", key, "on")], "standing",
                 ["hands on the {n}", "both hands resting on the {n}", "leaning on the {n}",
                  "standing at the {n} with both hands on it"], nouns),
            _aff(_act("touch", key, numbered), [("right_hand", key, "touching")], "standing",
                 ["hand on the {n}", "touching the {n}"], nouns),
            _aff(_act("sit_on", key, numbered), [("buttocks", key, "on")], "sitting",
                 ["sitting on the {n}", "sitting up on the {n}", "perched on the {n}"], nouns)]


def _sitting_at(placed: dict, classes: dict, walk_in: bool) -> list[Affordance]:
    """Sitting at a table, desk or counter: on the nearest seat in front of it (its top 0.15-0.5 m
    above the seat, the seat's centre within 0.6 m of the top's edge in plan)."""
    out = []
    seats = [k for k in placed if classes[k] in FAMILIES["seating"] or classes[k] == "perch"]
    for key, top in placed.items():
        if classes[key] not in FAMILIES["top"]:
            continue
        best, best_d = None, 0.6
        for k in seats:
            s = placed[k]
            if not 0.15 <= top.z - s.z <= 0.5:
                continue
            local = np.abs(top.axes @ (s.centre - top.centre)) - top.half
            d = float(np.linalg.norm(np.maximum(local, 0.0)))
            if d <= best_d:
                best, best_d = k, d
        if best is not None:
            numbered = sum(classes[k] == classes[key] for k in placed) > 1
            nouns = _words(classes[key]) if walk_in else tuple(dict.fromkeys(
                w for c in FAMILIES["top"] for w in _words(c)))
            out.append(_aff(_act("sit_at", key, numbered), [("buttocks", best, "on")], "sitting",
                            ["sitting at the {n}", "seated at the {n}", "sit at the {n}", "working at the {n}"],
                            nouns))
    return out


def _stair_sitting(steps: list[str]) -> list[Affordance]:
    """Sitting on stairs, as people do: on the third step with the feet two steps down (on the
    first, or the floor below a lower one); the first listed is the usual one."""
    out = []
    order = sorted(range(len(steps)), key=lambda i: (i != 2, i))
    for i in order:
        feet = steps[i - 2] if i >= 2 else "floor.surface"
        out.append(_aff(_act("sit", steps[i], len(steps) > 1), [("buttocks", steps[i], "on"), ("left_sole", feet, "on"),
                                                                  ("right_sole", feet, "on")], "sitting",
                        ["sitting on the {n}", "sit on the {n}", "sitting on a step"], _words("step")))
    return out


def _wall_affordances(key: str) -> list[Affordance]:
    return [_aff(f"lean_{key}", [("back", key, "against")], "leaning",
                 ["leaning against the {n}", "leaning with the back against the {n}", "back to the {n}"], ("wall",)),
            _aff(f"push_{key}", [("left_hand", key, "against"), ("right_hand", key, "against")], "standing",
                 ["hands on the {n}", "palms against the {n}"], ("wall",))]


def _bar_affordances(key: str, cls: str) -> list[Affordance]:
    nouns = _words(cls)
    return [_aff(f"hold_{key}", [("right_hand", key, "gripping")], "standing",
                 ["holding the {n}", "gripping the {n}", "hand on the {n}"], nouns),
            _aff(f"hold_both_{key}", [("left_hand", key, "gripping"), ("right_hand", key, "gripping")], "standing",
                 ["holding the {n} with both hands", "both hands on the {n}"], nouns)]
