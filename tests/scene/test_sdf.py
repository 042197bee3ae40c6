"""Signed distance: grids vs analytic shapes, overlaps, torch gradients, outside bound, PROX, cache."""

import time

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from tests.scene.analytic import BOX, BOX_C, SPHERE_C, box_sdf, sphere_sdf
from interact.scene import Scene, SDFGrid, load_prox_sdf
from interact.scene.sdf import BAND, Solid, compute_grid, exact_sdf

RNG = np.random.default_rng(0)


def _grid_points(g):
    axes = [g.origin[d] + np.arange(g.values.shape[d]) * g.spacing[d] for d in range(3)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1)


def _object_grid(scene, name):
    o = scene.object(name)
    return compute_grid(o.all_solids())


def test_open3d_exact_against_analytic_box_and_sphere(shapes):
    p = RNG.uniform(-0.8, 1.0, (20000, 3))
    assert np.abs(shapes.sdf(p, exact=True) - np.minimum(box_sdf(p), sphere_sdf(p))).max() < 2e-3  # sphere facets
    box = shapes.object("box")
    assert np.abs(exact_sdf(box.all_solids(), p) - box_sdf(p)).max() < 1e-5


def test_box_grid_exact_at_samples_and_within_a_voxel_between(shapes):
    g = _object_grid(shapes, "box")
    pts = _grid_points(g)
    err = np.abs(g.values - box_sdf(pts))
    assert err[np.abs(box_sdf(pts)) < BAND].max() < 1e-5          # samples near surfaces: exact
    assert err.max() < g.spacing.max()                             # far field (narrow band): within a voxel
    lo, hi = g.origin, g.upper
    p = RNG.uniform(lo, hi, (50000, 3))
    err = np.abs(shapes.part_sdf("box.mesh", p) - box_sdf(p))
    voxel = g.spacing.max()
    assert err.max() < voxel                                        # trilinear: bounded by the voxel
    near = np.abs(box_sdf(p)) < 0.03
    assert np.median(err[near]) < 0.1 * voxel


def test_sphere_grid_within_a_voxel(shapes):
    grid = shapes.part_grid("sphere.mesh")
    p = SPHERE_C + RNG.uniform(-0.28, 0.28, (50000, 3))
    err = np.abs(grid.numpy(p) - sphere_sdf(p))
    assert err.max() < grid.voxel_size and np.percentile(err, 99) < 0.3 * grid.voxel_size


def test_scene_sdf_is_min_over_objects_and_floor(shapes, bench):
    p = np.concatenate([RNG.uniform(-0.8, 1.0, (10000, 3)), BOX_C + RNG.uniform(-0.3, 0.3, (5000, 3)),
                        SPHERE_C + RNG.uniform(-0.3, 0.3, (5000, 3))])
    true, got = np.minimum(box_sdf(p), sphere_sdf(p)), shapes.sdf(p)
    # never reports a penetration that is not there: exact within a grid's box, and outside it a
    # lower bound that is at least the grid's margin (0.1 m)
    assert np.all(got >= np.minimum(true, 0.1) - 0.01)
    near = np.abs(true) < 0.05                        # near a surface: inside that object's grid
    assert near.sum() > 500 and np.abs(got - true)[near].max() < 0.01
    q = np.array([[3.0, 3.0, 0.4], [3.0, 3.0, -0.2]])       # far from the bench: the floor plane
    assert np.allclose(bench.sdf(q), [0.4, -0.2], atol=1e-5)


def test_sign_inside_overlapping_solids(shapes_dir):
    s = Scene.load(shapes_dir / "overlap.ply")
    overlap = np.array([[0.225, 0.225, 0.225], [0.2, 0.25, 0.2]])
    only_a, only_b = np.array([[0.05, 0.05, 0.05]]), np.array([[0.4, 0.4, 0.4]])
    for exact in (True, False):
        assert np.all(s.part_sdf("overlap.mesh", overlap, exact=exact) < -0.05)
        assert s.part_sdf("overlap.mesh", only_a, exact=exact)[0] == pytest.approx(-0.05, abs=2e-3)
        assert s.part_sdf("overlap.mesh", only_b, exact=exact)[0] == pytest.approx(-0.05, abs=2e-3)
    # the naive single-mesh ray-parity query gets the overlap wrong: what the per-solid min fixes
    naive = exact_sdf([Solid(s.object("overlap").parts["overlap.mesh"], True)], overlap)
    assert np.all(naive > 0)


def test_sign_inside_overlapping_objects(tmp_path, shapes_dir):
    (tmp_path / "two.yaml").write_text(
        f"floor: false\nobjects:\n  - {{name: a, mesh: {shapes_dir / 'box.ply'}}}\n"
        f"  - {{name: b, mesh: {shapes_dir / 'box.ply'}, position: [0.15, 0, 0]}}\n")
    s = Scene.load(tmp_path / "two.yaml")
    p = BOX_C + [[0.1, 0, 0], [0.2, 0, 0]]
    assert np.all(s.sdf(p) < -0.05) and np.all(s.sdf(p, exact=True) < -0.05)


def test_torch_gradient_matches_finite_differences(shapes):
    grid = shapes.sdf_grid()
    g64 = SDFGrid(grids=[(_object_grid(shapes, "box"), np.eye(3), np.zeros(3))], dtype=torch.float64)
    p = torch.tensor(BOX_C + RNG.uniform(-0.3, 0.3, (16, 3)), dtype=torch.float64, requires_grad=True)
    assert torch.autograd.gradcheck(g64, (p,), eps=1e-6, atol=1e-5)
    rot = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    boxes = SDFGrid(boxes=[(BOX_C, BOX / 2, rot)], planes=[((0, 0, 1), 0.1)], dtype=torch.float64)
    q = torch.tensor(BOX_C + RNG.uniform(-0.4, 0.4, (16, 3)), dtype=torch.float64, requires_grad=True)
    assert torch.autograd.gradcheck(boxes, (q,), eps=1e-6, atol=1e-5)
    # float32 scene grid: autograd gradient vs central differences, and unit length near surfaces
    x = torch.tensor(BOX_C + [[0.25, 0.013, 0.021], [0.0, 0.2, 0.033], [0.05, 0.0, 0.14]], dtype=torch.float32,
                     requires_grad=True)
    grid(x).sum().backward()
    h = 1e-3
    fd = torch.stack([(grid(x.detach() + h * e) - grid(x.detach() - h * e)) / (2 * h) for e in torch.eye(3)], -1)
    assert torch.allclose(x.grad, fd, atol=2e-3)
    assert torch.allclose(x.grad.norm(dim=-1), torch.ones(3), atol=0.02)


def test_points_all_inside_a_grid_read_as_in_a_mixed_batch(shapes):
    """A batch wholly inside a grid's box skips the bound outside it: the same values and
    gradients as those points among others outside the box."""
    g = SDFGrid(grids=[(_object_grid(shapes, "box"), np.eye(3), np.zeros(3))])
    inner = torch.tensor(BOX_C + RNG.uniform(-0.1, 0.1, (40, 3)), dtype=torch.float32, requires_grad=True)
    far = torch.tensor(BOX_C + RNG.uniform(2.0, 3.0, (10, 3)), dtype=torch.float32)
    alone = g(inner)
    (ga,) = torch.autograd.grad(alone.sum(), inner)
    mixed = g(torch.cat([inner, far]))[:40]
    (gm,) = torch.autograd.grad(mixed.sum(), inner)
    assert torch.equal(alone, mixed) and torch.equal(ga, gm)


@pytest.mark.parametrize("shape", [(7, 5, 9), (1, 4, 3), (6, 1, 2), (3, 3, 1)])
def test_slice_atlas_is_the_trilinear_lookup_of_the_volume(shape):
    """Two bilinear lookups of the stacked slices are grid_sample's trilinear lookup of the volume
    (align_corners=True), its values and gradient, inside the box and on its faces."""
    from interact.scene.grid import _atlas, _trilinear

    values = RNG.normal(size=shape)
    u = torch.tensor(RNG.uniform(-1, 1, (3, 200)), dtype=torch.float64)
    u[:, :3] = torch.tensor([[-1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, -1.0]])   # corners of the box
    got, grad = _trilinear(u, _atlas(values, torch.float64, "cpu"), True)
    vol = torch.tensor(np.transpose(values, (2, 1, 0)).copy())[None, None]
    q = u.T.clone().view(1, -1, 1, 1, 3).requires_grad_(True)
    want = F.grid_sample(vol, q, mode="bilinear", padding_mode="border", align_corners=True).view(-1)
    want.sum().backward()
    assert torch.allclose(got, want, atol=1e-12)
    inner = u.abs().amax(0) < 1   # on a face the 3-D kernel's border clamp zeroes the gradient across it
    assert torch.allclose(grad[:, inner], q.grad.view(-1, 3).T[:, inner], atol=1e-10)


def test_outside_grid_is_a_growing_bound_not_a_clamp(shapes):
    grid = shapes.part_grid("box.mesh")
    g = _object_grid(shapes, "box")
    far = torch.tensor([[g.upper[0] + d, BOX_C[1], BOX_C[2]] for d in (0.0, 0.5, 1.0, 2.0)],
                       dtype=torch.float32, requires_grad=True)
    v = grid(far)
    assert torch.allclose(v, torch.tensor(box_sdf(far.detach().numpy()), dtype=torch.float32), atol=1e-4)
    v.sum().backward()
    assert torch.allclose(far.grad, torch.tensor([[1.0, 0.0, 0.0]] * 4), atol=1e-3)
    diag = np.array([g.upper + 0.7, g.origin - 0.7])
    exact = box_sdf(diag)
    got = grid.numpy(diag)
    assert np.allclose(got, exact, atol=1e-3)          # a box's bounds are the box: exact
    # a sphere: outside its grid box the distance to its bounds, a lower bound of the true distance
    sg = _object_grid(shapes, "sphere")
    q = np.array([sg.upper + 0.3, sg.origin - [0.5, 0.0, 0.2], [sg.upper[0] + 0.4, *SPHERE_C[1:]]])
    got, true = shapes.part_grid("sphere.mesh").numpy(q), sphere_sdf(q)
    assert np.all(got <= true + 1e-3) and np.all(got >= 0.3) and got[2] == pytest.approx(true[2], abs=2e-3)


def test_batched_query_shapes_and_speed(bench):
    grid = bench.sdf_grid()
    p = torch.rand(8, 7000, 3) * torch.tensor([2.0, 1.0, 1.2]) - torch.tensor([1.0, 0.5, 0.1])
    p.requires_grad_(True)
    t = time.perf_counter()
    d = grid(p)
    torch.relu(-d).sum().backward()
    assert d.shape == (8, 7000) and p.grad.shape == p.shape and torch.isfinite(p.grad).all()
    assert time.perf_counter() - t < 2.0
    assert grid.to("cpu")(p[:1]).shape == (1, 7000)


def test_part_sdf_of_the_seat(bench):
    top = bench.part_mesh("bench.seat").bounds[1][2]
    above = np.array([[0.0, 0.0, top + 0.05], [0.1, 0.05, top + 0.01]])
    assert np.allclose(bench.part_sdf("bench.seat", above), [0.05, 0.01], atol=1e-3)
    assert np.allclose(bench.sdf(above), [0.05, 0.01], atol=1e-3)
    assert bench.sdf([[0.0, 0.0, top - 0.02]])[0] < -0.015


def test_prox_round_trip(bench, tmp_path):
    npy, js = bench.export_prox(tmp_path, dim=48)
    assert npy.name == "bench_sdf.npy" and js.name == "bench.json"
    g = load_prox_sdf(js)
    assert g.values.shape == (48, 48, 48)
    pts = _grid_points(g)
    assert np.abs(g.values - bench.sdf(pts)).max() < 1e-5
    # read it the way PROX/POSA do: grid_sample on the (z, y, x)-ordered normalised coordinates
    p = RNG.uniform(g.origin, g.upper, (5000, 3))
    lo, hi = torch.tensor(g.origin), torch.tensor(g.upper)
    norm = ((torch.tensor(p) - lo) / (hi - lo) * 2 - 1).float()
    sdf = torch.from_numpy(np.load(npy)).reshape(48, 48, 48)
    prox = F.grid_sample(sdf[None, None], norm[:, [2, 1, 0]].view(1, -1, 1, 1, 3), padding_mode="border",
                         align_corners=True).reshape(-1).numpy()
    bench.mesh().export(tmp_path / "bench.ply")       # PROX layout: the scene mesh beside its SDF
    s2 = Scene.load(js)
    assert s2.object_names() == ["bench"] and s2.prox_grid is not None
    assert np.abs(s2.sdf(p) - prox).max() < 1e-5
    assert np.abs(prox - bench.sdf(p)).max() < 1.8 * g.spacing.max()


def test_second_load_hits_the_cache(bench):
    again = Scene.load("bench")
    t = time.perf_counter()
    again.sdf_grid()
    dt = time.perf_counter() - t
    assert all(st["cached"] for st in again.sdf_stats) and again.sdf_stats
    assert dt < 0.5
    assert np.array_equal(again.sdf([[0.1, 0.1, 0.3]]), bench.sdf([[0.1, 0.1, 0.3]]))


def test_sparse_gradient_is_the_dense_one_where_the_loss_reads_it(bench):
    """`sparse_grad` works the gradient out only at points whose output gradient is not zero (a
    penetration term's, a closest point's): there it is the dense pass's, elsewhere zero."""
    grid = bench.sdf_grid()
    lo, hi = bench.bounds
    pts = torch.tensor(RNG.uniform(lo - 0.2, hi + 0.2, (4, 300, 3)), dtype=torch.float32)

    def loss(d):   # the optimiser's penetration and floating terms
        return torch.relu(0.004 - d).sum() + (torch.relu(d.amin(1)) ** 2).sum()

    grads = []
    for sparse in (False, True):
        x = pts.clone().requires_grad_(True)
        d = grid(x, sparse_grad=sparse)
        loss(d).backward()
        grads.append(x.grad)
    assert torch.equal(grid(pts), grid(pts, sparse_grad=True).detach())
    read = grads[0].abs().sum(-1) > 0
    assert 0 < int(read.sum()) < read.numel() // 2             # a few points read, the rest not
    assert torch.allclose(grads[1], grads[0], atol=1e-6)
    assert torch.all(grads[1][~read] == 0)
