"""Verification, not trust in the score: every candidate's contacts, collisions and requested
posecodes are measured on the full mesh, and candidates that satisfy more of them rank first."""

from __future__ import annotations

import numpy as np
import torch

from interact import measure
from interact import tolerances as tol
from interact.body.self_contact import surface_gap
from interact.result import rank


def verify_candidates(problem, verts: torch.Tensor, joints: torch.Tensor, terms: dict, total: torch.Tensor) -> list[dict]:
    """One row per candidate: metrics, each relation's distance and whether it holds, each
    requested posecode and whether it holds, and the objective terms."""
    with torch.no_grad():
        d_scene = problem.scene_grid(verts).cpu().numpy()
        self_overlap = problem.self_contact.overlap(joints).amax(1).cpu().numpy()   # (B,) metres
        pieces, option_of = {}, {}
        for t in problem.targets:   # one target per side; a side in pieces where every piece must touch
            key = (t.relation.body_part, t.relation.object_part, t.relation.kind)
            pieces.setdefault(key, []).extend(t.grid(verts[:, torch.as_tensor(ids, device=verts.device)]).cpu().numpy()
                                              for ids in (t.groups or [t.vertex_ids]))
            if t.alternative is not None:
                option_of[key] = t.alternative
        rel_dist = {key: measure.relation_distance(*p) for key, p in pieces.items()}
        chosen = _chosen_options(rel_dist, option_of)
        touch_dist = [(t, surface_gap(verts, t.ids, t.surface_ids).cpu().numpy()) for t in problem.touches]
    rows = []
    for b in range(verts.shape[0]):
        relations = [{"body_part": k[0], "object_part": k[1], "kind": k[2], "distance": round(float(v[b]), 4),
                      "holds": bool(v[b] <= tol.CONTACT)} for k, v in rel_dist.items()
                     if k not in option_of or chosen[option_of[k][0]][b] == option_of[k][1]]
        posecodes = problem.text.check(joints, index=b) if problem.text is not None else []
        touches = [{"body_part": t.contact.body_part, "surface": t.contact.surface, "apart": t.contact.apart,
                    "distance": round(float(d[b]), 4), "holds": bool(touch_holds(float(d[b]), t.contact.apart))}
                   for t, d in touch_dist]
        nc = measure.non_collision(d_scene[b])
        pen = measure.penetration(d_scene[b])
        rows.append({
            "candidate": b,
            "total": float(total[b]),
            "terms": {k: float(v[b]) for k, v in terms.items()},
            "non_collision": nc,
            "contact": measure.contact(d_scene[b]),
            "penetration_max": pen["max"],
            "penetration_mean": pen["mean"],
            "self_penetration": round(float(self_overlap[b]), 4),
            "requested_contact_accuracy": measure.requested_contact_accuracy([r["distance"] for r in relations]),
            "relations": relations,
            "posecodes": posecodes,
            "self_contacts": touches,
            "checks_passed": sum(r["holds"] for r in relations) + sum(p["holds"] for p in posecodes)
            + sum(t["holds"] for t in touches) + int(nc >= tol.NON_COLLISION_MIN),
            "checks_total": len(relations) + len(posecodes) + len(touches) + 1,
        })
    return rows


def _chosen_options(rel_dist: dict, option_of: dict) -> dict:
    """group -> (B,) the option each candidate meets best (the smallest of its farthest relation)."""
    worst = {}
    for key, (group, option) in option_of.items():
        per = worst.setdefault(group, {})
        per[option] = np.maximum(per.get(option, rel_dist[key]), rel_dist[key])
    return {g: np.array(list(per))[np.argmin(np.stack(list(per.values())), 0)] for g, per in worst.items()}


def touch_holds(distance: float, apart: bool) -> bool:
    """A self-contact holds within the contact tolerance; parts kept apart, beyond `tolerances.APART`."""
    return distance > tol.APART if apart else distance <= tol.CONTACT


def rank_candidates(rows: list[dict]) -> list[int]:
    """Indices best first (`interact.result.rank`: more verified checks, then lower objective)."""
    return rank([r["checks_passed"] for r in rows], [r["total"] for r in rows])


def diverse_top_k(order: list[int], params: dict, k: int, min_transl: float = 0.15, min_pose: float = 0.6) -> list[int]:
    """Greedy top-k in rank order, skipping candidates too close (in placement and pose) to one taken."""
    chosen = []
    transl = params["transl"].cpu().numpy()
    pose = params["body_pose"].cpu().numpy()
    for i in order:
        if len(chosen) == k:
            break
        if all(np.linalg.norm(transl[i] - transl[j]) > min_transl or np.linalg.norm(pose[i] - pose[j]) > min_pose
               for j in chosen):
            chosen.append(i)
    for i in order:  # fill up if diversity left too few
        if len(chosen) == k:
            break
        if i not in chosen:
            chosen.append(i)
    return chosen
