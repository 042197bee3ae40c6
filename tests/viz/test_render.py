"""Offscreen rendering: real Open3D, real PNGs."""

import numpy as np
import pytest
import trimesh

from interact.viz import VIEWS, render_views
from interact.viz.render import camera_pose


def _read_png(path):
    import open3d as o3d

    return np.asarray(o3d.io.read_image(str(path)))


@pytest.fixture(scope="module")
def scene():
    floor = trimesh.creation.box((2.0, 2.0, 0.02))
    floor.apply_translation((0, 0, -0.01))
    body = trimesh.creation.capsule(height=1.2, radius=0.25)
    body.apply_translation((0, 0, 0.85))
    arm = trimesh.creation.box((0.8, 0.1, 0.1))
    arm.apply_translation((0.6, 0, 1.3))  # sticks out toward +X
    return body, arm, floor


def test_render_writes_side_by_side_png(tmp_path, scene):
    body, arm, floor = scene
    out = render_views([body, (arm, (0.9, 0.1, 0.1)), floor], tmp_path / "v.png", size=(200, 160))
    img = _read_png(out)
    assert img.shape == (160, 400, 3)
    # not blank: many non-background pixels in each view, and the body colour is present
    for view in (img[:, :200], img[:, 200:]):
        assert (view.reshape(-1, 3) < 245).any(axis=1).mean() > 0.1
    red = (img[..., 0] > 150) & (img[..., 1] < 90) & (img[..., 2] < 90)
    assert red.sum() > 20


def test_front_view_shows_plus_x_on_the_right(tmp_path, scene):
    _, arm, _ = scene
    out = render_views([(arm, (0.9, 0.1, 0.1))], tmp_path / "a.png", views=("front", "back"), size=(200, 200),
                       target=np.array([[-1.0, -1.0, 0.0], [1.0, 1.0, 2.0]]))
    img = _read_png(out)
    cols = np.nonzero((img[..., 0] > 150) & (img[..., 1] < 90))[1]
    front, back = cols[cols < 200], cols[cols >= 200] - 200
    assert front.mean() > 110 and back.mean() < 90


def test_y_up_meshes_render_upright(tmp_path):
    # a tall thin box along +Y (SMPL frame) must appear tall in the picture with up="y"
    tall = trimesh.creation.box((0.2, 1.6, 0.2))
    img = _read_png(render_views([tall], tmp_path / "t.png", views=("front",), size=(200, 200), up="y"))
    rows, cols = np.nonzero((img < 245).any(axis=2))
    assert np.ptp(rows) > 2.5 * np.ptp(cols)


def test_camera_frames_bbox():
    bbox = np.array([[-0.5, -0.3, 0.0], [0.5, 0.3, 1.8]])
    for view in VIEWS:
        ext = camera_pose(view, bbox, 320, 240)
        rot = ext[:3, :3]
        assert np.allclose(rot @ rot.T, np.eye(3), atol=1e-9)
        centre_cam = rot @ bbox.mean(0) + ext[:3, 3]
        assert centre_cam[2] > 0 and np.allclose(centre_cam[:2], 0, atol=1e-9)


def test_unknown_view_is_a_user_error(tmp_path, scene):
    from interact.errors import InteractError

    with pytest.raises(InteractError):
        render_views([scene[0]], tmp_path / "x.png", views=("sideways",))


DRAW_IN_PROCESS = """
import sys
import numpy as np
import trimesh
from interact.viz import render_process, render_views
from interact.viz.render import start_drawing_process

assert start_drawing_process()

body = trimesh.creation.capsule(height=1.2, radius=0.25)
arm = trimesh.creation.box((0.8, 0.1, 0.1))
arm.apply_translation((0.6, 0, 0.3))
out = sys.argv[1]
render_views([body, (arm, (0.9, 0.1, 0.1))], out + "/far.png", size=(120, 100))
room = trimesh.creation.box((4.0, 4.0, 2.5))
room.apply_translation((0, 0, 1.25))
render_views([body, room], out + "/cut.png", size=(120, 100),
             cut=dict(focus=body.bounds, points=body.vertices[::10], room=room.bounds, floor=0.0))
print("open3d here after the drawing process drew:", "open3d" in sys.modules)
render_process._PROCESS[0].kill()   # the drawing process is gone: this process draws instead
render_process._PROCESS[0].join()
render_views([body, (arm, (0.9, 0.1, 0.1))], out + "/here.png", size=(120, 100))
print("open3d here after drawing itself:", "open3d" in sys.modules, render_process.running())
"""


def test_the_drawing_process_draws_what_this_process_would(tmp_path):
    """A command that starts the drawing process gets the same picture without importing Open3D
    itself, cut-away views of a room included; if that process stops, the picture is drawn in the
    command's own process."""
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-c", DRAW_IN_PROCESS, str(tmp_path)], capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    assert "open3d here after the drawing process drew: False" in run.stdout
    assert "open3d here after drawing itself: True False" in run.stdout
    far, here = _read_png(tmp_path / "far.png"), _read_png(tmp_path / "here.png")
    assert far.shape == here.shape == (100, 240, 3)
    assert (far.reshape(-1, 3) < 245).any(axis=1).mean() > 0.05
    assert np.mean(far != here) < 1e-3   # the same drawing code; a few edge pixels may differ
    cut = _read_png(tmp_path / "cut.png")   # the room's walls and ceiling cut away: the body in sight
    assert ((cut[..., 0] > 150) & (cut[..., 2] < 150)).mean() > 0.01


def test_the_drawing_process_is_not_started_once_torch_is_loaded():
    import torch  # noqa: F401 (forking after torch has started its threads is not safe)

    from interact.viz import render_process
    from interact.viz.render import start_drawing_process

    assert not start_drawing_process() and not render_process.running()


def test_frames_of_a_moving_mesh_are_what_render_views_draws_of_each(tmp_path, scene):
    """`render_frames` draws the static meshes once and updates the moving one: the same pictures
    as a `render_views` call per frame, for a mesh that moves and changes shape."""
    from interact.viz.render import render_frames

    body, _, floor = scene
    statics = [(floor, (0.7, 0.7, 0.75))]
    v = np.asarray(body.vertices)
    frames = np.stack([v * [1.0, 1.0, 1.0 - 0.2 * k] + [0.3 * k, 0, 0] for k in range(3)])   # squashed and moved
    views, target = [(30.0, 15.0), (-60.0, 15.0)], np.array([[-1.0, -1.0, 0.0], [1.5, 1.0, 2.0]])
    pictures = render_frames(statics, frames, body.faces, (0.9, 0.55, 0.35), views, (160, 120), target)
    assert len(pictures) == 3 and pictures[0].shape == (120, 320, 3) and pictures[0].dtype == np.uint8
    for k, f in enumerate(frames):
        each = _read_png(render_views(statics + [(trimesh.Trimesh(f, body.faces, process=False), (0.9, 0.55, 0.35))],
                                      tmp_path / f"{k}.png", views=views, size=(160, 120), target=target))
        assert np.mean(pictures[k] != each) < 1e-3, k
    assert np.mean(pictures[0] != pictures[2]) > 0.01   # the mesh did move


def test_a_cut_away_keeps_the_faces_a_submesh_would():
    """The cut-away views draw a mesh's kept faces from its arrays: the same vertices, faces and
    colours as trimesh's submesh of them (which would also repack any textures), and a mesh with
    face colours keeps each kept face's colour."""
    from interact.viz.render import _arrays, _kept_faces

    mesh = trimesh.creation.icosphere(subdivisions=2)
    keep = mesh.triangles_center[:, 2] < 0.3
    got, want = _kept_faces(_arrays(mesh, (0.2, 0.4, 0.6), "z"), keep), _arrays(mesh.submesh([keep], append=True),
                                                                                 (0.2, 0.4, 0.6), "z")
    for g, w in zip(got, want):
        np.testing.assert_array_equal(g, w)
    mesh.visual.face_colors = np.random.default_rng(1).integers(0, 255, (len(mesh.faces), 4))
    (v, f, c), (V, F, C) = _kept_faces(_arrays(mesh, None, "z"), keep), _arrays(mesh, None, "z")
    np.testing.assert_array_equal(v[f], V[F[keep]])
    np.testing.assert_array_equal(c[f], C[F[keep]])
