"""Measures shared by the optimiser, evaluation and viewer: metrics with the literature's
definitions (so numbers compare across papers) and relation distances (their tolerances are in
`interact.tolerances`).

- non-collision (PSI, Zhang et al. 2020; used by POSA, COINS, GenZI): fraction of body vertices
  with scene SDF >= 0;
- contact (PSI/GenZI/COINS convention): 1 if any body vertex has SDF <= 0, else 0 (a sample score;
  average over samples);
- penetration depth: max and mean of -SDF over penetrating vertices (0 when none penetrate);
- relation distance: the closest approach of a body part to an object part, its farthest side's
  for a plural group ("hands": every side must touch);
- requested-contact accuracy: fraction of requested (body part, object part) relations whose body
  part comes within `tolerances.CONTACT` of the object part;
- diversity (PSI protocol): k-means on pose parameters; entropy of cluster sizes and mean
  distance of samples to their cluster centre.
"""

from __future__ import annotations

import numpy as np

from interact.tolerances import CONTACT as CONTACT_TOLERANCE


def non_collision(sdf: np.ndarray) -> float:
    """Fraction of vertices with SDF >= 0. `sdf`: (V,) scene SDF at the body's vertices."""
    sdf = np.asarray(sdf)
    return float((sdf >= 0).mean()) if sdf.size else 1.0


def contact(sdf: np.ndarray) -> float:
    """1.0 if any vertex has SDF <= 0 (touches or enters the scene), else 0.0."""
    return float(np.any(np.asarray(sdf) <= 0))


def penetration(sdf: np.ndarray) -> dict:
    """Max and mean depth (metres, positive) of the penetrating vertices of one body (`sdf` (V,))."""
    sdf = np.asarray(sdf)
    inside = -sdf[sdf < 0]
    if inside.size == 0:
        return {"max": 0.0, "mean": 0.0, "count": 0}
    return {"max": float(inside.max()), "mean": float(inside.mean()), "count": int(inside.size)}


def penetration_depth(sdf: np.ndarray) -> np.ndarray:
    """(..., V) how deep each vertex is inside the scene (metres, 0 outside), from its SDF."""
    return np.maximum(-np.asarray(sdf), 0.0)


def deepest_penetration(sdf: np.ndarray) -> np.ndarray:
    """(...,) the deepest penetration (metres, 0 when none) of each body in `sdf` (..., V)."""
    return penetration_depth(sdf).max(-1)


def relation_distance(*sides: np.ndarray):
    """Closest approach of a body part to an object part: the object part's SDF at the body part's
    vertices, its minimum, 0 when touching or inside (inf for no vertices). Given the SDF at each
    side's (or piece's) vertices, the farthest side's: a plural group ("hands", "soles") touches
    only with every side. Each `sides[k]` is (n,) for one body (a float back) or (B, n) for B."""
    out = None
    for d in sides:
        d = np.asarray(d)
        near = np.maximum(d.min(-1), 0.0) if d.shape[-1] else np.full(d.shape[:-1], np.inf)
        out = near if out is None else np.maximum(out, near)
    return float(out) if out.ndim == 0 else out


def relation_distance_sided(scene, body_parts: dict, vertices: np.ndarray, body_part: str,
                            object_part: str) -> float:
    """Closest approach of `body_part` to `object_part` on one posed body (`vertices` (V,3), world
    frame; `body_parts`: name -> vertex ids), its farthest side's for a plural group."""
    from interact.body.parts_vocab import sided

    sides = [p for p in sided(body_part) if p in body_parts] or [body_part]
    return relation_distance(*(scene.part_sdf(object_part, vertices[np.asarray(body_parts[p])]) for p in sides))


def requested_contact_accuracy(distances: list[float], tol: float = CONTACT_TOLERANCE) -> float:
    """Fraction of requested relations whose distance is within `tol` (1.0 when none requested)."""
    if not distances:
        return 1.0
    return float(np.mean([d <= tol for d in distances]))


def diversity(poses: np.ndarray, k: int = 20, seed: int = 0, iters: int = 100, n_init: int = 10) -> dict:
    """PSI diversity: k-means (k clusters) over (N, D) pose parameters; returns the entropy of
    the cluster-size distribution (nats) and the mean distance to the assigned centre.

    k-means uses k-means++ seeding and keeps the lowest-inertia of `n_init` runs (scikit-learn's
    defaults, which the PSI code used); a single random seeding often merges separate clusters."""
    X = np.asarray(poses, dtype=np.float64)
    n = len(X)
    if n == 0:
        return {"k": k, "entropy": 0.0, "mean_distance": 0.0}
    k = min(k, n)
    rng = np.random.default_rng(seed)
    best = None
    for _ in range(max(1, n_init)):
        labels, centres = _kmeans(X, _kmeans_pp(X, k, rng), iters)
        inertia = ((X - centres[labels]) ** 2).sum()
        if best is None or inertia < best[0] - 1e-12:
            best = (inertia, labels, centres)
    _, labels, centres = best
    d = np.sqrt(((X - centres[labels]) ** 2).sum(-1))
    counts = np.bincount(labels, minlength=k).astype(np.float64)
    p = counts[counts > 0] / n
    return {"k": k, "entropy": float(-(p * np.log(p)).sum()), "mean_distance": float(d.mean())}


def _kmeans_pp(X: np.ndarray, k: int, rng) -> np.ndarray:
    """k-means++ seeding: each next centre drawn with probability proportional to the squared
    distance to the nearest centre chosen so far."""
    centres = [X[rng.integers(len(X))]]
    d2 = ((X - centres[0]) ** 2).sum(-1)
    for _ in range(1, k):
        total = d2.sum()
        i = rng.choice(len(X), p=d2 / total) if total > 0 else rng.integers(len(X))
        centres.append(X[i])
        d2 = np.minimum(d2, ((X - X[i]) ** 2).sum(-1))
    return np.array(centres)


def _kmeans(X: np.ndarray, centres: np.ndarray, iters: int) -> tuple[np.ndarray, np.ndarray]:
    """Lloyd iterations from `centres`; an emptied cluster keeps its centre."""
    k = len(centres)
    for _ in range(iters):
        labels = _nearest(X, centres)
        counts = np.bincount(labels, minlength=k)
        sums = np.zeros_like(centres)
        np.add.at(sums, labels, X)
        new = np.where(counts[:, None] > 0, sums / np.maximum(counts, 1)[:, None], centres)
        if np.allclose(new, centres):
            centres = new
            break
        centres = new
    return _nearest(X, centres), centres


def _nearest(X: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Index of each row's nearest centre (squared distances by expansion: no (N, k, D) array)."""
    d2 = (X * X).sum(1)[:, None] - 2.0 * X @ centres.T + (centres * centres).sum(1)[None]
    return d2.argmin(1)
