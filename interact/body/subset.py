"""Vertex subsets for the optimiser's coarse stages: spread evenly over the surface."""

from __future__ import annotations

import numpy as np


def even_subset(points: np.ndarray, n: int) -> np.ndarray:
    """Sorted indices of about `n` points spread evenly: one point per cell of a cubic grid whose
    cell size is found by bisection (the point nearest each occupied cell's centre). O(V log V)
    per trial, deterministic."""
    points = np.asarray(points, dtype=np.float64)
    if n >= len(points):
        return np.arange(len(points))
    lo_pt = points.min(0)
    extent = float((points.max(0) - lo_pt).max())
    lo, hi = extent / 1000.0, extent
    for _ in range(24):
        cell = 0.5 * (lo + hi)
        flat = np.sort(_cell_keys(points, lo_pt, cell)[1])
        m = 1 + int(np.count_nonzero(flat[1:] != flat[:-1]))
        if abs(m - n) <= max(1, n // 50):
            break
        if m > n:
            lo = cell
        else:
            hi = cell
    scaled, flat = _cell_keys(points, lo_pt, cell)
    _, inverse = np.unique(flat, return_inverse=True)
    offset = scaled - np.floor(scaled) - 0.5
    order = np.lexsort(((offset ** 2).sum(1), inverse))
    first = order[np.r_[True, inverse[order][1:] != inverse[order][:-1]]]
    return np.sort(first)


def _cell_keys(points, lo_pt, cell):
    """The points in cell units from `lo_pt`, and each point's cell as one integer."""
    scaled = (points - lo_pt) / cell
    keys = np.floor(scaled).astype(np.int64)
    dims = keys.max(0) + 1
    return scaled, (keys[:, 0] * dims[1] + keys[:, 1]) * dims[2] + keys[:, 2]
