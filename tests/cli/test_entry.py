"""The `interact` command's exit: the status of `main`, output flushed, and under a profiler the
usual exit so that the profile is written."""

import subprocess
import sys


def test_the_status_and_the_output_survive_the_fast_exit():
    proc = subprocess.run([sys.executable, "-m", "interact", "scenes"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "piano_room" in proc.stdout
    proc = subprocess.run([sys.executable, "-m", "interact", "scene", "show", "no_such_scene"], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2 and proc.stderr.startswith("interact: error:")


def test_a_profiler_gets_its_profile(tmp_path):
    out = tmp_path / "scenes.prof"
    proc = subprocess.run([sys.executable, "-m", "cProfile", "-o", str(out), "-m", "interact", "scenes"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert out.is_file() and out.stat().st_size > 1000
