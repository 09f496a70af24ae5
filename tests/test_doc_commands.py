"""Every command and Python call the documentation shows runs, as a newcomer would type it.

- README.md: the quick start (its `kinedyn` half; the `pip install` half is how this suite was installed),
  the command-line tour line by line, then every `kinedyn ...` written in its prose, in one folder where
  the Python tour has run (it saves `desk4.toml`) and `kinedyn init my_arm.toml` has written the robot
  file the tour edits;
- docs/tutorial.md, docs/conventions.md and docs/equations.md: every `kinedyn ...` in their prose
  (tests/test_tutorial.py runs the tutorial's console blocks and checks their output), in a folder that
  has the files those pages tell the reader to make (the tutorial's desk.toml and pick.toml, my_arm.toml,
  my_derivation.toml copied from examples/derivation.toml, a URDF file);
- docs/conventions.md: every concrete Python call in its prose (`kd.ik(robot, p, pitch=-math.pi / 2)`).

A command with a placeholder (`X Y Z`, `FILE`, `...`, `[--to-rpy R P Y]`), a bare command name
(`kinedyn ik`) or an option named in a sentence (OPTION_NAMES) is not run; every other one must exit 0 (or
the code in EXIT) and print what CLAIMS says the doc claims of it. The counts are pinned below them, so
a command the rules skip by mistake shows up as a changed count.
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import shlex
import shutil
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
TUTORIAL = ROOT / "docs" / "tutorial.md"

# a placeholder: a word in capitals (FILE, ROLL, NAME.toml), a lone capital (X Y Z), "...", "[...]", a/b
PLACEHOLDER = re.compile(r"\b[A-Z]{2,}\w*|(?<![\w.-])[A-Z](?![\w.])|\.\.\.|\[|\w/\w")
# a command that fails on purpose: the original report's derivation has wrong entries (exit 1)
EXIT = {"kinedyn check-derivation --report": 1}
# the original report's derivation written out, to correct: the pages' way to start without the repository
WRITE = "kinedyn check-derivation --write my_derivation.toml"
# what the doc says a command prints (in a comment of the tour or the sentence around it)
CLAIMS = {
    "kinedyn ik 0.4 0.2 0.5 --rpy 180 0 90 --deg --robot ur5e": "8 valid solutions (closed form, three parallel axes)",
    "kinedyn ik 0.4 0.1 0.3 --rpy 0 180 0 --deg --robot puma560": "1 valid solution (closed form, spherical wrist)",
    "kinedyn ik 1.3 1.3 1.3": "4 valid solutions (closed form)",
    "kinedyn robot --list": "rrr ",
    "kinedyn robot ur5e": "source: ",
    "kinedyn robot puma560 --deg": "lengths in m, angles in deg",
    "kinedyn traj": "-2.6642 + 1.7726 t^2 - 1.1817 t^3",
    "kinedyn traj --line 1.3 1.3 1.3 2 2.5 2.5 --hand-speed 0.5": "hand: peak speed 0.5 m/s",
    "kinedyn dynamics --q 0.3 -0.7 1.1 --f-tip 0 0 -10 0 0 0": "J(q)^T f_tip",
    "kinedyn size --catalog example --gearboxes example --safety 1.5": "safety factor 1.5 on every torque need",
    "kinedyn simulate --q0 0 -1 1 --duration 5 --controller gravity": "q(T)  = (0.0000, -1.0000, 1.0000) rad",
    "kinedyn ik 0.35 0.1 0.05 --pitch -90 --deg --robot desk4.toml": "4 valid solutions (closed form, waist and",
    "kinedyn traj --robot desk4.toml --from 0.3 0.2 0.05 --to 0.1 -0.35 0.05 --pitch -90 --deg": "tool pitch -90 deg",
    "kinedyn traj --robot panda --line 0.4 -0.2 0.5 0.4 0.2 0.5 --rpy 3.1416 0 0": "continued numerically",
    "kinedyn check-derivation my_derivation.toml": "13 of 13 entries correct",
    "kinedyn check-derivation --report": "M symmetric: FAILS",
    "kinedyn init --preset ur5e ur.toml": "wrote ur.toml",
    "kinedyn robot ur5e.urdf": "read from ur5e.urdf (URDF)",
}


def inline_commands(text: str) -> list[str]:
    """The `kinedyn ...` spans of a page's prose (fenced blocks left out), whitespace joined."""
    prose = re.sub(r"```.*?```", "", text, flags=re.S)
    return [" ".join(c.split()) for c in re.findall(r"`(kinedyn [^`]*)`", prose)]


# an option named in a sentence ("`kinedyn ik --near`"), not a command to run
OPTION_NAMES = {"kinedyn ik --near", "kinedyn ik --pitch", "kinedyn dynamics --f-tip"}


def runnable(command: str) -> bool:
    return not PLACEHOLDER.search(command) and len(command.split()) > 2 and command not in OPTION_NAMES


def run(command: str) -> tuple[int, str]:
    """`kinedyn ...` through kinedyn.cli.main, in-process: (exit code, stdout + stderr)."""
    from kinedyn.cli import main

    argv = shlex.split(command)
    assert argv[0] == "kinedyn", command
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv[1:])
        except SystemExit as exc:  # --help
            code = exc.code or 0
    return code, out.getvalue() + err.getvalue()


def check(command: str) -> str:
    code, text = run(command)
    assert code == EXIT.get(command, 0), f"`{command}` exits {code}:\n{text[-2000:]}"
    if command in CLAIMS:
        assert CLAIMS[command] in text, f"`{command}` no longer prints {CLAIMS[command]!r}:\n{text[-2000:]}"
    return text


def tutorial_files(folder: Path) -> None:
    """The files docs/tutorial.md tells the reader to save (its ``<!-- file: NAME -->`` blocks)."""
    for name, body in re.findall(r"<!-- file: (\S+) -->\n```toml\n(.*?)```", TUTORIAL.read_text(), re.S):
        (folder / name).write_text(body, encoding="utf-8")


def readme_python(folder: Path, monkeypatch) -> dict:
    """README's Python tour, run as a newcomer pastes it; its namespace."""
    text = (ROOT / "README.md").read_text()
    code = "\n".join(re.findall(r"```python\n(.*?)```", text, re.S))
    monkeypatch.chdir(folder)
    namespace: dict = {"__name__": "__readme__"}
    with contextlib.redirect_stdout(io.StringIO()) as out:
        exec(compile(code, "README.md", "exec"), namespace)
    namespace["_stdout"] = out.getvalue()
    return namespace


def test_the_readme_runs_as_written(tmp_path, monkeypatch):
    """The quick start (what CI runs, too), the Python tour, then the command-line tour line by line,
    then every command of the prose, in one folder."""
    text = (ROOT / "README.md").read_text()
    quick = text.split("## Quick start", 1)[1].split("## ", 1)[0]
    blocks = re.findall(r"```\n(.*?)```", quick, re.S)
    assert blocks == ["python3 -m pip install . && kinedyn analyze\n",
                      "python3 -m pip install '.[test]' && python3 -m pytest\n"]
    assert "python3 -m pip install '.[test]' && python3 -m pytest" in (ROOT / ".ci" / "run").read_text()
    monkeypatch.chdir(tmp_path)
    check("kinedyn analyze")
    assert (tmp_path / "kinedyn-report" / "report.html").stat().st_size < 4e6  # "under 4 MB"
    assert sum(p.stat().st_size for p in (tmp_path / "kinedyn-report").rglob("*") if p.is_file()) < 8e6

    ns = readme_python(tmp_path, monkeypatch)
    # what the tour's comments say
    assert ns["plan"].branch == "front-down" and "the default" in ns["plan"].branch_reason
    assert ns["J"].shape == (6, 3) and ns["T"].shape == (4, 4) and ns["M"].shape == (101, 3, 3)
    assert ns["q"].shape == ns["qd"].shape == ns["qdd"].shape == (101, 3) and ns["hands"].shape == (1_000_000, 3)
    assert np.allclose(sum(v for k, v in ns["parts"].items() if k != "total"), ns["parts"]["total"], atol=1e-12)
    assert ns["sols"].q.shape == (1000, 8, 6) and ns["sols"].branches[0] == "front-up-noflip"
    assert ns["ok"].shape == (1000, 8) and ns["sols"].reaches.all()
    assert (ns["num"].search.solutions == 8).all() and "found no new solution" in ns["num"].note[0]
    assert ns["down"].q.shape == (4, 4) and ns["down"].branches == ("front-up", "front-down", "back-up", "back-down")
    assert ns["down"].valid.all() and np.allclose(ns["alone"].q, ns["down"].q)
    assert (tmp_path / "desk4.toml").exists()

    text = (ROOT / "README.md").read_text()
    block = text.split("### Command line", 1)[1].split("```", 2)[1]
    tour = [line.split("#")[0].strip() for line in block.strip().splitlines()]
    tour = [c for c in tour if c]
    assert len(tour) > 30 and all(c.startswith("kinedyn") for c in tour)
    for command in tour:
        check(command)
    assert (tmp_path / "line.csv").exists() and (tmp_path / "my_arm.urdf").exists() and (tmp_path / "out").is_dir()
    shutil.copy(ROOT / "examples" / "derivation.toml", tmp_path / "my_derivation.toml")  # "start from it"
    check("kinedyn urdf ur5e -o ur5e.urdf")  # stands for the maker's URDF the prose reads
    prose = [c for c in inline_commands(text) if runnable(c) and c not in tour]  # not twice: `kinedyn init` refuses
    assert len(prose) == 6, prose
    for command in prose:
        if command == WRITE:   # "or from the original report's": instead of the example
            (tmp_path / "my_derivation.toml").unlink()
        check(command)


def page_folder(folder: Path) -> None:
    tutorial_files(folder)
    check("kinedyn init my_arm.toml")
    check("kinedyn urdf my_arm.toml -o arm.urdf")
    shutil.copy(ROOT / "examples" / "derivation.toml", folder / "my_derivation.toml")


@pytest.mark.parametrize(("page", "count"), [("tutorial.md", 6), ("conventions.md", 6), ("equations.md", 4)])
def test_every_command_in_a_page_runs(page, count, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    page_folder(tmp_path)
    commands = [c for c in inline_commands((ROOT / "docs" / page).read_text()) if runnable(c)]
    assert len(commands) == count, commands
    printed = {}
    for c in commands:
        if c in ("kinedyn init my_arm.toml", WRITE):
            (tmp_path / c.split()[-1]).unlink()  # the page tells the reader to make it; the folder had it already
        printed[c] = check(c)
    if page == "conventions.md":  # "... is `kinedyn fk 0 0.785398 -1.570796 --robot desk.toml --rad`"
        deg = printed["kinedyn fk 0 45 -90 --robot desk.toml"]
        rad = printed["kinedyn fk 0 0.785398 -1.570796 --robot desk.toml --rad"]
        assert deg.split("tool position")[1].split("tool rpy")[0] == rad.split("tool position")[1].split("tool rpy")[0]


def test_the_equations_page_block_runs_and_its_entries_are_printed(tmp_path, monkeypatch):
    """docs/equations.md: the commands of its first block, and the report's arm's entries it shows are
    those `kinedyn equations --symbols L1 L2 L3 m1 m2 m3 g` prints."""
    monkeypatch.chdir(tmp_path)
    page_folder(tmp_path)
    text = (ROOT / "docs" / "equations.md").read_text()
    blocks = re.findall(r"```\n(.*?)```", text, re.S)
    commands = [line.split("#")[0].strip() for line in blocks[0].splitlines()]
    assert len(commands) == 6
    for command in commands:
        check(command)
    printed = check("kinedyn equations --symbols L1 L2 L3 m1 m2 m3 g").splitlines()
    shown = [" ".join(line.split()) for line in blocks[1].splitlines()]
    assert len(shown) == 4
    for line in shown:
        assert any(" ".join(p.split()) == line for p in printed), line


# docs/conventions.md's Python calls, with the names they use bound to what the text means by them
def conventions_namespace(folder: Path) -> dict:
    import kinedyn as kd
    from kinedyn.trajectory import scale_to_hand_limits, scale_to_limits, scale_to_torque_limits

    robot = kd.load_robot(folder / "desk4.toml")  # a pitch arm: `pitch=` and tool_pitch need one
    p = [0.35, 0.1, 0.05]
    q = kd.ik(robot, p).branch("front-up")[0]
    sol = kd.ik(robot, p)
    traj = kd.plan_line(kd.rrr(), [1.3, 1.3, 1.3], [2, 2.5, 2.5]).trajectory
    check("kinedyn init-study study.toml")
    study = kd.io.load_study(folder / "study.toml")
    return {"kd": kd, "kinedyn": kd, "np": np, "math": math, "robot": robot, "p": p, "q": q, "target": p,
            "sol": sol, "IKSolutions": sol, "traj": traj, "t": np.linspace(0, 1, 11), "Link": kd.Link,
            "scale_to_limits": scale_to_limits, "scale_to_torque_limits": scale_to_torque_limits,
            "scale_to_hand_limits": scale_to_hand_limits, "vmax": 1.0, "amax": 2.0, "tau_max": 5.0,
            "speed": 0.5, "acceleration": 1.0, "study": study}


def conventions_calls() -> list[str]:
    prose = re.sub(r"```.*?```", "", (ROOT / "docs" / "conventions.md").read_text(), flags=re.S)
    spans = [" ".join(s.split()) for s in re.findall(r"`([^`]+)`", prose)]
    call = re.compile(r"^(?:[A-Za-z_][\w.]*\.)?[A-Za-z_]\w*\(.*\)(?:\.\w+\(.*\))?$")
    names = ("kd.", "kinedyn.", "sol.", "traj.", "IKSolutions.", "Link(", "plan_line(", "scale_to_")
    return [s for s in spans if call.match(s) and "..." not in s and s.startswith(names)]


def test_every_python_call_in_the_conventions_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    page_folder(tmp_path)
    readme_python(tmp_path, monkeypatch)  # desk4.toml, the 4-axis arm
    ns = conventions_namespace(tmp_path)
    calls = conventions_calls()
    assert len(calls) >= 15, calls
    kd, puma = ns["kd"], ns["kd"].puma560()
    special = {  # calls about another kind of arm than the pitch arm
        "plan_line(robot, None, end, start_q=q)": {"robot": kd.panda(), "end": [0.4, 0.2, 0.5],
                                                  "q": np.array([0, -0.3, 0, -2.2, 0, 1.9, 0.8]),
                                                  "plan_line": kd.plan_line},
        "scale_to_torque_limits(robot, traj, tau_max)": {"robot": kd.rrr()},
        "kinedyn.plan(robot, T0, T1)": {"robot": puma, "T0": kd.fk(puma, [0, -0.5, 0.3, 0, 0.5, 0]),
                                        "T1": kd.fk(puma, [0.4, -0.3, 0.1, 0.2, 0.6, 0.1])},
    }
    for c in calls:
        env = dict(ns, **special.get(c, {}))
        try:
            eval(c, env)
        except Exception as exc:
            raise AssertionError(f"docs/conventions.md: `{c}` fails: {exc!r}") from exc


def test_the_conventions_python_blocks_print_what_the_page_shows(tmp_path, monkeypatch):
    """docs/conventions.md's ```python blocks, run in order in one namespace; the ```text block after
    ``<!-- output -->`` that follows each is what it prints (line by line, trailing spaces aside)."""
    monkeypatch.chdir(tmp_path)
    text = (ROOT / "docs" / "conventions.md").read_text()
    pairs = re.findall(r"```python\n(.*?)```\n\n<!-- output -->\n```text\n(.*?)```", text, re.S)
    assert len(pairs) == len(re.findall(r"```python\n", text)) >= 1  # every block shows its output
    namespace: dict = {"__name__": "__conventions__"}
    for code, shown in pairs:
        with contextlib.redirect_stdout(io.StringIO()) as out:
            exec(compile(code, "docs/conventions.md", "exec"), namespace)
        printed = [line.rstrip() for line in out.getvalue().splitlines()]
        assert printed == [line.rstrip() for line in shown.splitlines()], "\n".join(printed)


DOCS = ("README.md", "docs/tutorial.md", "docs/conventions.md", "docs/architecture.md", "docs/equations.md")
REMOVED = {"kinedyn.forward_kinematics"}  # conventions.md, "Names": the page says it was removed


def _resolves(name: str) -> bool:
    import importlib

    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for part in parts[i:]:
            if not hasattr(obj, part):
                return False
            obj = getattr(obj, part)
        return True
    return False


@pytest.mark.parametrize("page", DOCS)
def test_every_file_and_name_a_page_points_to_exists(page):
    """A path (tests/..., benchmarks/..., examples/..., docs/..., `kinematics/forward.py`) is a file of the
    repository, and a dotted name (`kinedyn.planning.rest_pose`, `kd.viz.plot_arm`) is importable."""
    text = (ROOT / page).read_text()
    paths = set(re.findall(r"(?<![\w/.-])((?:tests|benchmarks|examples|docs|src/kinedyn)/[\w/.-]*\w)", text))
    paths.discard("src/kinedyn/cli/cmd_")  # architecture.md's cmd_<name>.py
    modules = set(re.findall(r"`((?:[a-z_]+/)+[a-z_]+\.py)`", text))
    where = (ROOT, ROOT / "src", ROOT / "src" / "kinedyn", ROOT / "src" / "kinedyn" / "report")
    missing = [p for p in sorted(paths | modules) if not any((base / p).exists() for base in where)]
    files = {p.name for d in ("src", "tests", "benchmarks", "examples", "docs") for p in (ROOT / d).rglob("*.py")}
    missing += sorted(set(re.findall(r"`([a-z_]+\.py)`", text)) - files)  # a bare `inverse.py`
    assert not missing, missing
    dotted = re.findall(r"(?<![\w.])((?:kinedyn|kd)(?:\.[A-Za-z_]\w*)+)", text)
    names = {re.sub(r"^kd\.", "kinedyn.", n) for n in dotted}
    assert names, page
    unknown = [n for n in sorted(names - REMOVED) if not _resolves(n)]
    assert not unknown, unknown
