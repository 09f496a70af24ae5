"""One error family: every kinedyn exception is a KinedynError, and the command line maps the two
branches once (bad input: exit 2, computed but impossible: exit 1), one line each, for every command."""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from pathlib import Path

import pytest

import kinedyn
from kinedyn.cli import COMMANDS, main
from kinedyn.errors import InfeasibleError, InputError, KinedynError


def _kinedyn_exceptions():
    found = {}
    skip = ("kinedyn.viz", "kinedyn.symbolic", "kinedyn.report.build")  # heavy imports; grepped below
    for info in pkgutil.walk_packages(kinedyn.__path__, "kinedyn."):
        if info.name.startswith(skip) or info.name == "kinedyn.__main__":
            continue
        module = importlib.import_module(info.name)
        for _, obj in inspect.getmembers(module, inspect.isclass):
            if issubclass(obj, BaseException) and obj.__module__.startswith("kinedyn"):
                found[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return found


def test_every_exception_class_is_a_kinedyn_error():
    classes = _kinedyn_exceptions()
    assert len(classes) >= 12, sorted(classes)
    for name, cls in classes.items():
        assert issubclass(cls, KinedynError), name
        assert issubclass(cls, InputError) != issubclass(cls, InfeasibleError) or cls is KinedynError, name


def test_no_exception_class_hides_in_modules_not_imported_above():
    import pathlib
    import re

    src = pathlib.Path(kinedyn.__file__).parent
    for path in [*src.glob("viz/*.py"), *src.glob("symbolic*.py"), *src.glob("symbolic/*.py"),
                 src / "report" / "build.py"]:
        if path.exists():
            for base in re.findall(r"^class \w+\((\w+(?:, \w+)*)\):", path.read_text(), re.M):
                assert "Error" not in base or "KinedynError" in base or "InputError" in base \
                    or "InfeasibleError" in base, (path, base)


@pytest.mark.parametrize("name, home, branch, also", [
    ("ModelError", "kinedyn.model", InputError, ValueError),
    ("ConfigError", "kinedyn.io", InputError, ValueError),
    ("NotInFamilyError", "kinedyn.kinematics.inverse_analytic", InputError, ValueError),
    ("SingularMassMatrixError", "kinedyn.dynamics", InputError, ValueError),
    ("UsageError", "kinedyn.cli._common", InputError, ValueError),
    ("OutputError", "kinedyn.io._atomic", InputError, ValueError),
    ("PathError", "kinedyn.trajectory", InfeasibleError, ValueError),
    ("StudyError", "kinedyn.report.compute", InfeasibleError, ValueError),
    ("SimulationError", "kinedyn.dynamics", InfeasibleError, RuntimeError),
])
def test_each_class_keeps_its_name_home_and_old_base(name, home, branch, also):
    cls = getattr(importlib.import_module(home), name)
    assert issubclass(cls, branch) and issubclass(cls, also)  # `except ValueError` keeps working
    assert cls.exit_code == (2 if branch is InputError else 1)


def test_the_family_is_in_the_everyday_api():
    assert kinedyn.KinedynError is KinedynError and kinedyn.InputError is InputError
    assert kinedyn.InfeasibleError is InfeasibleError and issubclass(kinedyn.WorkLimitError, InputError)


# ------------------------------------------------------------------------------- the command line
def _study(tmp_path, point):
    p = tmp_path / "far.toml"
    p.write_text(f'[[motion]]\nname = "far"\nfrom = {list(point)}\nto = [2.0, 2.5, 2.5]\nduration = 1.0\n')
    return p


def _bad_robot(tmp_path):
    p = tmp_path / "arm.toml"
    p.write_text('[[link]]\nalpha = 0.0\na = 0.0\nd = -1e400\n')
    return p


PICK_PLACE = ["--from", "0.3", "0.2", "0.05", "--to", "0.1", "-0.35", "0.05"]   # on the 4-axis desktop arm

# (argv, words in the one line); each command appears at least once.
BAD_INPUT = [
    (["analyze", "{tmp}/missing.toml", "-o", "{tmp}/out"], ["missing.toml"]),
    (["init-study", "{tmp}"], ["is a folder"]),
    (["robot", "--robot", "{bad}"], ["arm.toml", "link 1", "d"]),
    (["fk", "0", "0"], ["3"]),
    (["ik", "1", "1", "nan"], ["finite"]),
    (["ik", "0.3", "0", "0.2", "--pitch", "-90"], ["--pitch", "3-joint arm places its tool point only"]),
    (["ik", "0.3", "0", "0.2", "--pitch", "nan", "--robot", "{desk}"], ["--pitch", "finite"]),
    (["ik", "0.3", "0", "0.2", "--pitch", "-90", "--rpy", "0", "0", "0", "--robot", "{desk}"],
     ["--pitch and --rpy", "give one"]),
    (["ik", "0", "0", "0.5", "--pitch", "-90", "--deg", "--robot", "ur5e"],
     ["pitch is measured from the horizontal", "axis 1"]),
    (["traj", "--dt", "0"], ["dt"]),
    (["traj", "--duration", "1_0"], ["--duration", "1_0"]),
    (["dynamics", "--q", "0", "0", "0", "--qd", "x"], ["--qd"]),
    (["torques", "--duration", "-1"], ["duration"]),
    (["size", "--catalog", "{tmp}/missing.csv"], ["missing.csv", "file not found"]),
    (["analyze", "{unit_word}", "-o", "{tmp}/out"], ["unit_word.toml", "angle_unit must be one of", '"degrees"',
                                                     'did you mean "deg"']),
    (["size", "{unit_number}"], ["unit_number.toml", "angle_unit must be one of", "got 57.3"]),
    (["analyze", "{unit_robot}", "-o", "{tmp}/out"], ["unit_robot.toml", "robot", "angle_unit must be one of",
                                                      '"Deg"']),
    (["simulate", "--q0", "0", "0", "0", "--duration", "0"], ["duration"]),
    (["equations", "--symbols", "L9"], ["unknown parameter 'L9'"]),
    (["check-derivation", "{tmp}/missing.toml"], ["missing.toml"]),
    (["urdf", "--robot", "{bad}"], ["arm.toml"]),
    (["init", "{tmp}"], ["is a folder"]),
    (["no-such-command"], ["no-such-command"]),
    (["traj", "--robot", "ur5e", "--line", "-0.57", "-0.32", "0.38", "-0.32", "-0.66", "0.42"],
     ["--line on this 6-joint arm", "--rpy"]),
    (["traj", "--robot", "ur5e", "--line", "-0.57", "-0.32", "0.38", "-0.32", "-0.66", "0.42", "--rpy", "3", "0",
      "1", "--branch", "front-up"], ["--branch", "front-up-noflip"]),
    (["traj", "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--rpy", "0", "0", "0"], ["drop --rpy"]),
    (["traj", "--robot", "panda", "--line", "0.3", "0.3", "0.3", "0.4", "0.4", "0.4"],
     ["--line on this 7-joint arm holds the tool's orientation too", "--rpy"]),
    (["traj", "--robot", "panda", "--line", "0.4", "-0.2", "0.5", "0.4", "0.2", "0.5", "--rpy", "3.14", "0", "0",
      "--branch", "front-up"],
     ["--branch picks a closed-form IK branch", "numeric continuation", "leave --branch out"]),
    (["traj", "--robot", "{desk}", "--line", "0.35", "0.1", "0.05", "0.2", "-0.25", "0.15", "--pitch", "-90", "0", "1"],
     ["--pitch needs 1 or 2 values"]),
    (["traj", "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--pitch", "-90"], ["drop --pitch"]),
    (["traj", "--robot", "{eng}", *PICK_PLACE, "--pitch", "-90", "0", "5"], ["--pitch needs 1 or 2 values"]),
    (["traj", "--robot", "{eng}", *PICK_PLACE, "--pitch", "nan"], ["--pitch must be an angle within +-180 deg"]),
    (["torques", "--robot", "{eng}", *PICK_PLACE, "--pitch", "270"], ["--pitch", "got 270"]),
    (["traj", "--pitch", "-90"], ["--pitch: this 3-joint arm places its tool point only"]),
    (["traj", "--robot", "{eng}", "--from-q", "0", "0", "0", "0", "--to-q", "1", "0", "0", "0", "--pitch", "-90"],
     ["--pitch goes with hand positions"]),
    (["traj", "--robot", "{eng}", *PICK_PLACE, "--branch", "front-up", "--near"], ["give --branch", "or --near"]),
    (["traj", "--robot", "ur5e", "--from", "0.4", "0.2", "0.5", "--rpy", "3.14", "0", "1.57", "--to", "0.3", "-0.3",
      "0.4", "--branch", "front-up"], ["--branch must be one of front-up-noflip"]),
    (["torques", "--from", "1.3", "1.3", "1.3", "--rpy", "0", "0", "0", "--to", "2", "2.5", "2.5"],
     ["--rpy: this 3-joint arm places its tool point only"]),
    (["analyze", "{pitch}", "-o", "{tmp}/out"], ["pitch.toml", "motion 1", "pitch must be within +-3.14159 rad"]),
]

IMPOSSIBLE = [
    (["ik", "10", "0", "0"], ["unreachable", "out of reach by 4.05 m"]),
    (["ik", "10", "0", "0", "--json"], ["unreachable"]),
    (["ik", "0.62", "0", "0.25", "--pitch", "-90", "--deg", "--robot", "{desk}"],
     ["is unreachable with this pitch: the nearest pitch the hand can take at this point is -42.17 deg",
      "closest: front-up q = (0, "]),
    (["ik", "1.3", "1.3", "1.3", "--rpy", "0", "0", "0"],
     ["is unreachable with this orientation: the closest pose is 91.35 deg / 0 mm away (front-up; the tool point "
      "fixes all three joints)", "closest: front-up q = (0.785398, "]),
    (["ik", "0.35", "0", "0.05", "--rpy", "0", "90", "0", "--deg", "--robot", "{desk}"],
     ["is unreachable with this orientation: the closest pose is 90 deg / 0 mm away", "closest: "]),
    (["traj", "--from", "10", "0", "0", "--to", "2", "2.5", "2.5"], ["cannot be reached"]),
    (["traj", "--line", "--from", "1.3", "1.3", "1.3", "--to", "-1.3", "-1.3", "1.3"], ["waist axis"]),
    (["traj", "--line", "--from", "1.3", "1.3", "1.3", "--to", "5", "5", "1.3"], ["leaves the workspace"]),
    (["traj", "--robot", "puma560", "--line", "0.4", "0.1", "0.3", "0.5", "-0.2", "0.3", "--rpy", "0", "3.14159", "0",
      "--branch", "front-up-flip"], ["crosses a singularity at t = 0.39", "q4, q6"]),
    (["traj", "--robot", "ur5e", "--line", "-0.57", "-0.32", "0.38", "-2", "-2", "0.42", "--rpy", "3.14159", "0",
      "1.67"], ["no IK branch can follow", "leaves the workspace at t = 0.19"]),
    (["traj", "--robot", "{desk}", "--line", "0.3", "0", "0.1", "-0.3", "0", "0.1", "--pitch", "-90", "--deg"],
     ["passes through the waist axis", "t = 0.5"]),
    (["torques", "--from", "10", "0", "0", "--to", "2", "2.5", "2.5"], ["cannot be reached"]),
    (["traj", "--robot", "ur5e", "--from", "0.4", "0.2", "0.5", "--rpy", "180", "0", "90", "--deg", "--to", "3", "0",
      "0.4"], ["the end point (3, 0, 0.4) rpy (180, 0, 90) deg cannot be reached", "out of reach by"]),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1", "--robot", "{rod}"], ["mass matrix is singular"]),
    (["analyze", "{far}", "-o", "{tmp}/out"], ["far.toml", "out of reach"]),
    (["size", "--catalog", "{small}", "--ratios", "5", "40"], ["no feasible drive for joint 1"]),
    (["check-derivation", "--report"], ["the original report's derivation has errors", "of 15 entries wrong"]),
    (["traj", "--vmax", "1", "--from", "1.3", "1.3", "1.3", "--to", "1e40", "0", "0"],
     ["the end point", "out of reach"]),
    (["traj", "--robot", "{eng}", "--from", "0.3", "0.2", "0.05", "--to", "0.6", "0", "0.25", "--pitch", "-90"],
     ["the end point (0.6, 0, 0.25) cannot be reached with this pitch: the nearest pitch"]),
]
# Commands that print their findings on stdout before the one line on stderr.
REPORTS_ON_STDOUT = {"size", "check-derivation"}
# Commands that cannot give an impossible result: every valid input has an answer.
NEVER_IMPOSSIBLE = {
    "fk": "forward kinematics is defined for any finite joint values",
    "robot": "describes the robot it read",
    "dynamics": "M, C, g and tau exist at any state (a singular M is reported, not refused)",
    "equations": "a symbolic derivation of any chain",
    "urdf": "writes any robot it read",
    "init": "writes a template",
    "init-study": "writes a template",
}


def _fill(argv, tmp_path):
    rod = tmp_path / "rod.toml"
    if not rod.exists():
        kinedyn.save_robot(kinedyn.rrr(inertia="rod"), rod)
    small = tmp_path / "small.csv"  # one motor too weak for every joint
    small.write_text("name,rated_torque,peak_torque,rated_speed,no_load_speed,rotor_inertia,mass\n"
                     "wee,0.001,0.003,300,400,1e-6,0.05\n")
    eng = Path(__file__).parent / "data" / "engineer_arm.toml"
    pitch = tmp_path / "pitch.toml"   # a pitch written in degrees in a study in radians
    pitch.write_text(f'angle_unit = "rad"\nrobot = "{eng}"\n'
                     '[[motion]]\nfrom = [0.3, 0.2, 0.05]\nto = [0.1, -0.35, 0.05]\npitch = -90\n'
                     "duration = 1.0\n")
    desk = tmp_path / "desk.toml"  # a 4-axis desktop arm: waist, three pitch axes
    if not desk.exists():
        kinedyn.save_robot(kinedyn.Robot(
            [kinedyn.Link(alpha=0.0, a=0.0, d=0.25), kinedyn.Link(alpha=1.5707963267948966, a=0.0, d=0.0),
             kinedyn.Link(alpha=0.0, a=0.30, d=0.0), kinedyn.Link(alpha=0.0, a=0.25, d=0.0)],
            tool=kinedyn.Frame.from_xyz_rpy((0.10, 0.0, 0.0)), name="desk"), desk)
    names = {"tmp": tmp_path, "bad": _bad_robot(tmp_path), "rod": rod, "desk": desk,
             "far": _study(tmp_path, (20.0, 0.0, 0.0)), "small": small, "eng": eng, "pitch": pitch}
    for name, text in (("unit_word", 'angle_unit = "degrees"\n'), ("unit_number", "angle_unit = 57.3\n"),
                       ("unit_robot", 'angle_unit = "deg"\n[robot]\nangle_unit = "Deg"\n[[robot.link]]\n'
                                      'alpha = 0\na = 0\nd = 1\n')):
        names[name] = tmp_path / f"{name}.toml"
        names[name].write_text(text)
    return [a.format(**names) for a in argv]


def _one_line(code, err, expected, words):
    assert code == expected, err
    assert err.startswith("kinedyn: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, (w, err)


def test_the_tables_cover_every_command():
    assert {argv[0] for argv, _ in BAD_INPUT} >= set(COMMANDS)


@pytest.mark.parametrize("argv, words", BAD_INPUT, ids=[" ".join(a) for a, _ in BAD_INPUT])
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, argv, words):
    code = main(_fill(argv, tmp_path))
    out, err = capsys.readouterr()
    _one_line(code, err, 2, words)
    assert out == ""
    assert not (tmp_path / "out").exists()


def test_the_impossible_table_covers_every_command_that_can_fail():
    covered = {argv[0] for argv, _ in IMPOSSIBLE}
    assert covered.isdisjoint(NEVER_IMPOSSIBLE) and covered | set(NEVER_IMPOSSIBLE) == set(COMMANDS)


@pytest.mark.parametrize("argv, words", IMPOSSIBLE, ids=[" ".join(a) for a, _ in IMPOSSIBLE])
def test_impossible_result_exits_1_with_one_line(capsys, tmp_path, argv, words):
    before = sorted(p.name for p in tmp_path.iterdir())
    code = main(_fill(argv, tmp_path))
    out, err = capsys.readouterr()
    _one_line(code, err, 1, words)
    assert not (tmp_path / "out").exists()
    if "--json" not in argv and argv[0] not in REPORTS_ON_STDOUT:
        assert out == ""
    made = {"rod.toml", "arm.toml", "far.toml", "small.csv", "desk.toml", "unit_word.toml", "unit_number.toml",
            "unit_robot.toml", "pitch.toml"}
    assert set(p.name for p in tmp_path.iterdir()) - made == set(before) - made  # no output file left


def test_a_kinedyn_error_from_any_command_is_mapped_by_its_branch(capsys, monkeypatch):
    from kinedyn.cli import cmd_fk

    for cls, code in ((InputError, 2), (InfeasibleError, 1), (KinedynError, 2)):
        def boom(args, cls=cls):
            raise cls("the reason\nin two lines")

        monkeypatch.setattr(cmd_fk, "run", boom)
        assert main(["fk", "0", "0", "0"]) == code
        assert capsys.readouterr().err == "kinedyn: error: the reason in two lines\n"


# Built-in exceptions kinedyn may still raise on purpose, each with its reason: (file, message start).
BUILTIN_RAISES_ALLOWED = {
    # A programming error (an object of the wrong Python type passed to a writer), not bad user input:
    # TypeError is the Python convention and tests/test_config.py expects it.
    ("io/robot_write.py", "robot must be a kinedyn Robot"),
    # Internal: _toml_value is only ever given the plain data robot_to_dict builds.
    ("io/robot_write.py", "cannot write "),
}


def test_no_plain_builtin_error_is_raised_in_src():
    """Every ``raise`` of ValueError/RuntimeError/TypeError/Exception in src/ is a family member instead
    (InputError for bad input, a more specific subclass where one fits, InfeasibleError for a computed
    but impossible result), except the explicit allow-list above."""
    import ast
    import pathlib

    src = pathlib.Path(kinedyn.__file__).parent
    found, used = [], set()
    for path in sorted(src.rglob("*.py")):
        rel = path.relative_to(src).as_posix()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if not (isinstance(node, ast.Raise) and node.exc is not None):
                continue
            call = node.exc if isinstance(node.exc, ast.Call) else None
            func = call.func if call else node.exc
            if not (isinstance(func, ast.Name) and func.id in ("ValueError", "RuntimeError", "TypeError",
                                                               "Exception")):
                continue
            text = ""
            if call and call.args:
                first = call.args[0]
                if isinstance(first, ast.JoinedStr):
                    first = first.values[0] if first.values else first
                if isinstance(first, ast.Constant) and isinstance(first.value, str):
                    text = first.value
            allowed = [key for key in BUILTIN_RAISES_ALLOWED if key[0] == rel and text.startswith(key[1])]
            if allowed:
                used.update(allowed)
            else:
                found.append(f"{rel}:{node.lineno}: raise {func.id}({text[:40]!r}...)")
    assert found == [], "plain built-in raises left (use kinedyn.errors):\n" + "\n".join(found)
    assert used == BUILTIN_RAISES_ALLOWED, f"stale allow-list entries: {BUILTIN_RAISES_ALLOWED - used}"
