"""Synthetic SMPL-family model files with the real array shapes, in .npz and chumpy-era .pkl.

The .pkl files are written the way the official ones are: a Python-2-era protocol-2 pickle
whose arrays are `chumpy.ch.Ch` objects and whose J_regressor is a `scipy.sparse.csc_matrix`.
Chumpy is not installed: a stand-in class is registered under its module name while dumping.
"""

from __future__ import annotations

import pickle
import sys
import types
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from interact.body.skeleton import JOINT_NAMES

SIZES = {  # kind: (vertices, shape components)
    "smpl": (6890, 10),
    "smplh": (6890, 16),
    "smplx": (10475, 400),
}


def parents_for(kind: str) -> np.ndarray:
    body = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]
    if kind == "smpl":
        return np.array(body + [20, 21])
    hands = []
    for wrist in (20, 21):
        start = len(body) + len(hands) + (3 if kind == "smplx" else 0)
        for finger in range(5):
            base = start + 3 * finger
            hands += [wrist, base, base + 1]
    extra = [15, 15, 15] if kind == "smplx" else []
    return np.array(body + extra + hands)


def make_arrays(kind: str, seed: int = 0, zero_posedirs: bool = False, hand_pca: bool = True) -> dict:
    rng = np.random.default_rng(seed)
    V, K = SIZES[kind]
    J = len(JOINT_NAMES[kind])
    parents = parents_for(kind)
    v_template = rng.normal(size=(V, 3)) * 0.3
    shapedirs = rng.normal(size=(V, 3, K)) * 0.01
    posedirs = np.zeros((V, 3, 9 * (J - 1))) if zero_posedirs else rng.normal(size=(V, 3, 9 * (J - 1))) * 0.005
    # Sparse, normalised regressor and skinning weights, as in the real files.
    Jreg = np.zeros((J, V))
    for j in range(J):
        ids = rng.choice(V, 12, replace=False)
        Jreg[j, ids] = rng.random(12)
    Jreg /= Jreg.sum(1, keepdims=True)
    weights = np.zeros((V, J))
    for k in range(4):
        weights[np.arange(V), rng.integers(0, J, V)] += rng.random(V)
    weights /= weights.sum(1, keepdims=True)
    kintree = np.stack([parents, np.arange(J)]).astype(np.int64)
    kintree[0, 0] = 4294967295  # as in the official files
    faces = rng.integers(0, V, size=(2 * V, 3))
    data = dict(v_template=v_template, shapedirs=shapedirs, posedirs=posedirs, J_regressor=Jreg,
                weights=weights, kintree_table=kintree, f=faces.astype(np.uint32))
    if kind != "smpl" and hand_pca:
        for s in "lr":
            q, _ = np.linalg.qr(rng.normal(size=(45, 45)))
            data[f"hands_components{s}"] = q.T
            data[f"hands_mean{s}"] = rng.normal(size=45) * 0.1
    if kind == "smplx":
        data["lmk_faces_idx"] = rng.integers(0, 2 * V, size=51)
        data["lmk_bary_coords"] = rng.dirichlet(np.ones(3), size=51)
    return data


class _Ch:
    """Pickles as chumpy.ch.Ch does: `copyreg._reconstructor` and the instance state that chumpy's
    `__getstate__` keeps (its `__dict__` less `_parents` and `_cache`), `_dirty_vars` a set included."""

    def __init__(self, x):
        self.x = x

    def __reduce_ex__(self, protocol):
        import copyreg

        state = {"x": self.x, "_dirty_vars": {"x"}, "_itr": None, "_depends_on_deps": {}, "_cache_info": {},
                 "_status": "undefined", "_default_kwargs": {"x": None}}
        return copyreg._reconstructor, (type(self), object, None), state


class _OldCsc:
    """Pickles as the scipy of the official files did: class `scipy.sparse.csc.csc_matrix`."""

    def __init__(self, m):
        self.m = sp.csc_matrix(m)

    def __reduce_ex__(self, protocol):
        import copyreg

        state = {"_shape": self.m.shape, "data": self.m.data, "indices": self.m.indices, "indptr": self.m.indptr,
                 "maxprint": 50, "format": "csc"}
        return copyreg._reconstructor, (type(self), object, None), state


def write_pkl(data: dict, path: Path) -> Path:
    mod = types.ModuleType("chumpy.ch")
    pkg = types.ModuleType("chumpy")
    _Ch.__module__, _Ch.__qualname__, _Ch.__name__ = "chumpy.ch", "Ch", "Ch"
    mod.Ch = _Ch
    csc = types.ModuleType("scipy.sparse.csc")
    _OldCsc.__module__, _OldCsc.__qualname__, _OldCsc.__name__ = "scipy.sparse.csc", "csc_matrix", "csc_matrix"
    csc.csc_matrix = _OldCsc
    saved = {k: sys.modules.get(k) for k in ("chumpy", "chumpy.ch", "scipy.sparse.csc")}
    sys.modules.update({"chumpy": pkg, "chumpy.ch": mod, "scipy.sparse.csc": csc})
    try:
        payload = dict(data)
        for key in ("v_template", "shapedirs", "weights"):
            payload[key] = _Ch(data[key])
        payload["J_regressor"] = _OldCsc(data["J_regressor"])
        payload["bs_style"] = "lbs"
        payload["bs_type"] = "lrotmin"
        with open(path, "wb") as fh:
            pickle.dump(payload, fh, protocol=2)
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    return path


def write_npz(data: dict, path: Path) -> Path:
    np.savez(path, **data)
    return path
