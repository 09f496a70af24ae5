"""Every --help ends with examples, and every example runs as written: each block (``kinedyn --help``'s and
each command's), read from the help text itself, line by line in its order, in an empty folder, as a user who
installed kinedyn with pip would type it (no tests/ or examples/ folder: a file an example uses is written by
an earlier line of its block)."""

from __future__ import annotations

import contextlib
import io
import shlex

import pytest

from kinedyn.cli import COMMANDS, build_parser, main
from kinedyn.cli._help import EXAMPLES, TOP_EXAMPLES

# The examples that end otherwise than with exit 0, and why.
EXIT = {
    "kinedyn check-derivation --report": 1,  # the original report's derivation has errors: it says which
    "kinedyn check-derivation my_derivation.toml": 1,  # as written by --write, the report's: the same errors
}
# Writing a whole report takes long; tests/test_report.py runs `kinedyn analyze` itself. Here: parsed only.
PARSED_ONLY = ("kinedyn analyze",)


def run(argv: list[str]) -> tuple[int, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as stop:  # --help
            code = stop.code
    return code, out.getvalue() + err.getvalue()


def help_text(*command: str) -> str:
    with pytest.raises(SystemExit) as stop, contextlib.redirect_stdout(io.StringIO()) as out:
        main([*command, "--help"])
    assert stop.value.code == 0
    return out.getvalue()


def examples_in(text: str) -> list[tuple[str, str]]:
    """The (line, note) pairs of a help text's examples block, as printed."""
    assert "\nexamples:\n" in text
    rows = text.split("\nexamples:\n", 1)[1].rstrip("\n").split("\n")
    assert len(rows) % 2 == 0, rows
    pairs = list(zip(rows[::2], rows[1::2], strict=True))
    for line, note in pairs:
        assert line.startswith("  kinedyn ") and note.startswith("      ") and note.strip(), (line, note)
    return [(line.strip(), note.strip()) for line, note in pairs]


BLOCKS = [("kinedyn", ())] + [(command, (command,)) for command in COMMANDS]


def test_every_help_has_examples_from_the_table():
    assert sorted(EXAMPLES) == sorted(COMMANDS)
    assert examples_in(help_text()) == TOP_EXAMPLES
    for command in COMMANDS:
        assert examples_in(help_text(command)) == [tuple(row) for row in EXAMPLES[command]], command
        assert any(shlex.split(line)[:2] == ["kinedyn", command] for line, _ in EXAMPLES[command]), command


@pytest.mark.parametrize("name, command", BLOCKS, ids=[b[0] for b in BLOCKS])
def test_every_help_example_runs_as_written_in_an_empty_folder(tmp_path, monkeypatch, name, command):
    monkeypatch.chdir(tmp_path)
    parser = build_parser()
    for line, _ in examples_in(help_text(*command)):
        argv = shlex.split(line)
        assert argv[0] == "kinedyn", line
        if line.startswith(PARSED_ONLY):
            assert parser.parse_args(argv[1:] or ["analyze"]).command == "analyze"
            continue
        code, out = run(argv[1:])
        assert code == EXIT.get(line, 0), (line, code, out)
        assert out.strip(), line


def test_no_example_names_a_file_a_pip_user_lacks():
    """Files an example reads are written by an earlier line of its block: none from the repository."""
    for _, command in BLOCKS:
        for line, note in examples_in(help_text(*command)):
            for word in ("tests/", "examples/", "engineer_arm", "docs/"):
                assert word not in line and word not in note, (line, note)
