"""The messages a newcomer meets first: a file of the other kind, the default motion on another arm,
an arm without masses. Each is one line that says what to do."""

from __future__ import annotations

import pytest
from cli_run import cli

from kinedyn.cli import main


@pytest.fixture
def files(tmp_path, capsys):
    assert main(["init", str(tmp_path / "arm.toml")]) == 0
    assert main(["init-study", str(tmp_path / "study.toml")]) == 0
    capsys.readouterr()
    return tmp_path


def test_a_robot_file_given_as_a_study(files, capsys):
    for argv in (["analyze", files / "arm.toml"], ["size", files / "arm.toml"]):
        code, out, err = cli(capsys, *argv)
        assert code == 2 and out == "" and err.count("\n") == 1
        assert "arm.toml: this is a robot description ([[link]] tables), not a study" in err
        assert 'robot = "FILE"' in err


def test_a_study_given_as_a_robot(files, capsys):
    code, out, err = cli(capsys, "fk", 0, 0, 0, "--robot", files / "study.toml")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "study.toml: this is a study file (it has a title or motions), not a robot description" in err


def test_the_default_motion_on_another_arm_says_it_was_the_default(capsys):
    for command in ("traj", "torques"):
        code, out, err = cli(capsys, command, "--robot", "puma560")
        assert code == 1 and out == "" and err.count("\n") == 1
        assert "the start point (1.3, 1.3, 1.3) cannot be reached: out of reach by" in err
        assert "(no motion given, so the report's, from (1.3, 1.3, 1.3) to (2, 2.5, 2.5) m" in err
    code, out, err = cli(capsys, "traj", "--robot", "puma560", "--from", 1.3, 1.3, 1.3, "--to", 0.4, 0.1, 0.3)
    assert code == 1 and "cannot be reached" in err and "no motion given" not in err  # the user's own points


def test_an_arm_without_masses_says_how_to_add_them(capsys):
    code, out, err = cli(capsys, "torques", "--robot", "kr6_r900", "--from-q", 0, 0, 0, 0, 0, 0,
                         "--to-q", 1, 0, 0, 0, 0, 0)
    assert code == 2 and out == ""
    assert err == ("kinedyn: error: dynamics needs mass properties for every link: link 1 has no inertial (give "
                   "each [[link]] of a robot file mass, com and inertia; `kinedyn init --preset NAME FILE` writes "
                   "a built-in arm as a file to edit)\n")


def test_built_in_sources_read_as_plain_text(capsys):
    code, out, _ = cli(capsys, "robot", "ur10e")
    assert code == 0 and "source: Sources as for the UR5e, ur5e() (UR e-Series DH table" in out
    assert ":func:" not in out and "``" not in out


def test_robot_list_names_every_built_in_arm(capsys):
    from kinedyn.model.presets import BUILTIN

    code, out, err = cli(capsys, "robot", "--list")
    lines = out.splitlines()
    assert code == 0 and err == "" and [line.split()[0] for line in lines] == list(BUILTIN)
    assert lines[1].startswith("puma560    PUMA 560: 6 joints, standard DH, masses; IK of a position numeric, "
                               "of a pose closed form")
    assert "kr6_r900   KUKA KR 6 R900 sixx: 6 joints, modified DH, no masses;" in out
    code, out, err = cli(capsys, "robot", "ur5e", "--list")
    assert code == 2 and out == "" and "--list takes no robot" in err


def test_quiet_is_q_wherever_it_is_an_option():
    from kinedyn.cli import build_parser

    parser = build_parser()
    for argv in (["analyze", "-q"], ["equations", "-q"], ["simulate", "--q0", "0", "0", "0", "--duration", "1", "-q"]):
        assert parser.parse_args(argv).quiet is True, argv


def test_rpy_in_degrees_without_deg_is_warned_once(capsys):
    code, out, err = cli(capsys, "ik", 0.4, 0.2, 0.5, "--robot", "ur5e", "--rpy", 180, 0, 90)
    assert code in (0, 1) and err.startswith(
        "kinedyn: warning: --rpy 180 0 90 is read in rad (more than a whole turn); add --deg if these are degrees\n")
    code, out, err = cli(capsys, "ik", 0.4, 0.2, 0.5, "--robot", "ur5e", "--rpy", 180, 0, 90, "--deg")
    assert code == 0 and err == ""
    code, out, err = cli(capsys, "ik", 0.4, 0.2, 0.5, "--robot", "ur5e", "--rpy", 3.14159, 0, 1.5708)
    assert code == 0 and err == ""
    code, out, err = cli(capsys, "traj", "--robot", "ur5e", "--line", -0.57, -0.32, 0.38, -0.32, -0.66, 0.42,
                         "--rpy", 3.1416, 0, 1.67, "--to-rpy", 170, 7, 94)
    assert "kinedyn: warning: --to-rpy 170 7 94 is read in rad" in err and "--rpy 3.1416" not in err


@pytest.mark.parametrize("argv, message", [
    (["traj", "--from-q", 0, 0, 0, "--to-q", 1, 1, 1, "--vmax", -90, "--deg"],
     "--vmax must be > 0 deg/s, got -90"),
    (["traj", "--from-q", 0, 0, 0, "--to-q", 1, 1, 1, "--vmax", 0], "--vmax must be > 0 rad/s, got 0"),
    (["torques", "--from-q", 0, 0, 0, "--to-q", 1, 1, 1, "--amax", 1, -2, 3, "--deg"],
     "--amax must be > 0 deg/s^2, got 1, -2, 3"),
    (["traj", "--from-q", 0, 0, 0, "--to-q", 1, 1, 1, "--amax", "nan"], "--amax must be > 0 rad/s^2, got nan"),
    (["traj", "--robot", "tests/data/gantry_xyz.urdf", "--from-q", 0, 0, 0, 0, "--to-q", 0.1, 0.1, 0.1, 0.1, "--vmax",
      -1, "--deg"], "--vmax must be > 0 deg/s or m/s, got -1"),
    (["traj", "--line", 1.3, 1.3, 1.3, 2, 2.5, 2.5, "--hand-speed", -0.5], "--hand-speed must be > 0 m/s, got -0.5"),
    (["traj", "--line", 1.3, 1.3, 1.3, 2, 2.5, 2.5, "--hand-acc", 0], "--hand-acc must be > 0 m/s^2, got 0"),
    (["simulate", "--q0", 0, 0, 0, "--duration", 1, "--dt", -1], "--dt must be > 0 s, got -1"),
])
def test_a_limit_that_must_be_positive_names_its_unit(capsys, argv, message):
    """The value as typed (not converted to SI) and the unit it was read in."""
    code, out, err = cli(capsys, *argv)
    assert code == 2 and out == "" and err == f"kinedyn: error: {message}\n"
