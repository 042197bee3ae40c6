"""How a mesh file is meant to stand: its up axis and its units, guessed from the shape and from
the size things of its kind have.

- Up: the file kind's convention (glTF and most .obj exports are Y-up, .ply/.stl/.off scans and CAD
  Z-up) unless the other of Y and Z faces much more flat area (tops, seats, floors face up and
  down): a glTF whose largest flat area faces +Z is Z-up.
- Units: metres, centimetres, millimetres or inches, whichever gives a plausible size: for the kind
  the object's name says (a chair 0.65-1.3 m tall, a bed 1.8-2.4 m long), else for things people
  use (0.2-10 m tall, grounds wider than tall up to 60 m). A model of a known kind that no unit
  makes plausible (a game kit's half-size bed) is scaled to its kind's usual size.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import trimesh

Y_UP_SUFFIXES = (".glb", ".gltf", ".obj")   # glTF says so; most .obj downloads (and Blender's export) are Y-up
UNITS = ((1.0, "metres"), (0.01, "centimetres"), (0.001, "millimetres"), (0.0254, "inches"))
FLAT = 0.975          # |n . axis| of a flat triangle
OTHER_UP = 1.3        # the other axis must face this many times more flat area to overturn the convention ...
OTHER_UP_UNNAMED = 1.6   # ... when the name says no kind to check the size against
REDUCED = (1.4, 2.6)  # a named model this many times smaller than its kind's usual size is a scale model

# kind -> (name words, (min, max) height, (min, max) longest side or None (metres), whether its
# largest flat areas face up: a table's top does, a cabinet's or a chair's sides need not); the
# first kind whose word is in the object's name counts
KINDS = (
    ("armchair", ("armchair", "egg", "recliner", "lounge"), (0.6, 1.3), None, False),
    ("sofa", ("sofa", "couch", "settee", "loveseat"), (0.55, 1.2), (1.2, 3.6), True),
    ("stool", ("stool",), (0.35, 0.95), None, True),
    ("bench", ("bench",), (0.35, 1.0), (0.8, 3.0), True),
    ("chair", ("chair", "seat"), (0.65, 1.3), None, False),
    ("bed", ("bed", "mattress"), (0.25, 1.5), (1.8, 2.5), True),
    ("desk", ("desk", "workstation"), (0.65, 1.9), (0.6, 2.4), True),
    ("toilet", ("toilet", "wc"), (0.6, 1.0), None, False),
    ("counter", ("counter", "worktop", "countertop"), (0.8, 2.5), None, True),
    ("cabinet", ("cabinet", "cupboard", "wardrobe", "dresser", "shelf", "bookcase"), (0.4, 2.5), None, False),
    ("table", ("table",), (0.35, 1.15), (0.4, 4.0), True),
    ("door", ("door",), (1.9, 2.6), None, False),
    ("stairs", ("stair", "stairs", "steps", "staircase"), (0.3, 6.0), None, True),
    ("car", ("car", "truck", "van", "pickup", "suv"), (1.2, 2.5), (3.0, 7.0), False),
    ("motorcycle", ("motorcycle", "motorbike", "bike", "scooter"), (0.8, 1.6), (1.5, 2.6), False),
    ("room", ("room", "kitchen", "office", "house", "apartment", "hall", "bathroom", "bedroom"), (2.0, 8.0), None,
     True),
)


def name_words(name: str) -> list[str]:
    """'desk_furniture_sim_studyTable_Main' -> ['desk', 'furniture', 'sim', 'study', 'table', 'main']."""
    spaced = re.sub(r"([a-z])([A-Z])", r"\1 \2", str(name))
    return [w.lower() for w in re.findall(r"[A-Za-z]+", spaced)]


def kind_of(name: str) -> tuple | None:
    words = set(name_words(name))
    words |= {w[:-1] for w in words if w.endswith("s")}
    for kind in KINDS:
        if words & set(kind[1]):
            return kind
    return None


def convention(path: Path | None) -> tuple[str, str]:
    if path is not None and path.suffix.lower() in Y_UP_SUFFIXES:
        return "y", f"{path.suffix.lower()} files usually are"
    return "z", "the usual for this file kind"


def flat_area(mesh: trimesh.Trimesh, axis: int) -> float:
    return float(mesh.area_faces[np.abs(mesh.face_normals[:, axis]) >= FLAT].sum())


def size_misfit(height: float, longest: float, widest_footprint: float, kind) -> float:
    """0 when the size is plausible; else how far off it is (sum of log ratios outside the ranges)."""
    def off(v, lo, hi):
        return 0.0 if lo <= v <= hi else abs(np.log(max(v, 1e-9) / (lo if v < lo else hi)))
    if kind is None:
        top = 60.0 if widest_footprint >= 3 * height else 10.0
        return off(height, 0.2, top)
    return off(height, *kind[2]) + (off(longest, *kind[3]) if kind[3] else 0.0)


def dims(mesh: trimesh.Trimesh, R: np.ndarray) -> tuple[float, float, float]:
    ext = trimesh.bounds.corners(mesh.bounds) @ R[:3, :3].T
    e = ext.max(0) - ext.min(0)
    return float(e[2]), float(max(e[0], e[1], e[2])), float(max(e[0], e[1]))


def guess_up(mesh: trimesh.Trimesh, path: Path | None, name: str, rotation) -> tuple[str, str]:
    """(up axis, why): the file's convention unless the other of Y and Z faces `OTHER_UP` times
    more flat area for a kind whose largest flat areas face up (`OTHER_UP_UNNAMED` and the most of
    any axis for a mesh of no known kind), or only the other makes the named kind a plausible size."""
    usual, why = convention(path)
    other = "z" if usual == "y" else "y"
    axis = {"y": 1, "z": 2}
    a_usual, a_other = flat_area(mesh, axis[usual]), flat_area(mesh, axis[other])
    kind = kind_of(name)

    def fits(up):
        return min(size_misfit(*(np.array(dims(mesh, rotation(up))) * s), kind) for s, _ in UNITS) == 0.0
    largest = a_other >= flat_area(mesh, 0)
    if kind is None and a_other >= OTHER_UP_UNNAMED * max(a_usual, 1e-12) and largest:
        return other, f"its largest flat area faces +{other.upper()}, not +{usual.upper()} as {why}"
    if kind is not None and kind[4] and a_other >= OTHER_UP * max(a_usual, 1e-12) \
            and (fits(other) or not fits(usual)):
        return other, f"its largest flat area faces +{other.upper()}, not +{usual.upper()} as {why}"
    if kind is not None and not fits(usual) and fits(other) and a_other > a_usual:
        return other, f"only then is a {kind[0]} a {kind[0]}'s size"
    return usual, why


def guess_scale(mesh: trimesh.Trimesh, name: str) -> tuple[float, str]:
    """(factor to metres, why) for a mesh already turned +Z up."""
    kind = kind_of(name)
    h, longest, foot = dims(mesh, np.eye(4))
    misfit = [size_misfit(h * s, longest * s, foot * s, kind) for s, _ in UNITS]
    best = int(np.argmin(misfit))
    if misfit[best] == 0.0 or kind is None:
        s, unit = UNITS[best]
        if s == 1.0:
            return 1.0, "metres"
        what = f"a {kind[0]}" if kind else "a thing people use"
        return s, f"{h:.4g} units tall, read as {unit} (then {what} is {h * s:.2f} m tall): scaled by {s:g} to metres"
    # a model of a known kind at no unit's size: scaled to the kind's usual size
    lo, hi = kind[3] if kind[3] else kind[2]
    value = longest if kind[3] else h
    factor = float(np.sqrt(lo * hi) / value)
    what = "long" if kind[3] else "tall"
    if not REDUCED[0] <= factor <= REDUCED[1] or kind[0] == "room":
        return 1.0, (f"{value:.3g} units {what}: no unit makes it a {kind[0]}'s size ({lo:g}-{hi:g} m {what}); "
                     "kept as metres (give `scale: F`)")
    nice = round(factor * 2) / 2
    return nice, (f"{value:.3g} units {what}: no unit makes it a {kind[0]}'s size ({lo:g}-{hi:g} m {what}), "
                  f"so it is a model at reduced size: scaled by {nice:g} to that size")
