"""Batch runs of a suite: one task per sample on a local process pool or on Ray, every finished
sample written at once (atomically) under `OUT/samples/<id>/`, resumable.

The task (`evaluate_sample`) is one function for both backends: it optimises, runs the suite's
checks, saves the result folder in a private temporary folder and returns the sample record
and the files' bytes. The driver is the only writer of `OUT`, so Ray workers on other machines
need no shared file system, and a crash or Ctrl-C loses only the samples in flight.
"""

from __future__ import annotations

import json
import os
import queue
import shutil
import socket
import sys
import tempfile
import time
import traceback
import uuid
from pathlib import Path

from interact.errors import InteractError
from interact.eval.suite import Sample, Suite, load_suite

SAMPLE_FILE = "sample.json"
RECORD_VERSION = 1
NEAR_CONTACT = 0.01  # metres: interact's own "near contact" (the literature's contact score has no tolerance)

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
        files = sorted(root.rglob("*.py")) + sorted((root.parent / "configs").glob("*.yaml"))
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


# ---------------------------------------------------------------------------- the task
def evaluate_sample(sample: dict) -> dict:
    """Run one sample (a `Sample.to_dict()`); never raises for a failing sample: the error is
    in the record. Returns {"record": dict, "files": {name: bytes}}."""
    import torch

    torch.set_num_threads(1)
    t0 = time.perf_counter()
    warm = _CACHE["done"] > 0
    _CACHE["done"] += 1
    record = {k: sample[k] for k in ("id", "key", "prompt_index", "sample_index", "scene", "text", "seed", "tags")}
    record.update(version=RECORD_VERSION, status="ok", error=None, code=code_digest(),
                  worker={"host": socket.gethostname(), "pid": os.getpid(), "warm": warm})
    files = {}
    try:
        from interact import __version__
        from interact.optim.config import OptimConfig
        from interact.optim.run import load_body, optimise
        from interact.scene import Scene

        record["interact_version"] = __version__
        timings = {}
        t = time.perf_counter()
        body = _CACHE["bodies"].get(sample["body"])
        if body is None:
            body = _CACHE["bodies"][sample["body"]] = load_body(sample["body"])
        scene = _CACHE["scenes"].get(sample["scene"])
        if scene is None:
            scene = _CACHE["scenes"][sample["scene"]] = Scene.load(sample["scene"])
        timings["load"] = time.perf_counter() - t
        cfg = OptimConfig.from_dict(sample["config"])
        n_grids = len(scene.sdf_stats)
        result = optimise(sample["text"], scene, body=body, config=cfg, seed=sample["seed"])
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
        record["metrics"]["near_contact"] = float(np.any(sdf <= NEAR_CONTACT))
        record["metrics"]["min_sdf"] = float(sdf.min())
        record["verification"] = {"checks_passed": best["checks_passed"], "checks_total": best["checks_total"],
                                  "relations": best["relations"], "posecodes": best["posecodes"]}
        record["caption"] = result.caption
        record["warnings"] = list(result.warnings)
        record["intent"] = result.intent.to_dict()
        t = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="interact-eval-") as tmp:
            folder = result.save(Path(tmp) / "result")
            files = {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}
        timings["save"] = time.perf_counter() - t
        built = [g for g in scene.sdf_stats[n_grids:] if not g.get("cached")]
        timings["sdf_build"] = float(sum(g.get("seconds", 0.0) for g in built))   # first use on this machine
        timings["optimise"] = float(result.timings.get("total", 0.0))
        timings["preview"] = float(result.timings.get("preview", 0.0))
        record["timings"] = timings
    except Exception as exc:  # recorded, the run goes on
        record.update(status="error", error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc())
        files = {}
    record["passed"] = sample_passed(record)
    record.setdefault("timings", {})["sample"] = time.perf_counter() - t0
    record["timings"] = {k: round(float(v), 4) for k, v in record["timings"].items()}
    return {"record": record, "files": files}


def _run_checks(checks: list, result) -> list[dict]:
    if not checks:
        return []
    from interact.eval.checks import run_checks

    return [{**{k: _jsonable(v) for k, v in c.items()}, "spec": _jsonable(spec)}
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


def _jsonable(x):
    import numpy as np

    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if x is None or isinstance(x, (bool, int, float, str)):
        return x
    return str(x)


# ---------------------------------------------------------------------------- the output folder
def write_sample(samples_dir: Path, record: dict, files: dict) -> Path:
    """Write `samples_dir/<id>/` (the result files and sample.json) atomically: into a hidden
    temporary folder first, renamed into place when complete."""
    final = samples_dir / record["id"]
    tmp = samples_dir / f".{record['id']}.tmp-{uuid.uuid4().hex[:8]}"
    tmp.mkdir(parents=True)
    try:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        with open(tmp / SAMPLE_FILE, "w") as f:
            json.dump(record, f, indent=2, default=str)
            f.flush()
            os.fsync(f.fileno())
        if final.exists():
            old = samples_dir / f".{record['id']}.old-{uuid.uuid4().hex[:8]}"
            final.rename(old)
            tmp.rename(final)
            shutil.rmtree(old, ignore_errors=True)
        else:
            tmp.rename(final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final


def read_record(folder: Path) -> dict | None:
    """A finished sample's record, or None (absent or unreadable)."""
    try:
        return json.loads((folder / SAMPLE_FILE).read_text())
    except (OSError, ValueError):
        return None


def finished_records(out, samples: list[Sample], retry_failed: bool = False, match_key: bool = True) -> dict[str, dict]:
    """id -> record for the samples already finished under `out` with the same key (inputs; any
    key unless `match_key`); failed ones count as finished unless `retry_failed`."""
    sdir = Path(out) / "samples"
    done = {}
    for s in samples:
        rec = read_record(sdir / s.id)
        if rec and (rec.get("key") == s.key or not match_key) and (rec.get("status") == "ok" or not retry_failed):
            done[s.id] = rec
    return done


def _clean_partials(samples_dir: Path) -> int:
    """Remove the hidden temporaries a killed run left behind."""
    n = 0
    for p in samples_dir.glob(".*"):
        if p.is_dir() and (".tmp-" in p.name or ".old-" in p.name):
            shutil.rmtree(p, ignore_errors=True)
            n += 1
    return n


# ---------------------------------------------------------------------------- backends
def _worker_main(wid: int, tasks, results) -> None:
    """A local pool worker: Ctrl-C is the driver's business; exit when the driver goes away."""
    import multiprocessing as mp
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # on terminate, exit through Python so atexit handlers run (a private Xvfb server is stopped)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    import torch

    torch.set_num_threads(1)
    parent = mp.parent_process()
    while True:
        try:
            sample = tasks.get(timeout=1.0)
        except queue.Empty:
            if parent is not None and not parent.is_alive():
                return
            continue
        if sample is None:
            return
        results.put((wid, evaluate_sample(sample)))


class LocalPool:
    """`n` spawned worker processes, one sample each at a time; a worker that dies is replaced
    and its sample recorded as failed."""

    def __init__(self, n: int):
        import multiprocessing as mp

        self.ctx = mp.get_context("spawn")
        self.results = self.ctx.Queue()
        self.workers: dict[int, tuple] = {}   # wid -> (process, task queue)
        self.busy: dict[int, dict] = {}       # wid -> sample in flight
        self._next = 0
        for _ in range(n):
            self._spawn()

    def _spawn(self) -> None:
        wid, self._next = self._next, self._next + 1
        tasks = self.ctx.Queue()
        p = self.ctx.Process(target=_worker_main, args=(wid, tasks, self.results), daemon=True,
                             name=f"interact-eval-{wid}")
        p.start()
        self.workers[wid] = (p, tasks)

    def run(self, samples: list[dict]):
        """Yield each sample's task output as it finishes (any order)."""
        todo = list(reversed(samples))
        while todo or self.busy:
            for wid, (_, tasks) in list(self.workers.items()):
                if wid not in self.busy and todo:
                    self.busy[wid] = todo.pop()
                    tasks.put(self.busy[wid])
            try:
                wid, out = self.results.get(timeout=0.5)
            except queue.Empty:
                for wid, (p, _) in list(self.workers.items()):
                    if not p.is_alive():
                        del self.workers[wid]
                        sample = self.busy.pop(wid, None)
                        self._spawn()
                        if sample is not None:
                            yield _crashed(sample, f"worker process died (exit code {p.exitcode})")
                continue
            self.busy.pop(wid, None)
            yield out

    def close(self, force: bool = False) -> None:
        for p, tasks in self.workers.values():
            if force:
                p.terminate()
            else:
                tasks.put(None)
        for p, _ in self.workers.values():
            p.join(timeout=5 if not force else 2)
            if p.is_alive():
                p.kill()
                p.join(timeout=2)
        self.workers.clear()


def _crashed(sample: dict, message: str) -> dict:
    record = {k: sample[k] for k in ("id", "key", "prompt_index", "sample_index", "scene", "text", "seed", "tags")}
    record.update(version=RECORD_VERSION, status="error", error=message, passed=False, timings={})
    return {"record": record, "files": {}}


def _run_local(samples: list[dict], workers: int):
    if workers <= 0:  # in this process (debugging)
        for s in samples:
            yield evaluate_sample(s)
        return
    pool = LocalPool(min(workers, len(samples)))
    clean = False
    try:
        yield from pool.run(samples)
        clean = True
    finally:
        pool.close(force=not clean)


def _run_ray(samples: list[dict], workers: int, address: str | None):
    try:
        import ray
    except ImportError:
        raise InteractError("--backend ray needs the `ray` package: pip install 'interact[ray]' "
                            "(or use --backend local)") from None
    started = False
    if not ray.is_initialized():
        kwargs = dict(include_dashboard=False, log_to_driver=False, logging_level="ERROR")
        if address:
            ray.init(address=address, **kwargs)
        else:
            ray.init(num_cpus=max(1, workers), **kwargs)
        started = True
    task = ray.remote(num_cpus=1, max_retries=1)(evaluate_sample)
    pending = {task.remote(s): s for s in samples}
    try:
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            sample = pending.pop(ready[0])
            try:
                yield ray.get(ready[0])
            except ray.exceptions.RayError as exc:
                yield _crashed(sample, f"ray task failed: {type(exc).__name__}: {str(exc).splitlines()[0]}")
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()


# ---------------------------------------------------------------------------- the run
class _Progress:
    """A progress bar over samples with the running pass rate (plain lines when not a terminal)."""

    def __init__(self, total: int, done: list[dict], enabled: bool | None):
        self.total, self.records = total, list(done)
        self.tty = sys.stderr.isatty() if enabled is None else enabled
        self.quiet = enabled is False
        self.bar = None
        if self.tty and not self.quiet:
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=len(done), unit="sample", dynamic_ncols=True, file=sys.stderr)
            self.bar.set_postfix_str(self._rate())

    def _rate(self) -> str:
        n = len(self.records)
        ok = sum(bool(r.get("passed")) for r in self.records)
        err = sum(r.get("status") != "ok" for r in self.records)
        return f"pass {ok}/{n} ({100 * ok / max(n, 1):.0f}%)" + (f" errors {err}" if err else "")

    def update(self, record: dict) -> None:
        self.records.append(record)
        if self.bar is not None:
            self.bar.set_postfix_str(self._rate(), refresh=False)
            self.bar.update(1)
        elif not self.quiet:
            mark = "PASS" if record.get("passed") else ("ERROR" if record.get("status") != "ok" else "FAIL")
            t = record.get("timings", {}).get("sample")
            extra = f" ({record['error']})" if record.get("error") else ""
            print(f"[{len(self.records)}/{self.total}] {mark} {record['id']}"
                  + (f" {t:.1f}s" if t is not None else "") + f"  {self._rate()}{extra}", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def evaluate(suite, out, workers: int | None = None, backend: str = "local", address: str | None = None,
             limit: int | None = None, config=None, progress: bool | None = None, retry_failed: bool = False,
             run: bool = True, report: bool = True) -> dict:
    """Run `suite` (a Suite, name or path) into folder `out`, resuming what is finished there;
    write the report (report.md, results.csv, summary.json, grid.png). Returns the summary."""
    if backend not in ("local", "ray"):
        raise InteractError(f"unknown backend {backend!r}; use local or ray")
    suite = suite if isinstance(suite, Suite) else load_suite(suite)
    samples = suite.samples(limit, config)
    if run:
        suite.validate_scenes()
    if workers is None:
        workers = os.cpu_count() or 1
    out = Path(out)
    sdir = out / "samples"
    sdir.mkdir(parents=True, exist_ok=True)
    _clean_partials(sdir)
    done = finished_records(out, samples, retry_failed, match_key=run)   # a report-only run reports what is there
    todo = [s for s in samples if s.id not in done]
    t0 = time.perf_counter()
    info = {"suite": suite.name, "suite_path": suite.path, "suite_digest": suite.digest, "backend": backend,
            "workers": workers, "address": address, "samples": len(samples), "skipped": len(done),
            "to_run": len(todo) if run else 0, "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "config": samples[0].config if samples else None, "code": code_digest(), "git": git_revision()}
    if run:
        (out / "run.json").write_text(json.dumps(info, indent=2, default=str))
    elif (out / "run.json").is_file():
        info = {**json.loads((out / "run.json").read_text()), "report_only": True}
    if run and todo:
        if progress is not False:
            print(f"interact evaluate: {suite.name}: {len(samples)} samples, {len(done)} finished already, "
                  f"{len(todo)} to run on {backend} with {workers} worker(s)", file=sys.stderr, flush=True)
        bar = _Progress(len(samples), list(done.values()), progress)
        it = (_run_ray(_dicts(todo), workers, address) if backend == "ray"
              else _run_local(_dicts(todo), workers))
        try:
            for outp in it:
                rec = outp["record"]
                write_sample(sdir, rec, outp["files"])
                done[rec["id"]] = rec
                bar.update(rec)
        except KeyboardInterrupt:
            bar.close()
            it.close()
            print(f"interact evaluate: interrupted; {len(done)} of {len(samples)} samples are finished in "
                  f"{sdir}; rerun the same command to resume", file=sys.stderr, flush=True)
            raise
        finally:
            bar.close()
    wall = time.perf_counter() - t0
    if run:
        info.update(wall_s=wall, finished=len(done), ran=len(done) - info["skipped"],
                    ended=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
        (out / "run.json").write_text(json.dumps(info, indent=2, default=str))
        summary = {"samples": len(samples), "finished": len(done), "skipped": info["skipped"],
                   "ran": len(done) - info["skipped"], "wall_s": wall}
    else:
        summary = {"samples": len(samples), "finished": len(done), "skipped": len(done), "ran": 0, "wall_s": 0.0}
    if report:
        from interact.eval.report import write_report

        summary = write_report(out, suite, samples, done, run_info=info) | summary
    return summary


def _dicts(samples: list[Sample]) -> list[dict]:
    return [s.to_dict() for s in samples]
