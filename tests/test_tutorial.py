"""docs/tutorial.md runs as it is written, and prints what it shows.

The page is made of fenced blocks the test reads in order, in one fresh folder:

- a ```toml block after ``<!-- file: NAME -->`` is written to NAME;
- a ```console block holds commands (``$ kinedyn ...``), each followed by the output it prints; every
  command must exit 0 and print exactly that (trailing spaces aside). A line ``...`` in the output stands
  for any lines, so a long output can be cut;
- the ```python blocks run one after another in one namespace; a ```text block after ``<!-- output -->``
  is what the python block before it prints;
- the "Robotics Toolbox" table's kinedyn column: every call in it runs.

When an output changes on purpose, rewrite the page's outputs from a real run with
``PYTHONPATH=src python tests/test_tutorial.py --update`` (a cut ``...`` keeps as many lines before and
after it as it had), and read the diff.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import sys
from pathlib import Path

import numpy as np
import pytest

DOC = Path(__file__).resolve().parent.parent / "docs" / "tutorial.md"
BLOCK = re.compile(r"(?:<!-- (file|output):? ?([^\s>]*) -->\n)?```(\w*)\n(.*?)```", re.S)
UPDATE_HINT = "rewrite the outputs with `PYTHONPATH=src python tests/test_tutorial.py --update` and read the diff"


def blocks(text: str):
    """(marker, name, language, body, span of body) for every fenced block, in order."""
    return [(m.group(1), m.group(2), m.group(3), m.group(4), m.span(4)) for m in BLOCK.finditer(text)]


def console_steps(body: str) -> list[tuple[str, list[str]]]:
    """A console block's (command, expected output lines) pairs."""
    steps: list[tuple[str, list[str]]] = []
    for line in body.splitlines():
        if line.startswith("$ "):
            steps.append((line[2:], []))
        elif steps:
            steps[-1][1].append(line.rstrip())
        elif line.strip():
            raise AssertionError(f"console block starts with output, not a '$ ' command: {line!r}")
    return steps


def run_command(command: str) -> tuple[int, list[str]]:
    """``kinedyn ...`` through kinedyn.cli.main, in-process: (exit code, stdout then stderr lines)."""
    from kinedyn.cli import main

    argv = shlex.split(command)
    assert argv[0] == "kinedyn", command
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv[1:])
    return code, [line.rstrip() for line in (out.getvalue() + err.getvalue()).splitlines()]


def run_python(code: str, namespace: dict) -> list[str]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(DOC), "exec"), namespace)
    return [line.rstrip() for line in out.getvalue().splitlines()]


def matches(expected: list[str], actual: list[str]) -> bool:
    """Line by line; a line ``...`` stands for any number of lines."""
    pattern = "".join(r"(?:[^\n]*\n)*?" if line == "..." else re.escape(line) + r"\n" for line in expected)
    return re.fullmatch(pattern, "".join(line + "\n" for line in actual)) is not None


def cut_like(expected: list[str], actual: list[str]) -> list[str]:
    """``actual`` cut as ``expected`` was: the same number of lines before its first ``...`` and after its
    last (for --update)."""
    if "..." not in expected:
        return actual
    head = expected.index("...")
    tail = len(expected) - 1 - max(i for i, line in enumerate(expected) if line == "...")
    return [*actual[:head], "...", *actual[len(actual) - tail:]] if len(actual) > head + tail else actual


def walk(folder: Path, update: bool = False) -> str:
    """Run the page in ``folder``; return the page with its outputs rewritten from this run."""
    text = DOC.read_text(encoding="utf-8")
    pieces, last, namespace, python_out = [], 0, {"__name__": "__tutorial__"}, None
    os.chdir(folder)
    for marker, name, lang, body, (start, end) in blocks(text):
        new = body
        if marker == "file":
            assert lang == "toml" and name, (marker, name, lang)
            (folder / name).write_text(body, encoding="utf-8")
        elif lang == "console":
            parts = []
            for command, expected in console_steps(body):
                code, actual = run_command(command)
                assert code == 0, (command, code, actual)
                if not update:
                    assert matches(expected, actual), (
                        f"docs/tutorial.md: `{command}` prints something else now; {UPDATE_HINT}\n"
                        + "\n".join(actual))
                parts.append("$ " + command + "\n" + "".join(line + "\n" for line in cut_like(expected, actual)))
            new = "".join(parts)
        elif lang == "python" and marker is None:
            python_out = run_python(body, namespace)
        elif marker == "output":
            assert python_out is not None, "an output block without a python block before it"
            expected = body.splitlines()
            if not update:
                assert matches([line.rstrip() for line in expected], python_out), (
                    f"docs/tutorial.md: a python block prints something else now; {UPDATE_HINT}\n"
                    + "\n".join(python_out))
            new = "".join(line + "\n" for line in cut_like(expected, python_out))
            python_out = None
        pieces.append(text[last:start] + new)
        last = end
    pieces.append(text[last:])
    return "".join(pieces)


def toolbox_table() -> list[str]:
    """The kinedyn column of the "Coming from the Robotics Toolbox" table: the code in its cells."""
    text = DOC.read_text(encoding="utf-8")
    section = text.split("## Coming from the Robotics Toolbox", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| `")]
    cells = [row.split(" | ")[1] for row in rows]
    return [code for cell in cells for code in re.findall(r"`([^`]+)`", cell)]


def test_the_tutorial_runs_as_written(tmp_path):
    cwd = os.getcwd()
    try:
        assert walk(tmp_path) == DOC.read_text(encoding="utf-8")
    finally:
        os.chdir(cwd)
    # what the walk leaves behind, as the page says
    assert (tmp_path / "pick-report" / "report.html").exists()
    header = "t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,x,y,z"  # the columns the page names
    assert (tmp_path / "pick.csv").read_text().splitlines()[0] == header and f"`{header}`" in DOC.read_text()


def test_the_page_has_what_the_walk_needs():
    kinds = [(marker, lang) for marker, _, lang, _, _ in blocks(DOC.read_text(encoding="utf-8"))]
    assert kinds.count(("file", "toml")) == 2 and kinds.count((None, "python")) >= 1 and ("output", "text") in kinds
    commands = [c for _, _, lang, body, _ in blocks(DOC.read_text(encoding="utf-8")) if lang == "console"
                for c, _ in console_steps(body)]
    for word in ("robot", "fk", "ik", "traj", "torques", "size", "analyze"):
        assert any(c.split()[1] == word for c in commands), word


def test_every_toolbox_table_call_runs():
    """Each kinedyn call in the table runs on the PUMA 560 (the names the table uses are set here)."""
    import kinedyn as kd

    calls = toolbox_table()
    assert len(calls) >= 15
    robot = kd.puma560()
    q = np.array([0.1, -0.5, 0.3, 0.2, 0.4, -0.3])
    ns = {"kd": kd, "np": np, "robot": robot, "q": q, "qd": 0.5 * q, "qdd": -q, "tau": np.ones(6),
          "T": kd.fk(robot, q), "T0": kd.fk(robot, q),
          "T1": kd.fk(robot, 0.8 * q), "q0": np.zeros(6), "qf": q, "t": np.linspace(0, 2, 21), "T_end": 2.0,
          "p0": [0.5, 0.1, 0.4], "p1": [0.4, -0.1, 0.5], "rpy": [0.1, 0.2, 0.3], "xyz": [0.4, 0.1, 0.3],
          "R": kd.transforms.rpy_to_matrix([0.1, 0.2, 0.3])}
    for call in calls:
        try:
            exec(call, dict(ns))
        except Exception as exc:  # the table says which call broke
            raise AssertionError(f"docs/tutorial.md, Robotics Toolbox table: `{call}` fails: {exc!r}") from exc


def test_a_toolbox_method_on_a_robot_names_the_kinedyn_call():
    """`robot.fkine(q)` out of habit: the AttributeError says `kd.fk(robot, q)`, the table's call."""
    import kinedyn as kd
    from kinedyn.model.robot import _TOOLBOX_NAMES

    calls = {c.replace('"', "'") for c in toolbox_table()} | {"robot.dof", "robot.joint_limits"}
    robot = kd.puma560()
    for name, call in _TOOLBOX_NAMES.items():
        assert call in calls or call.split("(")[0] + "(" in " ".join(calls), (name, call)
        with pytest.raises(AttributeError, match=re.escape(f"no attribute '{name}': kinedyn calls functions, {call}")):
            getattr(robot, name)
    assert not hasattr(robot, "n") and not hasattr(robot, "fkine")
    with pytest.raises(AttributeError, match=r"^'Robot' object has no attribute 'nothing'$"):
        robot.nothing  # noqa: B018


def test_the_toolbox_table_agrees_with_the_toolbox():
    """Where the Robotics Toolbox is installed (`pip install '.[bench]'`), the table's pairs give the
    same numbers on its PUMA 560 (friction removed: kinedyn's PUMA has none)."""
    rtb = pytest.importorskip("roboticstoolbox")
    sm = pytest.importorskip("spatialmath")
    import kinedyn as kd

    r = rtb.models.DH.Puma560()
    rd = r.nofriction(coulomb=True, viscous=True)  # for the dynamics
    robot = kd.puma560()
    q = np.array([0.1, -0.5, 0.3, 0.2, 0.4, -0.3])
    qd, qdd = np.array([0.2, 0.1, -0.3, 0.4, 0.1, 0.2]), np.array([0.5, -0.2, 0.3, 0.1, -0.4, 0.2])
    T = kd.fk(robot, q)
    t = np.linspace(0, 2, 21)
    tau = kd.rnea(robot, q, qd, qdd)
    pairs = {
        "fkine": (r.fkine(q).A, kd.fk(robot, q)),
        "fkine_all": (np.array([x.A for x in r.fkine_all(q)]), kd.fk_frames(robot, q)[:-1]),
        "jacob0": (r.jacob0(q), kd.jacobian(robot, q)),
        "rne": (rd.rne(q, qd, qdd), tau),
        "inertia": (rd.inertia(q), kd.mass_matrix(robot, q)),
        "coriolis": (rd.coriolis(q, qd), kd.coriolis_matrix(robot, q, qd)),
        "gravload": (rd.gravload(q), kd.gravity_torque(robot, q)),
        "accel": (rd.accel(q, qd, tau), kd.forward_dynamics(robot, q, qd, tau)),
        "jtraj": (rtb.jtraj(np.zeros(6), q, t).q, kd.quintic(np.zeros(6), q, duration=t[-1]).sample(t)[0]),
        "trapezoidal": (rtb.mtraj(rtb.trapezoidal, np.zeros(6), q, t).q,
                        kd.trapezoidal(np.zeros(6), q, duration=t[-1]).sample(t)[0]),
        "manipulability": (r.manipulability(q), kd.manipulability(robot, q)),
        "rpy": (sm.SE3(T).rpy(), kd.transforms.matrix_to_rpy(T[:3, :3])),
        "qlim": (r.qlim.T, robot.joint_limits),
    }
    for label in ("run", "ruf", "rdn", "rdf", "lun", "luf", "ldn", "ldf"):
        name = {"r": "front", "l": "back"}[label[0]] + {"u": "-up", "d": "-down"}[label[1]] + \
            {"n": "-noflip", "f": "-flip"}[label[2]]
        pairs[f"ikine_a {label}"] = (r.ikine_a(T, config=label).q, kd.ik(robot, T).branch(name)[0])
    for name, (theirs, ours) in pairs.items():
        if name.startswith("ikine_a"):  # the same angle, up to a whole turn
            theirs, ours = kd.wrap_angle(np.asarray(theirs) - ours), 0.0
        assert np.allclose(theirs, ours, atol=1e-9, rtol=1e-9), (name, theirs, ours)


if __name__ == "__main__":  # PYTHONPATH=src python tests/test_tutorial.py --update
    import tempfile

    if sys.argv[1:] != ["--update"]:
        sys.exit("usage: PYTHONPATH=src python tests/test_tutorial.py --update")
    with tempfile.TemporaryDirectory() as folder:
        page = walk(Path(folder), update=True)
    DOC.write_text(page, encoding="utf-8")
    print(f"rewrote the outputs in {DOC}")
