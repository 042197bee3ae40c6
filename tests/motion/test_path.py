"""Walkable floor and paths: around obstacles, up stairs, circles on free floor."""

import numpy as np
import pytest

from interact.motion import path
from interact.motion.metrics import fit_circle
from interact.scene import Scene


def test_path_goes_round_the_bench_not_through_it():
    scene = Scene.load("bench")
    fm = path.floor_map(scene)
    route = path.plan(fm, [0.0, -1.2], [0.0, 1.2])
    dense = np.concatenate([np.linspace(a, b, 20) for a, b in zip(route[:-1], route[1:])])
    pts = np.column_stack([dense, np.full(len(dense), 0.5)])
    assert scene.sdf(pts, exact=True).min() > 0.25          # the body's centre keeps its room at hip height
    assert np.abs(dense[:, 0]).max() > 0.6                  # it had to go round the 1.2 m bench
    assert np.linalg.norm(route[-1] - [0.0, 1.2]) < 0.05


def test_stairs_are_walkable_and_rise_step_by_step():
    fm = path.floor_map(Scene.load("stairs"))
    route = path.plan(fm, [0.0, 1.5], [0.0, -0.55])
    dense = np.concatenate([np.linspace(a, b, 50) for a, b in zip(route[:-1], route[1:])])
    z = fm.height_at(dense)
    assert z[0] == pytest.approx(0.0, abs=1e-3) and z[-1] == pytest.approx(0.85, abs=0.01)
    assert np.diff(z).max() <= path.MAX_RISE
    assert not fm.is_free(np.array([[0.0, -0.75]]))[0]       # the drop behind the top step


def test_clockwise_circle_on_free_floor():
    fm = path.floor_map(Scene.load("empty_room"))
    for clockwise in (True, False):
        c = path.circle(fm, [0.0, 0.0], 0.0, clockwise)
        fit = fit_circle(c)
        assert 1.0 <= fit["radius_m"] <= 3.0 and fit["rms_m"] < 0.01
        assert (fit["swept_deg"] < -350) if clockwise else (fit["swept_deg"] > 350)
        assert fm.is_free(c).all()


def test_the_walkable_floor_is_the_roomiest_region():
    """empty_room's floor runs on outside its walls; the ring outside is larger than the room but
    narrow: walks happen inside."""
    from interact.motion import path
    from interact.scene import Scene

    fm = path.floor_map(Scene.load("empty_room"))
    assert fm.in_main(np.array([0.0, 0.0]))
    assert not fm.in_main(np.array([3.2, -2.75]))
    assert fm.clearance.max() > 1.2


def test_motion_penetration_is_the_per_body_measure_frame_by_frame():
    """metrics.penetration over (T, V) at once reads what measure.penetration reads on each frame."""
    from interact import measure
    from interact.motion.metrics import penetration

    rng = np.random.default_rng(0)
    for dtype in (np.float32, np.float64):
        sdf = rng.normal(0.05, 0.03, (12, 500)).astype(dtype)
        sdf[3] = np.abs(sdf[3]) + 0.01                          # a frame with nothing inside
        pen = penetration(sdf)
        per = [measure.penetration(f) for f in sdf]
        assert pen["per_frame_max_m"] == np.round(np.array([p["max"] for p in per], dtype), 4).tolist()
        assert pen["penetration_mean_m"] == round(float(np.mean([p["mean"] for p in per])), 5)
        assert pen["worst_frame"] == int(np.argmax([p["max"] for p in per]))
        assert pen == penetration(sdf, measure.deepest_penetration(sdf))
