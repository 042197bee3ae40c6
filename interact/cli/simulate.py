"""`interact simulate`: would the body stay where the optimiser put it? A MuJoCo check under gravity."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

OUTPUTS = ("simulation.json", "simulation.npz", "simulation.png", "simulation.gif")
STRIP_FRAMES = 5     # columns of the picture strip, evenly over the run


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
    write_npz(out / "simulation.npz", sim, result.body)
    if not args.no_picture:
        t0 = time.perf_counter()
        draw(sim, result.scene, result.body, out)
        sim.report["timings"]["pictures"] = round(time.perf_counter() - t0, 3)
    _atomic_write(out / "simulation.json", json.dumps(sim.report, indent=2).encode())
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


def write_npz(path: Path, sim, body) -> None:
    """Frames as a result.npz: the final state as the body (`global_orient` ... (1, D), `vertices`,
    `joints`), every frame as a candidate (`candidates_<name>` (T, D)), plus `times` and `fps`."""
    arrays = {k: v[-1:] for k, v in sim.frames.items()}
    arrays.update({f"candidates_{k}": v for k, v in sim.frames.items()})
    arrays.update(vertices=sim.vertices[-1].astype(np.float32), joints=sim.joints[-1].astype(np.float32),
                  faces=np.asarray(body.faces, np.int64), times=sim.times.astype(np.float32),
                  fps=np.float32(sim.report["settings"]["fps"]))
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz")
    os.close(fd)
    np.savez(tmp, **arrays)
    os.replace(tmp, path)


def _atomic_write(path: Path, data: bytes) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=path.suffix)
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def draw(sim, scene, body, out: Path, size=(300, 280)) -> None:
    """simulation.png (five frames evenly over the run in columns; a front and a side view in rows,
    labelled) and simulation.gif (the whole run, both views), cameras framed on every frame."""
    from PIL import Image, ImageDraw

    frames = _render_frames(sim, scene, body, size, step=2)
    times = sim.times[::2]
    picks = [int(np.argmin(np.abs(times - t))) for t in np.linspace(0.0, sim.times[-1], STRIP_FRAMES)]
    r = sim.report
    verdict = "stable" if r["stable"] else ("fell" if r["fell"] else "moved")
    w, h = frames[0].size
    strip = Image.new("RGB", (size[0] * len(picks), 2 * h // 1 + 22), (255, 255, 255))
    pen = ImageDraw.Draw(strip)
    for k, i in enumerate(picks):
        both = frames[i]
        strip.paste(both.crop((0, 0, size[0], h)), (k * size[0], 22))
        strip.paste(both.crop((size[0], 0, w, h)), (k * size[0], 22 + h))
        pen.text((k * size[0] + 8, 28), f"t = {times[i]:.1f} s", fill=(40, 40, 40))
    pen.text((8, 5), f"{verdict}: root moved {100 * r['root_displacement_m']:.1f} cm, pelvis dropped "
                     f"{100 * r['pelvis_drop_m']:.1f} cm, penetration {100 * r['penetration']['start_m']:.1f} -> "
                     f"{100 * r['penetration']['end_m']:.1f} cm", fill=(0, 0, 0))
    _save_image(strip, out / "simulation.png")
    gif = [im.convert("P", palette=Image.ADAPTIVE, colors=128) for im in frames]
    fd, tmp = tempfile.mkstemp(dir=out, suffix=".gif")
    os.close(fd)
    gif[0].save(tmp, save_all=True, append_images=gif[1:], duration=int(1000 * (times[1] - times[0])), loop=0)
    os.replace(tmp, out / "simulation.gif")


def _save_image(im, path: Path) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=path.suffix)
    os.close(fd)
    im.save(tmp)
    os.replace(tmp, path)


def _render_frames(sim, scene, body, size, step: int):
    """Every `step`-th frame rendered from the body's front and side (views no object blocks),
    framed on the body over the whole run: one image per frame, the views side by side."""
    import trimesh
    from PIL import Image

    from interact.viz.preview import BODY_RGB, SCENE_RGB, body_azimuth, clear_views
    from interact.viz.render import render_views

    allv = sim.vertices.reshape(-1, 3)
    lo, hi = allv.min(0), allv.max(0)
    target = np.stack([lo - 0.2, hi + 0.2])
    views = clear_views(scene, sim.vertices[0], body_azimuth(sim.joints[0]), n=2)
    statics = []
    for obj in scene.objects:
        if obj.type == "wall":          # walls hide the body from most cameras
            continue
        for mesh in obj.parts.values():
            if obj.type == "floor":
                c = allv.mean(0)
                mesh = trimesh.creation.box(extents=(3.0, 3.0, 0.02))
                mesh.apply_translation((c[0], c[1], scene.floor_height - 0.01))
            elif np.any(mesh.bounds[0] > hi + 1.0) or np.any(mesh.bounds[1] < lo - 1.0):
                continue
            statics.append((mesh, SCENE_RGB))
    images = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(0, len(sim.vertices), step):
            mesh = trimesh.Trimesh(sim.vertices[i], body.faces, process=False)
            png = render_views(statics + [(mesh, BODY_RGB)], Path(tmp) / f"{i}.png", views=views, size=size,
                               target=target)
            images.append(Image.open(png).convert("RGB"))
    return images


def physics_stage(result, draw=None):
    """`interact optimise --physics`: re-rank `result` by stability (printing what changed) and
    return a `draw(result, folder)` that also writes the chosen body's simulation.json / .npz."""
    from interact.physics.stability import rerank

    t0 = time.perf_counter()
    info = rerank(result)
    sim = info.pop("simulation")
    sim.report["rerank"] = info
    sim.report["timings"]["rerank"] = round(time.perf_counter() - t0, 3)
    verdict = "stays put" if info["stable"] else "moves (no candidate with as many checks stays put)"
    change = f"candidate {info['after']} replaces {info['before']}" if info["changed"] else f"candidate {info['after']} kept"
    print(f"physics    {change}: {verdict}, root moved {100 * sim.report['root_displacement_m']:.1f} cm "
          f"({len(info['tried'])} simulated, {time.perf_counter() - t0:.1f} s)", file=sys.stderr)

    def draw_all(res, folder: Path) -> None:
        if draw is not None:
            draw(res, folder)
        write_npz(folder / "simulation.npz", sim, res.body)
        _atomic_write(folder / "simulation.json", json.dumps(sim.report, indent=2).encode())

    return draw_all
