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


def test_read_yaml_keeps_lines_and_names_file_and_line_of_an_error(tmp_path):
    from interact.errors import InteractError

    good = tmp_path / "good.yaml"
    good.write_text("name: x\nitems:\n  - {a: 1}\n  - 2\n")
    data = io.read_yaml(good)
    assert data == {"name": "x", "items": [{"a": 1}, 2]}
    assert data.key_lines["items"] == 2 and data["items"].line == 3
    (tmp_path / "empty.yaml").write_text("")
    assert io.read_yaml(tmp_path / "empty.yaml") is None
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nitems: [1, 2\nmore: 3\n")
    with pytest.raises(InteractError, match=r"^suite .*bad\.yaml line \d+: malformed YAML"):
        io.read_yaml(bad, "suite")


@pytest.mark.parametrize("reader", ["suite", "config", "parameters"])
def test_every_yaml_reader_names_the_line(tmp_path, reader):
    from interact.errors import InteractError

    bad = tmp_path / "bad.yaml"
    bad.write_text("a: 1\nb: [1, 2\n")
    with pytest.raises(InteractError, match=r"bad\.yaml line \d+: malformed YAML"):
        if reader == "suite":
            from interact.eval.suite import load_suite

            load_suite(bad)
        elif reader == "config":
            from interact.optim.config import OptimConfig

            OptimConfig.load(str(bad))
        else:
            from interact.body import BodyModel
            from interact.body.params import read_params

            read_params(bad, BodyModel.default())
