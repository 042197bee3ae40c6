"""Body-model throughput: interact vs the smplx library on the same synthetic SMPL / SMPL-X files.

    .venv/bin/python benchmarks/body.py [--quick]

Prints bodies/s for forward and forward+backward (gradient w.r.t. pose and translation, betas
fixed as in the optimiser), batch 1/16/64/256, and the ratio interact/smplx measured in this run.
Extra rows: zero posedirs (the default body's case), the reduced vertex set (1,000 vertices), and
a different shape per body (betas (B, 10), as when fitting many people; smplx gets the same betas).
When `body-models` (PyPI, 0.26) is installed, its PyTorch SMPL runs the same SMPL rows (its shape
prepared once with `prepare_identity` for one shape, passed per body otherwise; vertices only,
since its joints are a second call), with its ratio to smplx beside ours, after a check that the
three libraries give the same vertices.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from interact.body import BodyModel  # noqa: E402
from tests.body.synthetic import make_arrays, write_npz  # noqa: E402


def smplx_model(kind, path, B):
    import smplx

    if kind == "smpl":
        return smplx.SMPL(model_path=str(path), data_struct=smplx.utils.Struct(**np.load(path)), batch_size=B,
                          num_betas=10)
    return smplx.SMPLX(model_path=str(path), ext="npz", batch_size=B, num_betas=10, use_pca=False)


def body_models_smpl(path):
    """body-models' PyTorch SMPL on `path`, or None when the package is not installed."""
    try:
        from body_models.smpl.torch import SMPL
    except ImportError:
        return None
    return SMPL(model_path=str(path))


def body_models_call(model, betas, one_shape: bool):
    """A step function for body-models with smplx-style parameters (vertices only)."""
    from types import SimpleNamespace

    identity = model.prepare_identity(betas) if one_shape else None

    def call(p):
        B = p["body_pose"].shape[0]
        kw = {"identity": identity} if one_shape else {"shape": betas}
        v = model.forward_vertices(p["body_pose"].reshape(B, 23, 3), pelvis_rotation=p["global_orient"],
                                   global_translation=p["transl"], **kw)
        return SimpleNamespace(vertices=v, joints=v[:, :0])
    return call


def agreement(path, bm) -> str:
    """Largest vertex difference of interact and body-models against smplx, a shape per body."""
    B = 8
    p = params_for("smpl", B)
    betas = torch.randn(B, 10, generator=torch.Generator().manual_seed(2)) * 0.5
    with torch.no_grad():
        ref = smplx_model("smpl", path, B)(betas=betas, **p).vertices
        ours = BodyModel.from_file(path, num_betas=10)(betas=betas, **p).vertices
        text = f"interact {float((ours - ref).abs().max()):.1e} m"
        if bm is not None:
            theirs = body_models_call(bm, betas, one_shape=False)(p).vertices
            text += f", body-models {float((theirs - ref).abs().max()):.1e} m"
    return text


def params_for(kind, B):
    g = torch.Generator().manual_seed(0)
    p = {"global_orient": torch.randn(B, 3, generator=g) * 0.3, "transl": torch.randn(B, 3, generator=g),
         "body_pose": torch.randn(B, 69 if kind == "smpl" else 63, generator=g) * 0.3}
    if kind == "smplx":
        p.update(left_hand_pose=torch.randn(B, 45, generator=g) * 0.3, right_hand_pose=torch.randn(B, 45, generator=g) * 0.3)
    return p


def rates(fns, B, min_time, rounds=5):
    """Bodies/s of each function, timed in alternating rounds (best round kept), so that load
    from other processes hits every contender alike."""
    for fn in fns:
        fn()  # warm-up
    best = [0.0] * len(fns)
    for _ in range(rounds):
        for i, fn in enumerate(fns):
            n, t0 = 0, time.perf_counter()
            while True:
                fn()
                n += 1
                dt = time.perf_counter() - t0
                if dt > min_time / rounds and n >= 2:
                    break
            best[i] = max(best[i], n * B / dt)
    return best


def make_step(call, params, backward):
    if not backward:
        def step():
            with torch.no_grad():
                call(params)
        return step
    leaves = {k: v.clone().requires_grad_(True) for k, v in params.items()}

    def step():
        for v in leaves.values():
            v.grad = None
        out = call(leaves)
        (out.vertices.square().sum() + out.joints.square().sum()).backward()
    return step


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="batches 1 and 64 only, shorter timing")
    ap.add_argument("--threads", type=int, default=torch.get_num_threads())
    args = ap.parse_args(argv)
    torch.set_num_threads(args.threads)
    batches = [1, 64] if args.quick else [1, 16, 64, 256]
    min_time = 0.5 if args.quick else 1.5
    tmp = Path(tempfile.mkdtemp())
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads; bodies/s (higher is better)")
    smpl_path = write_npz(make_arrays("smpl"), tmp / "SMPL_NEUTRAL.npz")
    bm = body_models_smpl(smpl_path)
    print("largest vertex difference to smplx (SMPL, a shape per body): " + agreement(smpl_path, bm)
          + ("" if bm is not None else "; body-models not installed"))
    head = f"{'model':<22}{'mode':<10}{'B':>5}{'smplx':>10}{'interact':>10}{'ratio':>8}"
    print(head + (f"{'body-models':>13}{'ratio':>8}" if bm is not None else ""))
    for kind in ("smpl", "smplx"):
        path = smpl_path if kind == "smpl" else write_npz(make_arrays(kind), tmp / f"{kind.upper()}_NEUTRAL.npz")
        zero_path = write_npz(make_arrays(kind, zero_posedirs=True), tmp / f"{kind}_zero.npz")
        ours = BodyModel.from_file(path, num_betas=10)
        ours_zero = BodyModel.from_file(zero_path, num_betas=10)
        betas = torch.randn(1, 10) * 0.5
        shaped = ours.shaped(betas)
        shaped_zero = ours_zero.shaped(betas)
        ids = np.linspace(0, ours.num_vertices - 1, 1000).astype(int)
        shaped_sub = ours.shaped(betas, vertex_ids=ids)
        variants = [("posedirs", shaped), ("zero posedirs", shaped_zero), ("1k vertices", shaped_sub)]
        for backward in (False, True):
            mode = "fwd+bwd" if backward else "fwd"
            for B in batches:
                params = params_for(kind, B)
                ref = smplx_model(kind, path, B)
                ref_betas = betas.expand(B, -1)
                steps = [make_step(lambda p: ref(betas=ref_betas, **p), params, backward)]
                steps += [make_step(lambda p, body=body: body(validate=False, **p), params, backward)
                          for _, body in variants]
                per_body = torch.randn(B, 10, generator=torch.Generator().manual_seed(1)) * 0.5
                steps += [make_step(lambda p: ref(betas=per_body, **p), params, backward),
                          make_step(lambda p: ours(validate=False, betas=per_body, **p), params, backward)]
                theirs = {}
                if kind == "smpl" and bm is not None:
                    steps += [make_step(body_models_call(bm, betas.expand(B, -1), one_shape=True), params, backward),
                              make_step(body_models_call(bm, per_body, one_shape=False), params, backward)]
                got = rates(steps, B, min_time)
                if len(got) > 6:
                    *got, theirs["posedirs"], theirs["betas per body"] = got
                ref_rate, *ours_rates, ref_each, ours_each = got
                rows = [(label, ref_rate, r) for (label, _), r in zip(variants, ours_rates)]
                rows.append(("betas per body", ref_each, ours_each))
                for label, ref_r, r in rows:
                    line = f"{kind + ' ' + label:<22}{mode:<10}{B:>5}{ref_r:>10.0f}{r:>10.0f}{r / ref_r:>7.2f}x"
                    if label in theirs:
                        line += f"{theirs[label]:>13.0f}{theirs[label] / ref_r:>7.2f}x"
                    print(line, flush=True)

if __name__ == "__main__":
    main()
