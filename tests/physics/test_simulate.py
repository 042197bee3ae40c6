"""Known cases and the simulator's verdicts: what rests stays, what is off balance or in the air
is flagged, what was pushed into an object comes out."""

import numpy as np
import pytest

from interact.physics.simulate import simulate
from tests.physics.conftest import lying, seated, standing, vertices_of

SEAT = dict(body_part="buttocks", object_part="bench.seat", kind="on")
SOLES = dict(body_part="soles", object_part="floor.surface", kind="on")
BACK = dict(body_part="back", object_part="bed.mattress", kind="on")


@pytest.fixture(scope="module")
def runs(body, scenes):
    """Each case simulated once (2 s each, about a second of CPU)."""
    cases = {
        "seated": (seated(body), "bench", [SEAT, SOLES]),
        "lying": (lying(body), "bedroom", [BACK]),
        "standing": (standing(body), "empty_room", [SOLES]),
        "leaning_30": (standing(body, 30.0), "empty_room", [SOLES]),
        "above_seat_20cm": (seated(body, lift=0.20), "bench", [SEAT]),
        "in_mattress_5cm": (lying(body, lift=-0.05), "bedroom", [BACK]),
    }
    return {k: simulate(body, p, scenes[s], rels) for k, (p, s, rels) in cases.items()}


def test_seated_on_the_bench_is_stable_and_the_seat_carries_the_weight(runs):
    r = runs["seated"].report
    assert r["stable"] and not r["fell"] and r["root_displacement_m"] < 0.05
    seat, soles = r["contacts"]
    assert seat["weight_share"] > 0.5 and seat["weight_share"] > soles["weight_share"] > 0.0
    assert r["support_share"] == pytest.approx(1.0, abs=0.05)     # seat and floor carry it all
    assert r["penetration"]["peak_m"] < 0.01 and not r["strained_joints"] and r["warnings"] == []


def test_lying_on_the_bed_is_stable_on_the_mattress(runs):
    r = runs["lying"].report
    assert r["stable"] and r["root_displacement_m"] < 0.02
    assert r["contacts"][0]["weight_share"] > 0.9


def test_standing_upright_is_stable_on_the_feet(runs):
    r = runs["standing"].report
    assert r["stable"] and r["contacts"][0]["weight_share"] > 0.9
    assert 0.01 < r["support_margin_m"] < 0.15      # the mass centre inside the feet's support


def test_support_margin_is_signed_distance_to_the_support_polygon():
    from interact.physics.simulate import support_margin

    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 2.0]], float)
    sdf = np.array([0, 0, 0, 0, 1.0])             # the top point touches nothing
    assert support_margin(np.array([0.5, 0.2, 1.0]), square, sdf) == pytest.approx(0.2)
    assert support_margin(np.array([1.3, 0.5, 1.0]), square, sdf) == pytest.approx(-0.3)
    assert support_margin(np.array([0.5, 0.5, 1.0]), square[:2], sdf[:2]) is None


def test_standing_30_degrees_off_balance_falls(runs):
    sim = runs["leaning_30"]
    r = sim.report
    assert r["fell"] and r["moved"] and not r["stable"]
    assert r["head_drop_m"] > 0.5                      # it went down, not just sideways
    assert r["support_margin_m"] < 0                  # its mass centre was beyond its toes
    assert sim.joints[-1, 0, 1] < sim.joints[0, 0, 1] - 0.3   # forward (-Y), the way it leant


def test_body_left_20cm_above_the_seat_drops_onto_it(runs):
    r = runs["above_seat_20cm"].report
    assert r["fell"] and r["moved"] and not r["stable"]
    assert r["pelvis_drop_m"] == pytest.approx(0.20, abs=0.03)
    assert r["loads"]["bench.seat"] > 0.5              # and then the seat carries it


def test_body_pushed_5cm_into_the_mattress_is_pushed_out(runs):
    sim = runs["in_mattress_5cm"]
    p = sim.report["penetration"]
    assert p["start_m"] == pytest.approx(0.05, abs=0.005)
    assert p["end_m"] < 0.005
    rise = sim.joints[-1, 0, 2] - sim.joints[0, 0, 2]
    assert rise == pytest.approx(0.05, abs=0.01)       # the pelvis came up by the depth it was in


def test_frames_start_at_the_given_pose_and_cover_2_seconds(body, runs):
    sim = runs["seated"]
    assert sim.times[0] == 0.0 and sim.times[-1] == pytest.approx(2.0)
    assert all(v.shape[0] == len(sim.times) for v in sim.frames.values())
    assert np.abs(sim.vertices[0] - vertices_of(body, seated(body))).max() < 1e-4


def test_torques_are_reported_against_human_limits(runs):
    t = runs["seated"].report["torques"]
    assert len(t) == 21
    assert all(0 <= j["mean_nm"] <= j["peak_nm"] + 1e-6 and j["peak_nm"] <= 1.0001 * j["limit_nm"] * 3 ** 0.5
               for j in t.values())
    assert t["left_hip"]["limit_nm"] > t["left_wrist"]["limit_nm"]
