"""The command line speaks in the unit the user typed: a study written for a degree robot file is in degrees
and reads back to the same radians; messages about a motion give its values in the unit of the command."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from cli_run import cli, ok

from kinedyn.io.study import load_study
from kinedyn.io.study_template import degrees_text
from kinedyn.planning import plan_study

ARM4 = str(Path(__file__).parent / "data" / "engineer_arm.toml")  # angle_unit = "deg"


def fails(capsys, *argv, code=2):
    got, out, err = cli(capsys, *argv)
    assert got == code and out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, (got, out, err)
    return err.removeprefix("kinedyn: error: ").rstrip("\n")


def _same_values(a, b):
    """Two studies' motions and points equal, floats to 1e-12 (degrees read back to radians)."""
    if isinstance(a, (tuple, list)):
        assert isinstance(b, (tuple, list)) and len(a) == len(b), (a, b)
        for x, y in zip(a, b, strict=True):
            _same_values(x, y)
    elif dataclasses.is_dataclass(a):
        _same_values(dataclasses.astuple(a), dataclasses.astuple(b))
    elif isinstance(a, float):
        assert b == pytest.approx(a, rel=0, abs=1e-12)
    else:
        assert a == b


# --------------------------------------------------------------------------------------------- init-study
@pytest.mark.parametrize("robot, extra", [(ARM4, ()), ("ur5e", ("--deg",)), ("rrr", ("--deg",)),
                                          (str(Path(__file__).parent / "data" / "ur5e.urdf"),
                                           ("--tip", "wrist_3_link", "--deg"))])
def test_a_degree_study_reads_back_to_the_radian_one(tmp_path, capsys, robot, extra):
    """init-study on a degree robot file (or with --deg) writes angle_unit = "deg" and degree values, without
    float noise (60.0, not 59.99999999999999), and the study loads to the same radians as the one written in
    radians, and plans the same motion."""
    deg, rad = tmp_path / "deg.toml", tmp_path / "rad.toml"
    out = ok(capsys, "init-study", deg, "--robot", robot, *extra)
    assert "angles in degrees" in out
    ok(capsys, "init-study", rad, "--robot", robot, *(x for x in extra if x != "--deg"), "--rad")
    text = deg.read_text()
    assert 'angle_unit = "deg"' in text and "Units are m, deg, s, kg." in text
    st_rad = load_study(rad)
    n = st_rad.robot.dof
    assert f"sweep_to = [{', '.join(['60.0'] * n)}]   # 60 deg each" in text
    assert 'angle_unit = "rad"' in rad.read_text() and "sweep_to = [1.0471975511965976" in rad.read_text()
    assert "99999" not in text and "00000001" not in text
    st_deg = load_study(deg)
    assert st_deg.angle_unit == "deg" and st_rad.angle_unit == "rad"
    assert st_deg.sweep_to == st_rad.sweep_to == pytest.approx((math.pi / 3,) * n, rel=0, abs=0)
    _same_values(st_deg.ik_points, st_rad.ik_points)
    _same_values(st_deg.ik_rpy, st_rad.ik_rpy)
    _same_values(st_deg.motions, st_rad.motions)
    if st_rad.ik_rpy is not None:  # the rpy written in degrees are the radian ones exactly
        assert st_deg.ik_rpy == st_rad.ik_rpy
        assert "rpy = [[180.0, 0.0, " in text
    (p_deg,), (p_rad,) = plan_study(st_deg), plan_study(st_rad)
    ts = np.linspace(0.0, p_rad.duration, 7)
    np.testing.assert_allclose(p_deg.trajectory.sample(ts)[0], p_rad.trajectory.sample(ts)[0], rtol=0, atol=1e-9)


def test_a_degree_robot_files_study_says_its_own_unit_unless_told(tmp_path, capsys):
    """The robot file's unit is the default; --rad writes radians for it; --deg/--rad without --robot (the
    report's study, in radians) is refused with one line and nothing written."""
    ok(capsys, "init-study", tmp_path / "a.toml", "--robot", ARM4)
    assert 'angle_unit = "deg"' in (tmp_path / "a.toml").read_text()
    ok(capsys, "init-study", tmp_path / "b.toml", "--robot", "ur5e")
    assert 'angle_unit = "rad"' in (tmp_path / "b.toml").read_text()
    err = fails(capsys, "init-study", tmp_path / "c.toml", "--deg")
    assert err == "--deg/--rad choose the unit of a study of --robot's arm; the report's study is in rad"
    assert not (tmp_path / "c.toml").exists()


@pytest.mark.parametrize("x", [0.0, math.pi, -math.pi / 2, math.pi / 3, 1e-3, -2.8623399732707004, 0.7663140551,
                               1.2345678901234567])
def test_degrees_text_reads_back_exactly_and_short(x):
    text = degrees_text(x)
    assert math.radians(float(text)) == pytest.approx(x, rel=1e-15, abs=0)
    assert len(text) <= len(repr(math.degrees(x) + 0.0))


def test_degrees_text_rounds_what_can_be_rounded():
    assert [degrees_text(v) for v in (math.pi / 3, math.pi, -math.pi / 2, -2.8623399732707004, 0.0, -0.0)] == \
        ["60.0", "180.0", "-90.0", "-164.0", "0.0", "0.0"]


# ------------------------------------------------------------------------------------------------ size
def test_the_largest_payload_is_said_to_be_on_top_of_the_robots_own(tmp_path, capsys):
    """A robot file with a 0.5 kg payload: size's line says the mass found is added to it, and its total; the
    JSON's mass is the added mass with the robot's own beside it. An arm without one says it carries none."""
    import json

    import kinedyn as kd

    study = tmp_path / "s.toml"
    ok(capsys, "init-study", study, "--robot", ARM4)
    assert kd.load_robot(ARM4).payload.mass == 0.5
    args = ("size", study, "--catalog", "example", "--payload", "0:2:0.25")
    data = json.loads(ok(capsys, *args, "--json"))["payload"]
    assert data["added_to"] == 0.5 and 0 < data["mass"] < 2
    out = ok(capsys, *args).splitlines()
    k = next(i for i, x in enumerate(out) if x.startswith("Largest payload"))
    m = data["mass"]
    assert out[k] == ("Largest payload added (point mass at the tool, on top of the robot's own 0.5 kg payload; "
                      f"checked 0 to 2 kg more in steps of 0.25 kg): {m:.4g} kg more ({0.5 + m:.4g} kg in all)")
    assert out[k + 1].startswith("  per joint, added: joint 1 ")
    data = json.loads(ok(capsys, "size", "--catalog", "example", "--payload", "0:1:0.25", "--json"))["payload"]
    assert data["added_to"] == 0.0
    line = next(x for x in ok(capsys, "size", "--catalog", "example", "--payload", "0:1:0.25").splitlines()
                if x.startswith("Largest payload"))
    assert line == ("Largest payload (point mass at the tool; the robot carries none of its own; checked 0 to 1 kg in "
                    f"steps of 0.25 kg): {data['mass']:.4g} kg")


# ------------------------------------------------------------------------------------------ too short
@pytest.mark.parametrize("command", ["traj", "torques"])
@pytest.mark.parametrize("limits, need, ok_at", [
    (("--vmax", 90), "needs more than 1 s, or --vmax > 180 deg/s", 1.01),  # 90 deg at 90 deg/s: 1 s, strictly more
    (("--amax", 90), "needs at least 2 s", 2.0),  # bang-bang: 2 sqrt(90 / 90) s
    (("--vmax", 90, "--amax", 90), "needs at least 2 s", 2.0),  # 90 / 90 + 90 / 90 s
])
def test_a_duration_too_short_for_one_limit_is_said_as_typed(capsys, command, limits, need, ok_at):
    """A degree arm's --duration shorter than --vmax or --amax alone allow: named as the option, in deg/s, with
    the shortest duration, and that duration (or just over it) works."""
    base = (command, "--robot", ARM4, "--from-q", 0, 0, 0, 0, "--to-q", 90, 0, 0, 0, "--profile", "trapezoidal")
    err = fails(capsys, *base, "--duration", 0.5, *limits)
    given = " and ".join(f"{k} 90 {u}" for k, u in (("--vmax", "deg/s"), ("--amax", "deg/s^2")) if k in limits)
    assert err == f"joint 1 cannot move 90 deg in 0.5 s with {given}: {need}"
    ok(capsys, *base, "--duration", ok_at, *limits)


def test_a_duration_too_short_in_radians_and_the_librarys_own_words(capsys):
    err = fails(capsys, "traj", "--from-q", 0, 0, 0, "--to-q", 0, 1, 0, "--profile", "trapezoidal", "--duration",
                0.5, "--vmax", 1, "--rad")
    assert err == "joint 2 cannot move 1 rad in 0.5 s with --vmax 1 rad/s: needs more than 1 s, or --vmax > 2 rad/s"
    from kinedyn.errors import InputError
    from kinedyn.trajectory import trapezoidal

    with pytest.raises(InputError, match=r"^joint 2 cannot move 1 in 0.5 s with vmax = 1: needs more than 1 s, or "
                                         r"vmax > 2$"):
        trapezoidal([0, 0], [0, 1], duration=0.5, vmax=1)
    with pytest.raises(InputError, match=r"^joint 1 cannot move 4 in 1 s with amax = 4: needs at least 2 s$"):
        trapezoidal([0], [4], duration=1, amax=4)


# ------------------------------------------------------------------------------------------ --rpy echo
@pytest.mark.parametrize("typed, unit, held, end", [
    (("3.1416", "0", "0"), "--rad", "(3.1416, 0, 0) rad", None),  # past pi: echoed, not wrapped to -3.1416
    (("180", "0", "90"), "--deg", "(180, 0, 90) deg", None),
    (("-180", "0", "90"), "--deg", "(-180, 0, 90) deg", None),  # as typed, whichever half turn
    (("180", "0", "90"), "--deg", "(180, 0, 90) deg", ("180", "0", "60")),
])
def test_traj_echoes_the_rpy_typed(capsys, typed, unit, held, end):
    """traj --line --rpy prints the orientation as typed (like ik), and the path does hold it: the tool
    orientation at both ends equals rpy_to_matrix of the typed angles."""
    import json

    import kinedyn as kd
    from kinedyn.transforms import rpy_to_matrix

    argv = ["traj", "--robot", "ur5e", "--line", -0.49, -0.13, 0.49, -0.4, -0.2, 0.4, "--rpy", *typed, unit]
    if end:
        argv += ["--to-rpy", *end]
    out = ok(capsys, *argv)
    line = next(x for x in out.splitlines() if x.startswith("tool orientation"))
    if end is None:
        assert line == f"tool orientation held at roll, pitch, yaw = {held}"
    else:
        assert line.startswith(f"tool orientation from roll, pitch, yaw = {held.removesuffix(' deg')} to "
                               "(180, 0, 60) deg: turned by 30 deg about the fixed world axis (0.0000, 0.0000, "
                               "-1.0000)")
    q = np.asarray(json.loads(ok(capsys, *argv, "--json"))["q"])
    conv = (lambda v: np.radians([float(x) for x in v])) if unit == "--deg" else (lambda v: [float(x) for x in v])
    for T, rpy in ((kd.fk(kd.ur5e(), q[0]), typed), (kd.fk(kd.ur5e(), q[-1]), end or typed)):
        np.testing.assert_allclose(T[:3, :3], rpy_to_matrix(conv(rpy)), atol=1e-9)


def test_traj_from_q_prints_the_start_orientation_as_fk_does(capsys):
    """A line from --from-q takes its start orientation from q (no --rpy typed): printed as computed, rounded,
    a half turn as +180 (fk's roll 180 here), without -0."""
    out = ok(capsys, "traj", "--robot", "ur5e", "--line", "--from-q", 0, -90, 90, -90, -90, 0, "--deg", "--to",
             -0.4, -0.2, 0.4, "--to-rpy", 180, 0, 60)
    line = next(x for x in out.splitlines() if x.startswith("tool orientation"))
    assert line.startswith("tool orientation from roll, pitch, yaw = (180, 0, 90) to (180, 0, 60) deg: turned by "
                           "30 deg")
    fk = ok(capsys, "fk", 0, -90, 90, -90, -90, 0, "--robot", "ur5e", "--deg")
    assert "roll = 180.000000  pitch = 0.000000  yaw = 90.000000" in fk


# ------------------------------------------------------------------------------------- line messages
def _narrow(tmp_path):
    """The degree 4-axis arm with every joint limited to +-100 deg."""
    path = tmp_path / "narrow.toml"
    path.write_text(Path(ARM4).read_text().replace("limits = [-180, 180]", "limits = [-100, 100]"))
    return str(path)


def test_a_line_leaving_joint_limits_is_said_in_degrees_on_a_degree_arm(tmp_path, capsys):
    """The limits and the joint value in the unit typed (deg by the robot file, rad with --rad); each branch's
    own joint and value (not one branch's said to be every branch's); the values are the IK's at the start."""
    import json

    arm = _narrow(tmp_path)
    line = ("traj", "--robot", arm, "--line", 0.3, 0.1, 0.1, 0.3, -0.1, 0.5)
    code, out, _ = cli(capsys, "ik", 0.3, 0.1, 0.1, "--pitch", -90, "--robot", arm, "--json")  # none within limits
    sols = json.loads(out)["solutions"]
    assert code == 1 and not any(s["valid"] for s in sols)
    q = {s["branch"]: np.degrees(s["q"]) for s in sols}
    assert q["front-up"][2] == pytest.approx(-109.471, abs=5e-4)
    assert q["back-up"][0] == pytest.approx(-161.565, abs=5e-4)
    err = fails(capsys, *line, "--pitch", -90, "--branch", "front-up", code=1)
    assert err == ("the line leaves joint 3's limits [-100, 100] deg on branch front-up at t = 0 s, at p = (0.3, 0.1, "
                   "0.1) (q3 = -109.471 deg)")
    err = fails(capsys, *line, "--pitch", -math.pi / 2, "--branch", "front-up", "--rad", code=1)
    assert err == ("the line leaves joint 3's limits [-1.74533, 1.74533] rad on branch front-up at t = 0 s, at p = "
                   "(0.3, 0.1, 0.1) (q3 = -1.91063 rad)")
    err = fails(capsys, *line, "--pitch", -90, code=1)
    assert err == ("no IK branch can follow the whole path: front-up: the line leaves joint 3's limits [-100, 100] "
                   "deg at t = 0 s, at p = (0.3, 0.1, 0.1) (q3 = -109.471 deg); front-down: the line leaves joint 3's "
                   "limits [-100, 100] deg at t = 0 s, at p = (0.3, 0.1, 0.1) (q3 = 109.471 deg); back-up, back-down: "
                   "the line leaves joint 1's limits [-100, 100] deg at t = 0 s, at p = (0.3, 0.1, 0.1) (q1 = -161.565 "
                   "deg)")
    assert fails(capsys, "torques", *line[1:], "--pitch", -90, code=1) == err


def test_a_path_error_keeps_its_joint_values_in_si_and_pickles():
    import pickle

    import kinedyn as kd
    from kinedyn.trajectory import PathError, cartesian_line

    robot = kd.load_robot(ARM4).replace(links=tuple(
        lk.replace(limits=(-math.radians(100), math.radians(100))) for lk in kd.load_robot(ARM4).links))
    with pytest.raises(PathError) as info:
        cartesian_line(robot, [0.3, 0.1, 0.1], [0.3, -0.1, 0.5], 1.0, branch="front-up", pitch=-math.pi / 2)
    exc = info.value
    assert str(exc) == ("the line leaves joint 3's limits [-1.74533, 1.74533] rad on branch front-up at t = 0 s, at "
                        "p = (0.3, 0.1, 0.1) (q3 = -1.91063 rad)")
    assert exc.values[0].value == pytest.approx((-math.radians(100), math.radians(100)), abs=1e-15)
    assert str(exc.shown(True)).endswith("(q3 = -109.471 deg)") and str(exc.shown(True).shown(False)) == str(exc)
    back = pickle.loads(pickle.dumps(exc))
    assert str(back) == str(exc) and str(back.shown(True)) == str(exc.shown(True)) and back.time == exc.time == 0.0


def test_a_near_waist_warning_gives_the_joint_speed_in_the_unit_typed(capsys):
    """A cubic 0.6 m line in 1 s peaks at 0.9 m/s halfway, 1 mm from the waist axis: |q1'| = v / d = 900 rad/s,
    51570 deg/s (4 digits, no exponent) on the degree arm."""
    line = ("--robot", ARM4, "--line", 0.3, 0.001, 0.2, -0.3, 0.001, 0.2)
    for command in ("traj", "torques"):
        code, _, err = cli(capsys, command, *line, "--pitch", -90)
        assert code == 0 and "|q1'| reaches 51570 deg/s, 156 x the path's mean joint speed" in err, err
        assert "p = (0, 0.001, 0.2)" in err
    code, _, err = cli(capsys, "traj", *line, "--pitch", -math.pi / 2, "--rad")
    assert code == 0 and "|q1'| reaches 900 rad/s, 156 x" in err, err
    assert math.degrees(900) == pytest.approx(51566, abs=1)


@pytest.mark.parametrize("line, words", [
    ((0.3, 0, 0.3, 0, 0, 0.3), "ends on the waist axis (joint 1's axis), a singularity where q1 is undetermined: "
                               "closest at t = 1 s of 1 s, at p = (0, 0, 0.3)"),
    ((0, 0, 0.3, 0.3, 0, 0.3), "starts on the waist axis (joint 1's axis), a singularity where q1 is undetermined: "
                               "closest at t = 0 s of 1 s, at p = (0, 0, 0.3)"),
])
def test_a_line_that_ends_on_the_waist_axis_says_so(capsys, line, words):
    """It used to end in an IndexError traceback (the singularity check read past the last sample)."""
    err = fails(capsys, "traj", "--robot", ARM4, "--line", *line, "--pitch", -90, code=1)
    assert err == f"the line {words}; plan the path further from the axis"


def test_positions_in_messages_have_no_float_noise():
    from kinedyn.trajectory.cartesian.errors import _fmt

    assert _fmt([5.551115123125783e-17, -1e-13, 0.30000000000000004]) == "(0, 0, 0.3)"
    assert _fmt([0.647723456, -7.0710678e-7, 12.5]) == "(0.647723, -7.07107e-07, 12.5)"


# -------------------------------------------------------------------------------- the rest of the walk
def test_fk_prints_a_half_turn_as_plus_180_not_the_noise_of_minus_180(capsys):
    """The KR 6-like URDF at (0, -90, 90, 0, 90, 0) deg turns its tool half round about z: matrix_to_rpy gives
    yaw -pi by rounding noise; fk prints +180 (angles in (-180, 180]), and that rpy is the pose."""
    import json

    import kinedyn as kd
    from kinedyn.transforms import rpy_to_matrix

    urdf = str(Path(__file__).parent / "data" / "kuka_kr6_like.urdf")
    q = (0, -90, 90, 0, 90, 0)
    out = ok(capsys, "fk", *q, "--deg", "--robot", urdf)
    assert "tool rpy (deg):     roll = 180.000000  pitch = 0.000000  yaw = 180.000000 " in out
    rad = ok(capsys, "fk", *np.radians(q), "--robot", urdf)
    assert "roll = 3.141593  pitch = 0.000000  yaw = 3.141593 " in rad
    T = kd.fk(kd.load_robot(urdf), np.radians(q))
    np.testing.assert_allclose(T[:3, :3], rpy_to_matrix([math.pi, 0, math.pi]), atol=1e-12)
    assert json.loads(ok(capsys, "fk", *q, "--deg", "--robot", urdf, "--json"))["rpy"][2] == pytest.approx(
        -math.pi, abs=1e-12)  # the JSON keeps the library's value


def test_analyze_echoes_the_studys_rpy(tmp_path, capsys):
    """A degree study of the UR5e: analyze's IK line gives the study's rpy as written (180, 0, -164)."""
    study = tmp_path / "u.toml"
    ok(capsys, "init-study", study, "--robot", "ur5e", "--deg")
    text = study.read_text()
    assert "rpy = [[180.0, 0.0, -164.0], [180.0, 0.0, -134.0]]" in text
    out = ok(capsys, "analyze", study, "-o", tmp_path / "out", "--no-animation")
    assert "  tool at (-0.568, -0.163, 0.197) m, rpy (180, 0, -164) deg" in out.splitlines()


def test_dynamics_names_the_inertia_model_per_link_in_link_order(capsys):
    """The 4-axis arm's cylinders of radius 0.04, 0.02, 0.015, 0.01 m (links 1 to 4): said with their links, not
    sorted as text (which read 0.01 first); one model for every link is said once."""
    import kinedyn as kd

    out = ok(capsys, "dynamics", "--robot", ARM4, "--q", 0, 45, -90, 0, "--qd", 10, 0, 0, 0)
    assert "inertia model: cylinder r=0.04 (link 1), cylinder r=0.02 (link 2), cylinder r=0.015 (link 3), " \
           "cylinder r=0.01 (link 4); payload 0.5 kg" in out
    assert [lk.inertial.radius for lk in kd.load_robot(ARM4).links] == [0.04, 0.02, 0.015, 0.01]
    assert "(inertia model: tensor)" in ok(capsys, "dynamics", "--q", 0, 0, 0, 0, 0, 0, "--robot", "ur5e")


def test_torques_say_their_unit_and_keep_their_columns(capsys):
    out = ok(capsys, "torques", "--robot", ARM4, "--from", 0.35, 0.1, 0.05, "--to", 0.3, -0.15, 0.05, "--pitch", -90,
             "--duration", 2).splitlines()
    assert any(x.endswith("(they add up to tau; N m):") for x in out)
    k = next(i for i, x in enumerate(out) if x.startswith("tau(t) = "))
    end = 6 + 12 * 4  # t, then four columns of 1 + 11 characters: each value ends at its column's right edge
    for r in out[k + 1:k + 23]:
        assert r[end - 1] != " " and r[end:end + 3] == "   ", r
        assert all(r[c] != " " and r[c + 1] == " " for c in range(6 + 11, end - 1, 12)), r


def test_a_line_from_q_outside_the_limits_is_said_in_the_unit_typed(tmp_path, capsys):
    """--line --from-q past a joint limit: exit 2, the limits and the value in deg on the degree arm (the library's
    own words are rad), nothing written."""
    arm = _narrow(tmp_path)
    out = tmp_path / "x.csv"
    err = fails(capsys, "traj", "--robot", arm, "--line", "--from-q", 150, 0, 0, 0, "--to", 0.3, 0, 0.3, "--pitch", -90,
                "--csv", out)
    assert err == "--from-q is outside joint 1's limits [-100, 100] deg: q1 = 150 deg" and not out.exists()
    err = fails(capsys, "traj", "--robot", arm, "--line", "--from-q", 0, 0, 2, 0, "--to", 0.3, 0, 0.3, "--pitch",
                -1.5, "--rad")
    assert err == "--from-q is outside joint 3's limits [-1.74533, 1.74533] rad: q3 = 2 rad"


def test_a_motion_between_tool_poses_echoes_the_rpy_typed(capsys):
    """traj and torques between two tool poses (--from --rpy --to --to-rpy): the rpy as typed, 3.1416 not the
    -3.1416 (-3.142) the IK's matrix gives back; and the motion's ends are those poses."""
    import json

    import kinedyn as kd
    from kinedyn.transforms import rpy_to_matrix

    argv = ("--robot", "ur5e", "--from", -0.49, -0.13, 0.49, "--rpy", 3.1416, 0, 1.5708, "--to", -0.4, -0.2, 0.4,
            "--to-rpy", 3.1416, 0, 1)
    out = ok(capsys, "traj", *argv).splitlines()
    assert any(x.startswith("IK at the start (-0.4900, -0.1300, 0.4900) m, rpy (3.1416, 0.0000, 1.5708) rad: ")
               for x in out), out
    assert any(x.startswith("IK at the end (-0.4000, -0.2000, 0.4000) m, rpy (3.1416, 0.0000, 1.0000) rad: ")
               for x in out), out
    line = next(x for x in ok(capsys, "torques", *argv).splitlines() if x.startswith("  hand from"))
    assert "m, tool rpy (3.142, 0, 1.571) to (3.142, 0, 1) rad, IK branch " in line  # typed, 4 digits
    q = np.asarray(json.loads(ok(capsys, "traj", *argv, "--json"))["q"])
    for T, rpy in ((kd.fk(kd.ur5e(), q[0]), (3.1416, 0, 1.5708)), (kd.fk(kd.ur5e(), q[-1]), (3.1416, 0, 1))):
        np.testing.assert_allclose(T[:3, :3], rpy_to_matrix(rpy), atol=1e-9)
