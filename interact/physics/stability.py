"""The physics check applied to optimiser results: per-sample figures for `interact evaluate`, their
aggregate, and re-ranking a result's candidates so the top one stays put (`--physics`).

Definitions (as the evaluation report states them):
- **physical stability**: the fraction of samples whose body, holding its pose under gravity for 2 s,
  moves its root (pelvis) less than 5 cm and does not fall (see `interact.physics.simulate`);
- **mean displacement**: the root's displacement after 2 s, averaged over samples (m);
- **support share**: the vertical contact force on the object parts the prompt names, as a share of
  the body's weight, averaged over the last 0.5 s and over samples whose prompt names a part.
"""

from __future__ import annotations

import numpy as np

from interact.physics.simulate import Settings, Simulation, simulate


def relations_of(result, i: int | None = None) -> list[dict]:
    """The prompt's relations (body_part, object_part, kind) of an optimiser `Result`'s row `i`
    (the best when None), or of a result read back (`interact.result.ResultFolder`)."""
    rows = getattr(result, "rows", None)
    if rows and "relations" in rows[0]:
        row = rows[0] if i is None else next(r for r in rows if r.get("candidate") == i)
        return [{k: r[k] for k in ("body_part", "object_part", "kind")} for r in row["relations"]]
    return list(getattr(result, "relations", []) or [])


def simulate_result(result, candidate: int | None = None, settings: Settings | None = None,
                    progress=None) -> Simulation:
    """Simulate an optimiser `Result`'s best body, or candidate `candidate`."""
    params = result.params if candidate is None else {k: v[candidate:candidate + 1] for k, v in result.candidates.items()}
    return simulate(result.body, params, result.scene, relations_of(result, candidate), settings, progress)


def sample_metrics(report: dict | None) -> dict:
    """One sample's physics figures for the evaluation (None where the simulation did not run)."""
    if not report:
        return {"physical_stability": None, "root_displacement": None, "support_share": None}
    return {"physical_stability": float(bool(report["stable"])), "root_displacement": report["root_displacement_m"],
            "support_share": report.get("support_share")}


def stability_metrics(reports) -> dict:
    """Aggregate simulation reports (a list of `simulation.json` dicts; None for a sample that did
    not run): physical stability, mean displacement, mean support share, fall rate, count."""
    ran = [r for r in reports if r]

    def mean(xs):
        xs = [x for x in xs if x is not None]
        return float(np.mean(xs)) if xs else None

    return {"samples": len(ran),
            "physical_stability": mean([float(r["stable"]) for r in ran]),
            "fell": mean([float(r["fell"]) for r in ran]),
            "mean_displacement_m": mean([r["root_displacement_m"] for r in ran]),
            "support_share": mean([r.get("support_share") for r in ran])}


def rerank(result, settings: Settings | None = None, progress=None) -> dict:
    """Re-rank an optimiser `Result` in place so that, among the candidates that pass the most
    verified checks, one that stays put comes first (checks first, then stability, then the
    objective). Candidates are simulated best first until one is stable. Returns what was done
    (each simulated candidate's verdict, the chosen one, its `Simulation`)."""
    import torch

    from interact.optim.verify import diverse_top_k

    top = result.rows[0]["checks_passed"]
    tried, chosen = [], None
    for row in result.rows:
        if row["checks_passed"] < top:
            break
        sim = simulate_result(result, row["candidate"], settings, progress)
        tried.append({"candidate": row["candidate"], "stable": sim.report["stable"], "fell": sim.report["fell"],
                      "root_displacement_m": sim.report["root_displacement_m"], "simulation": sim})
        if sim.stable:
            chosen = tried[-1]
            break
    if chosen is None:   # none stays: the one that moves least
        chosen = min(tried, key=lambda t: (t["fell"], t["root_displacement_m"]))
    before = result.rows[0]["candidate"]
    best = chosen["candidate"]
    if best != before:
        result.rows.sort(key=lambda r: r["candidate"] != best)   # stable sort: the rest keep their order
        c = result.candidates
        result.params = {k: v[best:best + 1] for k, v in c.items()}
        body = result.body.to("cpu")
        with torch.no_grad():
            out = body(**{k: torch.as_tensor(v) for k, v in result.params.items()})
        result.vertices, result.joints = out.vertices[0].numpy(), out.joints[0].numpy()
        order = [r["candidate"] for r in result.rows]
        result.top_k = diverse_top_k(order, {k: torch.as_tensor(c[k]) for k in ("transl", "body_pose")},
                                     len(result.top_k))
        from interact.text.pose.captioner import caption_body

        result.caption = caption_body(body, out.joints[0], out.vertices[0])
    return {"before": before, "after": best, "changed": best != before, "stable": chosen["stable"],
            "simulation": chosen["simulation"],
            "tried": [{k: v for k, v in t.items() if k != "simulation"} for t in tried]}


def physics_stage(result, draw=None):
    """Re-rank `result` by stability (`rerank`, as `interact optimise --physics`). Returns a
    `draw(result, folder)` for `Result.save` that also writes the chosen body's simulation.json
    and simulation.npz (after `draw`'s own pictures, when given), and one line saying what changed."""
    import time

    t0 = time.perf_counter()
    info = rerank(result)
    sim = info.pop("simulation")
    sim.report["rerank"] = info
    sim.report["timings"]["rerank"] = round(time.perf_counter() - t0, 3)
    verdict = "stays put" if info["stable"] else "moves (no candidate with as many checks stays put)"
    change = f"candidate {info['after']} replaces {info['before']}" if info["changed"] else f"candidate {info['after']} kept"
    line = (f"{change}: {verdict}, root moved {100 * sim.report['root_displacement_m']:.1f} cm "
            f"({len(info['tried'])} simulated, {time.perf_counter() - t0:.1f} s)")

    def draw_all(res, folder) -> None:
        if draw is not None:
            draw(res, folder)
        sim.save_npz(folder / "simulation.npz", res.body)
        sim.save_report(folder / "simulation.json")

    return draw_all, line


COMPACT = ("stable", "fell", "moved", "root_displacement_m", "root_rotation_deg", "pelvis_drop_m", "head_drop_m",
           "support_share", "support_margin_m", "loads", "peak_penetration_m", "strained_joints", "timings")


def evaluate_physics(result, rerank_first: bool = False, settings: Settings | None = None) -> dict:
    """What `interact evaluate` records per sample: `metrics` (see `sample_metrics`), a compact
    `report`, and with `rerank_first` the re-ranking done first (`rerank`). A simulation error is
    recorded (`error`), never raised: the sample's geometric figures still count."""
    try:
        if rerank_first:
            info = rerank(result, settings)
            sim = info.pop("simulation")
        else:
            info, sim = None, simulate_result(result, settings=settings)
    except Exception as exc:   # recorded; the evaluation goes on
        return {"metrics": sample_metrics(None), "error": f"{type(exc).__name__}: {exc}"}
    return {"metrics": sample_metrics(sim.report), "report": {k: sim.report.get(k) for k in COMPACT},
            "rerank": info}
