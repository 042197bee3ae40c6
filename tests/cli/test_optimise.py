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
    (["--text", "qwerty zxcvb on the horse", "--scene", "bench"], "can satisfy"),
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


def test_a_named_object_the_scene_lacks_stays_a_failed_check(tmp_path, capsys):
    """ "riding a horse" on a bench: a result is written, the horse is a failed check in the report,
    and the exit status (3, not 2 for bad input) says the result does not do what was asked."""
    import json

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


def test_a_seat_the_scene_lacks_is_missing_and_the_body_sits_on_what_is_there(tmp_path, capsys):
    """ "sitting on the chair" on a bench: the chair is a failed check, and the body sits on the
    bench (said in a warning), not in the air beside it."""
    import json

    out = tmp_path / "chair"
    rc = main(["optimise", "--text", "sitting on the chair", "--scene", "bench", "--out", str(out), "--config", "fast",
               "--no-picture", "--quiet"])
    assert rc == 3
    report = json.loads((out / "report.json").read_text())
    assert [u["named"] for u in report["checks"]["unmet"]] == ["chair"]
    seat = [r for r in report["checks"]["relations"] if r["body_part"] == "buttocks"]
    assert [(r["object_part"], r["holds"]) for r in seat] == [("bench.seat", True)], report["checks"]["relations"]
    assert "sitting on bench.seat instead" in capsys.readouterr().err


def test_refuses_an_existing_folder(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    proc = subprocess.run([sys.executable, "-m", "interact", "optimise", "--text", "sitting on the bench",
                           "--scene", "bench", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "already exists" in proc.stderr
    assert list(out.iterdir()) == []


def test_the_command_writes_every_file_and_its_exit_status(tmp_path):
    """The installed command end to end, as a user runs it: the picture drawn by the process
    started at launch, every result file written, and the exit status (3: something the prompt
    names is missing) kept by the command's fast exit."""
    from interact.result import RESULT_FILES

    def run(text, out):
        return subprocess.run([sys.executable, "-m", "interact", "optimise", "--text", text, "--scene", "bench",
                               "--config", "fast", "--out", str(out), "--quiet"],
                              capture_output=True, text=True, timeout=300)

    proc = run("sitting on the bench", tmp_path / "ok")
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in (tmp_path / "ok").iterdir()) == sorted(RESULT_FILES)
    assert "wrote" in proc.stdout and "checks" in proc.stdout
    assert (tmp_path / "ok" / "preview.png").stat().st_size > 10_000
    proc = run("sitting on the bench, a hand on the horse", tmp_path / "unmet")
    assert proc.returncode == 3 and "exit status 3" in proc.stderr
