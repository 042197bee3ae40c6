from interact.cli import entry

entry()
