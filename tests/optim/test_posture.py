"""What a posture implies without being said, and what the pose prior leaves to the prompt:
a body kneeling on one knee rests on either knee and the other foot (one option of a group, the
nearer), the learnt prior says nothing of the limbs the prompt's contacts place, a walk named
only by its place still asks for a stride, and the last stage's step size decays."""

import numpy as np
import pytest
import torch

from interact.body import BodyModel
from interact.body.prior import SEED_POSTURES, joint_limits, pose_prior
from interact.optim.candidates import initial_candidates
from interact.optim.config import OptimConfig
from interact.optim.objective import Objective
from interact.optim.problem import Problem
from interact.optim.solver import _evaluate, _pose, annealed
from interact.optim.verify import verify_candidates
from interact.scene import Scene
from interact.text.language.parse import parse
from interact.text.pose.posecodes import ground_contacts


@pytest.fixture(scope="module")
def body():
    return BodyModel.default()


@pytest.fixture(scope="module")
def kneel(body):
    scene = Scene.load("empty_room")
    return Problem(parse("kneeling on one knee", scene), scene, body)


def test_a_posture_puts_on_the_ground_what_its_posecodes_do():
    assert ground_contacts("kneeling_on_left_knee") == ["left_knee", "right_sole"]
    assert sorted(ground_contacts("kneeling")) == ["left_knee", "right_knee"]
    assert sorted(ground_contacts("all_fours")) == ["left_hand", "left_knee", "right_hand", "right_knee"]
    assert ground_contacts("left_arm_raised") == []


def test_kneeling_on_one_knee_rests_on_either_knee_and_the_other_foot(kneel):
    options = {t.body_part: t.alternative for t in kneel.targets}
    assert options["left_knee"] == options["right_sole"] != options["right_knee"] == options["left_sole"]
    assert {o[0] for o in options.values()} == {0} and kneel.support.object_part == "floor.surface"


def test_one_option_of_a_group_is_enough(kneel):
    """The contact term is the cheaper option's (not their sum, not always the first), and the
    verified relations are the option the body meets."""
    cfg = OptimConfig()
    obj = Objective(kneel, cfg, None)
    params, seeds, relaxed = initial_candidates(kneel, 4, 0)
    params["transl"][1, 0] += 0.3                       # candidate 1: the same body, elsewhere
    params["body_pose"][2] = SEED_POSTURES["standing"]  # candidate 2: standing, no knee down
    shaped = kneel.body.shaped()
    with torch.no_grad():
        full = _evaluate(shaped, obj, params, seeds, relaxed)["contact"]
        per_option = []
        for option in (0, 1):
            obj.targets = [x for x in Objective(kneel, cfg, None).targets if x[0].alternative[1] == option]
            per_option.append(_evaluate(shaped, obj, params, seeds, relaxed)["contact"])
    torch.testing.assert_close(full, torch.minimum(*per_option))
    assert float(full[2]) > 2 * float(full[0])          # a standing body does not kneel
    obj = Objective(kneel, cfg, None)
    with torch.no_grad():
        posed = _pose(shaped, params)
        terms = _evaluate(shaped, obj, params, seeds, relaxed)
        rows = verify_candidates(kneel, posed.vertices, posed.joints, terms, obj.total(terms))
    for row in rows:
        parts = {r["body_part"] for r in row["relations"]}
        assert parts in ({"left_knee", "right_sole"}, {"right_knee", "left_sole"})


def test_the_prior_says_nothing_of_the_limbs_contacts_place(kneel, body):
    legs = {f"{s}_{j}" for s in ("left", "right") for j in ("hip", "knee", "ankle")}
    assert legs <= set(kneel.placed_joints)
    prior, free = pose_prior(), pose_prior("cpu", kneel.placed_joints)
    assert free.dims.numel() == prior.dims.numel() - 18
    pose = SEED_POSTURES["kneeling"][None].repeat(2, 1)
    pose[1, 3:6] = torch.tensor([1.2, 0.0, 0.0])        # the right hip bent 70 degrees further
    assert float(prior(pose[1:]) - prior(pose[:1])) > 1.0
    torch.testing.assert_close(free(pose[1:]), free(pose[:1]))
    # it still knows the rest of the body: odd arms cost more than the seed's
    lim = joint_limits()
    g = torch.Generator().manual_seed(0)
    odd = (lim[..., 0] + (lim[..., 1] - lim[..., 0]) * torch.rand(16, 21, 3, generator=g)).reshape(16, 63)
    odd[:, :] = torch.where(torch.arange(63) < 36, pose[0], odd)   # hips..spine3 as the seed, arms and neck odd
    assert float(free(odd).median()) > float(free(pose[:1])) + 5.0
    # a standing body's feet on the floor are its usual stance: the prior keeps the legs
    scene = Scene.load("empty_room")
    assert Problem(parse("walking", scene), scene, body).placed_joints == ()


def test_a_walk_named_by_its_place_still_strides(body):
    scene = Scene.load("bridge")
    problem = Problem(parse("walking on a bridge", scene), scene, body)
    assert problem.text is not None
    assert any("foot_forward" in i for s in problem.text.posecodes for i in s.ids)


def test_the_refine_stage_settles():
    stage = OptimConfig.load("default").stages[-1]
    assert stage.anneal < 1.0
    f = [annealed(stage.anneal, i, stage.iters) for i in range(stage.iters)]
    assert f[0] == 1.0 and f[-1] == pytest.approx(stage.anneal) and all(np.diff(f) <= 0)
    assert annealed(1.0, 5, 10) == 1.0


def test_a_back_against_a_backrest_places_the_spine_and_a_lean_still_sits(body):
    """Leaning back against a backrest: the body sits (the lean is how, not what), and the prior says
    nothing of the spine the backrest curves; lying on a seat keeps the spine's prior."""
    sofa = Scene.load("living_room")
    intent = parse("relaxing on the sofa, leaning back against the backrest", sofa)
    assert intent.posture == "sitting"
    assert {"spine1", "spine2", "spine3"} <= set(Problem(intent, sofa, body).placed_joints)
    assert parse("leaning against the wall", Scene.load("bedroom")).posture == "leaning"
    bench = Scene.load("bench")
    assert not {"spine1", "spine2", "spine3"} & set(Problem(parse("lying on the bench", bench), bench, body).placed_joints)
