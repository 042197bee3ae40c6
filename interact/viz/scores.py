"""What the viewer says about a candidate: its scores measured on the posed mesh (the metrics'
definitions), one console line and a window title."""

from __future__ import annotations

import numpy as np

from interact import measure, tolerances
from interact.result import ResultFolder

CONTACT_RADIUS = tolerances.CONTACT   # metres: vertices this near an object show as contacts


def candidate_scores(data: ResultFolder, i: int, vertices: np.ndarray, sdf: np.ndarray | None = None) -> dict:
    """Scores of candidate `i` measured on its posed vertices (the metrics' definitions), plus the
    optimiser's saved total and checks. `sdf`: the scene SDF at `vertices`, if already known."""
    d = data.scene.sdf(vertices) if sdf is None else sdf
    pen = measure.penetration(d)
    names = set(data.scene.part_names())
    rels = []
    for r in data.relations:
        if r["object_part"] not in names:
            continue
        dist = measure.relation_distance_sided(data.scene, data.body.parts, vertices, r["body_part"], r["object_part"])
        rels.append({**r, "distance": dist, "holds": dist <= tolerances.CONTACT})
    return {
        "candidate": i,
        "rank": data.order.index(i) + 1,
        "count": data.count,
        "total": None if data.totals is None else float(data.totals[i]),
        "checks_passed": None if data.checks_passed is None else int(data.checks_passed[i]),
        "non_collision": measure.non_collision(d),
        "penetration_max": pen["max"],
        "contact_vertices": int((d <= CONTACT_RADIUS).sum()),
        "relations": rels,
    }


def format_scores(s: dict) -> str:
    """One console line for a candidate's scores."""
    head = f"candidate {s['candidate']}  rank {s['rank']}/{s['count']}"
    if s["total"] is not None:
        head += f"  total {s['total']:.3f}"
    if s["checks_passed"] is not None:
        head += f"  checks {s['checks_passed']}"
    head += f"  non-collision {s['non_collision']:.3f}  max penetration {100 * s['penetration_max']:.1f} cm"
    rels = "  ".join(f"{r['body_part']}->{r['object_part']} {100 * r['distance']:.1f} cm "
                     f"{'ok' if r['holds'] else 'MISS'}" for r in s["relations"])
    return head + ("  |  " + rels if rels else "")


def format_title(s: dict, prompt: str) -> str:
    bits = [f"candidate {s['candidate']} ({s['rank']}/{s['count']})"]
    if s["total"] is not None:
        bits.append(f"total {s['total']:.3f}")
    if s["relations"]:
        bits.append(f"contacts {sum(r['holds'] for r in s['relations'])}/{len(s['relations'])}")
    bits.append(f"non-collision {s['non_collision']:.3f}")
    bits.append(f"pen {100 * s['penetration_max']:.1f} cm")
    return "interact view - " + (f"{prompt} - " if prompt else "") + " | ".join(bits)


def self_touching(data: ResultFolder, vertices: np.ndarray) -> np.ndarray:
    """(V,) bool: the body vertices of the prompt's body-to-body contacts (a hand on the forehead)
    that lie within `CONTACT_RADIUS` of the other surface, on the posed `vertices`."""
    from interact.body.parts_vocab import sided
    from interact.body.self_contact import surface, touching

    mask = np.zeros(len(vertices), bool)
    parts = data.body.parts
    for c in data.self_contacts:
        if c.get("apart"):
            continue
        b = surface(data.body, c["surface"])
        for side in sided(c["body_part"]):
            a = np.asarray(parts.get(side, []))
            if not len(a) or not len(b):
                continue
            near_a, near_b = touching(vertices, a, b, CONTACT_RADIUS)
            mask[near_a] = True
            mask[near_b] = True
    return mask
