"""A built wheel is a whole tool: installed into a fresh virtual environment, away from the
checkout, it lists the built-in scenes, reads its presets and optimises a prompt."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def fresh_venv(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    run = dict(check=True, capture_output=True, text=True, timeout=300)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", str(ROOT),
                    "-w", str(tmp / "dist")], cwd=tmp, **run)
    wheel = next((tmp / "dist").glob("interact-*.whl"))
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], **run)
    python = venv / "bin" / "python"
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               **run).stdout.strip())
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-index", "--target", str(site),
                    str(wheel)], **run)
    # the dependencies (torch, open3d, ...) come from the project's environment as a plain path:
    # its .pth files, the checkout's editable install among them, are not read from there
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return python, tmp


def test_the_wheel_ships_scenes_and_presets_and_optimises(fresh_venv):
    python, tmp = fresh_venv
    script = """
import json, sys
import interact
from interact.optim.config import OptimConfig
from interact.optim.run import optimise
from interact.scene import builtin_names
cfg = OptimConfig.load("fast")
r = optimise("sitting on the bench", "bench", config=cfg, iters=12, candidates=2, seed=0)
r.save(sys.argv[1])
print(json.dumps({"file": interact.__file__, "scenes": builtin_names(), "checks": r.best["checks_passed"]}))
"""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([str(python), "-c", script, str(tmp / "result")], cwd=tmp, env=env, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    info = json.loads(out.stdout.strip().splitlines()[-1])
    assert Path(info["file"]).resolve().is_relative_to(tmp), info["file"]     # the wheel's copy, not the checkout
    assert not (Path(info["file"]).parent / "builtin" / "scenes").is_symlink()
    assert {"bench", "piano_room", "bedroom"} <= set(info["scenes"])
    assert (tmp / "result" / "result.npz").is_file() and (tmp / "result" / "report.json").is_file()
