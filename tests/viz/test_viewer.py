"""`interact view` in a real window: a private Xvfb, the viewer as a subprocess, keys and mouse
from xdotool, screenshots from the viewer's own `s` key, assertions on the PNGs.

One result folder (the real `interact optimise` CLI) and one viewer session serve the module:
the session runs a fixed script of keys once, and each test checks one thing about it.
"""

from __future__ import annotations

import os
import queue
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from interact.cli import main

W, H = 480, 360
X11 = Path("/tmp/.X11-unix")


def _read_png(path) -> np.ndarray:
    import open3d as o3d

    return np.asarray(o3d.io.read_image(str(path))).astype(np.int16)


def _free_display() -> int:
    for n in range(150 + os.getpid() % 100, 400):
        if not (X11 / f"X{n}").exists() and not Path(f"/tmp/.X{n}-lock").exists():
            return n
    raise RuntimeError("no free X display number")


def _no_window(reason: str):
    """Skip the window tests, or fail where a window must exist (`make test` sets
    INTERACT_REQUIRE_WINDOW=1: its set-up installs Xvfb, so a missing one is a defect there)."""
    if os.environ.get("INTERACT_REQUIRE_WINDOW") == "1":
        pytest.fail(f"window tests cannot run: {reason}; INTERACT_REQUIRE_WINDOW=1 says they must")
    pytest.skip(f"window tests NOT run: {reason}")


@pytest.fixture(scope="module")
def display(tmp_path_factory):
    """A private Xvfb server: its DISPLAY string. Skips (or fails, see `_no_window`) when Xvfb or
    xdotool cannot run."""
    exe, xdo = shutil.which("Xvfb"), shutil.which("xdotool")
    if exe is None or xdo is None:
        _no_window("Xvfb and xdotool are needed (tools/setup.sh installs xvfb, xdotool)")
    proc = None
    for _ in range(3):  # another process may take the same number between the check and the start
        n = _free_display()
        proc = subprocess.Popen([exe, f":{n}", "-screen", "0", "1280x1024x24", "+extension", "GLX", "-nolisten",
                                 "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.time() + 10
        while time.time() < deadline and proc.poll() is None and not (X11 / f"X{n}").exists():
            time.sleep(0.05)
        if proc.poll() is None and (X11 / f"X{n}").exists():
            break
        proc.kill()
        proc.wait()
        proc = None
    if proc is None:
        _no_window("Xvfb could not start a server here (tried three display numbers)")
    yield f":{n}"
    proc.terminate()
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


@pytest.fixture(scope="module")
def result(tmp_path_factory) -> Path:
    """A small optimisation result made by the real CLI, once for the module."""
    out = tmp_path_factory.mktemp("viewer") / "bench"
    # hands on the seat: contacts the first view sees (a seated body's own contacts, buttocks and
    # soles, face away from a front three-quarter camera); seed 2: a result whose hands and buttocks both touch
    subprocess.run([sys.executable, "-m", "interact", "optimise", "--text", "sitting on the bench with both hands on the seat",
                    "--scene", "bench",
                    "--out", str(out), "--config", "fast", "--candidates", "4", "--seed", "2", "--no-picture", "--quiet"],
                   check=True, timeout=300, capture_output=True)
    return out


def _env(display: str, tmp: Path) -> dict:
    env = dict(os.environ, DISPLAY=display, PYTHONUNBUFFERED="1", XDG_RUNTIME_DIR=str(tmp))
    env.pop("WAYLAND_DISPLAY", None)
    return env


class Window:
    """`interact view` running in a subprocess, driven with xdotool."""

    def __init__(self, folder: Path, display: str, tmp: Path, *args: str):
        self.display = display
        self.proc = subprocess.Popen([sys.executable, "-m", "interact", "view", str(folder), "--width", str(W),
                                      "--height", str(H), *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, env=_env(display, tmp))
        self.lines: list[str] = []
        self._queue: queue.Queue = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        self.wid = None

    def _read(self) -> None:
        for line in self.proc.stdout:
            self._queue.put(line.rstrip("\n"))
        self._queue.put(None)

    def wait_for(self, pattern: str, timeout: float = 60.0) -> re.Match:
        """The first new output line matching `pattern` (lines before it are kept in `lines`)."""
        deadline = time.time() + timeout
        while True:
            try:
                line = self._queue.get(timeout=max(0.01, deadline - time.time()))
            except queue.Empty:
                raise AssertionError(f"viewer said no {pattern!r} in {timeout} s; output:\n" + "\n".join(self.lines))
            if line is None:
                raise AssertionError(f"viewer exited ({self.proc.wait()}) before {pattern!r}; output:\n"
                                     + "\n".join(self.lines))
            self.lines.append(line)
            m = re.search(pattern, line)
            if m:
                return m

    def xdotool(self, *args: str) -> str:
        return subprocess.run(["xdotool", *args], env=dict(os.environ, DISPLAY=self.display), capture_output=True,
                              text=True, timeout=10).stdout.strip()

    def find(self) -> str:
        """The viewer's window id, found by the process id."""
        for _ in range(100):
            found = self.xdotool("search", "--pid", str(self.proc.pid))
            if found:
                self.wid = found.split()[0]
                self.xdotool("windowfocus", self.wid)
                return self.wid
            time.sleep(0.05)
        raise AssertionError("no window belongs to the viewer process")

    def key(self, *keys: str) -> None:
        self.xdotool("windowfocus", self.wid, "key", "--delay", "20", *keys)

    def shot(self) -> np.ndarray:
        self.key("s")
        self.last_shot = Path(self.wait_for(r"^screenshot (.+\.png)$").group(1))
        return _read_png(self.last_shot)

    def drag(self, dx: int, dy: int, steps: int = 4) -> None:
        """Left-button drag from the window's centre (Open3D turns the view)."""
        x, y = W // 2, H // 2
        args = ["mousemove", "--window", self.wid, str(x), str(y), "sleep", "0.05", "mousedown", "1"]
        for i in range(1, steps + 1):
            args += ["sleep", "0.05", "mousemove", "--window", self.wid, str(x + dx * i // steps),
                     str(y + dy * i // steps)]
        self.xdotool(*args, "sleep", "0.05", "mouseup", "1")

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


@pytest.fixture(scope="module")
def session(result, display, tmp_path_factory):
    """One viewer run: screenshots and output after a fixed sequence of keys and a mouse drag."""
    tmp = tmp_path_factory.mktemp("xdg")
    # --keys "nsp": the viewer itself shows the next candidate, saves a screenshot and comes back,
    # before any xdotool key; the interactive `n` later must show the same picture
    win = Window(result, display, tmp, "--keys", "nsp")
    out = {}
    try:
        start = win.wait_for(r"^candidate (\d+)")
        out["first_candidate"] = int(start.group(1))
        win.wait_for(r"^window open")
        out["scripted_next"] = _read_png(win.wait_for(r"^screenshot (.+\.png)$").group(1))
        win.wait_for(rf"^candidate {out['first_candidate']} ")
        win.find()
        out["title"] = win.xdotool("getwindowname", win.wid)
        out["plain"] = win.shot()
        win.key("c")
        out["contacts_line"] = win.wait_for(r"^contacts on: (\d+) body vertices").group(0)
        out["contacts"] = win.shot()
        out["contacts_camera"] = win.last_shot.with_suffix(".json")
        win.key("c")
        win.wait_for(r"^contacts off")
        out["contacts_off"] = win.shot()
        win.key("n")
        out["next_candidate"] = int(win.wait_for(r"^candidate (\d+)").group(1))
        out["next_title"] = win.xdotool("getwindowname", win.wid)
        out["next"] = win.shot()
        win.key("p")
        out["back_candidate"] = int(win.wait_for(r"^candidate (\d+)").group(1))
        out["back"] = win.shot()
        win.key("x")
        win.wait_for(r"^penetration on")
        out["heat"] = win.shot()
        win.key("x", "k")
        win.wait_for(r"^skeleton on")
        out["skeleton"] = win.shot()
        win.key("k", "o")
        win.wait_for(r"^object parts on")
        out["parts"] = win.shot()
        win.key("o")
        win.drag(120, 30)
        time.sleep(0.3)
        out["turned"] = win.shot()
        win.key("r")
        win.wait_for(r"^view reset")
        out["reset"] = win.shot()
        win.key("h")
        win.wait_for(r"^\s+q\s+quit")
        t0 = time.time()
        win.key("q")
        out["returncode"] = win.proc.wait(timeout=20)
        out["quit_seconds"] = time.time() - t0
        out["lines"] = win.lines
        out["folder"] = result
        yield out
    finally:
        win.close()


# ------------------------------------------------------------------------------- colour classes
def _white(img):
    return (img > 245).all(axis=2)


def _orange(img):  # the body: (0.90, 0.55, 0.35) shaded
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 90) & (r - b > 50) & (r - g > 25) & (g - b > 10)


def _green(img):   # contact vertices: (0.10, 0.78, 0.22)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (g > 90) & (g - r > 50) & (g - b > 40)


def _blue(img):    # requested object parts: (0.35, 0.65, 0.95)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (b > 120) & (b - r > 60) & (b - g > 15)


def _red(img):     # joints (0.85, 0.10, 0.10)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 100) & (g < 70) & (b < 70) & (r - g > 70)


def _grow(mask, n=2):
    out = mask.copy()
    for _ in range(n):
        grown = out.copy()
        grown[1:] |= out[:-1]
        grown[:-1] |= out[1:]
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out


# ------------------------------------------------------------------------------- tests
def test_first_frame_shows_body_in_scene(session):
    img = session["plain"]
    assert img.shape == (H, W, 3)
    assert (~_white(img)).mean() > 0.3, "the frame is (nearly) blank"
    body = _orange(img)
    assert body.mean() > 0.03, "the body does not show"
    # framed on the body: it spans most of the frame's height and sits near the middle
    rows, cols = np.nonzero(body)
    assert np.ptp(rows) > 0.5 * H
    assert abs(cols.mean() - W / 2) < W / 4 and abs(rows.mean() - H / 2) < H / 4


def test_starts_on_the_best_candidate_with_scores_in_title(session):
    import json

    report = json.loads((session["folder"] / "report.json").read_text())
    assert session["first_candidate"] == report["top_k"][0]["candidate"]
    assert f"candidate {session['first_candidate']} (1/4)" in session["title"]
    assert "total" in session["title"] and "non-collision" in session["title"]
    assert f"candidate {session['next_candidate']} (2/4)" in session["next_title"]


def _visible_contacts(folder: Path, camera_json: Path) -> np.ndarray:
    """Pixels (K,2 as row, col) of the best body's contact vertices (within 2 cm of the scene) that
    the screenshot's camera sees: ray-cast from the camera against the body and the scene."""
    import open3d as o3d

    from interact.scene import Scene

    arrays = np.load(folder / "result.npz")
    verts, faces = arrays["vertices"].astype(np.float64), arrays["faces"]
    scene = Scene.load("bench")
    contact = verts[scene.sdf(verts) <= 0.02]
    cam = o3d.io.read_pinhole_camera_parameters(str(camera_json))
    R, t, K = cam.extrinsic[:3, :3], cam.extrinsic[:3, 3], cam.intrinsic.intrinsic_matrix
    eye = -R.T @ t
    rc = o3d.t.geometry.RaycastingScene()
    for v, f in [(verts, faces)] + [(m.vertices, m.faces) for o in scene.objects for m in o.parts.values()]:
        rc.add_triangles(o3d.core.Tensor(np.asarray(v, np.float32)), o3d.core.Tensor(np.asarray(f, np.uint32)))
    dirs = contact - eye
    dist = np.linalg.norm(dirs, axis=1)
    rays = np.concatenate([np.broadcast_to(eye, dirs.shape), dirs / dist[:, None]], 1).astype(np.float32)
    hit = rc.cast_rays(o3d.core.Tensor(rays))["t_hit"].numpy()
    seen = contact[hit >= dist - 0.004]
    pc = seen @ R.T + t
    uv = (pc @ K.T)[:, :2] / pc[:, 2:]
    rows, cols = np.round(uv[:, 1]).astype(int), np.round(uv[:, 0]).astype(int)
    inside = (rows >= 0) & (rows < H) & (cols >= 0) & (cols < W)
    return np.stack([rows[inside], cols[inside]], 1)


def test_contacts_colour_the_body_where_it_touches(session):
    plain, contacts = session["plain"], session["contacts"]
    n_contact = int(re.search(r"(\d+) body vertices", session["contacts_line"]).group(1))
    assert n_contact > 0  # the result touches the scene (soles on the floor at least)
    green = _green(contacts)
    assert not _green(plain).any()
    # green shows exactly where the camera sees a contact vertex, and only on the body
    seen = _visible_contacts(session["folder"], session["contacts_camera"])
    near = _grow(green, 2)
    if len(seen) >= 3:
        assert near[seen[:, 0], seen[:, 1]].mean() > 0.6, "visible contact vertices are not coloured"
    else:
        assert green.sum() < 20, "green where no contact vertex is visible"
    assert (green & _grow(_orange(plain))).sum() >= 0.95 * green.sum()
    # the requested part (bench.seat, where the body sits) turns blue; nothing moves
    assert _blue(contacts).sum() > _blue(plain).sum() + 200
    assert (_white(plain) == _white(contacts)).mean() > 0.999
    # and `c` again gives back the plain picture
    assert np.abs(session["contacts_off"] - plain).mean() < 0.5


def test_next_candidate_moves_the_body(session):
    plain, nxt, back = session["plain"], session["next"], session["back"]
    assert session["next_candidate"] != session["first_candidate"]
    a, b = _orange(plain), _orange(nxt)
    changed = (a ^ b).sum() / max(a.sum(), 1)
    assert changed > 0.2, f"the body barely changed ({changed:.2f} of its pixels)"
    # `p` goes back to the same candidate and the same picture
    assert session["back_candidate"] == session["first_candidate"]
    assert np.abs(back - plain).mean() < 0.5


def test_penetration_heat_map_greys_the_body(session):
    plain, heat = session["plain"], session["heat"]
    body = _orange(plain)
    assert _orange(heat).sum() < 0.05 * body.sum()          # the body turns grey...
    grey = (np.ptp(heat, axis=2) < 20) & ~_white(heat)
    assert (grey & body).sum() > 0.8 * body.sum()           # ...where it was
    # the scene turns to wireframe: most of what was solid scene is now background
    scene = ~_white(plain) & ~_grow(_orange(plain), 3)
    assert _white(heat)[scene].mean() > 0.8
    # yellow-red shows only where something penetrates (this result has few or none)
    line = next(ln for ln in session["lines"] if ln.startswith("penetration on"))
    inside = int(re.search(r"on: (\d+) vertices", line).group(1))
    hot = (heat[..., 0] - heat[..., 2] > 80) & (np.ptp(heat, axis=2) > 60)
    assert hot.sum() <= 3 * inside + 5


def test_sunken_body_shows_penetration(result, tmp_path):
    """Without a window: a result moved 6 cm down into the bench scores and colours as penetrating."""
    from interact.result import read_result
    from interact.viz.overlays import heat_colours
    from interact.viz.scores import candidate_scores

    arrays = dict(np.load(result / "result.npz"))
    for k in ("transl", "candidates_transl"):
        arrays[k] = arrays[k] - np.float32([0, 0, 0.06])
    np.savez(tmp_path / "result.npz", **arrays)
    data = read_result(tmp_path / "result.npz", scene="bench")
    verts, _ = data.pose(data.best)
    s = candidate_scores(data, data.best, verts)
    assert 0.05 < s["penetration_max"] < 0.1 and s["non_collision"] < 0.99
    depth = np.maximum(-data.scene.sdf(verts), 0)
    colours = heat_colours(depth)
    deep, outside = depth >= 0.03, depth == 0
    assert np.allclose(colours[deep], [0.8, 0.0, 0.0]) and np.allclose(colours[outside], 0.8)


def test_frame_points_keeps_every_point_in_view():
    from interact.viz.overlays import frame_points

    rng = np.random.default_rng(0)
    pts = rng.normal(size=(500, 3)) * [0.3, 0.2, 0.8] + [1.0, -2.0, 0.9]
    for view in ((35, 20), (-120, 5), (0, 85)):
        E = frame_points(pts, view, aspect=4 / 3, fov_deg=40.0, margin=1.0)
        cam = pts @ E[:3, :3].T + E[:3, 3]
        assert (cam[:, 2] > 0).all()
        tan_v = np.tan(np.radians(20.0))
        x, y = cam[:, 0] / cam[:, 2], cam[:, 1] / cam[:, 2]
        assert np.abs(y).max() <= tan_v + 1e-9 and np.abs(x).max() <= tan_v * 4 / 3 + 1e-9
        # and tight: some point touches an edge of the frame
        assert max(np.abs(y).max() / tan_v, np.abs(x).max() / (tan_v * 4 / 3)) > 0.999


def test_wireframe_of_a_box_is_its_twelve_edges():
    import trimesh

    from interact.viz.overlays import wireframe

    box = trimesh.creation.box((1.0, 2.0, 3.0))
    lines = np.asarray(wireframe(np.asarray(box.vertices), np.asarray(box.faces)).lines)
    assert len(lines) == 12


def test_skeleton_shows_joints(session):
    plain, skel = session["plain"], session["skeleton"]
    assert _red(skel).sum() > 30 and _red(plain).sum() == 0   # joints
    body = _orange(plain)
    assert (~_orange(skel) & body).sum() > 0.3 * body.sum()   # the body is sparse points, not a surface
    assert ((skel.max(axis=2) < 60) & ~_red(skel)).sum() > 30  # bones


def test_object_parts_get_distinct_colours(session):
    plain, parts = session["plain"], session["parts"]
    scene = ~_white(plain) & ~_grow(_orange(plain))

    def colours(img):
        q = (img[scene] // 32).astype(np.int32)
        keys, counts = np.unique(q[:, 0] * 64 + q[:, 1] * 8 + q[:, 2], return_counts=True)
        return set(keys[counts > 100])

    assert len(colours(parts)) >= len(colours(plain)) + 2
    assert np.abs(parts - plain)[scene].mean() > 10


def test_reset_view_restores_the_camera(session):
    plain, turned, reset = session["plain"], session["turned"], session["reset"]
    assert np.abs(turned - plain).mean() > 3, "the mouse drag did not turn the view"
    assert np.abs(reset - plain).mean() < 0.5


def test_help_lists_every_key_and_q_exits_zero(session):
    from interact.viz.viewer import KEYS

    text = "\n".join(session["lines"])
    for k, _ in KEYS:
        assert re.search(rf"^\s+{k}\s+\S", text, re.M), f"help does not list {k}"
    assert session["returncode"] == 0
    assert session["quit_seconds"] < 10


def test_screenshots_are_numbered_in_the_result_folder(session):
    shots = sorted(p.name for p in session["folder"].glob("screenshot_*.png"))
    assert {f"screenshot_{i}.png" for i in range(1, 12)} == set(shots)  # one scripted, ten xdotool `s`
    assert all((session["folder"] / s).with_suffix(".json").is_file() for s in shots)  # with the camera


def test_scripted_keys_give_the_same_picture(session):
    """--keys drives the same actions as real key presses: its `n` then `s` shows what the
    xdotool `n` showed."""
    assert np.abs(session["scripted_next"] - session["next"]).mean() < 0.5


# ------------------------------------------------------------------------------- bad input
def _error(capsys, *argv) -> str:
    assert main(["view", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("interact: error:") and "\n" not in err
    return err


def test_missing_folder_is_one_line(tmp_path, capsys):
    assert "does not exist" in _error(capsys, str(tmp_path / "nope"))


def test_folder_without_result_is_one_line(tmp_path, capsys):
    assert "no result.npz" in _error(capsys, str(tmp_path))


def test_unknown_scene_is_one_line(result, capsys):
    assert "unknown scene 'no_such_scene'" in _error(capsys, str(result), "--scene", "no_such_scene")


def test_bare_npz_needs_a_scene(result, tmp_path, capsys):
    shutil.copy(result / "result.npz", tmp_path / "result.npz")
    assert "--scene" in _error(capsys, str(tmp_path / "result.npz"))


def test_unknown_scripted_key_is_one_line(result, capsys):
    assert "unknown key(s) 'z'" in _error(capsys, str(result), "--keys", "c,z")


def test_no_display_is_one_line(result, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert "no display" in _error(capsys, str(result))


def test_candidate_out_of_range_is_one_line(result, capsys):
    assert "out of range" in _error(capsys, str(result), "--candidate", "99")
