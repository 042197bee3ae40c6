"""Where evaluation tasks run: a local pool of spawned worker processes (a worker that dies is
replaced and its sample recorded as failed), or Ray tasks on a cluster. Both yield each task's
output as it finishes."""

from __future__ import annotations

import queue
import sys

from interact.errors import InteractError
from interact.eval.task import crashed, evaluate_sample


def _worker_main(wid: int, tasks, results, draw=None) -> None:
    """A local pool worker: Ctrl-C is the driver's business; exit when the driver goes away."""
    import multiprocessing as mp
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # on terminate, exit through Python so atexit handlers run (a private Xvfb server is stopped)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    import torch

    torch.set_num_threads(1)
    parent = mp.parent_process()
    while True:
        try:
            sample = tasks.get(timeout=1.0)
        except queue.Empty:
            if parent is not None and not parent.is_alive():
                results.cancel_join_thread()   # nobody reads the results: do not wait to flush them
                return
            continue
        if sample is None:
            return
        results.put((wid, evaluate_sample(sample, draw)))


class LocalPool:
    """`n` spawned worker processes, one sample each at a time; a worker that dies is replaced
    and its sample recorded as failed."""

    def __init__(self, n: int, draw=None):
        import multiprocessing as mp

        self.draw = draw
        self.ctx = mp.get_context("spawn")
        self.results = self.ctx.Queue()
        self.workers: dict[int, tuple] = {}   # wid -> (process, task queue)
        self.busy: dict[int, dict] = {}       # wid -> sample in flight
        self._next = 0
        for _ in range(n):
            self._spawn()

    def _spawn(self) -> None:
        wid, self._next = self._next, self._next + 1
        tasks = self.ctx.Queue()
        p = self.ctx.Process(target=_worker_main, args=(wid, tasks, self.results, self.draw), daemon=True,
                             name=f"interact-eval-{wid}")
        p.start()
        self.workers[wid] = (p, tasks)

    def run(self, samples: list[dict]):
        """Yield each sample's task output as it finishes (any order)."""
        todo = list(reversed(samples))
        while todo or self.busy:
            for wid, (_, tasks) in list(self.workers.items()):
                if wid not in self.busy and todo:
                    self.busy[wid] = todo.pop()
                    tasks.put(self.busy[wid])
            try:
                wid, out = self.results.get(timeout=0.5)
            except queue.Empty:
                for wid, (p, _) in list(self.workers.items()):
                    if not p.is_alive():
                        del self.workers[wid]
                        sample = self.busy.pop(wid, None)
                        self._spawn()
                        if sample is not None:
                            yield crashed(sample, f"worker process died (exit code {p.exitcode})")
                continue
            self.busy.pop(wid, None)
            yield out

    def close(self, force: bool = False) -> None:
        for p, tasks in self.workers.values():
            if force:
                p.terminate()
            else:
                tasks.put(None)
        for p, _ in self.workers.values():
            p.join(timeout=5 if not force else 2)
            if p.is_alive():
                p.kill()
                p.join(timeout=2)
        self.workers.clear()


def run_local(samples: list[dict], workers: int, draw=None):
    if workers <= 0:  # in this process (debugging)
        for s in samples:
            yield evaluate_sample(s, draw)
        return
    pool = LocalPool(min(workers, len(samples)), draw)
    clean = False
    try:
        yield from pool.run(samples)
        clean = True
    finally:
        pool.close(force=not clean)


def run_ray(samples: list[dict], workers: int, address: str | None, draw=None):
    try:
        import ray
    except ImportError:
        raise InteractError("backend ray needs the `ray` package: pip install 'interact[ray]' "
                            "(or use backend local)", arg="backend") from None
    started = False
    if not ray.is_initialized():
        kwargs = dict(include_dashboard=False, log_to_driver=False, logging_level="ERROR")
        if address:
            ray.init(address=address, **kwargs)
        else:
            ray.init(num_cpus=max(1, workers), **kwargs)
        started = True
    task = ray.remote(num_cpus=1, max_retries=1)(evaluate_sample)
    pending = {task.remote(s, draw): s for s in samples}
    try:
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            sample = pending.pop(ready[0])
            try:
                yield ray.get(ready[0])
            except ray.exceptions.RayError as exc:
                yield crashed(sample, f"ray task failed: {type(exc).__name__}: {str(exc).splitlines()[0]}")
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
