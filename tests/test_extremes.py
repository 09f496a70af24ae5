"""Extreme numbers, shapes and sizes: one `kinedyn: error:` line naming the file, key or option, the
right exit code, no traceback, no numpy warning, and work refused before it is allocated."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import kinedyn
from kinedyn import Link, ModelError, Robot
from kinedyn.cli import main
from kinedyn.errors import InputError, KinedynError, WorkLimitError

LINK = "[[link]]\nalpha = 0.0\na = 1.0\nd = 1.0\n"


def _files(tmp):
    """Robot and study files at the edges (name -> path)."""
    texts = {
        "bigint.toml": "[[link]]\nalpha = 0.0\na = 1" + "0" * 400 + "\nd = 1.0\n",
        "hugeint.toml": "[[link]]\nalpha = 0.0\na = 1" + "0" * 5000 + "\nd = 1.0\n",
        "nested.toml": "x = " + "{a = " * 400 + "1" + "}" * 400 + "\n" + LINK,
        "gravity.toml": "gravity = [" + ", ".join(["0.0"] * 200_000) + "]\n" + LINK,
        "dh.toml": "[[link]]\nalpha = 0.0\na = 1e308\nd = 1.0\n",
        "cylinder.toml": LINK + "mass = 1e300\ncom = [0.5, 0.0, 0.0]\ninertia = {cylinder = 1e300}\n",
        "inertia.toml": LINK + "mass = 1.0\ncom = [0.5, 0.0, 0.0]\n"
                        "inertia = [[1e308, 0.0, 0.0], [0.0, 1e308, 0.0], [0.0, 0.0, 1e308]]\n",
        "escape.toml": 'name = "\\u001b[31mred\\u001b[0m"\n' + LINK,
        "long.toml": LINK * 10_000,
        "study_dt.toml": "dt = 5e-324\n",
        "study_int.toml": "dt = 1" + "0" * 400 + "\n",
        "study_title.toml": 'title = "a\\u001b]0;owned\\u0007"\n',
        "nested_array.toml": "gravity = " + "[" * 1000 + "1" + "]" * 1000 + "\n" + LINK,
        "nested_array400.toml": "gravity = " + "[" * 400 + "1" + "]" * 400 + "\n" + LINK,
        "study_vmax.toml": '[[motion]]\nname = "m"\nfrom = [1.3, 1.3, 1.3]\nto = [2, 2.5, 2.5]\n'
                           'vmax = [1e308, 1e308, 1e308]\n',
        "study_hand.toml": '[[motion]]\nname = "m"\nkind = "line"\nfrom = [1.3, 1.3, 1.3]\nto = [2, 2.5, 2.5]\n'
                           'hand_speed = 1e-300\n',
    }
    for name, text in texts.items():
        (tmp / name).write_text(text, encoding="utf-8")
    with open(tmp / "big.toml", "wb") as fh:  # 17 MB, sparse: the reader stops after 16 MB
        fh.write(LINK.encode())
        fh.truncate(17_000_000)
    texts["big.toml"] = ""
    return {name.split(".")[0]: str(tmp / name) for name in texts}


# (argv, exit code, words in the one line); {name} is a file from _files
CASES = [
    (["robot", "--robot", "{bigint}"], 2, ["bigint.toml", "link 1", "a must be finite", "401 digits"]),
    (["robot", "--robot", "{hugeint}"], 2, ["hugeint.toml", "4300 digits"]),
    (["robot", "--robot", "{nested}"], 2, ["nested.toml", "nested too deep"]),
    (["robot", "--robot", "{gravity}"], 2, ["gravity.toml", "gravity must be a list of 3 numbers", "200000 items"]),
    (["robot", "--robot", "{dh}"], 2, ["dh.toml", "link 1: a must be within +-1e+12", "1e+308"]),
    (["robot", "--robot", "{cylinder}"], 2, ["cylinder.toml", "link 1: mass must be within"]),
    (["robot", "--robot", "{inertia}"], 2, ["inertia.toml", "link 1: inertia must be within"]),
    (["robot", "--robot", "{escape}"], 2, ["escape.toml", "name must be printable text", "\\x1b"]),
    (["robot", "--robot", "{long}"], 2, ["long.toml", "10000 [[link]] tables", "at most 200 joints"]),
    (["analyze", "{study_dt}", "-o", "{tmp}/out"], 2, ["study_dt.toml", "samples", "KINEDYN_MAX_VALUES"]),
    (["analyze", "{study_int}", "-o", "{tmp}/out"], 2, ["study_int.toml", "dt must be finite", "digits"]),
    (["analyze", "{study_title}", "-o", "{tmp}/out"], 2, ["study_title.toml", "title must be printable"]),
    (["traj", "--dt", "1e-320"], 2, ["samples", "limit"]),
    (["traj", "--duration", "1e308"], 2, ["duration must be from 1e-06 s to 1e+09 s", "1e+308"]),
    (["traj", "--duration", "1e-320"], 2, ["duration must be from"]),
    (["traj", "--duration", "1e400"], 2, ["--duration", "1e400 is beyond the range of a float"]),
    (["traj", "--from-q", "1e308", "0", "0", "--to-q", "0", "0", "0"], 2, ["--from-q", "within +-1e+12", "1e+308"]),
    (["traj", "--vmax", "1e308"], 2, ["--vmax 1e+308 would time the motion at 9.43363e-309 s", "smaller limits"]),
    (["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "1", "--sweep", "1e308"], 2,
     ["sweep must be finite and within"]),
    (["torques", "--duration", "1e308"], 2, ["duration must be from"]),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1e308"], 2, ["samples", "limit"]),
    (["simulate", "--q0", "0", "0", "0", "--dt", "1e-320", "--duration", "1"], 2, ["samples", "limit"]),
    (["dynamics", "--q", "0", "0", "0", "--qd", "1e308", "0", "0"], 2, ["--qd must be within +-1e+12", "1e+308"]),
    (["ik", "1e155", "0", "0"], 2, ["target must be within +-1e+50 m"]),
    (["ik", "1e40", "0", "0"], 1, ["unreachable", "out of reach by 1e+40 m"]),
    (["fk", "١", "0", "0"], 2, ["invalid float value", "0-9"]),
    (["fk", "𝟙", "0", "0"], 2, ["invalid float value"]),
    (["fk", "1_0", "0", "0"], 2, ["invalid float value: '1_0'"]),
    (["traj", "--dt", "0x10"], 2, ["--dt", "invalid float value"]),
    (["analyze", "-o", "{tmp}/out", "--dpi", "٣٠٠"], 2, []),  # refused (an unknown option or a bad number)
    # the rest of the rows: files at the edges, then each option whose value is used for a derived
    # quantity (a duration from limits, a point from an angle): the line names the option as typed
    (["robot", "--robot", "{nested_array}"], 2, ["nested_array.toml", "nested too deep"]),
    (["robot", "--robot", "{nested_array400}"], 2, ["nested_array400.toml", "gravity must be a list of 3 numbers"]),
    (["robot", "--robot", "{big}"], 2, ["big.toml", "larger than 16 MB"]),
    (["analyze", "{big}", "-o", "{tmp}/out"], 2, ["big.toml", "larger than 16 MB"]),
    (["robot", "--robot", "/dev/zero"], 2, ["/dev/zero"]),  # a device that never ends: refused, not read for ever
    (["robot", "--json", "--robot", "{dh}"], 2, ["dh.toml", "a must be within +-1e+12"]),
    (["ik", "1", "1", "1", "--robot", "{dh}"], 2, ["dh.toml", "a must be within +-1e+12"]),
    (["analyze", "{study_vmax}", "-o", "{tmp}/out"], 2,
     ["study_vmax.toml", "motion 1: m: vmax = [1e+308, 1e+308, 1e+308] would time"]),
    (["analyze", "{study_hand}", "-o", "{tmp}/out"], 2, ["study_hand.toml", "hand_speed = 1e-300", "longer than"]),
    (["traj", "--vmax", "1e-320"], 2, ["--vmax 9.99989e-321 would time the motion at inf s", "larger limits"]),
    (["traj", "--amax", "1e13"], 2, ["--amax 1e+13 would time the motion at 6.14284e-07 s"]),
    (["traj", "--profile", "trapezoidal", "--vmax", "1e-300", "--amax", "1e-300"], 2,
     ["--vmax 1e-300 and --amax 1e-300 would time the motion at 6.28909e+299 s"]),
    (["traj", "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--hand-speed", "1e13"], 2,
     ["--hand-speed 1e+13 would time the motion"]),
    (["traj", "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--hand-acc", "1e-320"], 2, ["--hand-acc", "inf s"]),
    (["traj", "--line", "1.3", "1.3", "1.3", "2", "2.5", "2.5", "--vmax", "1e300"], 2, ["--vmax 1e+300 would time"]),
    (["torques", "--vmax", "1e308"], 2, ["--vmax 1e+308 would time the motion"]),
    (["torques", "--duration", "1e308"], 2, ["--duration must be from 1e-06 s to 1e+09 s", "1e+308"]),
    (["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "0.3", "--start-angle", "inf"], 2,
     ["--start-angle must be finite and within +-1e+06 rad, got inf"]),
    (["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "0.3", "--start-angle", "nan"], 2,
     ["--start-angle must be finite"]),
    (["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "1e308"], 2, ["--radius", "at most 1e+50 m"]),
    (["traj", "--circle", "--center", "1e308", "0", "0", "--radius", "1"], 2, ["--center must be finite and within"]),
    (["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "0.3", "--normal", "0", "0", "0"], 2,
     ["--normal must be a non-zero vector"]),
    (["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "0.3", "--normal", "inf", "0", "0"], 2,
     ["--normal must be finite, got inf"]),
    (["traj", "--via", "1e308", "0", "0"], 2, ["--via must be finite and within +-1e+50 m"]),
    (["traj", "--line", "inf", "0", "0", "1", "1", "1"], 2, ["--line must be finite"]),
    (["traj", "--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--via-q", "0.5", "0.5", "0.5", "--durations",
      "1e-320", "1e-320"], 2, ["--durations must each be at least 1e-06 s"]),
    (["traj", "--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--via-q", "0.5", "0.5", "0.5", "--durations",
      "1e308", "1e308"], 2, ["--durations", "together at most 1e+09 s"]),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1", "--atol", "1e-320"], 2, ["--atol must be from 1e-30"]),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1", "--rtol", "1e-20"], 2, ["--rtol must be from 1e-13"]),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1", "--qd0", "1e13", "0", "0"], 2,  # ran for ever
     ["--qd0 must be within +-10000"]),
    (["simulate", "--q0", "1e300", "0", "0", "--duration", "1"], 2, ["--q0 must be within +-1e+12"]),
    (["simulate", "--q0", "0", "0", "0", "--duration", "1", "--controller", "pd", "--target", "1e308", "0", "0"], 2,
     ["--target must be within +-1e+12"]),
    (["size", "--efficiency", "1e-320"], 2, ["--efficiency must be from 0.01 to 1"]),
    (["size", "--gear-inertia", "1e308"], 2, ["--gear-inertia must be from 0 to 1e+12"]),
    (["size", "--ratios", "1e300", "5"], 2, ["--ratios must be numbers from 0.001 to 1e+06"]),
    (["size", "--dwell", "1e300"], 2, ["--dwell times must be from 0 to 1e+09 s"]),
    (["ik", "1", "1", "1", "--q0", "inf", "0", "0"], 2, ["--q0 must be finite joint values", "inf"]),
    (["dynamics", "--q", "0", "0", "0", "--f-tip", "1e308", "0", "0", "0", "0", "0"], 2, ["--f-tip must be within"]),
    (["dynamics", "--q", "1e13", "0", "0"], 2, ["--q must be within +-1e+12"]),
    (["dynamics", "--q", "0", "0", "0", "--qdd", "0", "0", "-1e300"], 2, ["--qdd must be within +-1e+12", "1e+300"]),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("edges")
    return {**_files(tmp), "tmp": str(tmp)}


@pytest.mark.parametrize("argv, code, words", CASES, ids=[" ".join(a)[:60] for a, _, _ in CASES])
def test_extreme_input_is_one_line(capsys, files, argv, code, words):
    got = main([a.format(**files) for a in argv])
    out, err = capsys.readouterr()
    assert got == code, err
    assert err.startswith("kinedyn: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err and "warning" not in err and len(err) < 700, err
    assert "\x1b" not in err
    for w in words:
        assert w in err, (w, err)


@pytest.mark.parametrize("argv", [
    ["traj", "--from", "-1e-1", "2", "2", "--to", "2", "2.5", "2.5"],
    ["traj", "--from", "-.1", "2", "2", "--to", "2", "2.5", "2.5", "--duration", "1E+0"],
    ["fk", "-1e-1", "+0.5", ".25"],
])
def test_numbers_as_a_person_types_them(capsys, argv):
    assert main(argv) == 0, capsys.readouterr().err
    assert capsys.readouterr().err == ""


def test_numbers_in_the_parsers_are_ascii_only():
    from kinedyn.cli._common import parse_number, parse_whole_number

    assert parse_number("-1.5e-3") == -1.5e-3 and parse_number(" 2 ") == 2.0 and parse_number(".5") == 0.5
    for bad in ("١٢", "𝟙", "1_0", "0x10", "1e", "--1", "", "١.٥"):
        with pytest.raises(Exception, match="invalid float value"):
            parse_number(bad)
    assert parse_whole_number("20") == 20
    for bad in ("٣", "2_0", "2.0", "1" * 40):
        with pytest.raises(Exception, match="invalid int value"):
            parse_whole_number(bad)


def test_no_numpy_warning_reaches_the_terminal_and_the_state_is_restored(capsys):
    before = np.geterr()
    code = main(["traj", "--from-q", "1e308", "0", "0", "--to-q", "-1e308", "0", "0"])
    err = capsys.readouterr().err
    assert code == 2 and "warning" not in err and "nan" not in err.lower()
    assert np.geterr() == before


# -------------------------------------------------------------------------------------- the library
def test_the_model_refuses_values_whose_products_overflow():
    with pytest.raises(ModelError, match=r"link: a must be within \+-1e\+12"):
        Link(alpha=0.0, a=1e300, d=0.0)
    with pytest.raises(ModelError, match="a must be a number"):
        Link(alpha=0.0, a="1", d=0.0)
    with pytest.raises(ModelError, match="beyond the range of a float"):
        Link(alpha=0.0, a=10 ** 400, d=0.0)
    with pytest.raises(ModelError, match="at most 200 joints, got 201"):
        Robot([Link(alpha=0.0, a=1.0, d=0.0)] * 201)
    Robot([Link(alpha=0.0, a=1e12, d=-1e12)] * 200)  # the limits themselves are fine
    with pytest.raises(ModelError, match=r"name must be printable text .*\\x9b"):
        Robot([Link(alpha=0.0, a=1.0, d=0.0)], name="csi\x9b31m")
    with pytest.raises(ModelError, match=r"\\u202e"):
        Robot([Link(alpha=0.0, a=1.0, d=0.0)], name="bidi\u202e")


def test_ik_far_targets_are_unreachable_or_refused_never_nan():
    robot = kinedyn.rrr()
    sol = kinedyn.ik(robot, [1e40, 0.0, 0.0])
    assert not sol.reachable and np.all(~sol.valid) and "out of reach" in sol.reason
    with pytest.raises(InputError, match="target must be within"):
        kinedyn.ik(robot, [1e155, 0.0, 0.0])


def test_work_limit_from_the_environment(monkeypatch, capsys):
    from kinedyn._checks import check_work, max_values

    monkeypatch.setenv("KINEDYN_MAX_VALUES", "900")
    assert max_values() == 900
    with pytest.raises(WorkLimitError, match=r"101 samples x 9 values, more than the limit of 900 values"):
        kinedyn.cubic([0.0] * 3, [1.0] * 3, 1.0).time_grid(0.01)
    assert main(["traj"]) == 2 and "KINEDYN_MAX_VALUES" in capsys.readouterr().err
    monkeypatch.setenv("KINEDYN_MAX_VALUES", "1e3")
    assert len(kinedyn.cubic([0.0] * 3, [1.0] * 3, 1.0).time_grid(0.01)) == 101
    for bad in ("lots", "-1", "1.5", "inf", "١٠٠٠"):
        monkeypatch.setenv("KINEDYN_MAX_VALUES", bad)
        with pytest.raises(InputError, match="KINEDYN_MAX_VALUES must be a whole number"):
            check_work(10, 1, "this")
    monkeypatch.delenv("KINEDYN_MAX_VALUES")
    assert isinstance(WorkLimitError("x"), KinedynError) and WorkLimitError.exit_code == 2


_PROBE = r"""
import json, resource, sys, time
from kinedyn.cli import main
t = time.process_time()
code = main(json.loads(sys.argv[1]))
try:  # this process's own peak (ru_maxrss may keep the forking parent's after exec)
    peak = next(int(line.split()[1]) * 1024 for line in open("/proc/self/status") if line.startswith("VmHWM"))
except OSError:
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps([code, time.process_time() - t, peak]))
"""


def test_too_much_work_is_refused_before_it_is_allocated(tmp_path):
    study = tmp_path / "fine.toml"
    study.write_text("dt = 1e-7\n")
    long_robot = tmp_path / "long.toml"
    long_robot.write_text(LINK * 10_000)
    runs = [(["traj", "--duration", "1e7"], "1e+09 samples x 9 values"),
            (["traj", "--dt", "1e-7", "--json"], "1e+07 samples x 9 values"),
            (["torques", "--duration", "1e7"], "1e+09 samples"),
            (["simulate", "--q0", "0", "0", "0", "--dt", "1e-6", "--duration", "10"], "1e+07 samples x 13 values"),
            (["analyze", str(study), "-o", str(tmp_path / "out")], "samples x 9 values"),
            (["ik", "1", "1", "1", "--robot", str(long_robot)], "at most 200 joints"),
            (["dynamics", "--q", "0", "--robot", str(long_robot)], "at most 200 joints")]
    env = {**os.environ, "PYTHONPATH": str(Path(kinedyn.__file__).parent.parent)}
    for argv, words in runs:
        # each would need gigabytes (or, for the simulation, minutes); refused at once, in a fresh process
        proc = subprocess.run([sys.executable, "-c", _PROBE, json.dumps(argv)], capture_output=True, text=True,
                              timeout=300, env=env)
        code, used, maxrss = json.loads(proc.stdout)
        assert code == 2 and proc.stderr.startswith("kinedyn: error: ") and proc.stderr.count("\n") == 1, proc.stderr
        assert words in proc.stderr, proc.stderr
        # the bound: under 1 s of CPU (0.13-0.54 s measured) and 200 MB (36-87 MB), whatever the load
        assert used < 1.0 and maxrss < 200e6, (argv, used, maxrss)
    assert not (tmp_path / "out").exists()


def test_a_huge_normal_is_scaled_not_overflowed():
    """The issue's `--normal 1e308 0 1`: |n| overflowed to inf and the plane to (0, 0, 0); scaled first, it
    is the plane of (1, 0, 1e-308), i.e. of x, and the circle the same as with normal (1, 0, 0)."""
    from kinedyn.planning import plan_circle
    from kinedyn.trajectory.cartesian import plane_basis

    n, e1, e2 = plane_basis((1e308, 0.0, 1.0))
    assert np.allclose(n, [1, 0, 0]) and np.allclose(np.cross(n, e1), e2) and abs(e1 @ n) < 1e-15
    robot = kinedyn.rrr()
    huge, unit = (plan_circle(robot, (1.5, 1.5, 2.0), 0.3, nrm) for nrm in ((1e308, 0.0, 1.0), (1.0, 0.0, 0.0)))
    t = np.linspace(0.0, 1.0, 11)
    assert np.allclose(huge.trajectory.sample_path(t)[0], unit.trajectory.sample_path(t)[0], atol=1e-12)
    p = huge.trajectory.sample_path(t)[0]
    assert np.allclose(p[:, 0], 1.5) and np.allclose(np.linalg.norm(p[:, 1:] - [1.5, 2.0], axis=1), 0.3)
