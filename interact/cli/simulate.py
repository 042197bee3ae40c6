"""`interact simulate`: would the body stay where the optimiser put it? A MuJoCo check under gravity."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

OUTPUTS = ("simulation.json", "simulation.npz", "simulation.png", "simulation.gif")


def register(sub) -> None:
    p = sub.add_parser("simulate", help="check in a physics simulator that a result's body stays put",
                       description="Hold a result's pose with human-strength joints under gravity for 2 s in "
                                   "MuJoCo; write simulation.json (stable, root_displacement_m, fell, contact "
                                   "loads, penetration, joint torques), simulation.npz (per-frame smplx "
                                   "parameters, viewable with `interact view DIR/simulation.npz`), a picture "
                                   "strip simulation.png and an animation simulation.gif into the result folder.")
    p.add_argument("path", metavar="DIR", help="an `interact optimise` output folder, or a result.npz (with --scene)")
    p.add_argument("--scene", help="scene name or file (default: the one named in report.json)")
    p.add_argument("--body", help="body model file, for results made with a non-default body")
    p.add_argument("--candidate", type=int, help="candidate index to simulate (default: the best)")
    p.add_argument("--duration", type=float, default=2.0, help="seconds to simulate (default 2)")
    p.add_argument("--out", help="folder for the outputs (default: the result's folder)")
    p.add_argument("--overwrite", action="store_true", help="replace earlier simulation files")
    p.add_argument("--no-picture", action="store_true", help="skip simulation.png and simulation.gif")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from interact.errors import InteractError
    from interact.viz.render import start_drawing_process

    if not args.no_picture:
        start_drawing_process()   # Open3D loads in a second process while this one loads torch and MuJoCo
    from interact.physics.simulate import Settings, simulate
    from interact.result import read_result

    if not 0.5 <= args.duration <= 30:
        raise InteractError(f"--duration {args.duration:g} is out of range; give 0.5 to 30 seconds")
    t0 = time.perf_counter()
    result = read_result(args.path, scene=args.scene, body=args.body)
    out = Path(args.out) if args.out else result.folder
    existing = [f for f in OUTPUTS if (out / f).exists()]
    if existing and not args.overwrite:
        raise InteractError(f"{out / existing[0]} already exists; pass --overwrite to replace the simulation files")
    params = result.params
    if args.candidate is not None:
        if not 0 <= args.candidate < result.count:
            raise InteractError(f"--candidate {args.candidate} is out of range: the result has {result.count} "
                                f"candidates (0..{result.count - 1})")
        params = {k: v[args.candidate:args.candidate + 1] for k, v in result.candidates.items()}
    loaded = time.perf_counter() - t0
    sim = simulate(result.body, params, result.scene, result.relations, Settings(duration=args.duration),
                   progress=lambda m: print(f"interact: {m}", file=sys.stderr))
    sim.report["timings"] = {"load": round(loaded, 3), **sim.report["timings"]}
    sim.report["source"] = {"result": str(result.folder), "prompt": result.prompt, "candidate":
                            result.best if args.candidate is None else args.candidate}
    out.mkdir(parents=True, exist_ok=True)
    for f in existing:              # --overwrite: no picture of an earlier run stays beside the new figures
        (out / f).unlink()
    sim.save_npz(out / "simulation.npz", result.body)
    if not args.no_picture:
        from interact.viz.simulation import draw_simulation

        t0 = time.perf_counter()
        draw_simulation(sim, result.scene, result.body, out)
        sim.report["timings"]["pictures"] = round(time.perf_counter() - t0, 3)
    sim.save_report(out / "simulation.json")
    print(summary(sim.report))
    print(f"wrote      {out}/ ({', '.join(f for f in OUTPUTS if (out / f).exists())})")
    return 0


def summary(r: dict) -> str:
    """A few lines a person reads: the verdict, how far it moved, what carried the weight, what strained."""
    verdict = "STABLE" if r["stable"] else ("FELL" if r["fell"] else "MOVED")
    lines = [f"verdict    {verdict}: root moved {100 * r['root_displacement_m']:.1f} cm, turned "
             f"{r['root_rotation_deg']:.1f} deg; pelvis dropped {100 * r['pelvis_drop_m']:.1f} cm, head "
             f"{100 * r['head_drop_m']:.1f} cm; body {r['mass_kg']:.1f} kg"]
    if r.get("support_margin_m") is not None:
        m = r["support_margin_m"]
        lines.append(f"balance    centre of mass {100 * abs(m):.1f} cm {'inside' if m >= 0 else 'OUTSIDE'} the support "
                     "at the start")
    for c in r["contacts"]:
        lines.append(f"  {c['body_part']} {c['kind']} {c['object_part']}: {c['vertical_n']:.0f} N up "
                     f"({100 * c['weight_share']:.0f}% of the weight)")
    if r["loads"]:
        lines.append("loads      " + ", ".join(f"{k} {100 * v:.0f}%" for k, v in r["loads"].items()))
    p = r["penetration"]
    lines.append(f"penetration start {100 * p['start_m']:.1f} cm, peak {100 * p['peak_m']:.1f} cm "
                 f"at {p['peak_time_s']:.2f} s, end {100 * p['end_m']:.1f} cm")
    top = sorted(r["torques"].items(), key=lambda kv: -kv[1]["load"])[:3]
    lines.append("torques    " + ", ".join(f"{k} {t['mean_nm']:.0f} N m ({100 * t['load']:.0f}% of limit)"
                                           for k, t in top)
                 + (f"; at the limit: {', '.join(r['strained_joints'])}" if r["strained_joints"] else ""))
    lines += [f"warning    {w}" for w in r.get("warnings", [])]
    lines.append("time       " + "  ".join(f"{k} {v:.2f}s" for k, v in r["timings"].items()))
    return "\n".join(lines)
