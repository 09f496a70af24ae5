"""The kinematics commands: robot, fk, ik, init, analyze. In-process through kinedyn.cli.main, plus
one subprocess run of the installed console script."""

from __future__ import annotations

import json
import math
import shutil
import subprocess

import numpy as np
import pytest
from cli_run import cli

import kinedyn as kd
from kinedyn import Link, Robot
from kinedyn.cli import main
from kinedyn.io import init_template, load_robot, save_robot
from kinedyn.transforms import rpy_to_matrix

L1, L2, L3 = 1.0, 3.0, 3.0
START, END = (1.3, 1.3, 1.3), (2.0, 2.5, 2.5)
# DESIGN.md errata 5: the correct joint angles on the report's branch (4 decimals as published).
CORRECT = {"start": (0.7854, -2.6642, 2.5102), "end": (0.8961, -2.0733, 1.8813)}
BRANCHES = {"front-up", "front-down", "back-up", "back-down"}


def cli_json(capsys, *argv, expect=0):
    code, out, err = cli(capsys, *argv, "--json")
    assert code == expect, err
    return json.loads(out)


def assert_one_line_error(code, out, err, *fragments):
    assert code == 2
    assert err.startswith("kinedyn: error: ") and err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err and out == ""
    for f in fragments:
        assert f in err, (f, err)


def hand_closed_form(q):
    """The report's hand position (IK section, corrected): DESIGN.md section 5."""
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    s2, c2 = math.sin(q[1]), math.cos(q[1])
    s23, c23 = math.sin(q[1] + q[2]), math.cos(q[1] + q[2])
    return np.array([-c1 * (L2 * s2 + L3 * s23), -s1 * (L2 * s2 + L3 * s23), L1 + L2 * c2 + L3 * c23])


@pytest.fixture
def bad_file(tmp_path):
    p = tmp_path / "my_arm.toml"
    p.write_text(init_template().replace("mass = 0.05\ncom = [1.5", "mass = -1\ncom = [1.5", 1))
    return p


# -- kinedyn robot -----------------------------------------------------------------------------------
def test_robot_prints_the_dh_table_lengths_and_masses(capsys):
    code, out, err = cli(capsys, "robot")
    assert code == 0 and err == ""
    assert out.startswith("RRR arm of the report (waist, shoulder, elbow): 3 joints, modified DH (Craig)")
    rows = [line.split() for line in out.splitlines()]
    assert ["2", "pi/2", "0", "0", "q2", "+", "pi/2"] in [r[:7] for r in rows]
    assert ["tool", "0", "3", "0", "0", "fixed"] in [r[:6] for r in rows]
    assert "distances between frame origins at q = 0 (m): base->1 1, 1->2 0, 2->3 3, 3->tool 3" in out
    assert "hand at q = 0: (0, 0, 7) m" in out
    # isotropic m L^2/12 with m = 0.05: L = 1 -> 0.00416667, L = 3 -> 0.0375 on every axis
    link1 = next(r for r in rows if r[:2] == ["1", "0.05"])
    assert "L = 1" in " ".join(link1) and link1[-3:] == ["0.00416667"] * 3
    link3 = next(r for r in rows if r[:2] == ["3", "0.05"])
    assert "isotropic" in link3 and link3[-3:] == ["0.0375"] * 3


def test_robot_json_equals_the_library(capsys):
    data = cli_json(capsys, "robot")
    robot = kd.rrr()
    assert data["name"] == robot.name and data["dof"] == 3 and data["convention"] == "mdh"
    for row, lk in zip(data["links"], robot.links, strict=True):
        assert (row["alpha"], row["a"], row["d"], row["offset"], row["joint"]) == (
            lk.alpha, lk.a, lk.d, lk.offset, lk.joint)
        assert row["mass"] == lk.inertial.mass and row["inertia_model"] == "isotropic"
        assert np.array_equal(row["inertia"], lk.inertial.inertia)
        assert np.array_equal(row["com"], lk.inertial.com)
    assert [s["length"] for s in data["segments_at_q0"]] == pytest.approx([L1, 0.0, L2, L3], abs=1e-12)
    assert data["hand_at_q0"] == pytest.approx([0, 0, L1 + L2 + L3], abs=1e-12)
    assert np.array_equal(data["T_tool"], robot.T_tool)
    assert [r["bar_length"] for r in data["links"]] == pytest.approx([L1, L2, L3])


def test_robot_from_files(capsys, tmp_path):
    p = tmp_path / "arm.toml"
    p.write_text(init_template())
    assert cli_json(capsys, "robot", "--robot", p) == cli_json(capsys, "robot")
    bare = save_robot(kd.rrr(masses=None), tmp_path / "bare.toml")
    code, out, err = cli(capsys, "robot", "--robot", bare)
    assert code == 0 and "no mass properties: kinematics only" in out
    puma = save_robot(kd.puma560(), tmp_path / "puma.toml")
    code, out, err = cli(capsys, "robot", "--robot", puma)
    assert code == 0 and out.startswith("PUMA 560: 6 joints, standard DH")
    # published inertias that break the triangle inequality: one warning line each, not an error
    warns = err.splitlines()
    assert len(warns) == 2 and all(w.startswith(f"kinedyn: warning: {puma}: link ") for w in warns)


# -- kinedyn fk --------------------------------------------------------------------------------------
def test_fk_json_equals_the_library_and_the_closed_form(capsys):
    q = [0.3, -0.7, 1.1]
    data = cli_json(capsys, "fk", *q)  # negative values as positional arguments
    T = np.array(data["T"])
    assert np.array_equal(T, kd.fk(kd.rrr(), q))
    assert data["q"] == q
    assert np.array_equal(data["position"], T[:3, 3])
    assert np.allclose(data["position"], hand_closed_form(q), atol=1e-12)
    assert np.allclose(rpy_to_matrix(data["rpy"]), T[:3, :3], atol=1e-12)
    assert "frames" not in data


def test_fk_text(capsys):
    q = [0.3, -0.7, 1.1]
    code, out, err = cli(capsys, "fk", *q)
    assert code == 0 and err == ""
    x, y, z = hand_closed_form(q)
    assert f"x = {x:.6f}  y = {y:.6f}  z = {z:.6f}" in out
    assert "tool pose T_world_tool:" in out and out.count("[") == 4


def test_fk_frames_and_degrees(capsys):
    deg = [30, -45, 60]
    data = cli_json(capsys, "fk", *deg, "--deg", "--frames")
    q = np.radians(deg)
    assert data["q"] == pytest.approx(q.tolist(), abs=0)
    frames = kd.fk_frames(kd.rrr(), q)
    assert [f["frame"] for f in data["frames"]] == ["base", "joint 1", "joint 2", "joint 3", "tool"]
    assert np.array_equal([f["T"] for f in data["frames"]], frames)
    assert np.array_equal([f["origin"] for f in data["frames"]], frames[:, :3, 3])
    code, out, err = cli(capsys, "fk", *deg, "--deg", "--frames")
    assert code == 0 and "(deg)" in out and "frame origins in the world (m):" in out
    assert "joint 3" in out and f"{frames[3, 0, 3]:10.6f}" in out
    # scientific notation and a leading dot are numbers too, even when negative
    data = cli_json(capsys, "fk", "-1e-3", "-.5", "2E-1")
    assert data["q"] == [-1e-3, -0.5, 0.2]


def test_fk_prismatic_joints_stay_in_metres_with_deg(capsys, tmp_path):
    robot = Robot([Link(joint="prismatic", alpha=0.2), Link(a=1.0)], name="slider")
    p = save_robot(robot, tmp_path / "slider.toml")
    data = cli_json(capsys, "fk", "0.5", "90", "--deg", "--robot", p)
    assert data["q"] == [0.5, math.pi / 2]
    assert np.array_equal(data["T"], kd.fk(robot, [0.5, math.pi / 2]))


@pytest.mark.parametrize("argv, fragments", [
    (["fk", "0.3", "-0.7"], ["Q needs 3 values (one per joint of", "got 2"]),
    (["fk", "0.3", "-0.7", "1", "2"], ["Q needs 3 values (one per joint of", "got 4"]),
    (["fk", "0.3", "-0.7", "nan"], ["finite"]),
    (["fk", "0.3", "-0.7", "inf"], ["finite"]),
    (["fk", "0.3", "x", "1"], ["invalid float value: 'x'"]),
    (["fk"], ["required"]),
    (["fk", "1", "2", "3", "--bogus"], ["unrecognized arguments: --bogus"]),
])
def test_fk_bad_input(capsys, argv, fragments):
    assert_one_line_error(*cli(capsys, *argv), *fragments)


# -- kinedyn ik --------------------------------------------------------------------------------------
def test_ik_json_every_solution_checked_by_fk(capsys):
    robot = kd.rrr()
    for label, target in (("start", START), ("end", END)):
        data = cli_json(capsys, "ik", *target)
        assert data["reachable"] is True and data["method"] == "analytic"
        sols = data["solutions"]
        assert {s["branch"] for s in sols} == BRANCHES and all(s["valid"] for s in sols)
        qs = np.array([s["q"] for s in sols])
        # independent FK check, closed form and library
        for s, q in zip(sols, qs, strict=True):
            assert np.linalg.norm(hand_closed_form(q) - target) < 1e-9
            assert s["residual"] == pytest.approx(np.linalg.norm(kd.fk(robot, q)[:3, 3] - target), abs=1e-15)
        # four distinct solutions, and the report's (corrected) angles are among them
        assert len({tuple(np.round(q, 9)) for q in qs}) == 4
        assert np.min(np.abs(qs - CORRECT[label]).max(axis=1)) < 5e-5
        assert np.all((qs > -math.pi) & (qs <= math.pi))


def test_ik_text_and_degrees(capsys):
    code, out, err = cli(capsys, "ik", *START)
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert lines[0] == ("RRR arm of the report (waist, shoulder, elbow): tool point at (1.3, 1.3, 1.3) m: 4 valid "
                        "solutions (closed form)")
    assert sum(line.split()[0] in BRANCHES for line in lines[1:]) == 4
    assert "-2.664157" in out and "2.510227" in out  # the report's branch, corrected
    code, out, err = cli(capsys, "ik", *START, "--deg")
    assert code == 0 and "45.000000" in out and "q1 (deg)" in out
    assert f"{math.degrees(2.5102270589634497):.6f}" in out


def test_ik_one_branch(capsys):
    data = cli_json(capsys, "ik", *START, "--branch", "front-down")
    assert [s["branch"] for s in data["solutions"]] == ["front-down"]
    q = data["solutions"][0]["q"]
    assert np.linalg.norm(hand_closed_form(q) - START) < 1e-9
    code, out, err = cli(capsys, "ik", *START, "--branch", "front-dwn")
    assert_one_line_error(code, out, err, "unknown branch 'front-dwn'", "did you mean 'front-down'?",
                          "front-up, front-down, back-up, back-down")


def test_ik_respects_joint_limits(capsys, tmp_path):
    limits = np.array([(-3.0, 3.0), (-2.0, 0.0), (-3.0, 3.0)])
    p = save_robot(kd.rrr(limits=limits.tolist()), tmp_path / "limited.toml")
    data = cli_json(capsys, "ik", *START, "--robot", p)
    for s in data["solutions"]:
        q = np.array(s["q"])
        inside = bool(np.all((q >= limits[:, 0]) & (q <= limits[:, 1])))
        assert s["within_limits"] == inside and s["valid"] == inside
        assert np.linalg.norm(hand_closed_form(q) - START) < 1e-9  # still solutions of the geometry
    assert [s["branch"] for s in data["solutions"] if s["valid"]] == ["front-up"]  # q2 = -0.154
    code, out, err = cli(capsys, "ik", *START, "--robot", p)
    assert code == 0 and out.count("no (limits: q") == 3
    # the only branch asked for is outside the limits: computed, but impossible
    code, out, err = cli(capsys, "ik", *START, "--robot", p, "--branch", "back-up")
    assert code == 1 and "0 valid solutions" in out
    assert err == ("kinedyn: error: RRR arm of the report (waist, shoulder, elbow): tool point at (1.3, 1.3, 1.3) m: "
                   "no solution within the joint limits\n")


def test_ik_unreachable_exits_1_with_the_reason(capsys):
    code, out, err = cli(capsys, "ik", "10", "0", "0")
    assert code == 1 and out == "" and err.count("\n") == 1  # one line on stderr, as for every failure
    assert err.startswith("kinedyn: error: ") and "unreachable" in err and "out of reach by 4.05 m" in err
    data = cli_json(capsys, "ik", "10", "0", "0", expect=1)
    assert data["reachable"] is False and not any(s["valid"] for s in data["solutions"])
    # 10.05 m from the shoulder at (0, 0, 1), the stretched arm reaches 6 m: out by 4.05 m
    assert "4.05" in data["reason"]


def test_ik_special_cases(capsys):
    data = cli_json(capsys, "ik", "0", "0", "5")  # on the waist axis
    assert data["waist_axis"] is True and "waist axis" in data["reason"]
    for s in data["solutions"]:
        assert np.linalg.norm(hand_closed_form(s["q"]) - [0, 0, 5]) < 1e-9
    data = cli_json(capsys, "ik", "-1.3", "-1.3", "1.3")  # negative coordinates
    assert all(np.linalg.norm(hand_closed_form(s["q"]) - [-1.3, -1.3, 1.3]) < 1e-9
               for s in data["solutions"])


@pytest.mark.parametrize("argv, fragments", [
    (["ik", "1", "2"], ["the following arguments are required: Z"]),
    (["ik", "1", "2", "3", "4"], ["unrecognized arguments: 4"]),
    (["ik"], ["required"]),
    (["ik", "1", "2", "nan"], ["finite"]),
    (["ik", "1", "two", "3"], ["invalid float value: 'two'"]),
])
def test_ik_bad_input(capsys, argv, fragments):
    assert_one_line_error(*cli(capsys, *argv), *fragments)


# -- kinedyn init ------------------------------------------------------------------------------------
def test_init_writes_the_template_and_refuses_to_overwrite(capsys, tmp_path):
    p = tmp_path / "my_arm.toml"
    code, out, err = cli(capsys, "init", p)
    assert code == 0 and str(p) in out and err == ""
    assert p.read_text() == init_template()
    assert load_robot(p) == kd.rrr()
    p.write_text("# edited by hand\n")
    assert_one_line_error(*cli(capsys, "init", p), f"{p} exists; use --force")
    assert p.read_text() == "# edited by hand\n"
    code, out, err = cli(capsys, "init", p, "--force")
    assert code == 0 and p.read_text() == init_template()
    assert sorted(x.name for x in tmp_path.iterdir()) == ["my_arm.toml"]  # no temporary left
    assert_one_line_error(*cli(capsys, "init", tmp_path / "nowhere" / "a.toml"), "does not exist")
    assert not (tmp_path / "nowhere").exists()
    assert_one_line_error(*cli(capsys, "init", tmp_path, "--force"), f"{tmp_path} is a folder")


# -- kinedyn analyze ---------------------------------------------------------------------------------
def test_analyze_summary(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "analyze", "--no-animation")
    assert code == 0 and err == ""
    assert (tmp_path / "kinedyn-report" / "report.html").is_file()
    assert "Report written to kinedyn-report/report.html" in out
    assert out.count("<- the report's branch") == 2
    lines = out.splitlines()
    start = next(line for line in lines if line.split()[:1] == ["start"] and "3.1416" in line)
    end = next(line for line in lines if line.split()[:1] == ["end"] and "-1.5708" in line)
    assert start.split()[1:3] == ["3.1416", "-2.6642"] and end.split()[1:3] == ["-1.5708", "-2.0733"]
    # a second run refuses to replace the report without --force
    code, out, err = cli(capsys, "analyze", "--no-animation")
    assert code == 2 and "exists; use --force" in err and out == ""


def test_kinematic_study_text_shows_the_cramer_rule():
    from kinedyn.cli.cmd_analyze import render
    from kinedyn.report.kinematics import kinematic_study

    out = render(kinematic_study())
    assert "Hand at q = 0: (0, 0, 7) m" in out
    assert "= pi" in out and "= -pi/2" in out  # the report's Cramer's rule, re-run
    assert out.count("q2 + pi/2") == 1  # the DH table


def test_kinematic_study_json():
    from kinedyn.cli._common import dumps
    from kinedyn.report.kinematics import kinematic_study

    study = kinematic_study()
    data = json.loads(dumps(study))  # the record as JSON: every field but the robot object
    assert "robot" not in data and study.robot == kd.rrr()
    assert data["hand_at_q0"] == pytest.approx([0, 0, 7], abs=1e-12)
    diff = {row["point"]: row for row in data["report_differs"]["points"]}
    for label, target in (("start", START), ("end", END)):
        row = diff[label]
        assert row["theta2"] == pytest.approx(CORRECT[label][1], abs=5e-5)
        assert np.allclose(row["q"], CORRECT[label], atol=5e-5)
        assert np.linalg.norm(hand_closed_form(row["q"]) - target) < 1e-9
        # the report's angles miss the target; where they put the hand is FK of them
        assert np.allclose(row["report_hand"], hand_closed_form(row["report_q"]), atol=1e-12)
        assert row["report_miss"] == pytest.approx(np.linalg.norm(hand_closed_form(row["report_q"]) - target))
        assert row["report_miss"] > 0.5
        # re-running the report's Cramer's rule reproduces its wrong theta2 (pi and -pi/2)
        assert row["cramer"]["theta2"] == pytest.approx(row["report_theta2"], abs=1e-4)
        # ... while its theta1 and theta3 are right
        assert row["cramer"]["theta1"] == pytest.approx(row["q"][0], abs=1e-12)
        assert row["cramer"]["theta3"] == pytest.approx(row["q"][2], abs=1e-12)
        branch = data["report_branch"][label]
        assert branch == row["branch"] and branch in BRANCHES
    assert diff["start"]["report_theta2"] == 3.1416 and diff["end"]["report_theta2"] == -1.5708


def test_cramer_rule_is_singular_as_the_errata_say():
    from kinedyn.report.kinematics import kinematic_study, report_cramer_theta2

    start, end = report_cramer_theta2(START), report_cramer_theta2(END)
    # start: x = y, so both rows of the (typo'd) matrix are equal: a determinant of rounding noise
    assert abs(start.det) < 1e-14 and start.det_s2 == 0.0
    assert start.theta2 == pytest.approx(math.pi)
    # end: x s1 - y c1 = 0 makes the c2 numerator vanish, so theta2 = atan2(s2, 0) = -pi/2
    assert abs(end.det_c2) < 1e-14 and end.theta2 == pytest.approx(-math.pi / 2)
    # the fixed formula of DESIGN.md erratum 5 gives the right theta2
    for target, c, label in ((START, start, "start"), (END, end, "end")):
        x, y, z = target
        c1, s1 = math.cos(c.theta1), math.sin(c.theta1)
        u, w = -(x * c1 + y * s1), z - L1
        t2 = math.atan2(u, w) - math.atan2(L3 * c.s3, L2 + L3 * c.c3)
        assert t2 == pytest.approx(CORRECT[label][1], abs=5e-5)
    # another arm gets the kinematic study without the report's errata
    other = kinematic_study(kd.rrr(L1=1.0, L2=3.0, L3=3.5))
    assert other.report_differs is None and other.points["start"].reachable


# -- bad robot files, through every command -----------------------------------------------------------
@pytest.mark.parametrize("argv", [["robot"], ["fk", "0", "0", "0"], ["ik", "1.3", "1.3", "1.3"]])
def test_bad_robot_file_is_one_line_exit_2(capsys, bad_file, tmp_path, argv):
    code, out, err = cli(capsys, *argv, "--robot", bad_file)
    assert_one_line_error(code, out, err)
    assert err == f"kinedyn: error: {bad_file}: link 2: mass must be >= 0, got -1\n"
    syntax = tmp_path / "syntax.toml"
    syntax.write_text('name = "x"\n[[link]]\nalpha = 0\na = = 0\n')
    assert_one_line_error(*cli(capsys, *argv, "--robot", syntax), f"{syntax}: line 4, column",
                          "TOML syntax error")
    typo = tmp_path / "typo.toml"
    typo.write_text(init_template().replace("\nmass = 0.05\n", "\nmas = 0.05\n", 1))
    assert_one_line_error(*cli(capsys, *argv, "--robot", typo),
                          f"{typo}: link 1: unknown key 'mas' (did you mean 'mass'?)")
    assert_one_line_error(*cli(capsys, *argv, "--robot", tmp_path / "missing.toml"),
                          "missing.toml", "no such file, and not a built-in arm", "ur5e")


def test_console_script_is_installed():
    exe = shutil.which("kinedyn")
    assert exe is not None, "the kinedyn console script is not on PATH (pip install -e .)"
    proc = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stderr == ""
    for command in ("analyze", "robot", "fk", "ik", "init"):
        assert command in proc.stdout


def test_ik_of_a_whole_pose_for_the_puma(capsys, tmp_path):
    robot = kd.puma560()
    p = save_robot(robot, tmp_path / "puma.toml")
    q = np.array([0.3, 0.5, 0.2, 0.5, 0.7, -0.4])  # inside the PUMA's limits
    T = kd.fk(robot, q)
    from kinedyn.transforms import matrix_to_rpy

    args = ["ik", *(repr(float(v)) for v in T[:3, 3]), "--rpy", *(repr(float(v)) for v in matrix_to_rpy(T[:3, :3]))]
    data = cli_json(capsys, *args, "--robot", p)
    assert data["method"] == "analytic" and len(data["solutions"]) == 8
    qs = np.array([s["q"] for s in data["solutions"]])
    F = kd.fk(robot, qs)  # every row checked here too, position and orientation
    np.testing.assert_allclose(F[:, :3, 3], np.broadcast_to(T[:3, 3], (8, 3)), atol=1e-9)
    np.testing.assert_allclose(F[:, :3, :3], np.broadcast_to(T[:3, :3], (8, 3, 3)), atol=1e-9)
    assert all(s["orientation_residual"] < 1e-9 for s in data["solutions"])
    assert min(np.abs(qs - q).max(axis=1)) < 1e-9  # the pose's own joint vector is one of them
    assert any(s["valid"] for s in data["solutions"]) and not all(s["valid"] for s in data["solutions"])  # limits
    code, out, err = cli(capsys, *args, "--robot", p)
    assert code == 0 and "tool pose at" in out and "front-up-noflip" in out and "orientation (rad)" in out
    deg = ["ik", *args[1:4], "--rpy", *(repr(float(np.degrees(v))) for v in matrix_to_rpy(T[:3, :3])), "--deg"]
    code, out, err = cli(capsys, *deg, "--robot", p)  # --deg: the orientation in degrees too
    assert code == 0 and "deg" in out.splitlines()[0] and f"{np.degrees(q[3]):.6f}" in out
    # a 3-joint arm's tool point fixes its orientation: a pose it does not take is refused with the closest
    code, out, err = cli(capsys, "ik", "1.3", "1.3", "1.3", "--rpy", "0", "0", "0")
    assert code == 1 and out == "" and err.count("\n") == 1
    assert "is unreachable with this orientation: the closest pose is 91.35 deg" in err
    assert "not reachable" not in err   # said once


def test_built_in_arms_by_name_and_as_files(capsys, tmp_path):
    code, out, err = cli(capsys, "robot", "--robot", "puma560")
    assert code == 0 and out.startswith("PUMA 560: 6 joints, standard DH")
    code, out, err = cli(capsys, "init", str(tmp_path / "p.toml"), "--preset", "puma560")
    assert code == 0 and "PUMA 560" in out
    import warnings

    from kinedyn.io.config import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the Robotics Toolbox's PUMA inertias break the triangle inequality
        again = load_robot(tmp_path / "p.toml")
    q = np.array([0.1, 0.2, -0.3, 0.4, 0.5, 0.6])
    np.testing.assert_allclose(kd.fk(again, q), kd.fk(kd.puma560(), q), atol=1e-12)
    (tmp_path / "s.toml").write_text('robot = "planar_2r"\n[ik]\npoints = [[1.2, 0.5, 0.0]]\n')
    from kinedyn.io.study import load_study

    assert load_study(tmp_path / "s.toml").robot.name == kd.planar_2r().name
    code, out, err = cli(capsys, "robot", "--robot", "pumaa560")
    assert code == 2 and "pumaa560" in err


def test_robot_names_the_pitch_closed_form_of_a_four_axis_arm(capsys):
    """`kinedyn robot` says which IK a 4-axis pitch arm gets for poses (its closed form, as `kinedyn ik
    --pitch` uses), not "numeric"; and the answer is what kd.ik reports as its method."""
    from pathlib import Path

    path = Path(__file__).parent / "data" / "engineer_arm.toml"
    assert main(["robot", str(path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)["inverse_kinematics"]
    assert info["pose"].startswith("closed form (waist and three pitch axes")
    assert info["position"].startswith("closed form (at the default pitch, -90 deg")
    sol = kd.ik(kd.load_robot(path), [0.35, 0.1, 0.05], pitch=-math.pi / 2)
    assert sol.method != "numeric" and sol.valid.any()
    assert kd.ik(kd.load_robot(path), [0.35, 0.1, 0.05]).method == "analytic"


def test_numeric_ik_failure_names_the_python_options_it_suggests(capsys):
    """The planar 2R arm cannot put its tool 0.2 m off its plane: the one-line error gives the best
    residual and points to kd.ik's search options (the CLI has none of them)."""
    code = main(["ik", "1", "0.5", "0.2", "--robot", "planar_2r"])
    out, err = capsys.readouterr()
    assert code == 1 and out == ""
    assert err.count("\n") == 1 and "best position residual 0.2 m" in err
    assert "kd.ik in Python can search longer: a larger max_iter or n_starts" in err
