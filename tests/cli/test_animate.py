"""`interact animate`: a motion folder from a sentence, bad input as one line each."""

import json

from interact.cli import main


def test_jumping_jacks_count_and_files(tmp_path):
    out = tmp_path / "jj"
    rc = main(["animate", "--text", "a person does four jumping jacks", "--scene", "empty_room", "--out", str(out),
               "--iters", "20", "--config", "fast", "--preview-frames", "6", "--quiet"])
    assert rc == 0
    names = {p.name for p in out.iterdir()}
    assert {"motion.npz", "motion.bvh", "motion.glb", "preview.gif", "report.json"} <= names
    report = json.loads((out / "report.json").read_text())
    (step,) = report["steps"]
    peaks = next(c for c in step["checks"] if "above the head" in c["text"])
    assert peaks["value"] == 4 and peaks["holds"]
    from PIL import Image

    assert Image.open(out / "preview.gif").n_frames == 6
    # an existing folder is never replaced without --overwrite
    assert main(["animate", "--text", "waves", "--scene", "empty_room", "--out", str(out)]) == 2


def test_bad_input_is_one_line(tmp_path, capsys):
    assert main(["animate", "--text", " ", "--scene", "empty_room", "--out", str(tmp_path / "a")]) == 2
    assert main(["animate", "--text", "walks", "--scene", "no_such_scene", "--out", str(tmp_path / "b")]) == 2
    assert main(["animate", "--text", "a green idea", "--scene", "empty_room", "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(line.startswith("interact: error:") for line in err)
    assert not any((tmp_path / n).exists() for n in "abc")
