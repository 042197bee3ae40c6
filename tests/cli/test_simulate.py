"""`interact simulate` on a result folder, and bad input."""

import json

import numpy as np
import pytest
from PIL import Image

from interact.cli import main
from interact.result import read_result
from tests.physics.conftest import RELATIONS, seated, seated_and_above, vertices_of


@pytest.fixture(scope="module")
def folder(body, tmp_path_factory):
    """A result folder as `interact optimise` writes it, made by hand (no optimiser)."""
    d = tmp_path_factory.mktemp("result")
    cands = seated_and_above(body)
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
