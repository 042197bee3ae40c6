"""One sample of a motion suite: animate the prompt, run the suite's motion checks, measure the
motion metrics, and return what the evaluation record and the sample folder hold.
`interact.eval.task.evaluate_sample` calls this for suites with `kind: motion`."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

# the record's motion metrics (flat numbers, averaged over samples by the report)
METRICS = ("steps_holding", "planted_skating_cm_s", "foot_skating_cm_s", "penetration_max_m",
           "penetration_mean_m", "jerk_m_s3")


def run_motion_sample(sample: dict, body=None, scene=None, draw=None) -> tuple[dict, dict]:
    """(record fields, files) for a sample dict (scene, text, seed, config, checks)."""
    from interact.motion.animate import animate
    from interact.motion.checks import run_motion_checks

    t0 = time.perf_counter()
    cfg = sample.get("config") or {}
    from interact.optim.config import OptimConfig

    motion = animate(sample["text"], scene or sample["scene"], body=body or sample.get("body"),
                     seed=sample.get("seed", 0), config=OptimConfig.from_dict(cfg) if cfg else None,
                     iters=sample.get("motion_iters"))
    checks = run_motion_checks(sample.get("checks") or [], motion)
    fields = {
        "checks": [dict(c, spec=spec) for spec, c in zip(sample.get("checks") or [], checks)],
        "metrics": {k: motion.metrics.get(k) for k in METRICS},
        "verification": {"checks_passed": sum(s["holds"] for s in motion.step_reports),
                         "checks_total": len(motion.step_reports),
                         "steps": [{k: s[k] for k in ("text", "verb", "holds")} for s in motion.step_reports]},
        "caption": " / ".join(s["text"] for s in motion.step_reports),
        "warnings": list(motion.warnings),
        "intent": {"steps": [s.to_dict() for s in motion.steps]},
        "timings_optimise": {k: round(float(v), 4) for k, v in motion.timings.items()},
    }
    with tempfile.TemporaryDirectory(prefix="interact-motion-") as tmp:
        folder = Path(tmp)
        motion.write(folder)
        if draw is not None:
            draw(motion, folder)
        files = {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}
    fields["timings"] = {"optimise": float(motion.timings.get("total", 0.0)),
                         "motion_total": time.perf_counter() - t0}
    return fields, files
