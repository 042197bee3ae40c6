"""`interact scenes`: the listing ends quietly when its reader leaves."""


def test_a_closed_pipe_ends_the_listing_quietly():
    """`interact scenes | head -1`: no BrokenPipeError traceback when the reader leaves early."""
    import subprocess
    import sys

    cli = subprocess.Popen([sys.executable, "-m", "interact", "scenes"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    cli.stdout.readline()
    cli.stdout.close()                      # the reader goes away after one line
    err = cli.stderr.read().decode()
    assert cli.wait(timeout=60) in (0, 141)
    assert "Traceback" not in err and "BrokenPipe" not in err
