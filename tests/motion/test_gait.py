"""Gait: stride and cadence from the leg length; the shipped CMU stride is a walk."""

import math

import numpy as np
import pytest

from interact.body import BodyModel
from interact.motion import gait, path
from interact.motion.keystates import J, Kinematics
from interact.motion.steps import verb_table
from interact.scene import Scene


def test_learnt_stride_is_a_symmetric_walk():
    cycle = gait.learnt_cycle()
    assert cycle is not None, "interact/motion/assets/gait_walk.npz is missing (tools/learn_motion.py)"
    with np.load(gait.GAIT_FILE) as z:
        assert "mocap.cs.cmu.edu" in str(z["credit"])
    P = len(cycle)
    hip = np.degrees(cycle[:, J["left_hip"] - 1, 0])
    knee = np.degrees(cycle[:, J["left_knee"] - 1, 0])
    assert hip[0] < -20 and hip[: P // 2].max() > 0          # flexed at heel strike, extended before toe-off
    swing = knee[int(0.55 * P):int(0.9 * P)]
    assert swing.max() > 50 and knee[: P // 2].max() < swing.max()   # the knee bends most in swing
    right = np.roll(np.degrees(cycle[:, J["right_hip"] - 1, 0]), -P // 2)
    np.testing.assert_allclose(right, hip, atol=1.0)        # the right leg half a stride later


@pytest.mark.parametrize("verb", ["walk", "run"])
def test_stride_and_cadence_follow_the_leg_length(verb):
    k = Kinematics(BodyModel.default())
    fm = path.floor_map(Scene.load("empty_room"))
    entry = verb_table()[verb]
    route = np.array([[0.0, 0.0], [3.0, 0.0]])
    w = gait.walk(k, fm, route, entry, 30, 0.0)
    v = math.sqrt(entry["froude"] * 9.81 * k.leg_length)
    assert w.speed == pytest.approx(v)
    assert w.step_length == pytest.approx(entry["step"] * k.leg_length, rel=0.15)
    assert w.cadence == pytest.approx(60 * v / w.step_length)
    steps = w.footsteps
    assert np.all(np.diff(steps[2:-1, 0]) > 0)              # forward, one foot after the other
    sides = np.sign(steps[2:, 1])
    assert np.all(sides[:-1] != sides[1:])                  # left, right, left...
    assert w.planted.any(1).all()                          # a walk (and this run) always has a foot down
