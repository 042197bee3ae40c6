"""Writing files and folders safely (everything goes to a temporary file or folder beside the
target and is moved into place only when complete, so no half-written file or folder ever looks
like a result or a cache entry), the cache folders, and making data JSON-ready."""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

from interact.errors import InteractError


@contextmanager
def atomic_folder(out: str | Path, overwrite: bool = False):
    """`with atomic_folder(out) as tmp:` write files into `tmp`; on success `tmp` becomes `out`
    (replacing an existing `out` only when `overwrite`); on any error nothing is left behind."""
    out = Path(out)
    if out.exists() and not overwrite:
        raise InteractError(f"{out} already exists; overwrite it or choose another folder", arg="overwrite")
    tmp = _temporary_beside(out)
    try:
        yield tmp
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
            os.replace(out, old / out.name)
            os.replace(tmp, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


@contextmanager
def atomic_file(path: str | Path):
    """`with atomic_file(path) as tmp:` write the file `tmp` (beside `path`, with its suffix); when
    the block ends well `tmp` replaces `path` in one step, on any error it is removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.tmp-", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_bytes(path: str | Path, data: bytes) -> None:
    """Write `data` to `path` atomically (`atomic_file`)."""
    with atomic_file(path) as tmp:
        tmp.write_bytes(data)


def save_npz(path: str | Path, **arrays) -> None:
    """`numpy.savez(path, **arrays)`, atomically (`atomic_file`)."""
    import numpy as np

    with atomic_file(path) as tmp:
        np.savez(tmp, **arrays)


def content_hash(*parts) -> str:
    """The sha256 hex digest of `parts` in order (text as utf-8, bytes, numpy arrays as their bytes
    in C order): the name of a cache entry keyed by what it was computed from."""
    import hashlib

    import numpy as np

    h = hashlib.sha256()
    for p in parts:
        h.update(p.encode() if isinstance(p, str) else p if isinstance(p, bytes) else np.ascontiguousarray(p).tobytes())
    return h.hexdigest()


def cached_npz(path: str | Path, compute, use_cache: bool = True) -> tuple[dict, bool]:
    """The arrays in the cache file `path`, or else `compute()`'s (a dict of arrays), saved at
    `path` atomically; (arrays, whether they came from the cache). A damaged file is computed
    again; without `use_cache` the file is neither read nor written."""
    import numpy as np

    path = Path(path)
    if use_cache and path.is_file():
        try:
            with np.load(path) as z:
                return {k: z[k] for k in z.files}, True
        except (OSError, ValueError, KeyError, EOFError):
            pass
    arrays = compute()
    if use_cache:
        save_npz(path, **arrays)
    return arrays, False


def cache_dir(kind: str) -> Path:
    """Where interact caches what it computes once (`kind`: sdf, embeddings, convex, mass...):
    `$INTERACT_CACHE_DIR/<kind>`, default `~/.cache/interact/<kind>`."""
    root = os.environ.get("INTERACT_CACHE_DIR")
    base = Path(root).expanduser() if root else Path.home() / ".cache" / "interact"
    return base / kind


def check_writable(out: str | Path, overwrite: bool = False) -> None:
    """Fail early, with one line, when `out` cannot be written as a folder (exists without
    `overwrite`, or its parent cannot be created or written)."""
    out = Path(out)
    if out.exists() and not overwrite:
        raise InteractError(f"{out} already exists; overwrite it or choose another folder", arg="overwrite")
    shutil.rmtree(_temporary_beside(out))


def _temporary_beside(out: Path) -> Path:
    """A new hidden temporary folder in `out`'s parent (created if missing)."""
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        return Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    except OSError as exc:
        raise InteractError(f"cannot write {out}: {exc.strerror or exc} in {out.parent}; "
                            "choose a folder you can write", arg="out") from None


class LDict(dict):
    """A mapping from a YAML file that remembers its line (1-based) and each key's line."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.line, self.key_lines = 0, {}


class LList(list):
    """A list from a YAML file that remembers its line (1-based)."""
    line: int = 0


def read_yaml(path: str | Path, what: str = "", text: str | None = None):
    """The YAML file `path` as plain values in LDict / LList (None when empty). A syntax error is
    one line naming `what` (e.g. "suite"), the file and the line. `text`: the file's text, when
    the caller has already read it."""
    import yaml

    path = Path(path)
    label = f"{what} {path}" if what else str(path)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)   # libyaml's parser where installed
    try:
        node = yaml.compose(path.read_text() if text is None else text, Loader=loader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        line = f" line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InteractError(f"{label}{line}: malformed YAML ({problem}); fix the syntax there") from None
    if node is None:
        return None
    constructor = yaml.SafeLoader("")
    try:
        return _yaml_value(node, constructor)
    finally:
        constructor.dispose()


def _yaml_value(node, constructor):
    import yaml

    if isinstance(node, yaml.MappingNode):
        out = LDict()
        out.line = node.start_mark.line + 1
        for k, v in node.value:
            key = _yaml_value(k, constructor)
            out[key] = _yaml_value(v, constructor)
            out.key_lines[key] = k.start_mark.line + 1
        return out
    if isinstance(node, yaml.SequenceNode):
        out = LList(_yaml_value(v, constructor) for v in node.value)
        out.line = node.start_mark.line + 1
        return out
    return constructor.construct_object(node, deep=True)


def jsonable(x):
    """`x` with numpy scalars and arrays turned into plain Python, recursively (anything else
    unknown becomes its str), ready for `json.dumps`."""
    import numpy as np

    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if x is None or isinstance(x, (bool, int, float, str)):
        return x
    return str(x)
