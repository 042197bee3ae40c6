"""Result folders read back: ranking, and a mesh scene reloaded as it was placed."""

from __future__ import annotations

import json

import numpy as np
import trimesh

from interact.result import rank, read_result


def test_rank_is_more_checks_then_lower_total():
    assert rank([1, 3, 3, 0], [0.5, 2.0, 1.0, 0.1]) == [2, 1, 0, 3]
    assert rank(None, [0.3, 0.1, 0.2]) == [1, 2, 0]


def test_a_mesh_scene_is_reloaded_with_its_placement(tmp_path):
    box = trimesh.creation.box((0.5, 0.5, 0.45))
    box.apply_translation([0, 0, 0.225])
    box.apply_scale(100.0)                          # centimetres: only --scale 0.01 makes it a seat
    path = tmp_path / "stool.ply"
    box.export(path)
    np.savez(tmp_path / "result.npz", transl=np.zeros((1, 3), np.float32), body_pose=np.zeros((1, 63), np.float32))
    report = {"prompt": "sitting on the stool",
              "scene": {"name": "stool", "source": str(path), "options": {"up": "z", "scale": 0.01}}}
    (tmp_path / "report.json").write_text(json.dumps(report))
    r = read_result(tmp_path)
    assert r.scene.options == {"up": "z", "scale": 0.01}
    np.testing.assert_allclose(r.scene.bounds[1, 2], 0.45, atol=0.01)   # metres, as placed
