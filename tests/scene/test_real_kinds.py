"""Meshes as people have them, each built here: a high chair with a back, a desk with its bench
attached, a king bed, a room on a floor slab, a table and chairs beside a stray cube, a kitchen
worktop under wall cabinets. Discovery must find what they afford and the floor they stand on."""

import numpy as np
import pytest
import trimesh

from interact.scene import Scene
from interact.text import parse

HANDS = ("hands", "left_hand", "right_hand")


def box(lo, hi):
    return trimesh.creation.box(bounds=[lo, hi])


def legs(x0, x1, y0, y1, z0, z1, t=0.04):
    return [box([x, y, z0], [x + t, y + t, z1]) for x in (x0, x1 - t) for y in (y0, y1 - t)]


def chair(x=0.0, y=0.0, seat=0.45, turn=0.0):
    parts = [box([-0.22, -0.22, seat - 0.04], [0.22, 0.22, seat]),
             box([-0.22, -0.22, seat], [0.22, -0.18, seat + 0.45])]
    parts += legs(-0.22, 0.22, -0.22, 0.22, 0.0, seat - 0.04)
    m = trimesh.util.concatenate(parts)
    m.apply_transform(trimesh.transformations.rotation_matrix(turn, [0, 0, 1]))
    m.apply_translation([x, y, 0.0])
    return m


def table(x=0.0, y=0.0, top=0.75, size=(1.6, 0.9), z0=0.0):
    sx, sy = size[0] / 2, size[1] / 2
    return trimesh.util.concatenate([box([x - sx, y - sy, z0 + top - 0.04], [x + sx, y + sy, z0 + top])]
                                    + legs(x - sx, x + sx, y - sy, y + sy, z0, z0 + top - 0.04, 0.05))


def load(tmp_path, name, mesh, **kw):
    mesh.export(tmp_path / f"{name}.ply")
    return Scene.load(tmp_path / f"{name}.ply", **kw)


def classes(scene, name):
    return scene.object(name).classes


def rels(text, scene):
    return {(r.body_part, r.object_part) for r in parse(text, scene).relations}


def test_high_chair_with_a_back_is_a_seat(tmp_path):
    s = load(tmp_path, "high_chair", chair(seat=0.66))
    assert classes(s, "high_chair")["high_chair.seat"] == "seat"
    assert ("buttocks", "high_chair.seat") in rels("sitting on the chair", s)


def test_desk_with_bench_attached(tmp_path):
    desk = table(top=0.75, size=(1.4, 0.7))
    bench = [box([-0.7, -0.85, 0.41], [0.7, -0.5, 0.45])] + legs(-0.7, 0.7, -0.85, -0.5, 0.0, 0.41)
    bars = [box([-0.7, -0.7, 0.1], [0.7, -0.65, 0.15])]     # a rail tying the bench to the desk's legs
    s = load(tmp_path, "study_desk", trimesh.util.concatenate([desk, *bench, *bars]))
    c = classes(s, "study_desk")
    assert sorted(c.values()).count("bench") + sorted(c.values()).count("seat") == 1, c
    assert "table" in c.values(), c
    seat = next(k for k, v in c.items() if v in ("bench", "seat"))
    top = next(k for k, v in c.items() if v == "table")
    r = rels("sitting at the desk with both hands on the desk", s)
    assert ("buttocks", seat) in r and any(b in HANDS and o == top for b, o in r), r


def test_king_bed_is_a_bed_to_lie_on(tmp_path):
    bed = [box([-0.98, -1.05, 0.0], [0.98, 1.05, 0.6]), box([-1.0, 1.05, 0.0], [1.0, 1.12, 1.2])]
    s = load(tmp_path, "king_bed", trimesh.util.concatenate(bed))
    assert classes(s, "king_bed")["king_bed.bed"] == "bed"
    assert ("back", "king_bed.bed") in rels("lying on the bed", s)


def test_floor_slab_top_is_the_floor(tmp_path):
    slab = box([-3, -3, 0.0], [3, 3, 0.21])
    walls = [box([-3, -3, 0.21], [3, -2.9, 2.7]), box([-3, 2.9, 0.21], [3, 3, 2.7]),
             box([-3, -2.9, 0.21], [-2.9, 2.9, 2.7]), box([2.9, -2.9, 0.21], [3, 2.9, 2.7])]
    room = trimesh.util.concatenate([slab, *walls, table(0.5, 0.5, z0=0.21)])
    s = load(tmp_path, "slab_room", room)
    assert abs(s.floor_height - 0.21) < 0.02
    assert any("floor at z = 0.21" in n for n in s.object("slab_room").notes)
    over = Scene.load(tmp_path / "slab_room.ply", floor=0.0)         # the user's word wins
    assert abs(over.floor_height) < 1e-9


def test_stray_cube_does_not_move_the_floor(tmp_path):
    dining = [table()] + [chair(x, y, turn=t) for x, y, t in ((-0.6, -0.75, 0), (0.0, -0.75, 0), (0.6, -0.75, 0),
                                                              (-0.6, 0.75, np.pi), (0.0, 0.75, np.pi),
                                                              (0.6, 0.75, np.pi))]
    cube = box([3.0, -1.0, -1.0], [5.0, 1.0, 1.0])                   # a modelling tool's leftover, lower down
    s = load(tmp_path, "dining", trimesh.util.concatenate([*dining, cube]))
    assert abs(s.floor_height) < 0.02
    seats = [k for k, v in classes(s, "dining").items() if v == "seat"]
    assert len(seats) == 6, classes(s, "dining")


def test_worktop_under_wall_cabinets_is_a_counter(tmp_path):
    floor = box([-2.5, -2.5, -0.05], [2.5, 2.5, 0.0])
    walls = [box([-2.5, -2.5, 0.0], [2.5, -2.4, 2.6]), box([-2.5, 2.4, 0.0], [2.5, 2.5, 2.6]),
             box([-2.5, -2.4, 0.0], [-2.4, 2.4, 2.6]), box([2.4, -2.4, 0.0], [2.5, 2.4, 2.6])]
    base = box([-2.4, 1.8, 0.0], [0.6, 2.4, 0.86])
    worktop = box([-2.4, 1.78, 0.86], [0.6, 2.4, 0.9])
    wall_cabinets = box([-2.4, 2.05, 1.45], [0.6, 2.4, 2.2])
    room = trimesh.util.concatenate([floor, *walls, base, worktop, wall_cabinets])
    s = load(tmp_path, "kitchen", room)
    c = classes(s, "kitchen")
    counters = [k for k, v in c.items() if v == "counter"]
    assert counters, c
    top = s.part_mesh(counters[0])
    assert abs(top.bounds[1, 2] - 0.9) < 0.03 and top.area > 1.0
    assert any(b in HANDS and o == counters[0] for b, o in rels("hands on the worktop", s))


@pytest.mark.parametrize("units,scale", [("cm", 100.0), ("inches", 1 / 0.0254)])
def test_units_from_the_named_kind(tmp_path, units, scale):
    m = chair(seat=0.45)
    m.apply_scale(scale)
    s = load(tmp_path, f"chair_{units}", m)
    assert 0.85 < s.bounds[1, 2] - s.bounds[0, 2] < 0.95, s.object(f"chair_{units}").notes
    assert any(("centimetres" if units == "cm" else "inches") in n for n in s.object(f"chair_{units}").notes)


def test_z_up_gltf_by_its_flat_area(tmp_path):
    m = table()
    m.export(tmp_path / "table.glb")       # trimesh writes Z-up geometry as it is: the top faces +Z
    s = Scene.load(tmp_path / "table.glb")
    assert abs(s.bounds[1, 2] - s.bounds[0, 2] - 0.75) < 0.01
    assert any("Z-up" in n for n in s.object("table").notes)


def test_a_support_the_scene_lacks_is_reported_missing(tmp_path):
    """A tall closed cabinet has no top anyone sits on: "sitting on the kitchen counter" must not
    quietly become sitting on the floor."""
    s = load(tmp_path, "cabinet", box([0, 0, 0], [0.6, 1.2, 1.6]))
    intent = parse("sitting on the kitchen counter", s)
    assert len(intent.missing) == 1 and intent.missing[0]["named"].endswith("counter"), intent.missing
    # an object named twice whose top is not found is one missing object
    intent = parse("sitting on the cabinet, lying on the cabinet", s)
    assert [m["named"] for m in intent.missing] == ["cabinet"], intent.missing
    assert sum("has no surface found" in w for w in intent.warnings) == 2, intent.warnings


def test_scalar_floor_in_a_spec_and_legend_rows(tmp_path):
    from interact.viz.legend import part_rows

    chair(seat=0.45).export(tmp_path / "chair.ply")
    (tmp_path / "s.yaml").write_text("floor: 0.05\nobjects:\n  - {name: chair, mesh: chair.ply}\n")
    s = Scene.load(tmp_path / "s.yaml")
    assert abs(s.floor_height - 0.05) < 1e-9
    rows = dict((text.split(" ")[0], text) for _, text in part_rows(s, {p: (1, 0, 0) for p in s.part_names()}))
    assert "sit" in rows["seat"] and "(seat)" in rows["seat"] and "backrest" in rows


def test_floor_option_on_the_command_line(tmp_path, capsys):
    from interact.cli import main

    table().export(tmp_path / "table.ply")
    assert main(["scene", "info", str(tmp_path / "table.ply"), "--floor", "0.3"]) == 0
    captured = capsys.readouterr()
    assert "floor at z = 0.300" in captured.err
    assert main(["scene", "info", "bench", "--floor", "0.3"]) == 2
    assert "--floor" in capsys.readouterr().err
