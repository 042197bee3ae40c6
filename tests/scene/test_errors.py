"""Bad input gives one clear InteractError line."""

import pytest

from interact.errors import InteractError
from interact.scene import Scene


def _err(tmp_path, text, name="bad.yaml"):
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(InteractError) as e:
        Scene.load(p)
    msg = str(e.value)
    assert "\n" not in msg
    return msg


def test_unknown_scene_lists_builtins():
    with pytest.raises(InteractError) as e:
        Scene.load("no_such_scene")
    assert "piano_room" in str(e.value) and "\n" not in str(e.value)


def test_missing_mesh(tmp_path):
    msg = _err(tmp_path, "objects:\n  - name: x\n    mesh: nowhere.ply\n")
    assert "nowhere.ply" in msg and "not found" in msg and "line 3" in msg


def test_unknown_type_lists_known(tmp_path):
    msg = _err(tmp_path, "objects:\n  - {name: p, type: pianoo}\n")
    assert "pianoo" in msg and "piano" in msg and "bench" in msg and "line 2" in msg


def test_malformed_yaml_has_line_number(tmp_path):
    msg = _err(tmp_path, "objects:\n  - name: a\n    type: bench\n    position: [0, 1\n  - name: b\n")
    assert "malformed YAML" in msg and "line" in msg


def test_unknown_part_in_affordance(tmp_path):
    msg = _err(tmp_path, "objects:\n  - name: b\n    type: bench\n    affordances:\n      - action: nap\n"
                         "        contacts: [{body: back, part: sofa_cushion}]\n")
    assert "sofa_cushion" in msg and "seat" in msg and "line 6" in msg


def test_unknown_body_part_and_bad_values(tmp_path):
    msg = _err(tmp_path, "objects:\n  - name: b\n    type: bench\n    affordances:\n      - action: nap\n"
                         "        contacts: [{body: tail, part: seat}]\n")
    assert "tail" in msg and "buttocks" in msg
    assert "colour" in _err(tmp_path, "objects:\n  - {type: bench, params: {colour: red}}\n")
    assert "position" in _err(tmp_path, "objects:\n  - {type: bench, position: [1]}\n")
    assert "unknown key" in _err(tmp_path, "objets: []\n")
    assert "unique" in _err(tmp_path, "objects:\n  - {name: a, type: bench}\n  - {name: a, type: chair}\n")


def test_unknown_part_query():
    s = Scene.load("bench")
    with pytest.raises(InteractError) as e:
        s.part_mesh("bench.cushion")
    assert "bench.seat" in str(e.value)
