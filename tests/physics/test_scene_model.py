"""Scene solids become exact primitives where they are boxes, CoACD pieces where not (cached)."""

import numpy as np
import pytest
import trimesh

from interact.physics.scene_model import decompose, scene_geoms


def test_bench_is_a_plane_and_exact_boxes(scenes):
    geoms = scene_geoms(scenes["bench"])
    kinds = [g.kind for g in geoms]
    assert kinds.count("plane") == 1 and set(kinds) == {"plane", "box"}
    seat = [g for g in geoms if g.part == "bench.seat"]
    assert len(seat) == 1
    top = seat[0].pos[2] + seat[0].size[2]
    assert abs(top - 0.45) < 1e-6                 # the seat's top face where the bench puts it


def test_region_keeps_only_nearby_solids(scenes):
    far = np.array([[10.0, 10.0, 0.0], [11.0, 11.0, 1.0]])
    assert [g.kind for g in scene_geoms(scenes["bench"], far)] == ["plane"]


def test_a_torus_is_decomposed_once_then_read_from_the_cache(monkeypatch):
    ring = trimesh.creation.torus(0.3, 0.05, major_sections=24, minor_sections=8)
    pieces = decompose(ring)
    assert len(pieces) >= 4                       # a ring is not convex
    hull_volume = sum(trimesh.convex.convex_hull(p).volume for p in pieces)
    assert ring.volume <= 1.02 * hull_volume < 1.5 * ring.volume
    assert all(np.linalg.norm(p[:, :2], axis=1).min() > 0.2 for p in pieces)   # the hole stays open
    import coacd

    monkeypatch.setattr(coacd, "run_coacd", None)  # a second call must not decompose again
    again = decompose(ring)
    assert len(again) == len(pieces) and all(np.allclose(a, b) for a, b in zip(again, pieces))


def test_an_open_flat_sheet_collides_as_a_thin_slab(scenes):
    """A user mesh that is a single open square (zero thickness) still becomes a convex piece the
    simulator accepts."""
    import mujoco

    from interact.physics.scene_model import MIN_THICKNESS, _piece

    sheet = np.array([[0, 0, 0.5], [1, 0, 0.5], [1, 1, 0.5], [0, 1, 0.5]], float)
    g = _piece("s.top", sheet, np.eye(3), np.zeros(3))
    assert np.ptp(g.vertices[:, 2]) == pytest.approx(MIN_THICKNESS)
    verts = " ".join(f"{x:g}" for x in g.vertices.ravel())
    xml = f'<mujoco><asset><mesh name="p" vertex="{verts}"/></asset><worldbody><geom type="mesh" mesh="p"/></worldbody></mujoco>'
    mujoco.MjModel.from_xml_string(xml)


def test_an_open_mesh_becomes_thin_slabs_near_the_body(tmp_path):
    """A triangle soup (a table top as one open square, a wall sheet 5 m away) is one thin slab
    per triangle, only where the region reaches, and the simulator accepts them."""
    import mujoco

    from interact.physics.scene_model import MIN_THICKNESS
    from interact.scene import Scene

    top = trimesh.Trimesh([[0, 0, 0.7], [1, 0, 0.7], [1, 1, 0.7], [0, 1, 0.7]], [[0, 1, 2], [0, 2, 3]])
    wall = trimesh.Trimesh([[5, 0, 0], [5, 1, 0], [5, 1, 2], [5, 0, 2]], [[0, 1, 2], [0, 2, 3]])
    trimesh.util.concatenate([top, wall]).export(tmp_path / "soup.ply")
    scene = Scene.load(tmp_path / "soup.ply")
    region = np.array([[-0.5, -0.5, 0.0], [1.5, 1.5, 2.0]])
    geoms = [g for g in scene_geoms(scene, region) if g.kind == "mesh"]
    assert len(geoms) == 2                                   # the table's two triangles, not the wall's
    for g in geoms:
        assert g.vertices.shape == (6, 3) and np.ptp(g.vertices[:, 2]) == pytest.approx(MIN_THICKNESS)
        assert abs(g.vertices[:, 2].mean() - 0.7) < 1e-6
    assets = "".join(f'<mesh name="m{i}" vertex="{" ".join(f"{x:g}" for x in g.vertices.ravel())}"/>'
                     for i, g in enumerate(geoms))
    bodies = "".join(f'<geom type="mesh" mesh="m{i}"/>' for i in range(len(geoms)))
    mujoco.MjModel.from_xml_string(f"<mujoco><asset>{assets}</asset><worldbody>{bodies}</worldbody></mujoco>")
