"""What a newcomer's walk through the commands found: each stumble, as the text it prints now.

The 4-axis arm is tests/data/engineer_arm.toml (degrees); the other arms are built in. Every number a test
reads from the text is checked against the JSON of the same command or an independent computation.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from cli_run import cli, ok

import kinedyn as kd

ARM4 = str(Path(__file__).parent / "data" / "engineer_arm.toml")


def fails(capsys, *argv, code=2):
    got, out, err = cli(capsys, *argv)
    assert got == code and out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, (got, out, err)
    return err.removeprefix("kinedyn: error: ").rstrip("\n")


# ------------------------------------------------------------------------------------------------ fk
def test_fk_on_a_pitch_arm_prints_the_pitch_that_ik_takes(capsys):
    """fk's rpy pitch is the tool frame's angle about world y (90 deg for the gripper down here); the pitch
    ik --pitch takes is another angle (-90 deg): fk prints it, and it round-trips through ik."""
    out = ok(capsys, "ik", 0.3, 0.1, 0.05, "--pitch", -90, "--robot", ARM4, "--json")
    sol = next(s for s in json.loads(out)["solutions"] if s["valid"])
    q_deg = [math.degrees(v) for v in sol["q"]]
    text = ok(capsys, "fk", *[repr(v) for v in q_deg], "--robot", ARM4)
    line = next(x for x in text.splitlines() if x.startswith("tool pitch"))
    assert line.startswith("tool pitch (deg):   -90.000000   (its approach direction from the horizontal, -90 straight")
    data = json.loads(ok(capsys, "fk", *[repr(v) for v in q_deg], "--robot", ARM4, "--json"))
    assert data["pitch"] == pytest.approx(-math.pi / 2, abs=1e-9)
    robot = kd.load_robot(ARM4)
    from kinedyn.kinematics.inverse_lowdof import tool_pitch

    assert data["pitch"] == pytest.approx(float(tool_pitch(robot, np.array(sol["q"]))), abs=1e-12)
    rad = ok(capsys, "fk", *[repr(v) for v in sol["q"]], "--robot", ARM4, "--rad")
    assert "tool pitch (rad):   -1.570796" in rad and "-1.570796 straight down" in rad
    # an arm without a pitch (6 joints, 3 joints) prints none
    assert "tool pitch" not in ok(capsys, "fk", 0, 0, 0, 0, 0, 0, "--robot", "ur5e")
    assert "pitch" not in json.loads(ok(capsys, "fk", 0, 0, 0, "--json"))


def test_fk_prints_no_negative_zero_and_keeps_its_columns(capsys):
    out = ok(capsys, "fk", 0, -90, 90, 0, 90, 0, "--robot", "ur5e", "--deg")
    assert "-0.000000" not in out
    rpy = next(x for x in out.splitlines() if x.startswith("tool rpy"))
    assert re.search(r"roll = 90\.000000  pitch = 0\.000000  yaw = -90\.000000 ", rpy), rpy
    rows = [x for x in out.splitlines() if x.startswith("  [")]
    assert len(rows) == 4 and len({len(r) for r in rows}) == 1  # aligned
    T = kd.fk(kd.ur5e(), np.radians([0, -90, 90, 0, 90, 0]))
    for row, expect in zip(rows, T, strict=True):
        assert [float(v) for v in row.strip("[] ").split()] == pytest.approx(expect, abs=1e-6)


def test_fk_refuses_joint_values_beyond_the_bound(capsys):
    assert fails(capsys, "fk", 1, 2, "1e300") == "Q must be within +-1e+12 rad, got 1e+300 rad (joint 3)"


# ------------------------------------------------------------------------------------------------ ik
def test_ik_names_the_joints_whose_limits_a_solution_breaks(capsys):
    args = ("ik", 0.4, 0.1, 0.3, "--rpy", 0, 180, 0, "--deg", "--robot", "puma560")
    out = ok(capsys, *args)
    data = json.loads(ok(capsys, *args, "--json"))
    lim = kd.puma560().joint_limits
    seen = 0
    for s in data["solutions"]:
        line = next(x for x in out.splitlines() if x.strip().startswith(s["branch"] + " "))
        q = np.array(s["q"])
        outside = [i + 1 for i in range(6) if not lim[i, 0] <= q[i] <= lim[i, 1]]
        if s["valid"]:
            assert " yes " in line and not outside
        else:
            assert s["reaches"] and outside
            assert "no (limits: " + ", ".join(f"q{i}" for i in outside) + ")" in line, line
            seen += 1
    assert seen == 7  # the README's case: 1 of the 8 within the PUMA's limits


# ------------------------------------------------------------------------------------------------ traj
def test_a_circle_prints_no_negative_zero(capsys):
    out = ok(capsys, "traj", "--robot", ARM4, "--circle", "--center", 0.3, 0, 0.08, "--radius", 0.05, "--normal",
             0, 0, 1, "--pitch", -90, "--duration", 3)
    assert "-0.0000" not in out
    assert "hand from (0.3500, 0.0000, 0.0800) to (0.3500, 0.0000, 0.0800) m" in out


def test_pitch_on_a_5_axis_line_says_to_give_the_orientation(capsys, tmp_path):
    five = kd.Robot([kd.Link(d=0.12), kd.Link(alpha=math.pi / 2), kd.Link(a=0.2), kd.Link(a=0.18),
                     kd.Link(alpha=math.pi / 2, a=0.04)], tool=kd.Frame.from_xyz_rpy((0, 0, 0.08)), name="five")
    assert kd.planning.branch.pitch_arm(five)
    path = tmp_path / "five.toml"
    kd.save_robot(five, path)
    err = fails(capsys, "traj", "--robot", path, "--line", 0.25, 0.05, 0.1, 0.2, -0.1, 0.1, "--pitch", -1.5)
    assert err.startswith("--line on this 5-joint arm holds the whole tool orientation, not a pitch alone "
                          "(--pitch is for 4-axis arms): give --rpy ROLL PITCH YAW instead")


def test_rpy_on_a_joint_motion_plans_between_the_two_poses(capsys):
    """--rpy beside --from/--to (it used to say to solve each pose with ik and give --from-q/--to-q): a joint
    motion between the two tool poses, the end keeping --rpy's orientation (no --to-rpy)."""
    from kinedyn.transforms import homogeneous, rpy_to_matrix

    argv = ("traj", "--robot", "ur5e", "--from", 0.4, 0.2, 0.5, "--to", 0.3, -0.3, 0.4, "--rpy", 180, 0, 90, "--deg")
    out = ok(capsys, *argv)
    assert "IK at the start (0.4000, 0.2000, 0.5000) m, rpy (180.0000, 0.0000, 90.0000) deg: chosen branch" in out
    assert "IK at the end (0.3000, -0.3000, 0.4000) m, rpy (180.0000, 0.0000, 90.0000) deg: chosen branch" in out
    q = np.array(json.loads(ok(capsys, *argv, "--json"))["q"])
    R = rpy_to_matrix(np.radians([180, 0, 90]))
    np.testing.assert_allclose(kd.fk(kd.ur5e(), q[[0, -1]]),
                               [homogeneous(R, (0.4, 0.2, 0.5)), homogeneous(R, (0.3, -0.3, 0.4))], atol=1e-9)


# ------------------------------------------------------------------------------------------------ simulate
def test_simulate_prints_joint_values_with_fixed_decimals(capsys):
    argv = ("simulate", "--robot", "ur5e", "--q0", 0, -90, 90, 0, 90, 0, "--deg", "--duration", 0.2,
            "--controller", "pd", "--target", 10, -80, 80, 0, 90, 0)
    out = ok(capsys, *argv)
    res = kd.simulate(kd.ur5e(), np.radians([0, -90, 90, 0, 90, 0]), duration=0.2, dt=0.01,
                      controller=kd.dynamics.PD(50.0, 10.0, np.radians([10, -80, 80, 0, 90, 0])))
    line = next(x for x in out.splitlines() if x.strip().startswith("q(T)"))
    cells = line.split("= (", 1)[1].split(")")[0].split(",")
    shown = [float(v) for v in cells]
    assert line.endswith(") deg") and all(re.fullmatch(r"-?\d+\.\d{4}", v.strip()) for v in cells), line
    assert shown == pytest.approx(np.degrees(res.q[-1]), abs=5e-5)
    assert "e-0" not in line and "-0.0000" not in out


def test_a_track_file_without_rows_is_one_line(capsys, tmp_path):
    empty = tmp_path / "e.csv"
    empty.write_text("t,q1,q2,q3\n")
    assert fails(capsys, "simulate", "--q0", 0, 0, 0, "--duration", 1, "--controller", "computed-torque", "--track",
                 empty) == f"{empty}: needs at least 2 rows of 4 numbers"
    other = tmp_path / "j.json"
    other.write_text("{}\n")
    assert "needs columns t, q1, q2, q3" in fails(capsys, "simulate", "--q0", 0, 0, 0, "--duration", 1,
                                                  "--controller", "computed-torque", "--track", other)


# ------------------------------------------------------------------------------------------------ size
def test_size_prints_a_joint_that_does_not_move_as_zero(capsys, tmp_path):
    """The UR5e study init-study writes: its wrist joint 5 stays put (speed 1e-17 rad/s of rounding) and
    gravity does not load it; the needs print 0 and the margins inf, the JSON keeps the computed values."""
    study = tmp_path / "ur.toml"
    ok(capsys, "init-study", study, "--robot", "ur5e")
    out = ok(capsys, "size", study, "--catalog", "example")
    data = json.loads(ok(capsys, "size", study, "--catalog", "example", "--json"))
    req = data["requirements"]
    assert abs(req["peak_speed"][4]) < 1e-12 < req["peak_speed"][5]  # the case is real
    row = next(x.split() for x in out.split("What each joint needs")[1].splitlines() if x.split()[:1] == ["5"])
    assert row[5:8] == ["0", "0", "0"]
    block = out.split("Joint 5:")[1].split("\n\n")[0]
    speed = next(x for x in block.splitlines() if x.strip().startswith("speed"))
    assert speed.split()[1:5] == ["0", "rad/s", "(0", "rpm)"] and speed.split()[-1] == "inf"
    best = data["joints"][4]["best"]
    hold = next(x for x in block.splitlines() if x.strip().startswith("holding"))
    assert abs(best["holding_torque"]) < 1e-12 and hold.split()[1] == "0" and hold.split()[-1] == "inf"
    rms = next(x for x in block.splitlines() if x.strip().startswith("RMS torque"))
    assert rms.split()[2] == f"{best['rms_torque']:.4g}" and float(rms.split()[-1]) == pytest.approx(
        best["margins"]["rms"], rel=5e-3)


# ------------------------------------------------------------------------------------------------ torques
@pytest.mark.parametrize("robot, argv, unit", [
    (None, [], "N m"),
    (str(Path(__file__).parent / "data" / "gantry_xyz.urdf"), ["--from-q", 0, 0, 0, 0, "--to-q", 0.1, 0.1, 0.1, 0.1],
     "N m, N for prismatic joints"),
])
def test_the_torque_table_over_time_says_its_unit(capsys, robot, argv, unit):
    out = ok(capsys, "torques", *(["--robot", robot] if robot else []), *argv)
    assert f"tau(t) = M q'' + C q' + g ({unit}; every 0.1 s; --csv for all samples):" in out


def test_a_joint_that_does_not_move_has_no_peak_time(capsys):
    out = ok(capsys, "traj", "--robot", "ur5e", "--from-q", 0, -90, 90, 0, 90, 0, "--to-q", 60, -90, 90, 0, 90, 0,
             "--deg")
    rows = [x.split() for x in out.split("with the time they occur)")[1].splitlines()[2:8]]
    # joint 1: a cubic over 60 deg in 1 s peaks at 1.5 * 60 deg/s at t = 0.5 s and 6 * 60 deg/s^2 at the start
    assert rows[0] == ["1", "90.0000", "0.500", "360.0000", "0.000"]
    assert all(r[1:] == ["0.0000", "-", "0.0000", "-"] for r in rows[1:]), rows


def test_a_target_without_a_controller_says_which_to_give(capsys):
    err = fails(capsys, "simulate", "--q0", 0, 0, 0, "--duration", 1, "--target", 0, 0.5, 0.5)
    assert err == ("--target/--track/--kp/--kd do not apply to --controller zero (the default): give --controller pd "
                   "(to --target or along --track) or computed-torque (along --track)")


def test_a_trapezoid_too_short_for_its_limits_is_said_as_typed(capsys):
    """--duration shorter than --vmax and --amax allow: the error names the options and gives their values
    in the unit typed (a degree arm's 90 deg/s, not 1.5708), and the library's own error stays SI."""
    from kinedyn.trajectory import trapezoidal

    err = fails(capsys, "traj", "--robot", ARM4, "--from-q", 0, 0, 0, 0, "--to-q", 90, 0, 0, 0, "--profile",
                "trapezoidal", "--duration", 0.5, "--vmax", 90, "--amax", 90)
    assert err == ("joint 1 cannot move 90 deg in 0.5 s with --vmax 90 deg/s and --amax 90 deg/s^2: needs at "
                   "least 2 s")
    err = fails(capsys, "traj", "--from-q", 0, 0, 0, "--to-q", 1, 1, 1, "--profile", "trapezoidal", "--duration",
                0.5, "--vmax", 1, "--amax", 1, "--rad")
    assert err == "joint 1 cannot move 1 rad in 0.5 s with --vmax 1 rad/s and --amax 1 rad/s^2: needs at least 2 s"
    with pytest.raises(kd.InputError, match=r"^joint 2 cannot move 1 in 0.5 s with vmax = 1 and amax = 1: needs "
                                            r"at least 2 s$"):
        trapezoidal([0, 0], [0, 1], duration=0.5, vmax=1, amax=1)
