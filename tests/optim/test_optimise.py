"""The optimiser end to end on real scenes and the open default body (fast preset, few candidates)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.errors import InteractError
from interact.optim.config import OptimConfig
from interact.optim.run import optimise
from interact.result import RESULT_FILES
from interact.viz.preview import draw_preview

FAST = dict(config="default", candidates=6)


@pytest.fixture(scope="module")
def bench_result():
    return optimise("sitting on the bench", "bench", seed=1, **FAST)


def test_sitting_on_the_bench_is_verified(bench_result):
    best = bench_result.best
    rel = {(r["body_part"], r["object_part"]): r for r in best["relations"]}
    assert rel[("buttocks", "bench.seat")]["holds"], rel
    assert rel[("soles", "floor.surface")]["holds"], rel      # implied: seated feet rest on the floor
    assert best["non_collision"] >= 0.98
    pelvis = bench_result.joints[0]
    seat = bench_result.scene.part_mesh("bench.seat").bounds
    assert seat[1, 2] < pelvis[2] < seat[1, 2] + 0.3            # pelvis above the seat top
    assert np.all(pelvis[:2] > seat[0, :2] - 0.05) and np.all(pelvis[:2] < seat[1, :2] + 0.05)


def test_saved_params_reproduce_the_world_vertices(bench_result, tmp_path):
    out = bench_result.save(tmp_path / "r", draw=draw_preview)
    assert sorted(p.name for p in out.iterdir()) == sorted(RESULT_FILES)
    data = np.load(out / "result.npz")
    body = BodyModel.default()
    params = {k: torch.as_tensor(data[k]) for k in ("betas", "global_orient", "body_pose", "left_hand_pose",
                                                     "right_hand_pose", "transl")}
    verts = body(**params).vertices[0].numpy()
    np.testing.assert_allclose(verts, data["vertices"], atol=1e-4)
    assert data["candidates_body_pose"].shape[1] == 63 and len(data["candidates_body_pose"]) >= 1
    report = json.loads((out / "report.json").read_text())
    for key in ("prompt", "intent", "metrics", "checks", "stages", "timings", "caption", "scene", "body"):
        assert key in report
    assert report["scene"]["id"] == bench_result.scene.id
    assert {"non_collision", "contact", "requested_contact_accuracy", "penetration_max"} <= set(report["metrics"])


def test_existing_results_are_never_overwritten_silently(bench_result, tmp_path):
    out = bench_result.save(tmp_path / "r")
    marker = out / "result.npz"
    before = marker.stat().st_mtime_ns
    with pytest.raises(InteractError, match="already exists"):
        bench_result.save(out)
    assert marker.stat().st_mtime_ns == before
    bench_result.save(out, overwrite=True)
    assert not list(tmp_path.glob(".r.*"))  # no temporary folders left behind


def test_deterministic_for_a_seed():
    cfg = OptimConfig.load("fast")
    for s in cfg.stages:
        s.iters = 5
    a = optimise("sitting on the bench", "bench", config=cfg, candidates=2, seed=3)
    b = optimise("sitting on the bench", "bench", config=cfg, candidates=2, seed=3)
    np.testing.assert_array_equal(a.params["body_pose"], b.params["body_pose"])


@pytest.mark.parametrize("args,pattern", [
    (["--text", "", "--scene", "bench"], "prompt is empty"),
    (["--text", "sitting", "--scene", "no_such_scene"], "no_such_scene"),
    (["--text", "sitting", "--scene", "bench", "--body", "/nonexistent/model.npz"], "not found"),
    (["--text", "qwerty zxcvb on the horse", "--scene", "bench"], "can satisfy"),
    (["--text", "sitting", "--scene", "bench", "--iters", "-5"], "--iters must be at least 1"),
    (["--text", "sitting", "--scene", "bench", "--candidates", "0"], "--candidates must be at least 1"),
    (["--text", "sitting", "--scene", "bench", "--top-k", "0"], "--top-k must be at least 1"),
    (["--text", "sitting", "--scene", "bench", "--out", "/proc/interact-out"], "cannot write"),
])
def test_cli_bad_input(tmp_path, args, pattern, capsys):
    from interact.cli import main

    out = Path(args[args.index("--out") + 1]) if "--out" in args else tmp_path / "out"
    args = args if "--out" in args else [*args, "--out", str(out)]
    assert main(["optimise", *args, "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("interact: error") and pattern in lines[0], lines
    assert not out.exists()


def test_a_named_object_the_scene_lacks_stays_a_failed_check(tmp_path, capsys):
    """ "riding a horse" on a bench: a result is written, the horse is a failed check in the report,
    and the exit status (3, not 2 for bad input) says the result does not do what was asked."""
    import json

    from interact.cli import main
    from interact.cli.optimise import UNMET_STATUS

    out = tmp_path / "horse"
    rc = main(["optimise", "--text", "riding a horse", "--scene", "bench", "--out", str(out), "--config", "fast",
               "--iters", "10", "--candidates", "2", "--no-picture", "--quiet"])
    assert rc == UNMET_STATUS == 3
    report = json.loads((out / "report.json").read_text())
    unmet = report["checks"]["unmet"]
    assert [u["named"] for u in unmet] == ["horse"] and not unmet[0]["holds"]
    assert report["checks"]["passed"] < report["checks"]["total"]
    assert "[MISS] horse" in capsys.readouterr().out


def test_cli_refuses_existing_output(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    proc = subprocess.run([sys.executable, "-m", "interact", "optimise", "--text", "sitting on the bench",
                           "--scene", "bench", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "already exists" in proc.stderr
    assert list(out.iterdir()) == []


def test_any_model_file_can_be_the_body():
    from interact.body.model import ASSETS

    cfg = OptimConfig.load("fast")
    for s in cfg.stages:
        s.iters = 3
    r = optimise("sitting on the bench", "bench", body=ASSETS / "default_body_lite.npz", config=cfg, candidates=2)
    assert r.vertices.shape == (6906, 3) and r.body.kind == "smplh"
    assert np.isfinite(r.vertices).all()


def test_a_saved_result_reads_back_as_it_was_ranked(bench_result, tmp_path):
    from interact.result import read_result

    out = bench_result.save(tmp_path / "r")
    back = read_result(out)
    assert back.scene.id == bench_result.scene.id and back.prompt == bench_result.prompt
    assert back.order == [r["candidate"] for r in bench_result.rows]          # the optimiser's ranking
    assert back.best == bench_result.rows[0]["candidate"]
    np.testing.assert_allclose(back.vertices, bench_result.vertices, atol=1e-6)
    np.testing.assert_allclose(back.pose(back.best)[0], bench_result.vertices, atol=1e-4)
    for k, v in bench_result.params.items():
        np.testing.assert_array_equal(back.params[k], v)
    assert back.relations and back.rows[0]["relations"] == bench_result.best["relations"]



def _foot_lows(result):
    parts, V = result.body.parts, result.vertices
    return {n: float(V[parts[n], 2].min()) for n in ("left_heel", "right_heel", "left_toes", "right_toes")}


def test_feet_on_the_floor_are_flat(bench_result):
    """A sole on a floor-like face touches with the heel and with the ball of the foot, not on tiptoe."""
    lows = _foot_lows(bench_result)
    assert max(lows.values()) < 0.015, lows


def test_a_standing_body_stands_flat_footed_and_stays_in_the_simulator():
    from interact.physics.stability import simulate_result

    r = optimise("standing with the arms at the sides", "empty_room", seed=0, config="default", candidates=4)
    lows = _foot_lows(r)
    assert max(lows.values()) < 0.015, lows            # heels down (before: 2.6-3.6 cm up, on the toes)
    rep = simulate_result(r).report
    assert rep["stable"], (rep["root_displacement_m"], rep.get("support_margin_m"))
