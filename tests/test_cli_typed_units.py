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
@pytest.mark.parametrize("robot, extra", [(ARM4, ()), ("ur5e", ("--deg",)), ("rrr", ("--deg",))])
def test_a_degree_study_reads_back_to_the_radian_one(tmp_path, capsys, robot, extra):
    """init-study on a degree robot file (or with --deg) writes angle_unit = "deg" and degree values, without
    float noise (60.0, not 59.99999999999999), and the study loads to the same radians as the one written in
    radians, and plans the same motion."""
    deg, rad = tmp_path / "deg.toml", tmp_path / "rad.toml"
    out = ok(capsys, "init-study", deg, "--robot", robot, *extra)
    assert "angles in degrees" in out
    ok(capsys, "init-study", rad, "--robot", robot, "--rad")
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
