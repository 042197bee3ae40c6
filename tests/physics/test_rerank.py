"""Re-ranking a result's candidates by stability (`interact optimise --physics`)."""

import numpy as np

from interact.optim.config import OptimConfig
from interact.optim.run import Result
from interact.physics.stability import physics_stage, rerank, stability_metrics
from tests.physics.conftest import RELATIONS, seated_and_above, vertices_of


def _result(body, scene) -> Result:
    """Candidate 0 (in the air) ranks first by the optimiser; candidate 1 (seated) stays put;
    candidate 2, with fewer verified checks, is never simulated."""
    two = seated_and_above(body)
    cands = {k: np.concatenate([v, v[:1]]) for k, v in two.items()}
    rows = [{"candidate": 0, "checks_passed": 3, "total": 1.0, "relations": RELATIONS},
            {"candidate": 1, "checks_passed": 3, "total": 2.0, "relations": RELATIONS},
            {"candidate": 2, "checks_passed": 2, "total": 0.5, "relations": RELATIONS}]
    # candidates 0 and 1 swapped so the optimiser's best is the one in the air
    cands = {k: v[[1, 0, 2]] for k, v in cands.items()}
    best = {k: v[:1] for k, v in cands.items()}
    return Result(prompt="sitting on the bench", intent=None, scene=scene, body=body, params=best,
                  vertices=vertices_of(body, best), joints=np.zeros((52, 3)), candidates=cands, rows=rows,
                  top_k=[0, 1], stages=[], timings={}, config=OptimConfig())


def test_rerank_puts_the_candidate_that_stays_put_first(body, scenes):
    result = _result(body, scenes["bench"])
    cands = result.candidates
    info = rerank(result)
    assert info["before"] == 0 and info["after"] == 1 and info["changed"] and info["stable"]
    assert [t["candidate"] for t in info["tried"]] == [0, 1]
    assert [r["candidate"] for r in result.rows] == [1, 0, 2] and result.top_k[0] == 1
    assert np.abs(result.vertices - vertices_of(body, {k: v[1:2] for k, v in cands.items()})).max() < 1e-5
    assert isinstance(result.caption, str) and result.caption
    agg = stability_metrics([info["simulation"].report, None])
    assert agg["samples"] == 1 and agg["physical_stability"] == 1.0


def test_physics_stage_writes_the_chosen_bodys_simulation(body, scenes, tmp_path):
    import json
    from types import SimpleNamespace

    from interact.result import read_result

    drawn = []
    draw, line = physics_stage(_result(body, scenes["bench"]), lambda res, folder: drawn.append(folder))
    assert line.startswith("candidate 1 replaces 0: stays put")
    draw(SimpleNamespace(body=body), tmp_path)
    assert drawn == [tmp_path]
    report = json.loads((tmp_path / "simulation.json").read_text())
    assert report["stable"] and report["rerank"]["after"] == 1
    assert read_result(tmp_path / "simulation.npz", scene=scenes["bench"]).count > 1
