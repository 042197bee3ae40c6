"""The solver is device-clean: every tensor it makes follows the device it is given (checked on
the CPU, which is all the tests need), and asking for CUDA where there is none is a one-line error."""

import pytest
import torch

from interact.body import BodyModel
from interact.errors import InteractError
from interact.optim.config import OptimConfig
from interact.optim.run import check_device
from interact.optim.solver import solve
from interact.scene import Scene
from interact.text.language.parse import parse


@pytest.mark.parametrize("text,scene", [
    ("sitting and playing piano, hands on piano keys, feet flat on the ground", "piano_room"),  # part grids, palms, text
    ("standing with the right hand on the forehead", "empty_room"),                            # self-contact, balance
])
def test_no_tensor_is_made_off_the_solvers_device(text, scene):
    # With the default device set to "meta", a tensor made without naming a device is a meta
    # tensor, and the first operation mixing it with the CPU tensors of a CPU solve raises.
    body, scene = BodyModel.load(None), Scene.load(scene)
    cfg = OptimConfig.load("default")
    cfg.candidates = 3
    for s in cfg.stages:
        s.iters = 2
    intent = parse(text, scene)
    solve(intent, scene, body, cfg, "cpu", progress=False)   # grids and models loaded outside the check
    with torch.device("meta"):
        params, _, rows, _, _, out = solve(intent, scene, body, cfg, "cpu", progress=False)
    assert out.vertices.device.type == "cpu" and all(v.device.type == "cpu" for v in params.values())
    assert rows and all(r["checks_total"] > 0 for r in rows)


def test_devices_are_checked_before_any_work(monkeypatch):
    assert check_device("cpu") == "cpu"
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    with pytest.raises(InteractError, match="no CUDA device is available"):
        check_device("cuda")
    with pytest.raises(InteractError, match="unknown device"):
        check_device("gpu0")
    with pytest.raises(InteractError, match="unsupported device"):
        check_device("meta")


def test_cli_says_in_one_line_that_cuda_is_missing(monkeypatch, capsys, tmp_path):
    from interact.cli import main

    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    rc = main(["optimise", "--text", "sitting on the bench", "--scene", "bench", "--out", str(tmp_path / "o"),
               "--device", "cuda", "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "no CUDA device" in err[0], err
    assert not (tmp_path / "o").exists()
