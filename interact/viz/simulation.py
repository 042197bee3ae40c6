"""Pictures of a physics simulation (`interact.physics.simulate`): a strip of frames and an animation."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from interact import io

STRIP_FRAMES = 5     # columns of the picture strip, evenly over the run


def draw_simulation(sim, scene, body, out: Path, size=(300, 280)) -> None:
    """simulation.png (five frames evenly over the run in columns; a front and a side view in rows,
    labelled) and simulation.gif (the whole run, both views) in folder `out`, cameras framed on
    every frame."""
    from PIL import Image, ImageDraw

    out = Path(out)
    frames = _render_frames(sim, scene, body, size, step=2)
    times = sim.times[::2]
    picks = [int(np.argmin(np.abs(times - t))) for t in np.linspace(0.0, sim.times[-1], STRIP_FRAMES)]
    r = sim.report
    verdict = "stable" if r["stable"] else ("fell" if r["fell"] else "moved")
    w, h = frames[0].size
    strip = Image.new("RGB", (size[0] * len(picks), 2 * h + 22), (255, 255, 255))
    pen = ImageDraw.Draw(strip)
    for k, i in enumerate(picks):
        both = frames[i]
        strip.paste(both.crop((0, 0, size[0], h)), (k * size[0], 22))
        strip.paste(both.crop((size[0], 0, w, h)), (k * size[0], 22 + h))
        pen.text((k * size[0] + 8, 28), f"t = {times[i]:.1f} s", fill=(40, 40, 40))
    pen.text((8, 5), f"{verdict}: root moved {100 * r['root_displacement_m']:.1f} cm, pelvis dropped "
                     f"{100 * r['pelvis_drop_m']:.1f} cm, penetration {100 * r['penetration']['start_m']:.1f} -> "
                     f"{100 * r['penetration']['end_m']:.1f} cm", fill=(0, 0, 0))
    with io.atomic_file(out / "simulation.png") as tmp:
        strip.save(tmp)
    gif = [im.convert("P", palette=Image.ADAPTIVE, colors=128) for im in frames]
    with io.atomic_file(out / "simulation.gif") as tmp:
        gif[0].save(tmp, save_all=True, append_images=gif[1:], duration=int(1000 * (times[1] - times[0])), loop=0)


def _render_frames(sim, scene, body, size, step: int):
    """Every `step`-th frame rendered from the body's front and side (views no object blocks),
    framed on the body over the whole run: one image per frame, the views side by side."""
    from PIL import Image

    from interact.viz.preview import BODY_RGB, body_azimuth, clear_views, scene_meshes
    from interact.viz.render import render_frames

    allv = sim.vertices.reshape(-1, 3)
    lo, hi = allv.min(0), allv.max(0)
    target = np.stack([lo - 0.2, hi + 0.2])
    views = clear_views(scene, sim.vertices[0], body_azimuth(sim.joints[0]), n=2)
    statics = scene_meshes(scene, allv)
    pictures = render_frames(statics, sim.vertices[::step], body.faces, BODY_RGB, views, size, target)
    images = [Image.fromarray(p) for p in pictures]
    return images
