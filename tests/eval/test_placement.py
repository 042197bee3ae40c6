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


def test_a_suite_reads_its_sentences_at_load_time(tmp_path):
    """`sentences:` + `sentence: ID/N`: the text comes from the file; without the file the suite is skipped."""
    from interact.eval.suite import SuiteUnavailable

    (tmp_path / "s.tsv").write_text("id\tmotion\tseconds\ttext\n007\tx\t1.0\tA person walks.\n007\tx\t1.0\tsomeone bows\n")
    suite = tmp_path / "kit.yaml"
    suite.write_text(f"kind: motion\nsentences: {tmp_path / 's.tsv'}\nprompts:\n"
                     "  - {scene: empty_room, sentence: 007/1, checks: [{check: steps_hold}]}\n")
    (p,) = load_suite(suite).prompts
    assert p.text == "someone bows" and p.id == "007_1"
    suite.write_text(suite.read_text().replace("007/1", "007/5"))
    with pytest.raises(InteractError, match="007/5"):
        load_suite(suite)
    suite.write_text(suite.read_text().replace(str(tmp_path / "s.tsv"), str(tmp_path / "gone.tsv")))
    with pytest.raises(SuiteUnavailable, match="skipped"):
        load_suite(suite)


def test_the_kit_suite_loads_where_the_shared_sentences_are():
    from interact.eval.suite import SuiteUnavailable

    try:
        suite = load_suite("kit")
    except SuiteUnavailable:
        pytest.skip("../shared/data/sentences/kitml.tsv is not here")
    assert suite.kind == "motion" and len(suite.prompts) >= 60
    assert all(p.text and p.checks for p in suite.prompts)
