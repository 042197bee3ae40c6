"""Parts from geometry reach the parser: words for a surface's class land on it, and a thing the
scene lacks still warns. Uses the real text encoder on the generated kitchen (conftest `room`)."""

import numpy as np
import pytest
import trimesh

from interact.scene import Scene
from interact.text import parse


@pytest.mark.parametrize("text,body,part", [
    ("sitting on the chair", "buttocks", "kitchen.seat"),
    ("sitting on the stool", "buttocks", "kitchen.seat"),
    ("sitting up on the kitchen counter", "buttocks", "kitchen.counter"),
    ("hands on the worktop", "hands", "kitchen.counter"),
    ("leaning against the wall", "back", None),
])
def test_class_words_land_on_the_discovered_surface(room, text, body, part):
    rels = {(r.body_part, r.object_part) for r in parse(text, room).relations}
    if part is None:   # any wall
        assert any(b == body and o.startswith("kitchen.wall_") for b, o in rels), rels
    else:
        names = {body, f"left_{body[:-1]}", f"right_{body[:-1]}"} if body.endswith("s") else {body}
        assert any(b in names and o == part for b, o in rels), rels


def test_a_thing_the_scene_lacks_still_warns(room):
    intent = parse("lying on the bed", room)
    assert any("bed" in w for w in intent.warnings)


def test_armchair_sofa_and_bed_from_their_shapes(tmp_path):
    box = lambda lo, hi: trimesh.creation.box(bounds=[lo, hi])   # noqa: E731
    legs = lambda x0, x1, y0, y1, z: [box([x, y, 0], [x + 0.05, y + 0.05, z])   # noqa: E731
                                      for x in (x0, x1 - 0.05) for y in (y0, y1 - 0.05)]
    armchair = [box([-0.4, -0.4, 0.3], [0.4, 0.4, 0.45]), box([-0.4, -0.4, 0.45], [0.4, -0.3, 1.0]),
                box([-0.4, -0.3, 0.45], [-0.3, 0.4, 0.68]), box([0.3, -0.3, 0.45], [0.4, 0.4, 0.68])]
    armchair += legs(-0.4, 0.4, -0.4, 0.4, 0.3)
    sofa = [box([-1.0, -0.45, 0.0], [1.0, 0.45, 0.45]), box([-1.0, -0.45, 0.45], [1.0, -0.25, 0.9])]
    bed = [box([-0.8, -1.0, 0.0], [0.8, 1.0, 0.55]), box([-0.8, -1.1, 0.0], [0.8, -1.0, 1.0])]
    found = {}
    for name, parts in (("armchair", armchair), ("sofa", sofa), ("bed", bed)):
        trimesh.util.concatenate(parts).export(tmp_path / f"{name}.ply")
        s = Scene.load(tmp_path / f"{name}.ply")
        found[name] = s.object(name)
    assert found["armchair"].classes["armchair.seat"] == "armchair"
    assert {"armchair.backrest", "armchair.left_armrest", "armchair.right_armrest"} <= set(found["armchair"].parts)
    assert np.allclose(found["armchair"].facing, [0, 1, 0], atol=1e-6)   # away from the backrest
    assert found["sofa"].classes["sofa.seat"] == "sofa" and "sofa.backrest" in found["sofa"].parts
    assert found["bed"].classes["bed.bed"] == "bed"
    s = Scene.load(tmp_path / "sofa.ply")
    rels = {(r.body_part, r.object_part) for r in parse("lying on the couch", s).relations}
    assert ("back", "sofa.seat") in rels
    s = Scene.load(tmp_path / "armchair.ply")
    intent = parse("curled up in the round armchair", s)
    assert ("buttocks", "armchair.seat") in {(r.body_part, r.object_part) for r in intent.relations}
    assert not any("armchair" in w for w in intent.warnings)


def test_prox_scan_gets_the_same_discovery(room, tmp_path):
    npy, js = room.export_prox(tmp_path / "kitchen.json", dim=48)
    trimesh.util.concatenate(list(room.object("kitchen").parts.values())).export(tmp_path / "kitchen.ply")
    s = Scene.load(js)
    assert s.prox_grid is not None
    assert set(s.object("kitchen").classes.values()) >= {"counter", "seat", "backrest", "wall"}
    assert any(a.action == "sit_on" for a in s.affordances)


def test_y_up_centimetre_obj_is_turned_and_scaled_and_says_so(tmp_path, capsys):
    box = lambda lo, hi: trimesh.creation.box(bounds=[lo, hi])   # noqa: E731
    chair = trimesh.util.concatenate([box([-0.23, -0.23, 0.41], [0.23, 0.23, 0.45]),
                                      box([-0.23, -0.23, 0.45], [0.23, -0.19, 0.9])]
                                     + [box([x, y, 0], [x + 0.04, y + 0.04, 0.41]) for x in (-0.23, 0.19)
                                        for y in (-0.23, 0.19)])
    chair.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0]))   # Z-up -> Y-up
    chair.apply_scale(100.0)                                                                # metres -> cm
    chair.export(tmp_path / "chair.obj")
    s = Scene.load(tmp_path / "chair.obj")
    o = s.object("chair")
    assert any("Y-up" in n for n in o.notes) and any("centimetres" in n for n in o.notes)
    assert abs(s.part_mesh("chair.seat").bounds[1, 2] - 0.45) < 0.01      # upright, in metres
    assert np.allclose(o.facing, [0, 1, 0], atol=1e-6)
    kept = Scene.load(tmp_path / "chair.obj", up="z", scale=1.0)
    assert kept.object("chair").notes[0].startswith("chair:") and kept.bounds[1, 1] > 50   # as the file says
    moved = Scene.load(tmp_path / "chair.obj", on_floor=True)
    assert abs(moved.floor_height) < 1e-6 and abs(moved.bounds[0, 2]) < 1e-6
