"""`interact parse`: a prompt's intent as JSON, an empty prompt as one line."""

import json


def test_prints_the_intent_and_rejects_an_empty_prompt(capsys):
    from interact.cli import main

    assert main(["parse", "--text", "perched on the bench", "--scene", "bench"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["posture"] == "sitting" and d["relations"][0]["body_part"] == "buttocks"
    assert main(["parse", "--text", " "]) == 2
