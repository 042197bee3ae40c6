"""`interact simulate` on a result folder, `--physics` re-ranking, and bad input."""

import json

import numpy as np
import pytest
from PIL import Image

from interact.cli import main
from interact.optim.config import OptimConfig
from interact.optim.run import Result
from interact.physics.stability import rerank, stability_metrics
from interact.result import read_result
from tests.physics.conftest import seated, vertices_of

RELATIONS = [{"body_part": "buttocks", "object_part": "bench.seat", "kind": "on", "distance": 0.002, "holds": True}]


def _candidates(body):
    """Candidate 0 seated on the bench, candidate 1 the same pose 20 cm above the seat."""
    a, b = seated(body), seated(body, lift=0.20)
    return {k: np.concatenate([a[k], b[k]]) for k in a}


@pytest.fixture(scope="module")
def folder(body, tmp_path_factory):
    """A result folder as `interact optimise` writes it, made by hand (no optimiser)."""
    d = tmp_path_factory.mktemp("result")
    cands = _candidates(body)
    best = {k: v[:1] for k, v in cands.items()}
    np.savez(d / "result.npz", **best, **{f"candidates_{k}": v for k, v in cands.items()},
             vertices=vertices_of(body, best), faces=body.faces, top_k=np.array([0, 1]))
    report = {"prompt": "sitting on the bench", "scene": {"name": "bench"}, "body": {"name": body.name},
              "checks": {"relations": RELATIONS, "posecodes": []}}
    (d / "report.json").write_text(json.dumps(report))
    return d


def test_simulate_writes_the_figures_the_frames_and_the_pictures(folder, capsys):
    assert main(["simulate", str(folder), "--duration", "1"]) == 0
    printed = capsys.readouterr().out
    assert "STABLE" in printed and "bench.seat" in printed
    r = json.loads((folder / "simulation.json").read_text())
    assert r["stable"] is True and r["fell"] is False and r["root_displacement_m"] < 0.05
    assert r["settings"]["duration"] == 1.0
    assert r["contacts"][0]["object_part"] == "bench.seat" and r["contacts"][0]["weight_share"] > 0.5
    assert {"peak_penetration_m", "torques", "loads", "support_share"} <= set(r)
    frames = read_result(folder / "simulation.npz")        # the viewer's reader: frames as candidates
    assert frames.count == 26 and frames.best == 25          # 1 s at 25 frames a second
    strip = Image.open(folder / "simulation.png")
    gif = Image.open(folder / "simulation.gif")
    assert strip.width > 4 * strip.height / 2 and gif.n_frames == 13
    # the strip is not blank: the body's colour is in it
    px = np.asarray(strip.convert("RGB")).reshape(-1, 3).astype(int)
    assert ((px[:, 0] - px[:, 2]) > 80).sum() > 1000


def test_existing_files_need_overwrite_and_a_candidate_can_be_chosen(folder, capsys):
    assert main(["simulate", str(folder), "--no-picture"]) == 2
    err = capsys.readouterr().err
    assert "already exists" in err and "--overwrite" in err and len(err.strip().splitlines()) == 1
    assert main(["simulate", str(folder), "--candidate", "1", "--overwrite", "--no-picture"]) == 0
    r = json.loads((folder / "simulation.json").read_text())
    assert r["fell"] and not r["stable"] and r["source"]["candidate"] == 1
    assert not (folder / "simulation.png").exists()         # no picture of the earlier run is left
    assert main(["simulate", str(folder), "--candidate", "7", "--overwrite"]) == 2
    assert "out of range" in capsys.readouterr().err


def test_nan_parameters_are_one_clear_line(body, tmp_path, capsys):
    p = seated(body)
    p["body_pose"][0, 5] = np.nan
    np.savez(tmp_path / "result.npz", **p)
    assert main(["simulate", str(tmp_path / "result.npz"), "--scene", "bench"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "NaN" in err


def test_rerank_puts_the_candidate_that_stays_put_first(body, scenes):
    """Candidate 0 (in the air) ranks first by the optimiser; candidate 1 (seated) stays put and
    takes its place; candidate 2, with fewer verified checks, is never simulated."""
    two = _candidates(body)
    cands = {k: np.concatenate([v, v[:1]]) for k, v in two.items()}
    rows = [{"candidate": 0, "checks_passed": 3, "total": 1.0, "relations": RELATIONS},
            {"candidate": 1, "checks_passed": 3, "total": 2.0, "relations": RELATIONS},
            {"candidate": 2, "checks_passed": 2, "total": 0.5, "relations": RELATIONS}]
    # candidates 0 and 1 swapped so the optimiser's best is the one in the air
    cands = {k: v[[1, 0, 2]] for k, v in cands.items()}
    best = {k: v[:1] for k, v in cands.items()}
    result = Result(prompt="sitting on the bench", intent=None, scene=scenes["bench"], body=body, params=best,
                    vertices=vertices_of(body, best), joints=np.zeros((52, 3)), candidates=cands, rows=rows,
                    top_k=[0, 1], stages=[], timings={}, config=OptimConfig())
    info = rerank(result)
    assert info["before"] == 0 and info["after"] == 1 and info["changed"] and info["stable"]
    assert [t["candidate"] for t in info["tried"]] == [0, 1]
    assert [r["candidate"] for r in result.rows] == [1, 0, 2] and result.top_k[0] == 1
    assert np.abs(result.vertices - vertices_of(body, {k: v[1:2] for k, v in cands.items()})).max() < 1e-5
    assert isinstance(result.caption, str) and result.caption
    agg = stability_metrics([info["simulation"].report, None])
    assert agg["samples"] == 1 and agg["physical_stability"] == 1.0
