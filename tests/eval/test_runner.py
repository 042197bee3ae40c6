"""The batch runner on a tiny suite (config fast, 3 candidates, 24 iterations: a few seconds a
sample): a run interrupted after its first sample resumes without redoing it; a failing prompt is
recorded and the run goes on; Ray with 2 local workers gives the same per-sample results."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from interact.errors import InteractError
from interact.eval.runner import evaluate, finished_records
from interact.eval.suite import load_suite, resolve_config, suite_names
from interact.viz.preview import draw_preview

REPO = Path(__file__).resolve().parents[2]
TINY = """\
name: tiny
description: two prompts and one nothing can satisfy
defaults: {config: {preset: fast, candidates: 3, iters: 24}, seed: 3, samples: 1}
prompts:
  - scene: bench
    text: sitting on the bench
    samples: 2
    checks:
      - {check: pelvis_above, part: bench.seat}
      - {check: non_collision, min: 0.95}
  - scene: empty_room
    text: raising both hands above the head
    checks:
      - {check: height, joint: [left_wrist, right_wrist], above_joint: head}
  - {scene: bench, text: "qwerty zxcvb"}
"""


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    path = tmp_path_factory.mktemp("suite") / "tiny.yaml"
    path.write_text(TINY)
    return path


def _finished(out: Path) -> list[Path]:
    return sorted(p for p in (out / "samples").glob("*/sample.json") if not p.parent.name.startswith("."))


def _default_sigint():
    """A shell that starts a job in the background makes it ignore SIGINT, and Python keeps an
    ignored SIGINT ignored: give the child the default so that Ctrl-C reaches it."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.fixture(scope="module")
def local_run(tiny, tmp_path_factory):
    """Run 1: `interact evaluate` in a subprocess (in-process samples), Ctrl-C (SIGINT to its process
    group) once the first sample is written. Run 2: the same suite again, on a worker pool."""
    out = tmp_path_factory.mktemp("local") / "run"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    log = open(out.parent / "run1.log", "w+")
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "interact", "evaluate", "--suite", str(tiny), "--out", str(out),
                             "--workers", "0"], cwd=REPO, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True, preexec_fn=_default_sigint)
    try:
        deadline = time.time() + 120
        while not _finished(out) and proc.poll() is None and time.time() < deadline:
            time.sleep(0.2)
        assert _finished(out), "the first run wrote no sample"
        first = _finished(out)[0]
        first_mtime = first.stat().st_mtime_ns
        os.killpg(proc.pid, signal.SIGINT)
        rc = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    print(f"run 1: {time.perf_counter() - t0:.1f} s")
    log.seek(0)
    text = log.read()
    interrupted = [p.parent.name for p in _finished(out)]
    # what a SIGKILL mid-write leaves behind: a hidden temporary folder, never taken as finished
    junk = out / "samples" / f".{load_suite(tiny).samples()[1].id}.tmp-deadbeef"
    junk.mkdir()
    (junk / "sample.json").write_text("{}")
    t0 = time.perf_counter()
    summary = evaluate(tiny, out, workers=1, progress=False, draw=draw_preview)   # a pool of one worker process
    print(f"run 2: {time.perf_counter() - t0:.1f} s")
    return dict(out=out, rc=rc, log=text, interrupted=interrupted, first=first, first_mtime=first_mtime,
                junk=junk, summary=summary)


def test_interrupt_then_resume(local_run, tiny):
    r = local_run
    assert r["rc"] == 130, r["log"]
    assert "interrupted" in r["log"] and "rerun the same command to resume" in r["log"]
    assert len(r["interrupted"]) == 1                      # Ctrl-C lost only the sample in flight
    s = r["summary"]
    assert s["skipped"] == 1 and s["ran"] == 3 and s["finished"] == 4 and not s["missing"]
    assert r["first"].stat().st_mtime_ns == r["first_mtime"]   # the finished sample was not redone
    assert not r["junk"].exists()                          # the killed run's temporary folder is gone
    ids = [smp.id for smp in load_suite(tiny).samples()]
    assert [p.parent.name for p in _finished(r["out"])] == sorted(ids)
    seeds = {json.loads((r["out"] / "samples" / i / "sample.json").read_text())["seed"] for i in ids[:2]}
    assert seeds == {3, 4}                                 # defaults.seed + sample index


def test_failure_is_recorded_and_the_run_goes_on(local_run):
    recs = {p.parent.name: json.loads(p.read_text()) for p in _finished(local_run["out"])}
    bad = [r for r in recs.values() if r["text"] == "qwerty zxcvb"]
    assert len(bad) == 1 and bad[0]["status"] == "error" and "InteractError" in bad[0]["error"]
    good = [r for r in recs.values() if r["status"] == "ok"]
    assert len(good) == 3
    for r in good:
        folder = local_run["out"] / "samples" / r["id"]
        for f in ("result.npz", "body.ply", "scene_with_body.ply", "report.json", "preview.png"):
            assert (folder / f).is_file(), f
        assert 0.0 <= r["metrics"]["non_collision"] <= 1.0
        assert [c["check"] for c in r["checks"]] and all({"check", "passed", "value", "detail"} <= set(c)
                                                          for c in r["checks"])
        assert r["passed"] == all(c["passed"] for c in r["checks"])
        assert r["timings"]["sample"] > 0 and r["caption"]


def test_report_files(local_run):
    out = local_run["out"]
    md = (out / "report.md").read_text()
    for want in ("## Overall", "## Per scene", "| bench |", "| empty_room |", "Zhang et al. 2020", "Hassan et al. 2021",
                 "Zhao et al. 2022", "Li et al. 2024", "SDF <= 0", "## Diversity", "qwerty zxcvb"):
        assert want in md, want
    rows = (out / "results.csv").read_text().splitlines()
    assert len(rows) == 1 + 4 and rows[0].startswith("id,scene,text")
    summary = json.loads((out / "summary.json").read_text())
    o = summary["overall"]
    assert o["samples"] == 4 and o["errors"] == 1
    assert o["pass_rate"] == pytest.approx(o["passed"] / 4)
    assert set(summary["scenes"]) == {"bench", "empty_room"}
    assert summary["diversity"]["samples"] == 3 and summary["diversity"]["k20"] is None
    from PIL import Image

    with Image.open(out / "grid.png") as im:
        assert im.width >= 3 * 500 and im.height > 150   # three prompt tiles in a row


def test_rerun_is_a_no_op_and_report_only(local_run, tiny):
    s = evaluate(tiny, local_run["out"], workers=2, progress=False)
    assert s["skipped"] == 4 and s["ran"] == 0
    cp = subprocess.run([sys.executable, "-m", "interact", "evaluate", "--suite", str(tiny), "--out",
                         str(local_run["out"]), "--report-only", "--quiet"], cwd=REPO, capture_output=True, text=True,
                        env=dict(os.environ, PYTHONPATH=str(REPO)))
    assert cp.returncode == 0, cp.stderr
    assert "4/4 samples finished" in cp.stdout and "pass rate" in cp.stdout


def test_changed_inputs_are_not_reused(local_run, tiny):
    suite = load_suite(tiny)
    same = finished_records(local_run["out"], suite.samples())
    assert len(same) == 4
    other = finished_records(local_run["out"], suite.samples(config={"preset": "fast", "candidates": 5}))
    assert other == {}
    assert len(finished_records(local_run["out"], suite.samples(), retry_failed=True)) == 3


def test_ray_matches_local(local_run, tiny, tmp_path_factory):
    pytest.importorskip("ray")
    out = tmp_path_factory.mktemp("ray") / "run"
    s = evaluate(tiny, out, workers=2, backend="ray", progress=False)
    assert s["ran"] == 4 and not s["missing"]
    for smp in load_suite(tiny).samples():
        a = json.loads((local_run["out"] / "samples" / smp.id / "sample.json").read_text())
        b = json.loads((out / "samples" / smp.id / "sample.json").read_text())
        assert a["status"] == b["status"] and a["passed"] == b["passed"]
        if a["status"] != "ok":
            continue
        assert a["metrics"] == b["metrics"]
        assert a["checks"] == b["checks"] and a["caption"] == b["caption"]
        with np.load(local_run["out"] / "samples" / smp.id / "result.npz") as za, \
                np.load(out / "samples" / smp.id / "result.npz") as zb:
            for k in ("body_pose", "transl", "global_orient", "vertices"):
                np.testing.assert_allclose(za[k], zb[k], atol=1e-6)
    pids = {json.loads(p.read_text())["worker"]["pid"] for p in _finished(out)}
    assert len(pids) >= 2                                  # two Ray workers shared the samples


# ---------------------------------------------------------------------------- suites (no optimisation)


def test_suite_errors(tmp_path):
    def load(text):
        p = tmp_path / "s.yaml"
        p.write_text(text)
        return load_suite(p)

    with pytest.raises(InteractError, match="unknown suite"):
        load_suite("no_such_suite")
    with pytest.raises(InteractError, match="non-empty `prompts:`"):
        load("defaults: {seed: 1}\n")
    with pytest.raises(InteractError, match=r"prompts\[0\].*unknown check 'levitates'"):
        load("prompts:\n  - {scene: bench, text: sit, checks: [{check: levitates}]}\n")
    with pytest.raises(InteractError, match=r"unknown key\(s\) sample"):
        load("prompts:\n  - {scene: bench, text: sit, sample: 3}\n")
    with pytest.raises(InteractError, match="same scene and text"):
        load("prompts:\n  - {scene: bench, text: sit}\n  - {scene: bench, text: sit}\n")
    with pytest.raises(InteractError, match="no part 'bench.saddle'"):
        load("prompts:\n  - {scene: bench, text: sit, checks: [{check: pelvis_above, part: bench.saddle}]}\n"
             ).validate_scenes()
    with pytest.raises(InteractError, match="unknown scene 'moon'"):
        load("prompts:\n  - {scene: moon, text: sit}\n").validate_scenes()


def test_config_resolution():
    cfg = resolve_config({"preset": "fast", "candidates": 4, "iters": 40})
    assert cfg.candidates == 4 and sum(s.iters for s in cfg.stages) == 40
    assert resolve_config("fast").candidates == resolve_config({"preset": "fast"}).candidates


@pytest.mark.parametrize("name", ["public", "full"])
def test_shipped_suites_are_valid(name):
    if name not in suite_names():
        pytest.skip(f"configs/suites/{name}.yaml not written yet")
    suite = load_suite(name)
    suite.validate_scenes()
    assert len({s.id for s in suite.samples()}) == len(suite.samples())
    if name == "full":
        from interact.scene.scene import builtin_names

        assert len(suite.prompts) >= 40
        assert {p.scene for p in suite.prompts} == set(builtin_names())
