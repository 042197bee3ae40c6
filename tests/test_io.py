"""Atomic files and the content-keyed cache: no half-written file is ever left, a damaged cache
entry is computed again."""

from __future__ import annotations

import numpy as np
import pytest

from interact import io


def test_atomic_file_replaces_whole_or_not_at_all(tmp_path):
    path = tmp_path / "sub" / "out.json"
    io.write_bytes(path, b"first")
    with pytest.raises(RuntimeError):
        with io.atomic_file(path) as tmp:
            tmp.write_bytes(b"half")
            raise RuntimeError("interrupted")
    assert path.read_bytes() == b"first"
    assert sorted(p.name for p in path.parent.iterdir()) == ["out.json"]   # no temporary file left
    io.write_bytes(path, b"second")
    assert path.read_bytes() == b"second"


def test_save_npz_keeps_the_name(tmp_path):
    io.save_npz(tmp_path / "a.npz", x=np.arange(3))
    with np.load(tmp_path / "a.npz") as z:
        assert z["x"].tolist() == [0, 1, 2]
    assert [p.name for p in tmp_path.iterdir()] == ["a.npz"]


def test_content_hash_is_the_digest_of_the_parts_in_order():
    import hashlib

    a = np.arange(4, dtype=np.int64)
    want = hashlib.sha256(b"v1" + b"x" + a.tobytes()).hexdigest()
    assert io.content_hash("v1", b"x", a) == want
    assert io.content_hash("x", "v1", a) != want


def test_cached_npz_computes_once_and_recovers_from_a_damaged_file(tmp_path):
    calls = []

    def compute():
        calls.append(1)
        return {"v": np.full(3, 7.0)}

    path = tmp_path / "c.npz"
    first, hit = io.cached_npz(path, compute)
    again, hit_again = io.cached_npz(path, compute)
    assert (hit, hit_again, len(calls)) == (False, True, 1)
    assert np.array_equal(first["v"], again["v"])
    path.write_bytes(b"not a zip file")
    _, hit = io.cached_npz(path, compute)
    assert not hit and len(calls) == 2
    _, hit = io.cached_npz(tmp_path / "off.npz", compute, use_cache=False)
    assert not hit and not (tmp_path / "off.npz").exists()
