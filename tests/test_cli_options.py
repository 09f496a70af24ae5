"""Options that mean the same on every command (docs/cli.md): the robot as ``--robot`` (and as the argument of
``robot`` and ``urdf``), ``--json [FILE]``, ``-o FILE`` by extension beside ``--csv``/``--json``/``--npz``, and
``ik --near`` (its old name ``--q0`` kept); every old spelling keeps its meaning."""

from __future__ import annotations

import json

import pytest
from cli_run import cli, ok


def refused(capsys, *argv, words=()):
    code, out, err = cli(capsys, *argv)
    assert code == 2 and out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, err
    return err


@pytest.mark.parametrize("command", ["robot", "urdf"])
def test_the_robot_as_argument_or_as_robot_option(capsys, command):
    assert ok(capsys, command, "ur5e") == ok(capsys, command, "--robot", "ur5e")
    refused(capsys, command, "ur5e", "--robot", "panda", words=["give the robot once", "ur5e", "panda"])
    helps = {o: a.help for a in _parser(command)._actions for o in a.option_strings}
    assert "--robot" in helps and "built-in arm" in helps["--robot"]   # shown in --help on both


def _parser(command):
    from kinedyn.cli import build_parser

    return build_parser()._subparsers._group_actions[0].choices[command]


# every command that gives JSON: (argv, whether a FILE after --json must end in .json)
JSON_COMMANDS = [
    (["fk", "0.3", "-0.7", "1.1"], True),
    (["ik", "1.3", "1.3", "1.3"], True),
    (["robot", "puma560"], True),
    (["dynamics", "--q", "0.3", "-0.7", "1.1"], False),
    (["traj", "--duration", "2"], False),
    (["torques", "--duration", "2"], False),
    (["simulate", "--q0", "0", "-1", "1", "--duration", "0.2"], False),
]


@pytest.mark.parametrize("argv, suffix", JSON_COMMANDS, ids=[c[0][0] for c in JSON_COMMANDS])
def test_json_prints_or_writes_a_file_on_every_command(capsys, tmp_path, argv, suffix):
    printed = ok(capsys, *argv, "--json")
    data = json.loads(printed)
    text = ok(capsys, *argv)
    path = tmp_path / "out.json"
    out = ok(capsys, *argv, "--json", path)
    assert json.loads(path.read_text()) == data   # the same JSON in the file ...
    assert out.startswith(text)   # ... beside the text, and one line saying so
    assert out[len(text):].startswith(f"wrote {path}") and out[len(text):].count("\n") == 1
    before = path.read_text()
    refused(capsys, *argv, "--json", path, words=["exists", "--force"])   # not overwritten without --force
    assert path.read_text() == before
    ok(capsys, *argv, "--json", path, "--force")
    assert _parser(argv[0])._option_string_actions["--json"].nargs == "?"


@pytest.mark.parametrize("argv", [
    ["fk", "--json", "0.3", "-0.7", "1.1"],
    ["fk", "--json", "-0.3", "0.7", "1.1"],
    ["ik", "--json", "1.3", "1.3", "1.3"],
    ["robot", "--json", "puma560"],
])
def test_the_old_json_flag_before_an_argument_keeps_its_meaning(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    moved = [a for a in argv if a != "--json"] + ["--json"]
    assert ok(capsys, *argv) == ok(capsys, *moved)   # JSON on stdout, as before
    assert list(tmp_path.iterdir()) == []            # and no file named after the argument


def test_json_equals_file_always_names_the_file(capsys, tmp_path):
    path = tmp_path / "pose.txt"
    ok(capsys, "fk", "0.3", "-0.7", "1.1", f"--json={path}")
    assert json.loads(path.read_text())["q"] == [0.3, -0.7, 1.1]


@pytest.mark.parametrize("command, formats, argv", [
    ("traj", ("csv", "json", "npz"), ["--duration", "2"]),
    ("torques", ("csv", "json"), ["--duration", "2"]),
    ("simulate", ("csv", "json"), ["--q0", "0", "-1", "1", "--duration", "0.2"]),
])
def test_output_by_extension_is_the_format_option(capsys, tmp_path, command, formats, argv):
    for fmt in formats:
        a, b = tmp_path / f"a.{fmt}", tmp_path / f"b.{fmt}"
        out_a = ok(capsys, command, *argv, "-o", a)
        out_b = ok(capsys, command, *argv, f"--{fmt}", b)
        assert out_a.replace(str(a), "F") == out_b.replace(str(b), "F")
        if fmt != "npz":
            assert a.read_bytes() == b.read_bytes()
        else:
            import numpy as np

            with np.load(a) as x, np.load(b) as y:
                assert sorted(x) == sorted(y) and all((x[k] == y[k]).all() for k in x)
    refused(capsys, command, *argv, "-o", tmp_path / "c.txt", words=["-o", "extension", ".csv"])
    refused(capsys, command, *argv, "-o", tmp_path / "d.csv", "--csv", tmp_path / "e.csv", words=["both write CSV"])
    refused(capsys, command, *argv, "-o", tmp_path / "a.csv", words=["exists", "--force"])
    assert not (tmp_path / "c.txt").exists() and not (tmp_path / "d.csv").exists()


def test_size_output_by_extension(capsys, tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    ok(capsys, "size", "-o", a)
    ok(capsys, "size", "--json", b)
    assert a.read_text() == b.read_text()
    refused(capsys, "size", "-o", tmp_path / "a.csv", words=[".json"])


def test_ik_near_is_the_reference_and_q0_its_old_name(capsys):
    argv = ["ik", "0.5", "0", "0.5", "--rpy", "180", "0", "0", "--deg", "--robot", "panda"]
    q = ["0", "0", "0", "-90", "0", "90", "45"]
    near = ok(capsys, *argv, "--near", *q)
    assert ok(capsys, *argv, "--q0", *q) == near
    assert "nearest" in near
    refused(capsys, *argv, "--near", *q[:6], words=["--near needs 7 values"])
    refused(capsys, *argv, "--q0", *q[:6], words=["--q0 needs 7 values"])   # named as typed
    helps = {o: a.help for a in _parser("ik")._actions for o in a.option_strings}
    assert "reference" in helps["--near"] and helps["--q0"] == "==SUPPRESS=="   # the alias, hidden
    ik_help = _parser("ik").format_help()
    assert "  --near Q" in ik_help and "  --q0" not in ik_help   # no line of its own


def test_analyze_json_keeps_the_study_argument():
    from kinedyn.cli import build_parser

    parser = build_parser()
    old = parser.parse_args(["analyze", "--json", "study.toml"])   # the flag, then the study: as before
    assert old.json == "-" and old.study == "study.toml"
    new = parser.parse_args(["analyze", "--json", "numbers.json", "study.toml"])
    assert new.json == "numbers.json" and new.study == "study.toml"
    assert parser.parse_args(["size", "-o", "need.json"]).output == "need.json"
