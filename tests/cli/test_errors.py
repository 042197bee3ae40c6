"""Library errors speak the library's terms (`candidates`, `overwrite`); the command adds the
option that sets the argument an error is about."""

import pytest

from interact.cli import main
from interact.errors import InteractError
from interact.optim.run import optimise


def test_a_library_error_names_the_argument_not_the_option():
    with pytest.raises(InteractError) as err:
        optimise("sitting on the bench", "bench", candidates=0)
    assert err.value.arg == "candidates" and "--" not in str(err.value)


@pytest.mark.parametrize("argv, option", [
    (["optimise", "--text", "sitting", "--scene", "bench", "--candidates", "0"], "(--candidates)"),
    (["optimise", "--text", "sitting", "--scene", "bench", "--top-k", "0"], "(--top-k)"),
    (["optimise", "--text", " ", "--scene", "bench"], "(--text)"),
    (["body", "--pose", "left_elbw=0,1,0"], "(--pose)"),
])
def test_the_command_adds_its_option(tmp_path, capsys, argv, option):
    assert main(argv + (["--out", str(tmp_path / "out")] if argv[0] == "optimise" else [])) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.endswith(option)


def test_an_existing_folder_names_overwrite(tmp_path, capsys):
    (tmp_path / "out").mkdir()
    assert main(["optimise", "--text", "sitting", "--scene", "bench", "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.strip().endswith("already exists; overwrite it or choose another folder (--overwrite)")
