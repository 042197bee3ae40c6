"""The joint and pose terms in a second process: the same values and gradient as in this process
(so the same bodies), the same joints as the body's, errors that say what failed, and nothing
left running."""

import multiprocessing as mp
import sys

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.body.rotations import rot6d_to_matrix
from interact.errors import InteractError
from interact.optim.candidates import initial_candidates
from interact.optim.config import OptimConfig
from interact.optim.joint_terms import NAMES, Joints, JointTerms, JointTermsProcess
from interact.optim.problem import Problem
from interact.optim.run import optimise
from interact.optim.solver import Adam, _pose
from interact.scene import Scene
from interact.text.language.parse import parse

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the second process forks (Linux)")

PROMPT = "sitting on the bench with the right hand on the left knee, arms crossed"


@pytest.fixture(scope="module")
def problem():
    scene = Scene.load("bench")
    body = BodyModel.default()
    return Problem(parse(PROMPT, scene), scene, body)


@pytest.fixture(scope="module")
def start(problem):
    params, seeds, relaxed = initial_candidates(problem, 4, 0)
    params = {k: v + 0.05 * torch.randn_like(v) for k, v in params.items()}   # off the seed postures
    return params, seeds, relaxed


def test_joints_are_the_bodys(problem, start):
    params = start[0]
    joints = Joints(problem)
    keep = joints.keep
    assert set(range(22)) <= set(keep.tolist()) and len(keep) < problem.body.num_joints
    ours, copies = joints(params)
    assert copies is None
    theirs = _pose(problem.body.shaped(), params).joints
    assert torch.allclose(ours[:, keep], theirs[:, keep], atol=1e-6)


def test_the_encoders_copies_posed_in_the_same_chain_score_as_the_encoder_alone(problem, start):
    params = start[0]
    joints = Joints(problem, copies=3)
    torch.manual_seed(7)
    ours, copies = joints(params)
    assert copies[0].shape == (12, 21, 3, 3) and copies[2].shape == (12, 22, 3)
    assert torch.equal(ours, Joints(problem)(params)[0])          # the bodies' rows are the same
    score = problem.align.score_posed(*copies, problem.align_text, 3)
    torch.manual_seed(7)   # the same noise, drawn by the encoder itself, posed on its own chain
    alone = problem.align.score(params["body_pose"], problem.align_text,
                                global_orient=rot6d_to_matrix(params["orient6d"]), copies=3)
    assert torch.allclose(score, alone, atol=1e-6) and float(score.std()) > 0


def test_second_process_answers_as_this_one(problem, start):
    params, seeds, relaxed = start
    cfg = OptimConfig()
    assert problem.align is not None and problem.text is not None   # the noisy pose encoder runs too
    opt = Adam(params, ["transl", "orient6d", "body_pose", "hands"], [0.01] * 4)
    here, there = JointTerms(problem, cfg), JointTermsProcess(problem, cfg, opt.x.shape)
    answers = []
    try:
        for joint in (here, there):
            joint.stage(None, opt.moving, opt.widths, opt.fixed, seeds, relaxed)
            joint.ask(opt.x)
            answers.append(joint.answer())
            joint.ask(opt.x, grad=False)
            answers.append(joint.answer())
    finally:
        there.close()
    (mine, my_grad), (mine_again, none), (theirs, grad), (theirs_again, _) = answers
    assert set(theirs) == set(NAMES) and none is None
    for name in NAMES:   # the same numbers, the encoder's noise included
        assert torch.equal(theirs[name], mine[name]) and torch.equal(theirs_again[name], mine_again[name]), name
    assert not torch.equal(mine["alignment"], mine_again["alignment"])   # fresh noise each call
    assert float(mine["text"].sum()) > 0                                  # the pose is asked for and not yet met
    assert torch.equal(grad, my_grad) and float(grad.abs().sum()) > 0
    assert not there.proc.is_alive()


def test_a_failure_in_the_second_process_is_one_clear_error(problem, start):
    second = JointTermsProcess(problem, OptimConfig(), (4, 162))
    try:
        second.ask(torch.zeros(4, 72))         # no stage announced
        with pytest.raises(InteractError, match="joint-terms process failed: .*no stage was announced"):
            second.answer()
    finally:
        second.close()
    assert not second.proc.is_alive()


def test_a_solve_in_two_processes_is_the_one_process_solve(problem):
    cfg = OptimConfig.load("fast")
    assert cfg.processes == 2
    text = "sitting on the bench, arms crossed"
    two = optimise(text, problem.scene, body=problem.body, config=cfg, progress=False)
    assert not [p for p in mp.active_children() if p.name == "interact-joint-terms"]
    one = optimise(text, problem.scene, body=problem.body,
                   config=OptimConfig.from_dict({**cfg.to_dict(), "processes": 1}), progress=False)
    assert two.best["checks_passed"] == two.best["checks_total"]
    assert np.array_equal(one.vertices, two.vertices)
