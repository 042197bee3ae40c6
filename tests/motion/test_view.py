"""`interact view` plays a motion: frames step with , and . (n/p too), space plays and pauses,
[ and ] change the speed, the title shows the timeline, the result keys work on the frame shown."""

from __future__ import annotations

import re
import subprocess
import sys
import time

import pytest

from tests.viz.test_viewer import Window, display  # noqa: F401  (the private Xvfb fixture)


@pytest.fixture(scope="module")
def motion(tmp_path_factory):
    out = tmp_path_factory.mktemp("motion") / "wave"
    subprocess.run([sys.executable, "-m", "interact", "animate", "--text", "waves the left hand twice", "--scene",
                    "empty_room", "--out", str(out), "--config", "fast", "--iters", "5", "--no-preview", "--quiet"],
                   check=True, timeout=300, capture_output=True)
    return out


def _frame(title: str) -> tuple[int, int]:
    m = re.search(r"frame (\d+)/(\d+)", title)
    assert m, title
    return int(m.group(1)), int(m.group(2))


def test_motion_plays_steps_and_changes_speed(motion, display, tmp_path):  # noqa: F811
    win = Window(motion, display, tmp_path)
    try:
        win.wait_for(r"^window open")
        win.find()
        title = win.xdotool("getwindowname", win.wid)
        assert "waves the left hand twice" in title and "paused" in title
        assert _frame(title)[0] == 1
        n = _frame(title)[1]
        win.key("period")
        win.wait_for(r"^frame 1 ")
        assert _frame(win.xdotool("getwindowname", win.wid))[0] == 2
        win.key("comma")
        win.wait_for(r"^frame 0 ")
        win.key("c")                                   # a result key, on the frame shown
        win.wait_for(r"^contacts on: \d+ body vertices")
        win.key("bracketright")
        win.wait_for(r"^speed x2")
        win.key("space")
        win.wait_for(r"^playing at x2")
        time.sleep(1.0)
        win.key("space")
        paused = win.wait_for(r"^paused at x2, frame (\d+)")
        assert 10 <= int(paused.group(1)) < n            # about 60 frames a second at x2, wrapping at the end
        assert "paused" in win.xdotool("getwindowname", win.wid)
        win.key("bracketleft")
        win.wait_for(r"^speed x1")
        win.key("q")
        assert win.proc.wait(timeout=20) == 0
    finally:
        win.close()
