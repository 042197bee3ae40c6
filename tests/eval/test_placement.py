"""A suite can place a mesh-file scene (`placement: {up, scale, on_floor}`), as --up/--scale/--on-floor do."""

from __future__ import annotations

import pytest
import trimesh

from interact.errors import InteractError
from interact.eval.suite import load_suite


def test_a_suite_places_a_mesh_scene(tmp_path):
    box = trimesh.creation.box((50.0, 50.0, 45.0))            # a stool in centimetres
    box.apply_translation([0, 0, 22.5])
    box.export(tmp_path / "stool.ply")
    suite = tmp_path / "s.yaml"
    suite.write_text(f"""name: placed
prompts:
  - {{scene: {tmp_path / 'stool.ply'}, placement: {{up: z, scale: 0.01}}, text: "sitting on the stool"}}
  - {{scene: {tmp_path / 'stool.ply'}, text: "sitting on the stool", id: guessed}}
""")
    s = load_suite(suite)
    placed, guessed = s.samples()
    assert placed.placement == {"up": "z", "scale": 0.01} and guessed.placement == {}
    assert placed.key != guessed.key                          # placement is part of what a result depends on
    s.validate_scenes()
    (tmp_path / "bad.yaml").write_text(f"prompts:\n  - {{scene: {tmp_path / 'stool.ply'}, placement: {{upside: z}}, "
                                       "text: sitting}\n")
    with pytest.raises(InteractError, match="placement` takes up, scale, on_floor"):
        load_suite(tmp_path / "bad.yaml")
