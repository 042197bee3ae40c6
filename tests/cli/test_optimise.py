"""`interact optimise`: bad input is one line naming the option; an existing folder is kept."""

import subprocess
import sys
from pathlib import Path

import pytest

from interact.cli import main


@pytest.mark.parametrize("args,pattern", [
    (["--text", "", "--scene", "bench"], "prompt is empty"),
    (["--text", "sitting", "--scene", "no_such_scene"], "no_such_scene"),
    (["--text", "sitting", "--scene", "bench", "--body", "/nonexistent/model.npz"], "not found"),
    (["--text", "riding a horse", "--scene", "bench"], "can satisfy"),
    (["--text", "sitting", "--scene", "bench", "--iters", "-5"], "iters must be at least 1 (got -5) (--iters)"),
    (["--text", "sitting", "--scene", "bench", "--candidates", "0"], "candidates must be at least 1 (--candidates)"),
    (["--text", "sitting", "--scene", "bench", "--top-k", "0"], "top_k must be at least 1 (--top-k)"),
    (["--text", "sitting", "--scene", "bench", "--out", "/proc/interact-out"], "cannot write"),
])
def test_bad_input_is_one_line(tmp_path, args, pattern, capsys):
    out = Path(args[args.index("--out") + 1]) if "--out" in args else tmp_path / "out"
    args = args if "--out" in args else [*args, "--out", str(out)]
    assert main(["optimise", *args, "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("interact: error") and pattern in lines[0], lines
    assert not out.exists()


def test_refuses_an_existing_folder(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    proc = subprocess.run([sys.executable, "-m", "interact", "optimise", "--text", "sitting on the bench",
                           "--scene", "bench", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "already exists" in proc.stderr
    assert list(out.iterdir()) == []
