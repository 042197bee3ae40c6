"""Optimiser speed: the piano prompt's core optimisation time against a reference measured in the
same run (200 Adam iterations of smplx's SMPL at batch 32 on a toy loss), plus the CLI wall time
(one call a round).

    .venv/bin/python benchmarks/optimise.py [--config default] [--rounds 3] [--device cpu|cuda] [--no-cli]

Reference and core alternate for `--rounds` rounds, so load from other processes hits both; the
ratio is printed best against best and per round (the spread). On a CPU with two cores the core
runs in two processes (the joint and pose terms on the second core, `processes: 2`) and the
reference at its faster thread count, so both may use the machine; the core in one process is
timed beside them. When the reference runs fastest on one thread (a busy machine) the processor
time each used is printed too: it moves far less than the wall time there. On a GPU both run
there. The goal: core <= 0.25x the reference on a 2-core CPU; the whole CLI call under 5 s.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

PROMPT = "sitting and playing piano, hands on piano keys, feet flat on the ground"


def _sync(device):
    if torch.device(device).type == "cuda":
        torch.cuda.synchronize(device)


def reference_seconds(device="cpu", iters: int = 200, batch: int = 32) -> tuple[float, float]:
    """smplx SMPL (synthetic file with the real array shapes), Adam on pose/orient/transl, toy loss:
    (wall, processor) seconds."""
    import smplx

    from tests.body.synthetic import make_arrays, write_npz

    path = write_npz(make_arrays("smpl"), Path(tempfile.mkdtemp()) / "SMPL_NEUTRAL.npz")
    model = smplx.SMPL(model_path=str(path), data_struct=smplx.utils.Struct(**np.load(path)), batch_size=batch,
                       num_betas=10).to(device)
    pose = torch.zeros(batch, 69, device=device, requires_grad=True)
    orient = torch.zeros(batch, 3, device=device, requires_grad=True)
    transl = torch.zeros(batch, 3, device=device, requires_grad=True)
    target = torch.randn(batch, 24, 3, device=device) * 0.3
    opt = torch.optim.Adam([pose, orient, transl], lr=0.01)
    _sync(device)
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(iters):
        opt.zero_grad()
        out = model(body_pose=pose, global_orient=orient, transl=transl)
        loss = ((out.joints[:, :24] - target) ** 2).sum() + 1e-3 * (out.vertices ** 2).sum() + (pose ** 2).sum()
        loss.backward()
        opt.step()
    _sync(device)
    return time.perf_counter() - t0, time.process_time() - c0


def core_seconds(config, device: str, body) -> tuple[float, float, object]:
    """Wall seconds of the optimisation stages, processor seconds of the whole `optimise` call
    (stages, setup and verification, and the second process's: an upper bound), and the result."""
    from interact.optim.run import optimise

    _sync(device)
    t0, c0 = time.perf_counter(), _processor()
    result = optimise(PROMPT, "piano_room", body=body, config=config, device=device)
    _sync(device)
    stages = sum(v for k, v in result.timings.items() if k.startswith("stage_"))
    return stages, _processor() - c0, result


def _processor() -> float:
    """Processor seconds of this process and of its children that have ended (the joint terms' process)."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="default")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--no-cli", action="store_true", help="skip the CLI wall-time run")
    args = ap.parse_args(argv)
    from interact.body import BodyModel
    from interact.optim.config import OptimConfig
    from interact.optim.run import optimise

    cpu = torch.device(args.device).type == "cpu"
    body = BodyModel.load(None).to(args.device)
    optimise(PROMPT, "piano_room", body=body, config=args.config, device=args.device)   # warm caches
    if not args.no_cli:
        cli_seconds(args.config, args.device)   # and the command's, its bytecode too: as after a first call
    threads = torch.get_num_threads()
    counts = sorted({threads, 1}) if cpu else [threads]
    one = OptimConfig.load(args.config)
    one.processes = 1
    refs, cores, ones, clis, first = [], [], [], [], {}
    for r in range(args.rounds):
        if r == 0:   # the reference at its best thread count (on a busy 2-core machine one thread can be faster)
            for n in counts:
                torch.set_num_threads(n)
                first[n] = reference_seconds(args.device)
            n_best = min(first, key=lambda n: first[n][0])
            refs.append(first[n_best])
        else:
            torch.set_num_threads(n_best)
            refs.append(reference_seconds(args.device))
        torch.set_num_threads(threads)
        *times, result = core_seconds(args.config, args.device, body)
        cores.append(times)
        if cpu:   # off the CPU the core runs in one process anyway
            ones.append(core_seconds(one, args.device, body)[0])
        if not args.no_cli:
            clis.append(cli_seconds(args.config, args.device))
    ref, core = min(w for w, _ in refs), min(w for w, _ in cores)
    per_round = sorted(c[0] / f[0] for c, f in zip(cores, refs))
    best = result.best
    print(f"device {args.device}" + (f" ({torch.cuda.get_device_name()})" if not cpu else "")
          + f", torch {torch.__version__}, {args.rounds} rounds")
    print("reference (smplx SMPL, B=32, 200 Adam iterations): "
          + ", ".join(f"{first[n][0]:.2f} s with {n} thread(s)" for n in first)
          + f"; rounds at {n_best}: " + ", ".join(f"{w:.2f}" for w, _ in refs) + f" s; best {ref:.2f} s")
    print(f"interact core optimisation, piano prompt ({args.config}): "
          + ", ".join(f"{w:.2f}" for w, _ in cores) + f" s; best {core:.2f} s   stages of the last: "
          + ", ".join(f"{s['stage']} {s['seconds']:.2f}s" for s in result.stages))
    print(f"ratio core/reference: {core / ref:.2f} best against best; per round {per_round[0]:.2f}-{per_round[-1]:.2f}"
          f"  (goal <= 0.25)")
    if ones:
        print("the same core in one process (processes: 1): " + ", ".join(f"{w:.2f}" for w in ones)
              + f" s; best {min(ones):.2f} s, ratio {min(ones) / ref:.2f}")
    if cpu and n_best == 1:
        cref, ccore = min(c for _, c in refs), min(c for _, c in cores)
        print(f"processor time: reference {cref:.2f} s, the whole optimise call (both processes) {ccore:.2f} s, "
              f"ratio {ccore / cref:.2f}")
    print(f"result: checks {best['checks_passed']}/{best['checks_total']}, non-collision {best['non_collision']:.3f}, "
          f"contact accuracy {best['requested_contact_accuracy']:.2f}")
    if clis:
        print("CLI wall time (interact optimise, all outputs incl. preview.png), a call a round: "
              + ", ".join(f"{w:.2f}" for w in clis) + f" s; best {min(clis):.2f} s  (goal < 5 s)")


def cli_seconds(config: str, device: str) -> float:
    """Wall seconds of one `interact optimise` call of the piano prompt, a fresh process. Python may
    cache the package's bytecode, as it does for a user after the first call (an environment that
    sets PYTHONDONTWRITEBYTECODE would otherwise compile every edited module on every call)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run([str(ROOT / ".venv/bin/interact"), "optimise", "--text", PROMPT, "--scene", "piano_room",
                        "--out", f"{tmp}/out", "--config", config, "--device", device, "--quiet"],
                       check=True, stdout=subprocess.DEVNULL, env=env)
        return time.perf_counter() - t0


if __name__ == "__main__":
    main()
