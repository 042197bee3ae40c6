"""Motions end to end: the seed's prompts and built-in scene motions, checked on their frames."""

import json

import numpy as np
import pytest

from interact.motion.animate import animate
from interact.tolerances import PENETRATION_MAX


@pytest.fixture(scope="module")
def bench_motion():
    return animate("walks to the bench and sits down", "bench", seed=0, config="fast", iters=40)


def test_walk_to_the_bench_and_sit(bench_motion):
    m = bench_motion
    walk, sit = m.step_reports
    assert walk["holds"] and sit["holds"], m.summary()
    # the last frame of "sits down" passes the optimiser's own checks (contacts, non-collision)
    on_frame = sit["key_state"]["on_frame"]
    assert on_frame["passed"] == on_frame["total"] >= 2
    assert any(r["object_part"] == "bench.seat" and r["holds"] for r in on_frame["relations"])
    toward = next(c for c in walk["checks"] if c["text"].startswith("toward"))
    assert toward["value"]["end_distance_m"] < toward["value"]["start_distance_m"]
    assert m.metrics["penetration_max_m"] <= PENETRATION_MAX
    assert m.metrics["planted_skating_cm_s"] < 2.0
    cadence = walk["gait"]["cadence_steps_per_min"]
    assert 70 < cadence < 140                     # a walk, from the leg length (humans: about 100-120)


def test_motion_files_read_back(bench_motion, tmp_path):
    import pygltflib

    from interact.motion.amass import read_npz
    from interact.motion.export_bvh import read_bvh

    bench_motion.save(tmp_path / "m")
    back = read_npz(tmp_path / "m" / "motion.npz")
    assert back["params"]["body_pose"].shape == (bench_motion.num_frames, 63)
    z = np.load(tmp_path / "m" / "motion.npz")
    assert z["poses"].shape[1] == 156 and float(z["mocap_framerate"]) == 30.0
    bvh = read_bvh(tmp_path / "m" / "motion.bvh")
    order = [bvh["names"].index(n) for n in bench_motion.body.joint_names]
    np.testing.assert_allclose(bvh["positions"][:, order], bench_motion.joints, atol=3e-4)
    gltf = pygltflib.GLTF2().load(str(tmp_path / "m" / "motion.glb"))
    assert gltf.animations[0].samplers and gltf.skins[0].joints
    report = json.loads((tmp_path / "m" / "report.json").read_text())
    assert report["frames"] == bench_motion.num_frames and len(report["steps"]) == 2


def test_rise_walk_a_clockwise_circle_and_lie_down():
    m = animate("the person rises from a laying position and walks in a clockwise circle, and then lays back down "
                "the ground", "empty_room", config="fast", iters=30)
    rise, walk, lie = m.step_reports
    assert all(s["holds"] for s in (rise, walk, lie)), m.summary()
    circle = next(c for c in walk["checks"] if "circle" in c["text"])["value"]
    assert 1.0 <= circle["radius_m"] <= 3.0 and circle["clockwise"] and circle["swept_deg"] <= -300
    from interact.motion.metrics import lying

    assert lying(m.joints[0]) and lying(m.joints[-1]) and not lying(m.joints[len(m.joints) // 2])
    assert m.metrics["penetration_max_m"] <= PENETRATION_MAX


def test_motion_suite_checks_on_the_frames(bench_motion):
    from interact.eval.suite import load_suite
    from interact.errors import InteractError
    from interact.motion.checks import run_motion_checks

    suite = load_suite("motions")
    assert suite.kind == "motion" and all(s.kind == "motion" for s in suite.samples())
    bench = next(p for p in suite.prompts if p.text == "walks to the bench and sits down")
    rows = run_motion_checks(bench.checks, bench_motion)
    assert all(r["passed"] for r in rows), rows
    # the same checks fail where the motion does not do it: no hand rises above the head here
    (peaks,) = run_motion_checks([{"check": "hand_peaks", "count": 4}], bench_motion)
    assert not peaks["passed"] and peaks["value"] == 0
    (lying,) = run_motion_checks([{"check": "lying", "at": "end"}], bench_motion)
    assert not lying["passed"]
    with pytest.raises(InteractError, match="unknown check"):
        run_motion_checks([{"check": "teleport"}], bench_motion)


def test_new_motion_checks_on_the_frames(bench_motion):
    """Walking to the bench and sitting: the body moves, its pelvis drops, no hand goes above the head."""
    from interact.errors import InteractError
    from interact.motion.checks import run_motion_checks

    rows = {r["check"]: r for r in run_motion_checks([
        {"check": "moves", "direction": "any", "min": 0.5},
        {"check": "lowers", "joint": "pelvis", "by": 0.3},
        {"check": "rises_above", "joint": "left_wrist", "over": "head", "count": 0, "max": 0},
        {"check": "ends", "joint": "head", "above": "pelvis", "by": 0.3},
        {"check": "turns", "absolute": True, "max": 360},
    ], bench_motion)}
    assert all(r["passed"] for r in rows.values()), rows
    failing = run_motion_checks([{"check": "lifts", "joint": "pelvis", "by": 0.5},
                                 {"check": "leans", "direction": "backward", "min": 60},
                                 {"check": "moves", "direction": "any", "max": 0.1}], bench_motion)
    assert not any(r["passed"] for r in failing), failing
    with pytest.raises(InteractError, match="direction"):
        run_motion_checks([{"check": "moves", "direction": "up"}], bench_motion)
    with pytest.raises(InteractError, match="unknown joint"):
        run_motion_checks([{"check": "lowers", "joint": "tail", "by": 0.1}], bench_motion)
