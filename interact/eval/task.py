"""One evaluation task: optimise a sample, run the suite's checks, and return the record with the
result folder's files as bytes. The same function runs in a local worker or a Ray task."""

from __future__ import annotations

import json
import os
import socket
import tempfile
import time
import traceback
from pathlib import Path

from interact import tolerances
from interact.io import jsonable

RECORD_VERSION = 1

# per-process caches: a worker loads each body model and scene once
_CACHE: dict = {"bodies": {}, "scenes": {}, "done": 0}


def code_digest() -> str:
    """A short hash of the interact package's Python sources and configs: which code made a sample
    (a resumed run may mix samples from older code; the report says so)."""
    if "code" not in _CACHE:
        import hashlib

        import interact

        root = Path(interact.__file__).resolve().parent
        h = hashlib.sha256()
        files = sorted(root.rglob("*.py")) + sorted(interact.CONFIG_DIR.glob("*.yaml"))
        for f in files:
            try:
                h.update(str(f.relative_to(root.parent)).encode())
                h.update(f.read_bytes())
            except (OSError, ValueError):
                continue
        _CACHE["code"] = h.hexdigest()[:12]
    return _CACHE["code"]


def git_revision() -> str | None:
    """`<commit>[+dirty]` of the checkout interact runs from, or None outside a git checkout."""
    import subprocess

    import interact

    root = Path(interact.__file__).resolve().parents[1]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=5)
        if head.returncode != 0:
            return None
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5)
        return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return None


def evaluate_sample(sample: dict, draw=None) -> dict:
    """Run one sample (a `Sample.to_dict()`); never raises for a failing sample: the error is
    in the record. Returns {"record": dict, "files": {name: bytes}}. `draw(result, folder)` adds
    the result folder's pictures (`Result.save`'s hook). A motion suite's sample (`kind: motion`)
    runs `interact animate` instead (`interact.motion.evaluate`)."""
    if sample.get("kind") == "motion":
        return _task(sample, _motion_work, kind="motion")
    return _task(sample, lambda s, record: _pose_work(s, record, draw))


def _task(sample: dict, work, kind: str | None = None) -> dict:
    """The record around one sample's `work(sample, record) -> files`: its identity, the worker,
    the status (an exception is recorded, not raised), whether it passed and its timings."""
    import torch

    torch.set_num_threads(1)
    t0 = time.perf_counter()
    warm = _CACHE["done"] > 0
    _CACHE["done"] += 1
    record = {k: sample[k] for k in ("id", "key", "prompt_index", "sample_index", "scene", "text", "seed", "tags")}
    record.update(version=RECORD_VERSION, status="ok", error=None, code=code_digest(),
                  worker={"host": socket.gethostname(), "pid": os.getpid(), "warm": warm})
    if kind is not None:
        record["kind"] = kind
    try:
        from interact import __version__

        record["interact_version"] = __version__
        files = work(sample, record)
    except Exception as exc:  # recorded, the run goes on
        record.update(status="error", error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc())
        files = {}
    record["passed"] = sample_passed(record)
    record.setdefault("timings", {})["sample"] = time.perf_counter() - t0
    record["timings"] = {k: round(float(v), 4) for k, v in record["timings"].items()}
    return {"record": record, "files": files}


def _pose_work(sample: dict, record: dict, draw) -> dict:
    """Optimise, run the suite's checks and the physics check; fill `record`; the result files."""
    from interact.optim.config import OptimConfig
    from interact.optim.run import optimise

    timings = {}
    t = time.perf_counter()
    body, scene = _inputs(sample)
    timings["load"] = time.perf_counter() - t
    cfg = OptimConfig.from_dict(sample["config"])
    n_grids = len(scene.sdf_stats)
    result = optimise(sample["text"], scene, body=body, config=cfg, seed=sample["seed"])
    t = time.perf_counter()
    from interact.physics.stability import evaluate_physics

    physics = evaluate_physics(result, rerank_first=cfg.physics)   # --physics re-ranks the result first
    timings["physics"] = time.perf_counter() - t
    record["timings_optimise"] = {k: round(float(v), 4) for k, v in result.timings.items()}
    t = time.perf_counter()
    record["checks"] = _run_checks(sample["checks"], result)
    timings["checks"] = time.perf_counter() - t
    best = result.best
    record["metrics"] = {k: _num(best.get(k)) for k in ("non_collision", "contact", "penetration_max",
                                                        "penetration_mean", "self_penetration",
                                                        "requested_contact_accuracy",
                                                        "text_score")}
    import numpy as np

    sdf = np.asarray(scene.sdf(result.vertices))
    record["metrics"]["near_contact"] = float(np.any(sdf <= tolerances.NEAR_CONTACT))
    record["metrics"]["min_sdf"] = float(sdf.min())
    record["metrics"].update(physics.pop("metrics"))
    record["physics"] = physics
    record["verification"] = {"checks_passed": best["checks_passed"], "checks_total": best["checks_total"],
                              "relations": best["relations"], "posecodes": best["posecodes"]}
    record["caption"] = result.caption
    record["warnings"] = list(result.warnings)
    record["intent"] = result.intent.to_dict()
    t = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="interact-eval-") as tmp:
        folder = result.save(Path(tmp) / "result", draw=draw)
        files = {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}
    timings["save"] = time.perf_counter() - t
    built = [g for g in scene.sdf_stats[n_grids:] if not g.get("cached")]
    timings["sdf_build"] = float(sum(g.get("seconds", 0.0) for g in built))   # first use on this machine
    timings["optimise"] = float(result.timings.get("total", 0.0))
    timings["preview"] = float(result.timings.get("preview", 0.0))
    record["timings"] = timings
    return files


def _motion_work(sample: dict, record: dict) -> dict:
    from interact.motion.evaluate import run_motion_sample

    body, scene = _inputs(sample)
    fields, files = run_motion_sample(sample, body=body, scene=scene)
    record.update(fields)
    return files


def _run_checks(checks: list, result) -> list[dict]:
    if not checks:
        return []
    from interact.eval.checks import run_checks

    return [{**{k: jsonable(v) for k, v in c.items()}, "spec": jsonable(spec)}
            for spec, c in zip(checks, run_checks(checks, result))]


def sample_passed(record: dict) -> bool:
    """A sample passes when it ran and every suite check passed; a prompt without suite checks
    passes when the optimiser's own verification (requested relations, posecodes, non-collision
    bar) holds in full."""
    if record.get("status") != "ok":
        return False
    if record.get("checks"):
        return all(bool(c.get("passed")) for c in record["checks"])
    v = record.get("verification") or {}
    return v.get("checks_total", 0) > 0 and v.get("checks_passed") == v.get("checks_total")


def _num(x):
    return None if x is None else float(x)


def _inputs(sample: dict):
    """The sample's body model and scene (placed as the suite says), each loaded once per process."""
    from interact.body import BodyModel
    from interact.scene import Scene

    body = _CACHE["bodies"].get(sample["body"])
    if body is None:
        body = _CACHE["bodies"][sample["body"]] = BodyModel.load(sample["body"])
    placement = sample.get("placement") or {}
    where = (sample["scene"], json.dumps(placement, sort_keys=True))
    scene = _CACHE["scenes"].get(where)
    if scene is None:
        scene = _CACHE["scenes"][where] = Scene.load(sample["scene"], **placement)
    return body, scene


def crashed(sample: dict, message: str) -> dict:
    record = {k: sample[k] for k in ("id", "key", "prompt_index", "sample_index", "scene", "text", "seed", "tags")}
    record.update(version=RECORD_VERSION, status="error", error=message, passed=False, timings={})
    return {"record": record, "files": {}}
