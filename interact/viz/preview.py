"""The picture of an optimisation result: body in scene, from views chosen around the body."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from interact.body.facing import across, forward

BODY_RGB = (0.90, 0.55, 0.35)
PART_RGB = (0.35, 0.65, 0.95)   # the object parts the prompt asks the body to touch
SCENE_RGB = (0.72, 0.72, 0.75)
FLOOR_LIFT = 0.001   # metres


def preview(result, out_path, size=(560, 480)) -> Path:
    """Front, side and three-quarter views of the best body in its scene, framed on the body
    and the parts it touches (requested parts coloured)."""
    import trimesh

    from interact.viz.render import render_views

    requested = {r["object_part"] for r in result.best["relations"]}
    meshes = scene_meshes(result.scene, result.vertices, requested)
    body = trimesh.Trimesh(result.vertices, result.body.faces, process=False)
    meshes.append((body, BODY_RGB))
    lo, hi = result.vertices.min(0), result.vertices.max(0)
    pad = 0.25
    target = np.stack([lo - pad, hi + pad])
    views = clear_views(result.scene, result.vertices, body_azimuth(result.joints))
    cut = room_cut(result.scene, target, result.vertices[:: max(1, len(result.vertices) // 300)])
    return render_views(meshes, out_path, views=views, size=size, target=target, cut=cut)


def scene_meshes(scene, vertices: np.ndarray, requested=()) -> list[tuple]:
    """(mesh, colour) of the scene around body `vertices` (N,3): walls left out (they would hide
    the body from most cameras), the floor as a patch under the body, parts more than 1 m beyond
    the body's bounds left out, the parts in `requested` coloured."""
    lo, hi = vertices.min(0) - 1.0, vertices.max(0) + 1.0
    meshes = []
    for obj in scene.objects:
        if obj.type == "wall":
            continue
        for name, mesh in obj.parts.items():
            if obj.type == "floor":
                mesh = _floor_patch(vertices, scene.floor_height)
            elif np.any(mesh.bounds[0] > hi) or np.any(mesh.bounds[1] < lo):
                continue  # far from the body
            meshes.append((mesh, PART_RGB if name in requested else SCENE_RGB))
    return meshes


def room_cut(scene, focus, points) -> dict | None:
    """The `cut` of `render_views` for a scene with a room in it (a walk-in mesh), else None: the
    ceiling and whatever stands between each camera and the body `points` go."""
    rooms = [o for o in scene.objects if getattr(o, "walk_in", False)]
    if not rooms:
        return None
    return dict(focus=np.asarray(focus, float), points=np.asarray(points, float), room=rooms[0].mesh().bounds,
                floor=scene.floor_height)


def clear_views(scene, vertices: np.ndarray, front_az: float, n: int = 3) -> list[tuple[float, float]]:
    """`n` (azimuth, elevation) views around the body, preferring front, side and three-quarter,
    skipping those whose line of sight to the body passes through an object (walls excepted)."""
    centre = vertices.mean(0)
    wanted = [(0, 10), (90, 10), (-90, 10), (40, 30), (-40, 30), (135, 25), (-135, 25), (180, 10), (0, 60)]
    solid = [o for o in scene.objects if o.type not in ("wall", "floor")]
    scored = []
    for rank, (da, el) in enumerate(wanted):
        az, e = np.radians(front_az + da), np.radians(el)
        back = np.array([np.sin(az) * np.cos(e), -np.cos(az) * np.cos(e), np.sin(e)])
        pts = centre + back * np.linspace(0.35, 3.0, 24)[:, None]
        blocked = sum(int((scene.part_sdf(o.name, pts) < 0.0).sum()) for o in solid)
        scored.append((blocked > 0, rank, (front_az + da, float(el))))
    scored.sort()
    return [v for _, _, v in scored[:n]]


def body_azimuth(joints: np.ndarray) -> float:
    """Camera azimuth (degrees, the render convention) that looks at the body's front, the body's
    forward across its hips (`interact.body.facing`)."""
    fwd = forward(across(joints, shoulders=False))
    if np.linalg.norm(fwd) < 1e-6:
        return 0.0
    fwd /= np.linalg.norm(fwd)
    # the camera sits in front of the body: its direction from the target is +fwd; azimuth 0 is -Y
    return float(np.degrees(np.arctan2(fwd[0], -fwd[1])))


def _floor_patch(vertices: np.ndarray, height: float = 0.0, half: float = 1.5):
    """A finite floor square under the body at the scene's floor `height` (the scene floor may be
    huge), its top FLOOR_LIFT above it so that a room mesh's own floor does not show through it in
    stripes."""
    import trimesh

    c = vertices.mean(0)
    box = trimesh.creation.box(extents=(2 * half, 2 * half, 0.02))
    box.apply_translation((c[0], c[1], height - 0.01 + FLOOR_LIFT))
    return box


def draw_preview(result, folder) -> None:
    """`preview.png` of `result` into `folder`, timed as `result.timings["preview"]`: the `draw`
    hook of `Result.save` (module level, so evaluation workers can take it)."""
    import time

    t0 = time.perf_counter()
    preview(result, Path(folder) / "preview.png")
    result.timings["preview"] = time.perf_counter() - t0
