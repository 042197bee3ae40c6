"""Batch runs of a suite: one task per sample (`task.evaluate_sample`) on a local process pool
or on Ray (`backends`), every finished sample written at once, atomically, under
`OUT/samples/<id>/` (`store`), resumable.

The driver is the only writer of `OUT`, so Ray workers on other machines need no shared file
system, and a crash or Ctrl-C loses only the samples in flight.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

from interact.errors import InteractError
from interact.eval.backends import run_local, run_ray
from interact.eval.store import clean_partials, finished_records, write_sample
from interact.eval.suite import Sample, Suite, load_suite
from interact.eval.task import code_digest, git_revision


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
             run: bool = True, report: bool = True, draw=None) -> dict:
    """Run `suite` (a Suite, name or path) into folder `out`, resuming what is finished there;
    write the report (report.md, results.csv, summary.json, grid.png). Returns the summary.
    `draw(result, folder)` draws each sample's pictures (e.g. `interact.viz.preview.draw_preview`;
    a module-level function, so workers can take it)."""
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
    try:
        sdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InteractError(f"cannot write {out}: {exc.strerror or exc}; choose a folder you can write",
                            arg="out") from None
    clean_partials(sdir)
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
        it = (run_ray(_dicts(todo), workers, address, draw) if backend == "ray"
              else run_local(_dicts(todo), workers, draw))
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
