"""Reading SMPL, SMPL+H and SMPL-X model files (.npz and chumpy-era .pkl) into plain arrays.

The official .pkl files are Python 2 pickles holding chumpy objects and scipy sparse matrices.
They load here without chumpy and without running arbitrary code: `SafeUnpickler` admits only
numpy arrays, numpy dtypes/scalars, scipy sparse matrices (old `scipy.sparse.csc` paths too),
chumpy `Ch` objects (turned into their arrays) and sets of plain values (chumpy keeps one in
every `Ch`), and refuses every other class.
"""

from __future__ import annotations

import pickle
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from interact.body.skeleton import JOINT_NAMES, KIND_BY_NUM_JOINTS
from interact.errors import InteractError

REQUIRED_KEYS = ("v_template", "shapedirs", "J_regressor", "weights", "kintree_table", "f")
GENDERS = ("neutral", "male", "female")


@dataclass
class ModelData:
    """A body model file's arrays, normalised (float32, dense, shape-only shapedirs)."""

    kind: str                          # "smpl" | "smplh" | "smplx"
    v_template: np.ndarray             # (V, 3)
    faces: np.ndarray                  # (F, 3) int64
    shapedirs: np.ndarray              # (V, 3, K) identity shape space
    exprdirs: np.ndarray | None        # (V, 3, E) SMPL-X expression space
    posedirs: np.ndarray | None        # (V, 3, 9*(J-1)); None when the file's posedirs are all zero
    J_regressor: np.ndarray            # (J, V)
    weights: np.ndarray                # (V, J)
    parents: np.ndarray                # (J,) int64, -1 for the root
    hands_components: dict = field(default_factory=dict)  # side -> (45, 45) PCA basis, rows = components
    hands_mean: dict = field(default_factory=dict)        # side -> (45,)
    extra: dict = field(default_factory=dict)             # other arrays (landmarks, joint names...)
    source: str = ""
    gender: str = "neutral"

    @property
    def joint_names(self) -> tuple[str, ...]:
        return JOINT_NAMES[self.kind]


# ---------------------------------------------------------------------------------------------
# Restricted unpickling


class _ChumpyArray:
    """Stands in for chumpy.ch.Ch while unpickling: keeps the state, exposes the array."""

    def __setstate__(self, state):
        self.state = state

    def to_array(self) -> np.ndarray:
        state = getattr(self, "state", None)
        if isinstance(state, dict) and "x" in state:
            return np.asarray(state["x"])
        raise InteractError("the .pkl holds a chumpy expression that is not a plain array; "
                            "re-save the model with numpy arrays (e.g. as .npz)")


class _SparseMatrix:
    """Stands in for scipy.sparse csc/csr matrices while unpickling; turned into a dense array."""

    fmt = "csc"

    def __setstate__(self, state):
        self.state = state

    def to_array(self) -> np.ndarray:
        import scipy.sparse as sp

        s = self.state
        shape = tuple(s.get("_shape") or s.get("shape"))
        cls = sp.csc_matrix if self.fmt == "csc" else sp.csr_matrix
        return cls((s["data"], s["indices"], s["indptr"]), shape=shape).toarray()


class _CsrMatrix(_SparseMatrix):
    fmt = "csr"


def _safe_reconstructor(cls, base, state):
    """copyreg._reconstructor restricted to the stand-in classes above."""
    if base is not object or cls not in (_ChumpyArray, _SparseMatrix, _CsrMatrix):
        raise pickle.UnpicklingError(f"refusing to reconstruct {cls!r} from base {base!r}")
    return object.__new__(cls)


try:  # numpy >= 2
    from numpy._core.multiarray import _reconstruct as _np_reconstruct
except ImportError:  # numpy 1.x
    from numpy.core.multiarray import _reconstruct as _np_reconstruct

_NUMPY_MODULES = ("numpy", "numpy.core.multiarray", "numpy._core.multiarray", "numpy.core.numeric",
                  "numpy._core.numeric")


class SafeUnpickler(pickle.Unpickler):
    """Unpickler that admits only the classes SMPL-family model files contain."""

    def find_class(self, module, name):
        if module in _NUMPY_MODULES and name in _NUMPY_ALLOWED:
            return _NUMPY_ALLOWED[name]
        if module in ("copy_reg", "copyreg") and name == "_reconstructor":
            return _safe_reconstructor
        if module == "_codecs" and name == "encode":
            return _latin1_bytes
        if module in ("__builtin__", "builtins") and name == "object":
            return object
        if module in ("__builtin__", "builtins") and name in _PLAIN_SETS:  # chumpy's Ch keeps a set
            return _PLAIN_SETS[name]
        if module.startswith("chumpy") and name == "Ch":
            return _ChumpyArray
        if module.startswith("scipy.sparse") and name == "csc_matrix":
            return _SparseMatrix
        if module.startswith("scipy.sparse") and name == "csr_matrix":
            return _CsrMatrix
        raise pickle.UnpicklingError(f"{module}.{name} is not allowed in a body model file")


def _latin1_bytes(text, encoding="latin1"):
    """What protocol-2 pickles written by Python 3 use to rebuild bytes; nothing else."""
    if not isinstance(text, str) or encoding not in ("latin1", "latin-1"):
        raise pickle.UnpicklingError("_codecs.encode is only allowed for latin-1 text")
    return text.encode("latin1")


def _plain(kind):
    """`set`/`frozenset` restricted to plain values (what chumpy's `_dirty_vars` holds)."""

    def build(items=()):
        items = list(items)
        if not all(isinstance(x, (str, bytes, int, float, bool, type(None))) for x in items):
            raise pickle.UnpicklingError(f"a {kind.__name__} of non-plain values is not allowed in a body model file")
        return kind(items)

    return build


_PLAIN_SETS = {"set": _plain(set), "frozenset": _plain(frozenset)}


def _numpy_scalar(dtype, data=None):
    return np.frombuffer(data if isinstance(data, bytes) else data.encode("latin1"), dtype=dtype)[0]


def _numpy_frombuffer(buf, dtype, shape, order):
    return np.frombuffer(buf, dtype=dtype).reshape(shape, order=order)


_NUMPY_ALLOWED = {
    "_reconstruct": _np_reconstruct,
    "ndarray": np.ndarray,
    "dtype": np.dtype,
    "scalar": _numpy_scalar,
    "_frombuffer": _numpy_frombuffer,
}


def _as_array(value):
    if isinstance(value, (_ChumpyArray, _SparseMatrix)):
        return value.to_array()
    return value


def _read_pkl(path: Path) -> dict:
    try:
        with open(path, "rb") as fh:
            data = SafeUnpickler(fh, encoding="latin1").load()
    except pickle.UnpicklingError as exc:
        raise InteractError(f"{path} was refused by the safe model-file unpickler ({exc}); "
                            "it is not a SMPL-family model file or it tries to run code") from None
    except (EOFError, ValueError, TypeError, AttributeError, IndexError, KeyError) as exc:
        raise InteractError(f"could not read {path} as a model .pkl ({type(exc).__name__}: {exc}); "
                            "the file is corrupted or truncated") from None
    if not isinstance(data, dict):
        raise InteractError(f"{path} does not hold a dictionary of model arrays; not a SMPL-family model file")
    return {k: _as_array(v) for k, v in data.items()}


def _read_npz(path: Path) -> dict:
    try:
        with np.load(path, allow_pickle=False) as npz:
            return {k: npz[k] for k in npz.files}
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
        raise InteractError(f"could not read {path} as .npz ({type(exc).__name__}: {exc}); "
                            "the file is corrupted or not a model file") from None


# ---------------------------------------------------------------------------------------------
# Locating files


def resolve_model_path(path: str | Path, gender: str = "neutral", kind: str | None = None) -> Path:
    """A model file path, or a folder laid out as smplx expects (`smplx/SMPLX_NEUTRAL.npz`...)."""
    path = Path(path).expanduser()
    gender = gender.lower()
    if gender not in GENDERS:
        raise InteractError(f"unknown gender {gender!r}; use one of {', '.join(GENDERS)}")
    if not path.exists():
        raise InteractError(f"body model {path} not found; pass a SMPL/SMPL+H/SMPL-X .npz or .pkl file, "
                            "or a folder with smpl/, smplh/ or smplx/ inside")
    if path.is_file():
        return path
    kinds = [kind] if kind else ["smplx", "smplh", "smpl"]
    found = []
    for k in kinds:
        for folder in (path / k, path):
            for ext in ("npz", "pkl"):
                candidate = folder / f"{k.upper()}_{gender.upper()}.{ext}"
                if candidate.is_file():
                    found.append(candidate)
                    break
            if found and found[-1].parent == folder:
                break
    found = list(dict.fromkeys(found))
    if not found:
        raise InteractError(f"no {gender} model file under {path}; expected e.g. "
                            f"{path}/smplx/SMPLX_{gender.upper()}.npz or {path}/smpl/SMPL_{gender.upper()}.pkl")
    kinds_found = sorted({f.name.split("_")[0].lower() for f in found})
    if len(kinds_found) > 1:
        raise InteractError(f"{path} holds several model kinds ({', '.join(kinds_found)}); choose one with kind=")
    return found[0]


def load_model_file(path: str | Path, gender: str = "neutral", kind: str | None = None) -> ModelData:
    """Read a model file (or smplx-style folder) into `ModelData`, inferring the kind from the arrays."""
    file = resolve_model_path(path, gender, kind)
    suffix = file.suffix.lower()
    if suffix == ".npz":
        raw = _read_npz(file)
    elif suffix == ".pkl":
        raw = _read_pkl(file)
    else:
        raise InteractError(f"{file}: unsupported model file type {suffix!r}; use .npz or .pkl")
    return _normalise(raw, file, gender, kind)


def _normalise(raw: dict, file: Path, gender: str, kind: str | None) -> ModelData:
    missing = [k for k in REQUIRED_KEYS if k not in raw]
    if missing:
        raise InteractError(f"{file} is not a SMPL-family model file: missing {', '.join(missing)}")
    try:
        v_template = np.asarray(raw["v_template"], dtype=np.float32)
        shapedirs = np.asarray(raw["shapedirs"], dtype=np.float32)
        J_regressor = np.asarray(_as_array(raw["J_regressor"]), dtype=np.float32)
        weights = np.asarray(raw["weights"], dtype=np.float32)
        kintree = np.asarray(raw["kintree_table"]).astype(np.int64)
        faces = np.asarray(raw["f"]).astype(np.int64)
    except (TypeError, ValueError) as exc:
        raise InteractError(f"{file}: model arrays have unexpected types ({exc})") from None
    V = v_template.shape[0] if v_template.ndim == 2 else -1
    J = J_regressor.shape[0] if J_regressor.ndim == 2 else -1
    problems = []
    if v_template.ndim != 2 or v_template.shape[1] != 3:
        problems.append(f"v_template {v_template.shape} is not (V,3)")
    if shapedirs.ndim == 2:
        shapedirs = shapedirs[:, :, None]
    if shapedirs.ndim != 3 or shapedirs.shape[:2] != (V, 3):
        problems.append(f"shapedirs {shapedirs.shape} is not (V,3,K)")
    if J_regressor.ndim != 2 or J_regressor.shape[1] != V:
        problems.append(f"J_regressor {J_regressor.shape} is not (J,{V})")
    if weights.shape != (V, J):
        problems.append(f"weights {weights.shape} is not ({V},{J})")
    if kintree.ndim != 2 or kintree.shape != (2, J):
        problems.append(f"kintree_table {kintree.shape} is not (2,{J})")
    if faces.ndim != 2 or faces.shape[1] != 3 or (faces.size and (faces.max() >= V or faces.min() < 0)):
        problems.append("f is not (F,3) vertex indices")
    if problems:
        raise InteractError(f"{file} is not a valid model file: {'; '.join(problems)}")
    inferred = KIND_BY_NUM_JOINTS.get(J)
    if inferred is None:
        raise InteractError(f"{file} has {J} joints; SMPL has 24, SMPL+H 52, SMPL-X 55 "
                            "(MANO/FLAME files are not whole-body models)")
    if kind is not None and kind != inferred:
        raise InteractError(f"{file} is a {inferred} file ({J} joints), not {kind}")
    kind = inferred

    parents = kintree[0].copy()
    parents[0] = -1
    if np.any(parents[1:] < 0) or np.any(parents[1:] >= np.arange(1, J)):
        raise InteractError(f"{file}: kintree_table parents must precede their children")

    exprdirs = None
    if kind == "smplx":
        total = shapedirs.shape[-1]
        # As smplx: 300 identity + 100 expression components, or 10 + 10 in reduced files.
        n_shape = 300 if total >= 400 else min(10, total)
        exprdirs = shapedirs[:, :, n_shape:n_shape + 100] if total > n_shape else None
        shapedirs = shapedirs[:, :, :n_shape]

    posedirs = raw.get("posedirs")
    if posedirs is not None:
        posedirs = np.asarray(posedirs, dtype=np.float32)
        if posedirs.ndim != 3 or posedirs.shape[:2] != (V, 3) or posedirs.shape[2] != 9 * (J - 1):
            raise InteractError(f"{file}: posedirs {posedirs.shape} is not ({V},3,{9 * (J - 1)})")
        if not np.any(posedirs):
            posedirs = None

    for name, arr in (("v_template", v_template), ("shapedirs", shapedirs), ("weights", weights),
                      ("J_regressor", J_regressor)):
        if not np.all(np.isfinite(arr)):
            raise InteractError(f"{file}: {name} contains NaN or infinite values; the file is corrupted")

    hands_components, hands_mean = {}, {}
    for side, suffix in (("left", "l"), ("right", "r")):
        comps = raw.get(f"hands_components{suffix}")
        mean = raw.get(f"hands_mean{suffix}")
        if comps is not None:
            hands_components[side] = np.asarray(comps, dtype=np.float32)
        if mean is not None:
            hands_mean[side] = np.asarray(mean, dtype=np.float32).reshape(-1)

    known = set(REQUIRED_KEYS) | {"posedirs", "hands_componentsl", "hands_componentsr", "hands_meanl", "hands_meanr"}
    extra = {k: v for k, v in raw.items() if k not in known and isinstance(v, np.ndarray)}
    return ModelData(
        kind=kind, v_template=v_template, faces=faces, shapedirs=shapedirs, exprdirs=exprdirs,
        posedirs=posedirs, J_regressor=J_regressor, weights=weights, parents=parents,
        hands_components=hands_components, hands_mean=hands_mean, extra=extra, source=str(file),
        gender=gender,
    )
