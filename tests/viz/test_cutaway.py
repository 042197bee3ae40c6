"""Cut-away by rays: exactly the faces between the camera and the body are dropped."""

from __future__ import annotations

import numpy as np
import trimesh

from interact.viz.cutaway import eye_of, occluding_faces
from interact.viz.overlays import frame_points


def test_walls_in_the_way_go_and_the_rest_stays():
    body = np.random.default_rng(0).uniform([-0.2, -0.2, 0.0], [0.2, 0.2, 1.7], (200, 3))
    eye = np.array([0.0, -5.0, 1.0])
    front = trimesh.creation.box((4.0, 0.1, 3.0), trimesh.transformations.translation_matrix([0, -2, 1.5]))
    behind = trimesh.creation.box((4.0, 0.1, 3.0), trimesh.transformations.translation_matrix([0, 2, 1.5]))
    fine = trimesh.creation.box((4.0, 0.1, 3.0), trimesh.transformations.translation_matrix([0, -1, 1.5])).subdivide().subdivide()
    side = trimesh.creation.box((0.1, 4.0, 3.0), trimesh.transformations.translation_matrix([3, 0, 1.5]))
    masks = occluding_faces([front, behind, fine, side], eye, body)
    n_front = front.face_normals[masks[0]]
    assert masks[0].any() and np.allclose(np.abs(n_front[:, 1]), 1.0)          # both faces of the near wall
    assert not masks[1].any() and not masks[3].any()                           # behind and beside: kept
    # of a finely divided wall, only the faces in front of the body go: a hole, not the wall
    gone = fine.triangles_center[masks[2]]
    assert 0 < masks[2].sum() < 0.5 * len(fine.faces)
    assert np.abs(gone[:, 0]).max() < 1.2 and gone[:, 2].min() > -0.2


def test_eye_of_a_framing_is_where_it_looks_from():
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.8]])
    E = frame_points(pts, (0.0, 10.0), 4 / 3)
    eye = eye_of(E)
    assert eye[1] < -1.0 and abs(eye[0]) < 1e-9                                # in front (-Y), on the body's axis
    np.testing.assert_allclose((E @ np.append(eye, 1.0))[:3], 0.0, atol=1e-9)

