"""Offscreen pictures of meshes: named views side by side in one PNG.

Rendering uses Open3D's legacy `Visualizer` with a hidden window. Without a display it renders
through EGL (about 0.1 s a frame); if that is not available and no display is set, a private
`Xvfb` server is started once for the process. Open3D's `OffscreenRenderer` is not used: it
takes tens of seconds a frame on CPU-only machines.

Views are azimuths around the world up axis (+Z): `front` looks from -Y (a body placed in the
world faces -Y), `side` from +X (the body's left), `back` from +Y, `three_quarter` from between
front and side, slightly above, and `top` straight down.
"""

from __future__ import annotations

import atexit
import os
import shutil
import subprocess
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from interact.errors import InteractError
from interact.viz import render_process

# view name -> (azimuth in degrees from -Y toward +X, elevation in degrees)
VIEWS = {
    "front": (0.0, 5.0),
    "side": (90.0, 5.0),
    "back": (180.0, 5.0),
    "three_quarter": (40.0, 20.0),
    "top": (0.0, 89.0),
}
BODY_COLOUR = (0.86, 0.62, 0.50)
SCENE_COLOURS = ((0.62, 0.70, 0.80), (0.75, 0.75, 0.70), (0.55, 0.75, 0.60), (0.80, 0.70, 0.55))
BACKGROUND = (1.0, 1.0, 1.0)
# A key light above-left of the camera, a fill on the right, a rim from behind; little specular.
# Positions are in Open3D's view-relative units (the camera sits at +Z).
LIGHTS = {
    "light0": dict(position=[-1.2, 1.6, 2.0], diffuse_power=0.62, specular_power=0.06, specular_shininess=40.0),
    "light1": dict(position=[1.6, 0.3, 2.0], diffuse_power=0.30, specular_power=0.02, specular_shininess=40.0),
    "light2": dict(position=[0.0, 1.5, -2.0], diffuse_power=0.18, specular_power=0.0, specular_shininess=40.0),
    "light3": dict(position=[0.0, -1.5, 1.0], diffuse_power=0.10, specular_power=0.0, specular_shininess=40.0),
}
AMBIENT = (0.22, 0.22, 0.22)
FOV_DEG = 30.0

_XVFB: subprocess.Popen | None = None


def render_views(
    meshes,
    out_path,
    views: Sequence[str] = ("front", "side"),
    size: tuple[int, int] = (640, 480),
    target=None,
    up: str = "z",
    cut: dict | None = None,
) -> Path:
    """Render `meshes` from each named view and write one PNG with the views side by side.

    meshes: a `trimesh.Trimesh`, a `(trimesh, rgb)` tuple, or a list of either. A mesh with its
        own vertex or face colours keeps them; others get `rgb` or a default colour (the first
        uncoloured mesh a skin tone, the rest greys and blues).
    views: names from `VIEWS` or (azimuth, elevation) pairs in degrees. size: (width, height) of each view in pixels.
    target: frame the camera on this bounding box ((2,3) array, or a mesh / list of meshes)
        instead of the union of all meshes. up: "z" (world frame) or "y" (SMPL model frame;
        the meshes are turned +Y up -> +Z up before rendering).
    cut: cut-away views of a room: `room` (its (2,3) bounds), `floor` (z), and optionally
        `points` ((N,3), e.g. body vertices, that must stay in sight) and `focus` ((2,3): meshes
        inside it are never cut); each view drops the ceiling (`cutaway`) and every face between
        its camera and the points (`interact.viz.cutaway.occluding_faces`), or, without points,
        the walls nearest the camera.
    Returns the PNG path.
    """
    items = _normalise(meshes)
    if not items:
        raise InteractError("render_views got no meshes: pass a trimesh.Trimesh or a list of them")
    unknown = [v for v in views if isinstance(v, str) and v not in VIEWS]
    if unknown:
        raise InteractError(f"unknown view(s) {unknown}: choose from {sorted(VIEWS)}")
    if up not in ("z", "y"):
        raise InteractError(f"up must be 'z' or 'y', got {up!r}")
    width, height = int(size[0]), int(size[1])
    arrays = [_arrays(mesh, rgb, up) for mesh, rgb in items]
    bbox = _bbox_of(target, up) if target is not None else _union_bbox(arrays)

    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    if cut is None:
        _draw("passes", [(arrays, list(views))], bbox, width, height, out_path)
    else:
        focus = cut.get("focus")
        inside = [focus is not None and bool(np.all(m.bounds[0] >= focus[0]) and np.all(m.bounds[1] <= focus[1]))
                  for m, _ in items]
        _draw("cut", arrays, inside, list(views), bbox, width, height, cut, out_path)
    return out_path


def render_frames(statics, frames: np.ndarray, faces: np.ndarray, rgb, views: Sequence, size: tuple[int, int],
                  target, up: str = "z") -> list[np.ndarray]:
    """One picture (H, W * len(views), 3) uint8 per frame of a mesh that moves among static ones
    (a motion, a simulation): `frames` (F, V, 3) its vertices, `faces` and `rgb` its triangles and
    colour, `statics` as `render_views` takes meshes. The pictures `render_views` would draw frame
    by frame, from one window: the static meshes are drawn in once, the moving one updated."""
    items = _normalise(statics) if statics else []
    width, height = int(size[0]), int(size[1])
    moving = np.stack([_turn(np.asarray(v, dtype=np.float64), up) for v in frames])
    return _draw("frames", [_arrays(m, c, up) for m, c in items], moving, np.asarray(faces, dtype=np.int32),
                 _solid(rgb, moving.shape[1]), _bbox_of(target, up), list(views), width, height)


def _draw(name: str, *args):
    """DRAWINGS[name](*args) in the drawing process when one runs, else here."""
    done, result = render_process.call(name, *args)
    return result if done else DRAWINGS[name](*args)


def draw_passes(passes, bbox: np.ndarray, width: int, height: int, out_path) -> None:
    """Render each pass (the arrays of its meshes, its views) and write the frames side by side
    as one PNG at `out_path`."""
    frames = []
    with _lit_window(width, height) as vis:
        for arrays, views in passes:
            vis.clear_geometries()
            for g in [_geometry(*a) for a in arrays]:
                vis.add_geometry(g, reset_bounding_box=True)
            frames += _capture(vis, bbox, views, width, height)
    _write_png(Path(out_path), np.concatenate(frames, axis=1))


def draw_cut(arrays, inside: list[bool], views, bbox: np.ndarray, width: int, height: int, cut: dict,
             out_path) -> None:
    """`draw_passes` for `render_views`' cut-away views: each view without the ceiling and the
    faces between its camera and the points to keep in sight, of the meshes not `inside` the
    focus box."""
    from interact.viz.cutaway import occluding_faces

    points = cut.get("points")
    top = None if points is None else float(np.max(np.asarray(points)[:, 2])) + 0.3
    cuttable = [i for i, flag in enumerate(inside) if not flag]
    faces_of = {i: _centres_and_normals(*arrays[i][:2]) for i in cuttable}
    passes = []
    for view in views:
        extrinsic = camera_pose(view, bbox, width, height)
        eye = -extrinsic[:3, :3].T @ extrinsic[:3, 3]
        hidden = ([] if points is None else
                  occluding_faces([arrays[i][:2] for i in cuttable], eye, np.asarray(points, float)))
        kept = []
        for i, a in enumerate(arrays):
            keep = np.ones(len(a[1]), bool)
            if i in faces_of:
                keep = cutaway(*faces_of[i], eye, cut.get("room"), cut.get("floor"), top)
                if hidden:
                    keep &= ~hidden[cuttable.index(i)]
            if keep.any():
                kept.append(a if keep.all() else _kept_faces(a, keep))
        passes.append((kept, [view]))
    draw_passes(passes, bbox, width, height, out_path)


def _centres_and_normals(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F, 3) face centres and unit normals (zero for a degenerate face), as trimesh gives them."""
    tri = vertices[faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(n, axis=1, keepdims=True)
    return tri.mean(1), np.divide(n, norm, out=np.zeros_like(n), where=norm > 0)


def draw_frames(statics, moving: np.ndarray, faces: np.ndarray, colours: np.ndarray, bbox: np.ndarray, views,
                width: int, height: int) -> list[np.ndarray]:
    """`render_frames`' pictures from the arrays of the static meshes, the (F, V, 3) frames and
    their (V, 3) colours."""
    import open3d as o3d

    body = _geometry(moving[0], faces, colours)
    pictures = []
    with _lit_window(width, height) as vis:
        for g in [_geometry(*a) for a in statics] + [body]:
            vis.add_geometry(g, reset_bounding_box=True)
        for k, vertices in enumerate(moving):
            if k:   # taken out and put back: the view's bounds, which place the lights, follow the mesh
                vis.remove_geometry(body, reset_bounding_box=True)
                body.vertices = o3d.utility.Vector3dVector(vertices)
                body.compute_vertex_normals()
                vis.add_geometry(body, reset_bounding_box=True)
            pictures.append(np.concatenate(_capture(vis, bbox, views, width, height), axis=1))
    return pictures


def cutaway(centres: np.ndarray, normals: np.ndarray, eye, room=None, floor=None, top=None) -> np.ndarray:
    """Which faces of a mesh (their (F,3) `centres` and unit `normals`, world, +Z up) to keep for a
    camera at `eye` (3,) in a room (`room`: its (2,3) bounds, `floor`: z): the ceiling goes (faces
    higher than 1.9 m above the floor and above `top`), and, when nothing says what must stay in
    sight, the upright faces in the outer 30% of the room on the sides that face the eye (its walls
    there). What hides a body is found by rays instead (`interact.viz.cutaway.occluding_faces`)."""
    c = centres
    keep = np.ones(len(c), bool)
    if room is None:
        return keep
    lo, hi = np.asarray(room, float)
    base = float(floor) if floor is not None else float(lo[2])
    keep &= c[:, 2] <= max(base + 1.9, -np.inf if top is None else top)
    if top is None:
        mid, half = (lo + hi) / 2, (hi - lo) / 2
        look = (eye - mid)[:2]
        upright = np.abs(normals[:, 2]) < 0.3
        for axis in (0, 1):
            for sign in (1.0, -1.0):
                if sign * look[axis] > 0.3 * np.linalg.norm(look):
                    keep &= ~(upright & (sign * (c[:, axis] - mid[axis]) > 0.7 * half[axis]))
    return keep


def _normalise(meshes) -> list:
    import trimesh

    if isinstance(meshes, (trimesh.Trimesh, tuple)):
        meshes = [meshes]
    items, default_i = [], 0
    for entry in meshes:
        rgb = None
        if isinstance(entry, tuple):
            entry, rgb = entry
        if not isinstance(entry, trimesh.Trimesh):
            raise InteractError(f"render_views takes trimesh.Trimesh meshes, got {type(entry).__name__}")
        if rgb is None and not _has_own_colours(entry):
            rgb = BODY_COLOUR if default_i == 0 else SCENE_COLOURS[(default_i - 1) % len(SCENE_COLOURS)]
            default_i += 1
        items.append((entry, rgb))
    return items


def _has_own_colours(mesh) -> bool:
    visual = mesh.visual
    return getattr(visual, "kind", None) in ("vertex", "face")


def _turn(vertices: np.ndarray, up: str) -> np.ndarray:
    if up == "y":  # +90 deg about X: (x, y, z) -> (x, -z, y)
        return np.stack([vertices[:, 0], -vertices[:, 2], vertices[:, 1]], axis=1)
    return vertices


def _arrays(mesh, rgb, up: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertices, faces, per-vertex colours in [0, 1]) of a mesh as it is drawn (turned to +Z up)."""
    vertices = _turn(np.asarray(mesh.vertices, dtype=np.float64), up)
    faces = np.asarray(mesh.faces, dtype=np.int32)
    if rgb is not None:
        colours = _solid(rgb, len(vertices))
    elif mesh.visual.kind == "vertex":
        colours = np.asarray(mesh.visual.vertex_colors, dtype=np.float64)[:, :3] / 255.0
    else:  # face colours: one vertex per face corner so each face keeps its colour
        fc = np.asarray(mesh.visual.face_colors, dtype=np.float64)[:, :3] / 255.0
        vertices = vertices[faces.reshape(-1)]
        faces = np.arange(len(vertices), dtype=np.int32).reshape(-1, 3)
        colours = np.repeat(fc, 3, axis=0)
    return vertices, faces, np.ascontiguousarray(colours)


def _solid(rgb, n: int) -> np.ndarray:
    """(n, 3) colours in [0, 1] of one colour `rgb`, given in [0, 1] or 0-255."""
    rgb = np.asarray(rgb, dtype=np.float64)
    return np.ascontiguousarray(np.broadcast_to(rgb / 255.0 if rgb.max() > 1.0 else rgb, (n, 3)))


def _kept_faces(arrays, keep: np.ndarray):
    """A mesh's arrays (`_arrays`) with the faces where `keep` (F,) holds, and the vertices they use."""
    vertices, faces, colours = arrays
    faces = faces[keep]
    used, faces = np.unique(faces, return_inverse=True)
    return vertices[used], faces.reshape(-1, 3).astype(np.int32), colours[used]


def _geometry(vertices: np.ndarray, faces: np.ndarray, colours: np.ndarray):
    import open3d as o3d

    geom = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(vertices), o3d.utility.Vector3iVector(faces))
    geom.vertex_colors = o3d.utility.Vector3dVector(colours)
    geom.compute_vertex_normals()
    return geom


def _union_bbox(arrays) -> np.ndarray:
    lo = np.min([v.min(0) for v, _, _ in arrays], axis=0)
    hi = np.max([v.max(0) for v, _, _ in arrays], axis=0)
    return np.stack([lo, hi])


def _bbox_of(target, up: str) -> np.ndarray:
    import trimesh

    if isinstance(target, trimesh.Trimesh):
        target = [target]
    if isinstance(target, (list, tuple)) and target and isinstance(target[0], trimesh.Trimesh):
        pts = np.concatenate([_turn(np.asarray(m.vertices, dtype=np.float64), up) for m in target])
        return np.stack([pts.min(0), pts.max(0)])
    box = np.asarray(target, dtype=np.float64).reshape(2, 3)
    corners = _turn(_corners(box), up)
    return np.stack([corners.min(0), corners.max(0)])


def _corners(box: np.ndarray) -> np.ndarray:
    idx = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
    return np.stack([box[idx[:, 0], 0], box[idx[:, 1], 1], box[idx[:, 2], 2]], axis=1)


def camera_pose(view, bbox: np.ndarray, width: int, height: int, fov_deg: float = FOV_DEG):
    """World-to-camera extrinsic (4,4) for a view that frames `bbox` ((2,3), world +Z up): a name
    from `VIEWS` or an (azimuth, elevation) pair in degrees (azimuth from -Y toward +X)."""
    azim, elev = np.radians(VIEWS[view] if isinstance(view, str) else view)
    # direction from the target toward the camera
    back = np.array([np.sin(azim) * np.cos(elev), -np.cos(azim) * np.cos(elev), np.sin(elev)])
    world_up = np.array([0.0, 1.0, 0.0]) if elev > np.radians(80) else np.array([0.0, 0.0, 1.0])
    right = np.cross(world_up, back)
    right /= np.linalg.norm(right)
    cam_up = np.cross(back, right)
    centre = bbox.mean(axis=0)
    rel = _corners(bbox) - centre
    half_w = np.abs(rel @ right).max() * 1.08
    half_h = np.abs(rel @ cam_up).max() * 1.08
    depth = np.abs(rel @ back).max()
    tan_v = np.tan(np.radians(fov_deg) / 2)
    tan_h = tan_v * width / height
    dist = max(half_w / tan_h, half_h / tan_v) + depth
    eye = centre + back * dist
    # Open3D camera: x right, y down, z forward (toward the scene)
    rot = np.stack([right, -cam_up, -back])
    extrinsic = np.eye(4)
    extrinsic[:3, :3] = rot
    extrinsic[:3, 3] = -rot @ eye
    return extrinsic


@contextmanager
def _lit_window(width: int, height: int):
    """A hidden window with the pictures' lights, closed on leaving."""
    vis = _open_window(width, height)
    try:
        apply_lighting(vis)
        yield vis
    finally:
        vis.destroy_window()


def _capture(vis, bbox, views: Iterable, width: int, height: int) -> list[np.ndarray]:
    """What the window's geometry looks like from each view, framed on `bbox`."""
    import open3d as o3d

    ctrl = vis.get_view_control()
    fy = height / 2 / np.tan(np.radians(FOV_DEG) / 2)
    intrinsic = o3d.camera.PinholeCameraIntrinsic(width, height, fy, fy, width / 2 - 0.5, height / 2 - 0.5)
    frames = []
    for view in views:
        params = o3d.camera.PinholeCameraParameters()
        params.intrinsic = intrinsic
        params.extrinsic = camera_pose(view, bbox, width, height)
        ctrl.convert_from_pinhole_camera_parameters(params, allow_arbitrary=True)
        ctrl.set_constant_z_near(0.01)
        ctrl.set_constant_z_far(1000.0)
        vis.poll_events()
        vis.update_renderer()
        buf = np.asarray(vis.capture_screen_float_buffer(do_render=True))
        frames.append((np.clip(buf, 0, 1) * 255).round().astype(np.uint8))
    return frames


def apply_lighting(vis, offscreen: bool = True) -> None:
    """Key, fill and rim lights (instead of Open3D's single default light) on a legacy
    visualiser; `offscreen` also sets the picture background and shows back faces."""
    import json
    import tempfile

    opt = vis.get_render_option()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "render_option.json"
        opt.save_to_json(str(path))
        spec = json.loads(path.read_text())
        for light, values in LIGHTS.items():
            for key, value in values.items():
                spec[f"{light}_{key}"] = value
            spec[f"{light}_color"] = [1.0, 1.0, 1.0]
        spec["light_ambient_color"] = list(AMBIENT)
        if offscreen:
            spec["background_color"] = list(BACKGROUND)
            spec["mesh_show_back_face"] = True
        spec["light_on"] = True
        path.write_text(json.dumps(spec))
        opt.load_from_json(str(path))


def ensure_runtime_dir() -> None:
    """GLFW/Mesa want XDG_RUNTIME_DIR (and print an error line without it): give them a private one."""
    if not os.environ.get("XDG_RUNTIME_DIR"):
        import tempfile

        os.environ["XDG_RUNTIME_DIR"] = tempfile.mkdtemp(prefix="interact-xdg-")


def _open_window(width: int, height: int):
    ensure_runtime_dir()
    import open3d as o3d

    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    vis = o3d.visualization.Visualizer()
    if vis.create_window(visible=False, width=width, height=height):
        return vis
    if not os.environ.get("DISPLAY") and _start_xvfb():
        vis = o3d.visualization.Visualizer()
        if vis.create_window(visible=False, width=width, height=height):
            return vis
    raise InteractError(
        "could not open an offscreen OpenGL context: install libegl1 (EGL) or xvfb (tools/setup.sh does both)"
    )


def start_drawing_process() -> bool:
    """Draw this process's pictures in a second one started now (`interact.viz.render_process`):
    call it before importing torch. True if it runs."""
    return render_process.start(warm_up, DRAWINGS, stop_xvfb)


def warm_up() -> None:
    """Import Open3D and open and close one hidden window (starting Xvfb if it is needed), so
    that the first picture does not wait for them; a failure here is left to that picture to report."""
    try:
        _open_window(64, 48).destroy_window()
    except InteractError:
        pass


def stop_xvfb() -> None:
    """Stop the Xvfb server this process started, if any (a process that leaves through os._exit,
    as a forked one does, runs no atexit handler)."""
    global _XVFB
    if _XVFB is not None:
        _XVFB.terminate()
        _XVFB = None


def _start_xvfb() -> bool:
    """Start a private Xvfb server for this process and point DISPLAY at it."""
    global _XVFB
    if _XVFB is not None:
        return True
    exe = shutil.which("Xvfb")
    if exe is None:
        return False
    for n in range(90 + os.getpid() % 50, 200):
        if Path(f"/tmp/.X11-unix/X{n}").exists() or Path(f"/tmp/.X{n}-lock").exists():
            continue
        proc = subprocess.Popen(
            [exe, f":{n}", "-screen", "0", "1280x1024x24", "+extension", "GLX", "-nolisten", "tcp"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        for _ in range(50):
            if Path(f"/tmp/.X11-unix/X{n}").exists():
                break
            if proc.poll() is not None:
                break
            time.sleep(0.1)
        if proc.poll() is None:
            _XVFB = proc
            os.environ["DISPLAY"] = f":{n}"
            atexit.register(proc.terminate)
            return True
    return False


def _write_png(path: Path, picture: np.ndarray) -> None:
    import open3d as o3d

    if not o3d.io.write_image(str(path), o3d.geometry.Image(np.ascontiguousarray(picture))):
        raise InteractError(f"could not write {path}: check the folder is writable")


DRAWINGS = {"passes": draw_passes, "cut": draw_cut, "frames": draw_frames}   # what the drawing process draws, by name
