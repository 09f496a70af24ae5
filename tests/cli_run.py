"""Running the command line inside a test: ``cli`` gives (exit code, stdout, stderr), ``ok`` the stdout
of a run that must succeed."""

from __future__ import annotations

from kinedyn.cli import main


def cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def ok(capsys, *argv):
    code, out, err = cli(capsys, *argv)
    assert code == 0, err
    return out
