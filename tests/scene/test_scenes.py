"""Built-in scenes, the Scene API, user meshes (files, parts, glTF nodes, open meshes)."""


import numpy as np
import pytest
import trimesh

from interact.scene import Scene, builtin_names

REQUIRED = {"piano_room", "bench", "bike", "recumbent_bike", "boat", "bridge", "bedroom", "living_room",
            "empty_room"}


@pytest.fixture(scope="module")
def loaded():
    return {n: Scene.load(n) for n in builtin_names()}


def test_builtin_names_cover_the_required_scenes():
    assert REQUIRED <= set(builtin_names())


def test_every_builtin_scene_loads_with_its_affordance_parts(loaded):
    for name, s in loaded.items():
        parts = set(s.part_names())
        assert "floor.surface" in parts, name
        assert s.affordances, name
        for a in s.affordances:
            assert a.object in s.object_names()
            for c in a.contacts:
                assert c.object_part in parts, (name, a.action, c)
        for o in s.objects:
            assert np.isclose(np.linalg.norm(o.front), 1.0) and o.front[2] == 0
            for p, m in o.parts.items():
                assert p.startswith(o.name + ".") and len(m.faces) > 0


def test_scene_id_is_a_stable_content_hash(loaded):
    assert Scene.load("bench").id == loaded["bench"].id
    assert len({s.id for s in loaded.values()}) == len(loaded)


def test_part_api_world_frame(loaded):
    s = loaded["piano_room"]
    keys = s.part_mesh("piano.keys")
    assert isinstance(keys, trimesh.Trimesh)
    assert abs(keys.bounds[1][2] - 0.72) < 0.01
    assert np.allclose(s.part_normal("piano.keys"), [0, 0, 1])
    assert s.part_normal("piano.legs") is None
    seat = s.part_mesh("bench.seat")
    # the bench is turned to face the piano: its sitting side (front) points to -Y
    assert np.allclose(s.object("bench").front, [0, -1, 0], atol=1e-9)
    gap = seat.bounds[0][1] - keys.bounds[1][1]          # key front edge -> bench front edge
    assert 0.2 <= gap <= 0.35, gap
    assert len(s.mesh().faces) == sum(len(m.faces) for o in s.objects for m in o.parts.values())
    w = loaded["empty_room"]
    for o in w.objects:
        if o.type == "wall":   # every wall faces the room's centre
            assert np.dot(o.front, -o.position) > 0
            assert np.allclose(w.part_normal(f"{o.name}.surface"), o.front)


def test_bike_affordance(loaded):
    ride = next(a for a in loaded["bike"].affordances if a.action == "ride")
    pairs = {(c.body_part, c.object_part, c.kind) for c in ride.contacts}
    assert ("buttocks", "bike.saddle", "on") in pairs
    assert ("left_hand", "bike.left_grip", "gripping") in pairs
    assert ("right_sole", "bike.right_pedal", "on") in pairs
    assert ride.posture == "riding" and ride.phrases


def test_single_mesh_file_is_a_scene(shapes_dir):
    s = Scene.load(shapes_dir / "box.ply")
    assert s.object_names() == ["box", "floor"]
    assert s.part_names() == ["box.step", "box.mesh", "floor.surface"]   # its top, 20 cm up, is a step
    assert np.isclose(s.floor_height, 0.4)      # floor at the mesh's lowest point


def test_user_mesh_parts_affordances_and_gltf_nodes(shapes_dir, tmp_path):
    seat = trimesh.creation.box(bounds=[[-0.2, -0.2, 0.4], [0.2, 0.2, 0.45]])
    leg = trimesh.creation.box(bounds=[[-0.02, -0.02, 0.0], [0.02, 0.02, 0.4]])
    g = trimesh.Scene()
    g.add_geometry(seat, node_name="Seat", geom_name="seat")
    g.add_geometry(leg, node_name="Leg", geom_name="leg")
    g.export(tmp_path / "stool.glb")
    leg.export(tmp_path / "leg.ply")
    (tmp_path / "s.yaml").write_text(
        "objects:\n"
        "  - name: stool\n"
        "    mesh: stool.glb\n"
        "    up: z\n"
        "    position: [1, 0, 0]\n"
        "    yaw: 90\n"
        "    front: [0, 1]\n"
        "    parts:\n"
        "      seat: {node: Seat, normal: [0, 0, 1]}\n"
        "    affordances:\n"
        "      - action: sit\n"
        "        posture: sitting\n"
        "        contacts: [{body: buttocks, part: seat}]\n"
        "        phrases: [sit on the stool]\n"
        "  - name: post\n"
        "    parts: {leg: leg.ply}\n"
        "    position: [-1, 0, 0]\n"
    )
    s = Scene.load(tmp_path / "s.yaml")
    assert set(s.part_names()) == {"stool.seat", "stool.mesh", "post.leg", "floor.surface"}
    assert np.allclose(s.part_mesh("stool.seat").bounds, [[0.8, -0.2, 0.4], [1.2, 0.2, 0.45]], atol=1e-6)
    assert np.allclose(s.object("stool").front, [-1, 0, 0], atol=1e-9)
    (sit,) = s.object("stool").affordances
    assert sit.contacts[0].object_part == "stool.seat" and sit.phrases == ("sit on the stool",)
    assert np.allclose(s.part_normal("stool.seat"), [0, 0, 1])
    d = s.part_sdf("stool.seat", [[1.0, 0.0, 0.55]])
    assert abs(d[0] - 0.10) < 2e-3


def test_open_tube_is_signed_by_winding_numbers(shapes_dir):
    s = Scene.load(shapes_dir / "tube.ply")
    assert s.object("tube").inside == "winding" and "inside by winding" in s.summary()
    centre = s.object("tube").position + [0, 0, 0]
    d = s.part_sdf("tube.mesh", [centre, centre + [0.1, 0, 0], centre + [0.2, 0, 0]], exact=True)
    assert -0.1 - 5e-3 < d[0] < -0.1 + 5e-3 and abs(d[1]) < 5e-3 and abs(d[2] - 0.1) < 5e-3


def test_boat_hull_is_a_closed_wall(loaded):
    s = loaded["boat"]
    t = s.object("boat").params["thickness"]
    cockpit, in_wall, under = [0.0, 0.3, 0.25], [0.0, 0.3, t / 2], [0.0, 0.3, -0.05]
    d = s.part_sdf("boat.hull", [cockpit, in_wall, under], exact=True)
    assert d[0] > 0.1 and -t / 2 - 1e-3 < d[1] < 0 and abs(d[2] - 0.05) < 2e-3
