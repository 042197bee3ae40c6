"""The metrics against hand-computed values: pure arrays, and a real default-body mesh in a scene
built from a YAML spec with a box (the wall type, whose SDF is the exact box distance)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from interact import measure, tolerances
from interact.eval.report import aggregate

# ---------------------------------------------------------------------------- pure functions


def test_non_collision_counts_zero_as_outside():
    assert measure.non_collision(np.array([-0.1, 0.0, 0.2, 0.3])) == 0.75
    assert measure.non_collision(np.array([-1.0, -2.0])) == 0.0
    assert measure.non_collision(np.zeros(0)) == 1.0


def test_contact_is_any_vertex_at_or_inside():
    assert measure.contact(np.array([0.3, 0.0, 0.1])) == 1.0      # touching counts (SDF <= 0)
    assert measure.contact(np.array([0.3, -0.01])) == 1.0
    assert measure.contact(np.array([0.3, 0.001])) == 0.0         # 1 mm above is no contact


def test_penetration_max_and_mean_over_penetrating_vertices():
    p = measure.penetration(np.array([-0.02, -0.04, 0.1, 0.0]))
    assert p == {"max": pytest.approx(0.04), "mean": pytest.approx(0.03), "count": 2}
    assert measure.penetration(np.array([0.1, 0.2])) == {"max": 0.0, "mean": 0.0, "count": 0}


def test_deepest_penetration_per_body():
    sdf = np.array([[0.1, -0.03, -0.01], [0.2, 0.1, 0.0]])
    assert measure.deepest_penetration(sdf).tolist() == [0.03, 0.0]
    assert float(measure.deepest_penetration(sdf[0])) == measure.penetration(sdf[0])["max"]


def test_relation_distance_is_the_farthest_sides():
    left, right = np.array([0.05, 0.01]), np.array([0.2, 0.04])
    assert measure.relation_distance(left, right) == 0.04          # every side must touch
    batched = measure.relation_distance(np.array([[0.05, -0.1], [0.3, 0.2]]), np.array([[0.01], [0.5]]))
    assert batched.tolist() == [0.01, 0.5]
    assert measure.relation_distance(np.zeros(0)) == float("inf")


def test_requested_contact_accuracy_tolerance_is_inclusive():
    assert measure.CONTACT_TOLERANCE == tolerances.CONTACT == 0.02
    assert measure.requested_contact_accuracy([0.0, 0.019, 0.02, 0.03]) == 0.75
    assert measure.requested_contact_accuracy([]) == 1.0
    assert measure.relation_distance(np.array([0.05, -0.01, 0.3])) == 0.0
    assert measure.relation_distance(np.array([0.05, 0.03])) == 0.03


# ---------------------------------------------------------------------------- diversity


def _clusters(sizes, dim=8, spread=10.0, r=0.5):
    """Clusters of points c +- r e_i (pairs), so each centroid is c and every point lies r from it."""
    pts = []
    for i, n in enumerate(sizes):
        c = np.zeros(dim)
        c[i % dim] = spread * (1 + i // dim)
        for j in range(n // 2):
            e = np.zeros(dim)
            e[j % dim] = r
            pts += [c + e, c - e]
    return np.array(pts)


def test_diversity_equal_clusters():
    X = _clusters([4, 4, 4, 4])
    for seed in range(5):
        d = measure.diversity(X, k=4, seed=seed)
        assert d["entropy"] == pytest.approx(math.log(4))
        assert d["mean_distance"] == pytest.approx(0.5)


def test_diversity_unequal_clusters_entropy():
    X = _clusters([8, 4, 2, 2])
    d = measure.diversity(X, k=4)
    p = np.array([8, 4, 2, 2]) / 16
    assert d["entropy"] == pytest.approx(float(-(p * np.log(p)).sum()))   # 1.2130 nats
    assert d["mean_distance"] == pytest.approx(0.5)


def test_diversity_twenty_clusters_and_edge_cases():
    X = _clusters([2] * 20, dim=20)
    d = measure.diversity(X, k=20)
    assert d["k"] == 20 and d["entropy"] == pytest.approx(math.log(20))
    assert d["mean_distance"] == pytest.approx(0.5)
    one = measure.diversity(X, k=1)                  # one cluster: no entropy, distance to the mean
    assert one["entropy"] == 0.0
    assert one["mean_distance"] == pytest.approx(np.linalg.norm(X - X.mean(0), axis=1).mean())
    assert measure.diversity(X[:3], k=20)["k"] == 3  # k is clamped to the sample count
    assert measure.diversity(np.zeros((0, 4)))["entropy"] == 0.0


# ---------------------------------------------------------------------------- a real body in a scene


@pytest.fixture(scope="module")
def body_world():
    """The default body in its rest pose, turned into the world frame (+Z up, facing -Y)."""
    from interact.body import BodyModel

    body = BodyModel.default()
    v = body().vertices[0].detach().numpy().astype(np.float64)
    return np.stack([v[:, 0], -v[:, 2], v[:, 1]], 1)    # SMPL (+Y up) -> world (+Z up)


def _scene(tmp_path, text):
    from interact.scene import Scene

    path = tmp_path / "scene.yaml"
    path.write_text(text)
    return Scene.load(path)


def test_body_half_inside_a_box(tmp_path, body_world):
    """A box x in [-2, 2], y in [-0.5, 0.5], z in [0, 3]; the body straddles its face y = 0.5 at the
    median of its vertices' y, so exactly half the vertices are inside: non-collision 0.5."""
    scene = _scene(tmp_path, "floor: false\nobjects:\n  - {name: box, type: wall, "
                             "params: {width: 4.0, height: 3.0, thickness: 1.0}}\n")
    V = body_world.copy()
    V[:, 2] += 0.5 - V[:, 2].min()
    ys = np.sort(V[:, 1])
    n = len(ys)
    assert n % 2 == 0 and ys[n // 2] - ys[n // 2 - 1] > 1e-6
    V[:, 1] += 0.5 - (ys[n // 2 - 1] + ys[n // 2]) / 2
    sdf = scene.sdf(V)
    assert measure.non_collision(sdf) == 0.5
    assert measure.contact(sdf) == 1.0
    inside = V[:, 1] < 0.5
    depth = 0.5 - V[inside, 1]            # the face y = 0.5 is the nearest face for every inside vertex
    pen = measure.penetration(sdf)
    assert pen["count"] == n // 2
    assert pen["max"] == pytest.approx(depth.max(), abs=1e-5)
    assert pen["mean"] == pytest.approx(depth.mean(), abs=1e-5)


def test_body_on_and_above_the_floor(tmp_path, body_world):
    scene = _scene(tmp_path, "objects: []\n")          # the floor alone: the exact plane z = 0
    V = body_world.copy()
    V[:, 2] -= V[:, 2].min()                           # lowest vertex exactly on the floor
    sdf = scene.sdf(V)
    assert measure.non_collision(sdf) == 1.0 and measure.contact(sdf) == 1.0
    assert measure.penetration(sdf)["count"] == 0
    up = scene.sdf(V + [0.0, 0.0, 0.01])               # 1 cm above: no contact, no collision
    assert measure.contact(up) == 0.0 and measure.non_collision(up) == 1.0
    down = scene.sdf(V - [0.0, 0.0, 0.05])             # 5 cm into the floor
    assert measure.penetration(down)["max"] == pytest.approx(0.05, abs=1e-6)
    assert measure.non_collision(down) == pytest.approx(float((V[:, 2] >= 0.05).mean()))


# ---------------------------------------------------------------------------- report aggregation


def _rec(passed, status="ok", nc=1.0, t=2.0, warm=True):
    return {"status": status, "passed": passed, "worker": {"warm": warm},
            "metrics": {"non_collision": nc, "contact": 1.0, "near_contact": 1.0, "requested_contact_accuracy": 1.0,
                        "penetration_max": 0.0, "penetration_mean": 0.0, "text_score": None},
            "timings": {"sample": t, "optimise": t / 2}}


def test_aggregate_pass_rate_counts_errors_and_metrics_skip_them():
    recs = [_rec(True, nc=0.9), _rec(False, nc=0.7, t=4.0), _rec(False, t=10.0, warm=False),
            {"status": "error", "passed": False, "timings": {"sample": 0.1}}]
    a = aggregate(recs)
    assert a["samples"] == 4 and a["errors"] == 1 and a["passed"] == 1
    assert a["pass_rate"] == 0.25
    assert a["non_collision"] == pytest.approx((0.9 + 0.7 + 1.0) / 3)
    assert a["text_score"] is None
    assert a["time_per_sample_s"] == pytest.approx(3.0)     # warm samples only
    assert a["first_sample_s"] == pytest.approx(10.0)
