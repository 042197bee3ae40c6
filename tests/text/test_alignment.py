"""The shipped wordless pose encoder: loads, scores differentiably, retrieves held-out captions."""

import importlib.util
from pathlib import Path

import pytest
import torch

from interact.text.pose.alignment import AlignmentModel

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def model():
    return AlignmentModel.load()


@pytest.fixture(scope="module")
def tool():
    spec = importlib.util.spec_from_file_location("train_alignment", ROOT / "tools" / "train_alignment.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_record_says_how(model):
    rec = model.record
    assert rec["command"].startswith("tools/train_alignment.py")
    assert rec["args"]["seed"] == 0 and rec["model"]["parameters"] < 2_000_000
    ev = rec["eval_heldout"]
    assert ev["sampled_paraphrased"]["top5"] > 0.1 and ev["driven_paraphrased"]["top5"] > 0.1, ev
    assert rec["data"]["with_self_contact"] > 1000          # trained on captions that say where the hands rest


def test_score_is_smoothed_and_differentiable(model):
    from interact.text.encoder import encode

    t = torch.as_tensor(encode("raising both hands above the head"))[0]
    bp = torch.zeros(3, 63, requires_grad=True)
    s = model.score(bp, t, generator=torch.Generator().manual_seed(0))
    assert s.shape == (3,) and ((s > -1) & (s < 1)).all()
    s.sum().backward()
    assert torch.isfinite(bp.grad).all() and bp.grad.abs().sum() > 0
    e = model.embed(torch.zeros(2, 63))
    assert torch.allclose(e.norm(dim=-1), torch.ones(2), atol=1e-5)
    a = model.score(bp, t, generator=torch.Generator().manual_seed(1))
    b = model.score(bp, t, generator=torch.Generator().manual_seed(1))
    assert torch.equal(a, b)


def test_heldout_retrieval(model, tool):
    """Unseen poses (another seed), paraphrased captions (another caption seed): well above chance."""
    from interact.body.rotations import axis_angle_to_matrix  # noqa: F401  (the tool's own imports)
    from interact.text.pose import captioner
    from interact.text.encoder import encode

    n = 200
    g = torch.Generator().manual_seed(4242)
    bp, root = tool.sample_poses(n, g)
    with torch.no_grad():
        _, J = tool.joints_of(model.rest, bp, root)
        caps = captioner.caption(J, seed=4243)
        T = torch.as_tensor(encode(caps))
        r = tool.retrieval(model.encoder, model.rest, bp, root, T)
    chance5 = 5 / n
    assert r["top5"] > 4 * chance5, r


def test_heldout_retrieval_of_self_contacts_and_actions(model, tool):
    """Unseen poses driven toward actions and self-contacts (another seed), captioned with what
    their meshes touch and the action they make, named by the held-out paraphrases: well above chance."""
    from interact.body import BodyModel
    from interact.text.encoder import encode

    body = BodyModel.default()
    n = 48
    g = torch.Generator().manual_seed(777)
    bp, root = tool.targeted_poses(body, n, g, print, iters=30, chunk=n)
    caps, touch = tool.captions_for(body, bp, root, seed=778, phrasings=tool.heldout_action_phrasings())
    assert sum(bool(t) for t in touch) >= n // 3, touch
    T = torch.as_tensor(encode(caps))
    r = tool.retrieval(model.encoder, model.rest, bp, root, T)
    assert r["top5"] > 3 * 5 / n, r
