"""A study's planning errors and warnings in the study's unit: on a degree study (its own angle_unit = "deg",
or its robot file's) ``kinedyn analyze`` says a path's joint limits and values, a duration too short for vmax,
a near-singular passage's joint speed and a tool pose's rpy in degrees, naming the study's keys; on a radian
study in radians. (They were all in rad, the library's words, whatever the study was written in.)"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import pytest

from kinedyn.cli import main

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A folder with the degree 4-axis arm (arm_deg.toml) and the same with every joint within +-100 deg
    (narrow.toml); the tests run in it."""
    shutil.copy(DATA / "engineer_arm.toml", tmp_path / "arm_deg.toml")
    text = (DATA / "engineer_arm.toml").read_text()
    (tmp_path / "narrow.toml").write_text(text.replace("limits = [-180, 180]", "limits = [-100, 100]"))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def study(robot, motion, top=""):
    Path("study.toml").write_text(f'{top}robot = "{robot}"\n[sections]\ninclude = ["trajectory"]\n[output]\n'
                                  f'formats = ["md"]\nanimation = false\n[[motion]]\nname = "m"\n{motion}\n')


def analyze(capsys, code):
    assert main(["analyze", "study.toml", "-o", "out", "--quiet"]) == code
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    return out, err


def error(capsys, code):
    _, err = analyze(capsys, code)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("kinedyn: error: study.toml: motion 1: m: "), err
    assert not Path("out").exists()
    return lines[0][len("kinedyn: error: study.toml: motion 1: m: "):]


LINE = 'kind = "line"\nduration = 1.0\nfrom = [0.3, 0.1, 0.1]\nto = [0.3, -0.1, 0.5]\nbranch = "front-up"\n'


def test_a_line_leaving_the_joint_limits_on_a_degree_study(capsys, folder):
    study("narrow.toml", LINE + "pitch = -90")
    assert error(capsys, 1) == ("the line leaves joint 3's limits [-100, 100] deg on branch front-up at t = 0 s, at "
                                "p = (0.3, 0.1, 0.1) (q3 = -109.471 deg)")
    study("narrow.toml", LINE + f"pitch = {-math.pi / 2!r}", top='angle_unit = "rad"\n')   # the study in rad
    assert error(capsys, 1) == ("the line leaves joint 3's limits [-1.74533, 1.74533] rad on branch front-up at t = "
                                "0 s, at p = (0.3, 0.1, 0.1) (q3 = -1.91063 rad)")


def test_every_branch_s_own_limit_on_a_degree_study(capsys, folder):
    study("narrow.toml", LINE.replace('branch = "front-up"\n', "") + "pitch = -90")
    assert error(capsys, 1) == (
        "no IK branch can follow the whole path: front-up: the line leaves joint 3's limits [-100, 100] deg at t = "
        "0 s, at p = (0.3, 0.1, 0.1) (q3 = -109.471 deg); front-down: the line leaves joint 3's limits [-100, 100] "
        "deg at t = 0 s, at p = (0.3, 0.1, 0.1) (q3 = 109.471 deg); back-up, back-down: the line leaves joint 1's "
        "limits [-100, 100] deg at t = 0 s, at p = (0.3, 0.1, 0.1) (q1 = -161.565 deg)")


def test_a_duration_too_short_for_vmax_on_a_degree_study(capsys, folder):
    study("arm_deg.toml", 'kind = "joint"\nprofile = "trapezoidal"\nfrom_q = [0, 30, -60, 0]\n'
          "to_q = [90, 30, -60, 0]\nduration = 0.5\nvmax = [90, 90, 90, 90]")
    assert error(capsys, 2) == ("joint 1 cannot move 90 deg in 0.5 s with vmax = 90 deg/s: needs more than 1 s, "
                                "or vmax > 180 deg/s")
    study("arm_deg.toml", 'kind = "joint"\nprofile = "trapezoidal"\nfrom_q = [0, 0.5, -1, 0]\n'
          "to_q = [1.5, 0.5, -1, 0]\nduration = 0.5\nvmax = [1, 1, 1, 1]", top='angle_unit = "rad"\n')
    assert error(capsys, 2) == ("joint 1 cannot move 1.5 rad in 0.5 s with vmax = 1 rad/s: needs more than 1.5 s, "
                                "or vmax > 3 rad/s")


def test_a_near_waist_passage_s_joint_speed_on_a_degree_study(capsys, folder):
    """The cubic 0.6 m line 1 mm from the waist axis: |q1'| = 0.9 m/s / 1 mm = 900 rad/s, 51570 deg/s, in the
    warning analyze prints and in the report's own note."""
    study("arm_deg.toml", 'kind = "line"\nduration = 1.0\nfrom = [0.3, 0.001, 0.2]\nto = [-0.3, 0.001, 0.2]\n'
          "pitch = -90")
    _, err = analyze(capsys, 0)
    assert "|q1'| reaches 51570 deg/s, 156 x the path's mean joint speed" in err and "rad/s" not in err, err
    report = Path("out/report.md").read_text()
    assert "|q1'| reaches 51570 deg/s" in report and "reaches 900" not in report


def test_an_unreachable_tool_pose_s_rpy_on_a_degree_study(capsys, folder):
    study("ur5e", 'kind = "joint"\nduration = 1.0\nfrom = [0.4, 0.2, 0.5]\nto = [3.0, 0.0, 0.5]\n'
          "rpy = [180, 0, 90]", top='angle_unit = "deg"\n')
    err = error(capsys, 1)
    assert err.startswith("the end point (3, 0, 0.5) rpy (180, 0, 90) deg cannot be reached"), err
    assert " rad" not in err, err


NARROW_LINE = dict(name="n", kind="line", start=(0.3, 0.1, 0.2), end=(0.3, -0.1, 0.2), pitch=-math.pi / 2,
                   duration=1.0)


def test_the_branches_not_reached_say_why_in_the_study_s_unit(tmp_path):
    """The branch comparison plans each other branch; those that leave a joint's limits say so in degrees
    on a degree study (compare_motion's angle_unit), in rad by default."""
    import kinedyn as kd
    from kinedyn.planning import Motion, compare_motion

    path = tmp_path / "narrow.toml"
    path.write_text((DATA / "engineer_arm.toml").read_text().replace("limits = [-180, 180]", "limits = [-150, 150]"))
    robot, m = kd.load_robot(path), Motion(**NARROW_LINE)
    deg = dict(compare_motion(robot, m, 0.01, angle_unit="deg").branches.unreached)
    rad = dict(compare_motion(robot, m, 0.01).branches.unreached)
    assert sorted(deg) == sorted(rad) == ["back-down", "back-up", "front-down"]
    assert deg["back-up"] == ("the line leaves joint 1's limits [-150, 150] deg on branch back-up at t = 0 s, at p = "
                              "(0.3, 0.1, 0.2) (q1 = -161.565 deg)")
    assert rad["back-up"] == ("the line leaves joint 1's limits [-2.61799, 2.61799] rad on branch back-up at t = 0 s, "
                              "at p = (0.3, 0.1, 0.2) (q1 = -2.81984 rad)")
    assert math.degrees(-2.81984) == pytest.approx(-161.565, abs=1e-3)


def test_a_degree_study_s_readout_gives_the_branches_not_reached_in_degrees(capsys, folder):
    Path("narrow150.toml").write_text(Path("arm_deg.toml").read_text().replace("limits = [-180, 180]",
                                                                                 "limits = [-150, 150]"))
    study("narrow150.toml", 'kind = "line"\nduration = 1.0\nfrom = [0.3, 0.1, 0.2]\nto = [0.3, -0.1, 0.2]\n'
          "pitch = -90")
    Path("study.toml").write_text(Path("study.toml").read_text().replace('include = ["trajectory"]',
                                                                           'include = ["readout"]'))
    analyze(capsys, 0)
    report = Path("out/report.md").read_text()
    assert "q1 = -161.565 deg" in report and "-2.81984 rad" not in report


def test_limits_that_cannot_time_a_motion_are_said_as_typed(capsys, folder):
    """vmax = 1e-9 deg/s is 1.74533e-11 rad/s to the library; the study (and the command line) say 1e-09, the
    value in the file (it said 1.74533e-11, a number the user never wrote)."""
    study("arm_deg.toml", 'kind = "joint"\nfrom_q = [0, 30, -60, 0]\nto_q = [90, 30, -60, 0]\n'
          "vmax = [1e-9, 1e-9, 1e-9, 1e-9]")
    assert error(capsys, 2) == ("vmax = [1e-09, 1e-09, 1e-09, 1e-09] would time the motion at 1.35e+11 s, longer "
                                "than a motion can take (1e-06 s to 1e+09 s): give larger limits")
    assert main(["traj", "--robot", "arm_deg.toml", "--from-q", "0", "30", "-60", "0", "--to-q", "90", "30", "-60", "0",
                 "--vmax", "1e-9", "--amax", "1e-9", "1", "1", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kinedyn: error: --vmax 1e-09 and --amax [1e-09, 1, 1, 1] would time the motion at "), err
    assert math.radians(1e-9) == pytest.approx(1.74533e-11, rel=1e-5)
