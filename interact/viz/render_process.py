"""Pictures drawn by a process started at launch, so that Open3D's import and the offscreen
window's start (0.3-0.7 s, Xvfb's too where one is needed) overlap the command's own work on the
other core instead of coming after it.

`interact.viz.render.start_drawing_process()` forks it (Linux) before the command loads its heavy
modules; from then on the drawing functions hand it the meshes' arrays and wait for the picture.
Without it, or if it has stopped, pictures are drawn in the calling process: the same drawing code
either way (this module is handed the drawing functions by name; it does not import them).
"""

from __future__ import annotations

import atexit
import multiprocessing as mp
import sys
import traceback

_PROCESS = None   # (process, connection) once started


def start(warm_up, drawings: dict, finish) -> bool:
    """Start the drawing process, which calls `warm_up()` once, `drawings[name](*args)` for each
    `call(name, *args)` and `finish()` before it ends; True if it runs. Only on Linux (fork) and
    only before torch and Open3D are imported here: then there is something to overlap, and no
    threads to fork."""
    global _PROCESS
    if _PROCESS is not None:
        return True
    if not sys.platform.startswith("linux") or "torch" in sys.modules or "open3d" in sys.modules:
        return False
    ctx = mp.get_context("fork")
    conn, child = ctx.Pipe()
    proc = ctx.Process(target=_serve, args=(child, conn, warm_up, drawings, finish), daemon=True, name="interact-render")
    proc.start()
    child.close()
    _PROCESS = (proc, conn)
    atexit.register(stop)
    return True


def running() -> bool:
    return _PROCESS is not None and _PROCESS[0].is_alive()


def call(name: str, *args) -> tuple[bool, object]:
    """(True, the result of drawing `name` on `args` in the drawing process), or (False, None)
    when there is none (or it has stopped): the caller then draws itself."""
    global _PROCESS
    if _PROCESS is None:
        return False, None
    from interact.errors import InteractError

    proc, conn = _PROCESS
    try:
        conn.send((name, args))
        error, result = conn.recv()
    except (EOFError, BrokenPipeError, OSError):
        _PROCESS = None
        proc.join(timeout=1.0)
        return False, None
    if error is not None:
        raise InteractError(error)
    return True, result


def stop() -> None:
    """Let the drawing process finish (it stops its Xvfb server, if it started one)."""
    global _PROCESS
    if _PROCESS is None:
        return
    proc, conn = _PROCESS
    _PROCESS = None
    try:
        conn.send(None)
    except (BrokenPipeError, OSError):
        pass
    proc.join(timeout=2.0)
    if proc.is_alive():
        proc.terminate()
    conn.close()


def _serve(conn, parent_end, warm_up, drawings, finish) -> None:
    import signal

    parent_end.close()   # the pipe reads as closed once the command's process has gone
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # Ctrl-C is the command's: it stops this process
    from interact.errors import InteractError

    try:
        warm_up()
        while True:
            try:
                job = conn.recv()
            except EOFError:
                return
            if job is None:
                return
            name, args = job
            try:
                reply = (None, drawings[name](*args))
            except InteractError as exc:
                reply = (str(exc), None)
            except Exception:
                reply = (f"drawing the picture failed: {traceback.format_exc().strip().splitlines()[-1]}", None)
            conn.send(reply)
    finally:
        finish()
