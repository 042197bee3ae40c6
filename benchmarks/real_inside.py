"""Non-collision of a finished `real` suite run, measured by an inside test independent of the
scene SDF's: exact generalised winding numbers (libigl's `winding_number`, not the fast
approximation the SDF uses, and no flood fill), piece by piece, with every piece that is a room
shell (walk-in sized) left out. A body vertex is inside when |w| > 1/2 for some piece.

    .venv/bin/python benchmarks/real_inside.py RUN_DIR      (from `interact evaluate --suite real --out RUN_DIR`)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def independent_non_collision(scene, vertices) -> float:
    """Fraction of `vertices` (N,3) outside every object piece and above the floor."""
    import igl
    import numpy as np
    import trimesh

    from interact.scene.meshes import clean, pieces, walk_in

    inside = np.zeros(len(vertices), bool)
    floor = scene.floor_height
    if floor is not None:
        inside |= vertices[:, 2] < floor
    for o in scene.objects:
        if o.type == "floor":
            continue
        whole = clean(trimesh.util.concatenate(list(o.parts.values())))
        for piece in pieces(whole):
            if walk_in(piece) or len(piece.faces) < 4:
                continue
            lo, hi = piece.bounds
            near = np.flatnonzero(np.all((vertices >= lo) & (vertices <= hi), axis=1) & ~inside)
            if len(near) == 0:
                continue
            w = igl.winding_number(np.asarray(piece.vertices, np.float64), np.asarray(piece.faces, np.int64),
                                   np.asarray(vertices[near], np.float64))
            inside[near[np.abs(w) > 0.5]] = True
    return float(1.0 - inside.mean())


def main(argv=None) -> int:
    from interact.result import read_result

    run = Path((argv or sys.argv[1:])[0])
    rows = []
    for folder in sorted((run / "samples").iterdir()):
        if not (folder / "report.json").exists():
            continue
        r = read_result(folder)
        own = json.loads((folder / "report.json").read_text()).get("metrics", {}).get("non_collision")
        rows.append((folder.name, independent_non_collision(r.scene, r.vertices), own))
    for name, nc, own in rows:
        print(f"{nc:6.3f}  (scene SDF: {own if own is None else round(own, 3)})  {name}")
    if rows:
        print(f"lowest independent non-collision {min(r[1] for r in rows):.3f} over {len(rows)} samples (goal >= 0.95)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
