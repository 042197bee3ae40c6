"""Inside and outside of faulty meshes: soups, open pieces, flipped and mixed normals, duplicated
faces, one-sided room shells. Each fault is built here; the SDF must keep its sign."""

import numpy as np
import pytest
import trimesh

from interact.scene import Scene
from tests.scene.analytic import box_sdf
from tests.scene.conftest import soup as _soup

C, EXT = np.array([0.0, 0.0, 0.5]), np.array([0.6, 0.4, 0.3])


def _box():
    return trimesh.creation.box(extents=EXT, transform=trimesh.transformations.translation_matrix(C))


def _faulty(kind: str) -> trimesh.Trimesh:
    rng = np.random.default_rng(0)
    b = _box()
    if kind == "soup":         # merged, a soup closes up: ray parity needs no orientation
        return _soup(b, rng)
    if kind == "open_soup":
        return _soup(_faulty("open"), rng)
    if kind == "flipped":
        b.invert()
        return b
    if kind == "duplicated":   # every face twice, the copy the other way round
        return trimesh.Trimesh(b.vertices, np.concatenate([b.faces, b.faces[:, ::-1]]), process=False)
    keep = (b.face_normals[:, 2] > -0.5) & (b.face_normals[:, 0] > -0.5)   # no bottom, no -X side
    if kind == "open":
        return trimesh.Trimesh(b.vertices, b.faces[keep], process=False)
    if kind == "mixed":        # open and half the faces flipped
        f = b.faces[keep].copy()
        f[::2] = f[::2, ::-1]
        return trimesh.Trimesh(b.vertices, f, process=False)
    raise ValueError(kind)


@pytest.mark.parametrize("kind,method", [("soup", "closed"), ("open_soup", "winding"), ("flipped", "closed"),
                                         ("duplicated", "closed"),
                                         ("open", "winding"), ("mixed", "winding")])
def test_faulty_furniture_keeps_its_inside(tmp_path, kind, method):
    path = tmp_path / f"{kind}.ply"
    _faulty(kind).export(path)
    s = Scene.load(path)
    o = s.object(kind)
    assert o.inside == method and f"inside by {method}" in s.summary()
    pts = np.array([C, C + [0.2, 0.1, 0.05], C + [0.0, 0.0, 0.1], C + [0.5, 0.0, 0.0], C + [0.0, 0.0, 0.3]])
    exact = s.sdf(pts, exact=True)
    grid = s.sdf(pts)
    want = np.minimum(box_sdf(pts, C, EXT), pts[:, 2] - s.floor_height)
    assert np.all(exact[:3] < 0) and np.all(exact[3:] > 0)
    assert np.allclose(exact, want, atol=2e-3)
    assert np.allclose(grid, want, atol=s.sdf_grid().voxel_size)


def test_room_air_is_free_and_its_furniture_solid(room):
    o = room.object("kitchen")
    assert o.inside == "flood"
    air = [[0.0, 0.0, 1.2], [-1.5, -1.0, 0.5], [2.0, 1.5, 2.2]]
    counter = [[-1.0, 1.55, 0.6], [0.3, 1.5, 0.9]]
    wall_beyond = [[0.0, 0.0, 3.5]]
    d = room.sdf(np.array(air + counter + wall_beyond))
    assert np.all(d[:3] > 0.3) and np.all(d[3:5] < -0.05) and d[5] > 0


def test_room_floor_is_where_people_stand(room):
    assert abs(room.floor_height - 0.12) < 0.02     # the slab's top, not its underside at z = 0


def test_room_parts_are_discovered_and_named(room):
    o = room.object("kitchen")
    classes = {p.split(".", 1)[1]: c for p, c in o.classes.items()}
    assert classes.get("counter") == "counter"
    assert classes.get("seat") == "seat" and classes.get("backrest") == "backrest"
    assert sum(c == "wall" for c in classes.values()) >= 4
    top = room.part_mesh("kitchen.counter").bounds
    assert abs(top[1, 2] - 1.02) < 0.01
    # the chair faces away from its backrest (+X .. the backrest is at -Y: facing +Y)
    front, facing = o.fronts["kitchen.seat"]
    assert facing[1] > 0.9
    # the counter's user stands on its open side (-Y of it), facing it
    front, facing = o.fronts["kitchen.counter"]
    assert front[1] < -0.9 and facing[1] > 0.9
    acts = {(a.action, tuple(c.object_part for c in a.contacts)) for a in o.affordances}
    assert ("sit_back", ("kitchen.seat", "kitchen.backrest")) in acts
    assert ("sit_on", ("kitchen.counter",)) in acts
    assert any("worktop" in ph for a in o.affordances for ph in a.phrases)
