"""Suite checks on hand-placed default-body poses in real built-in scenes (no optimisation)."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest
import torch

from interact.errors import InteractError
from interact.eval.checks import CHECKS, SPECS, run_checks, validate_checks
from interact.result import read_result


@pytest.fixture(scope="module")
def body():
    from interact.body import BodyModel

    return BodyModel.default()


@pytest.fixture(scope="module")
def scenes():
    from interact.scene import Scene

    return {n: Scene.load(n) for n in ("empty_room", "bench")}


def pose(body, scene, orient=(math.pi / 2, 0, 0), bend=None, xy=(0.0, 0.0), lift=0.0, base=None):
    """The default body posed by hand: `orient` axis-angle (default: upright, +Z up), `bend`
    {joint index: axis-angle}, its lowest vertex `lift` m above `base` (default: the floor) at `xy`."""
    body_pose = torch.zeros(1, 63)
    for j, aa in (bend or {}).items():
        body_pose[0, 3 * (j - 1):3 * j] = torch.tensor(aa)
    out = body(global_orient=torch.tensor([orient], dtype=torch.float32), body_pose=body_pose)
    V, J = out.vertices[0].numpy().astype(np.float64), out.joints[0].numpy().astype(np.float64)
    z0 = (scene.floor_height or 0.0) if base is None else base
    shift = np.array([xy[0] - V[:, 0].mean(), xy[1] - V[:, 1].mean(), z0 + lift - V[:, 2].min()])
    return SimpleNamespace(vertices=V + shift, joints=J + shift, body=body, scene=scene, rows=[{}], intent=None)


def passed(checks, result):
    return [r["passed"] for r in run_checks(checks, result)]


@pytest.fixture(scope="module")
def standing(body, scenes):
    return pose(body, scenes["empty_room"], lift=0.002)


def test_standing(standing):
    res = run_checks([
        {"check": "feet_on", "part": "floor.surface", "within": 0.03},
        {"check": "not_floating"},
        {"check": "non_collision", "min": 0.98},
        {"check": "penetration", "max": 0.01},
        {"check": "torso", "orientation": "vertical", "tolerance": 15},
        {"check": "torso", "orientation": "horizontal", "tolerance": 30},
        {"check": "joint_angle", "joint": ["left_knee", "right_knee"], "min": 165},
        {"check": "joint_angle", "joint": "left_knee", "min": 60, "max": 120},
        {"check": "joint_angle", "joint": "left_hip", "min": 150},
        {"check": "height", "joint": ["left_wrist", "right_wrist"], "above_joint": "head"},
        {"check": "height", "joint": "head", "min": 1.3, "max": 2.2},
        {"check": "relation", "body_part": "soles", "object_part": "floor.surface", "within": 0.02},
        {"check": "relation", "body_part": "hands", "object_part": "floor.surface"},
        {"check": "relation", "body_part": ["left_hand", "left_sole"], "object_part": "floor.surface", "any": True},
        {"check": "near", "joints": ["left_ankle", "right_ankle"], "part": "floor.surface", "within": 0.15},
        {"check": "near", "joints": ["left_index3", "left_ankle"], "part": "floor.surface", "within": 0.15},
        {"check": "near", "joints": ["left_index3", "left_ankle"], "part": "floor.surface", "within": 0.15,
         "any": True},
    ], standing)
    assert [r["passed"] for r in res] == [True, True, True, True, True, False, True, False, True, False, True,
                                          True, False, True, True, False, True], res
    assert all(set(r) == {"check", "passed", "value", "detail"} for r in res)
    assert res[0]["value"] < 0.01 and res[4]["value"] < 15 and res[6]["value"] > 165
    assert res[9]["value"] < -0.1            # wrists below the head by more than 10 cm in the rest pose
    assert "left_wrist" in res[9]["detail"] and "head" in res[9]["detail"]


def test_floating_and_sunk(body, scenes):
    up = pose(body, scenes["empty_room"], lift=0.30)
    res = run_checks([{"check": "not_floating"}, {"check": "feet_on", "part": "floor.surface"},
                      {"check": "non_collision"}], up)
    assert [r["passed"] for r in res] == [False, False, True]
    assert abs(res[0]["value"] - 0.30) < 0.01 and abs(res[1]["value"] - 0.30) < 0.01
    down = pose(body, scenes["empty_room"], lift=-0.30)
    res = run_checks([{"check": "non_collision", "min": 0.98}, {"check": "penetration", "max": 0.02},
                      {"check": "not_floating"}], down)
    assert [r["passed"] for r in res] == [False, False, True]
    assert res[0]["value"] < 0.95 and abs(res[1]["value"] - 0.30) < 0.02


def test_arms_raised_and_spread(body, scenes):
    # the rest pose holds the arms out sideways (left arm along +X in the body frame); rotating each
    # shoulder 90 deg about the body's forward axis raises the arm overhead
    raised = pose(body, scenes["empty_room"], bend={16: [0, 0, math.pi / 2], 17: [0, 0, -math.pi / 2]}, lift=0.002)
    res = run_checks([{"check": "height", "joint": ["left_wrist", "right_wrist"], "above_joint": "head", "by": 0.2},
                      {"check": "joint_angle", "joint": ["left_shoulder", "right_shoulder"], "min": 150},
                      {"check": "distance", "joints": ["left_wrist", "right_wrist"], "max": 0.8}], raised)
    assert [r["passed"] for r in res] == [True, True, True], res
    rest = pose(body, scenes["empty_room"], lift=0.002)
    res = run_checks([{"check": "distance", "joints": ["left_wrist", "right_wrist"], "min": 1.0},
                      {"check": "joint_angle", "joint": "left_shoulder", "min": 60, "max": 120},
                      {"check": "height", "joint": "left_wrist", "below_joint": "head", "by": 0.1}], rest)
    assert [r["passed"] for r in res] == [True, True, True], res


def test_knee_bent(body, scenes):
    bent = pose(body, scenes["empty_room"], bend={4: [math.pi / 2, 0, 0]}, lift=0.002)   # left knee 90 deg
    res = run_checks([{"check": "joint_angle", "joint": "left_knee", "min": 60, "max": 120},
                      {"check": "joint_angle", "joint": ["left_knee", "right_knee"], "min": 60, "max": 120},
                      {"check": "joint_angle", "joint": ["left_knee", "right_knee"], "min": 60, "max": 120,
                       "any": True},
                      {"check": "joint_angle", "joint": "left_knee", "points": ["left_hip", "left_knee", "left_ankle"],
                       "max": 120}], bent)
    assert [r["passed"] for r in res] == [True, False, True, True], res
    assert 80 < res[0]["value"] < 100
    assert res[1]["value"] > 170          # the failing value is the straight right knee


def test_lying(body, scenes):
    # body up (+Y) along world +X, body forward (+Z) stays world +Z: lying on the back
    supine = pose(body, scenes["empty_room"], orient=(0, 0, -math.pi / 2), lift=0.002)
    res = run_checks([{"check": "torso", "orientation": "horizontal", "tolerance": 20},
                      {"check": "torso", "orientation": "horizontal", "facing": "up"},
                      {"check": "torso", "orientation": "horizontal", "facing": "down"},
                      {"check": "torso", "orientation": "vertical"},
                      {"check": "relation", "body_part": "back", "object_part": "floor.surface", "within": 0.03},
                      {"check": "not_floating"}], supine)
    assert [r["passed"] for r in res] == [True, True, False, False, True, True], res
    assert res[0]["value"] < 5


def test_pelvis_above(body, scenes):
    bench = scenes["bench"]
    seat = bench.part_mesh("bench.seat")
    (x0, y0, _), (x1, y1, top) = seat.bounds
    on = pose(body, bench, xy=((x0 + x1) / 2, (y0 + y1) / 2), base=top, lift=0.002)
    res = run_checks([{"check": "pelvis_above", "part": "bench.seat", "within_footprint": True},
                      {"check": "pelvis_above", "part": "bench.seat", "max_height": 0.3},
                      {"check": "feet_on", "part": "bench.seat", "within": 0.03}], on)
    assert [r["passed"] for r in res] == [True, False, True], res
    off = pose(body, bench, xy=(x1 + 1.5, (y0 + y1) / 2), lift=0.002)
    res = run_checks([{"check": "pelvis_above", "part": "bench.seat"},
                      {"check": "pelvis_above", "part": "bench.seat", "within_footprint": False},
                      {"check": "pelvis_above", "part": "bench.seat", "margin": 2.0}], off)
    assert [r["passed"] for r in res] == [False, True, True], res
    assert "outside the footprint" in res[0]["detail"]


@pytest.mark.parametrize("check,words", [
    ({"check": "sitting"}, ["unknown check", "sitting"]),
    ({"check": "relation", "body_part": "buttocks"}, ["relation", "object_part"]),
    ({"check": "relation", "body_part": "buttocks", "object_part": "floor.surface", "tol": 1}, ["relation", "tol"]),
    ({"check": "near", "joints": ["left_index3"], "part": "floor.surface", "within": "3cm"}, ["near", "within"]),
    ({"check": "height", "joint": "left_wrist", "above_joint": "hed"}, ["height", "hed"]),
    ({"check": "height", "joint": "left_wrist"}, ["height", "above_joint"]),
    ({"check": "torso", "orientation": "diagonal"}, ["torso", "diagonal"]),
    ({"check": "joint_angle", "joint": "pelvis"}, ["joint_angle", "pelvis"]),
    ({"check": "feet_on", "part": "piano.keys"}, ["feet_on", "piano.keys"]),
    ({"check": "relation", "body_part": "tail", "object_part": "floor.surface"}, ["relation", "tail"]),
    ({"check": "distance", "joints": ["left_wrist"]}, ["distance", "two joints"]),
    ("not a mapping", ["check #0"]),
])
def test_bad_checks(standing, check, words):
    with pytest.raises(InteractError) as e:
        run_checks([check], standing)
    assert all(w in str(e.value) for w in words), str(e.value)


def test_validate_without_a_result():
    validate_checks([{"check": "not_floating"}, {"check": "torso", "orientation": "vertical"}])
    with pytest.raises(InteractError, match="must be a list"):
        validate_checks({"check": "not_floating"})
    assert set(CHECKS) == set(SPECS)


def test_checks_on_a_result_read_back(tmp_path, standing, body):
    (tmp_path / "report.json").write_text(json.dumps({
        "prompt": "standing", "intent": {"posture": "standing"}, "scene": {"name": "empty_room"},
        "metrics": {"non_collision": 1.0}, "checks": {"relations": [], "posecodes": []}}))
    np.savez(tmp_path / "result.npz", vertices=standing.vertices.astype(np.float32),
             joints=standing.joints.astype(np.float32), transl=np.zeros((1, 3), np.float32))
    loaded = read_result(tmp_path, body=body)
    assert loaded.scene.name == "empty_room" and loaded.rows[0]["non_collision"] == 1.0
    checks = [{"check": "feet_on", "part": "floor.surface"}, {"check": "torso", "orientation": "vertical"}]
    assert [r["value"] for r in run_checks(checks, loaded)] == pytest.approx(
        [r["value"] for r in run_checks(checks, standing)], abs=1e-3)
    with pytest.raises(InteractError, match="does not exist"):
        read_result(tmp_path / "nothing")
