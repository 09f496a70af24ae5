"""Joint limits on joint-space motions, as a user meets them: an end or a via point given as joint values
past its joint's limits is refused as bad input (exit 2, one line naming the option or key, the joint, the value
and the limits in the unit typed), at every entry point (``traj``/``torques`` --from-q/--to-q/--via-q, a study's
from_q/to_q/points_q, ``kd.plan``); a spline whose points are within the limits but whose curve between them is
not is refused as infeasible (exit 1), the same way. A single rest-to-rest segment never leaves the box of its
ends, so it is never refused for that."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.planning import JointLimitError, PlanError
from kinedyn.planning.joint_space import joint_extremes
from kinedyn.trajectory import PathError

DATA = Path(__file__).resolve().parent / "data"
PUMA = kd.load_robot("puma560")


def fails(capsys, code, *argv):
    """Run the CLI; it must exit ``code`` with one error line, no traceback; returns the line without the prefix."""
    assert main([str(a) for a in argv]) == code
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("kinedyn: error: ") and "Traceback" not in err, err
    return lines[0][len("kinedyn: error: "):]


@pytest.fixture
def arm(tmp_path):
    """The 4-axis desktop arm written in degrees (limits [-180, 180] deg on every joint)."""
    path = tmp_path / "arm_deg.toml"
    shutil.copy(DATA / "engineer_arm.toml", path)
    return path


# ------------------------------------------------------------------------------------------------- the ends
@pytest.mark.parametrize("command", ["traj", "torques"])
def test_to_q_past_a_limit_is_refused_in_the_unit_typed(capsys, tmp_path, arm, command):
    out = tmp_path / "x.csv"
    err = fails(capsys, 2, command, "--robot", arm, "--from-q", 0, 30, -60, 0, "--to-q", 0, 30, -60, 200,
                "--csv", out)
    assert err == ("--to-q is outside joint 4's limits [-180, 180] deg: q4 = 200 deg "
                   "(-160 deg, the same angle 1 turn less, is within them)")
    assert not out.exists()


def test_from_q_past_a_limit_on_a_radian_arm_and_in_degrees(capsys):
    err = fails(capsys, 2, "traj", "--robot", "puma560", "--from-q", 0, 0, 0, 0, 1.9, 0, "--to-q", 0, 0, 0, 0, 0, 0)
    assert err == "--from-q is outside joint 5's limits [-1.74533, 1.74533] rad: q5 = 1.9 rad"
    err = fails(capsys, 2, "traj", "--robot", "puma560", "--from-q", 0, 0, 0, 0, 0, 0, "--to-q", 400, 0, 0, 0, 0, 0,
                "--deg")
    assert err == ("--to-q is outside joint 1's limits [-160, 160] deg: q1 = 400 deg "
                   "(40 deg, the same angle 1 turn less, is within them)")


def test_a_limit_itself_is_within(capsys, arm):
    code = main(["traj", "--robot", str(arm), "--from-q", "0", "30", "-60", "-180", "--to-q", "0", "30", "-60", "180"])
    assert code == 0, capsys.readouterr().err


def test_via_q_past_a_limit_names_which(capsys, arm):
    err = fails(capsys, 2, "traj", "--robot", arm, "--from-q", 0, 30, -60, 0, "--via-q", 0, 30, -60, 90,
                "--via-q", -185, 30, -60, 90, "--to-q", 0, 30, -60, 0)
    assert err == ("--via-q of via point 2 is outside joint 1's limits [-180, 180] deg: q1 = -185 deg "
                   "(175 deg, the same angle 1 turn more, is within them)")


def test_the_library_refuses_with_the_values_in_si():
    with pytest.raises(JointLimitError) as info:
        kd.plan(PUMA, start_q=np.zeros(6), end_q=[0, 0, 0, 0, 2.0, 0])
    e = info.value
    assert isinstance(e, PlanError) and isinstance(e, kd.InputError)
    assert (e.key, e.joint, e.value, e.revolute) == ("end_q", 4, 2.0, True)
    assert e.limits == pytest.approx(tuple(PUMA.joint_limits[4]))
    assert str(e) == "end_q is outside joint 5's limits [-1.74533, 1.74533] rad: q5 = 2 rad"
    assert e.text(True, "to_q") == "to_q is outside joint 5's limits [-100, 100] deg: q5 = 114.592 deg"
    with pytest.raises(JointLimitError, match=r"q6 = 4.7 rad \(-1.58319 rad, the same angle 1 turn less, is "
                       r"within them\)$"):
        kd.plan(PUMA, start_q=np.zeros(6), end_q=[0, 0, 0, 0, 0, 4.7])
    with pytest.raises(JointLimitError, match=r"^via_q point 1 is outside joint 2's limits"):
        kd.plan(PUMA, start_q=np.zeros(6), via_q=[[0, -1, 0, 0, 0, 0]], end_q=np.zeros(6))
    with pytest.raises(JointLimitError, match=r"^start_q is outside joint 1's limits"):   # the other end a position
        kd.plan(PUMA, start=None, end=(0.5, 0.1, 0.5), start_q=[3, 0, 0, 0, 0, 0])


def test_the_error_survives_pickling():
    import pickle

    e = JointLimitError("to_q", 3, 3.5, (-math.pi, math.pi), True, None, True)
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is JointLimitError and str(back) == str(e) and "deg" in str(back)


STUDY = """\
robot = "{robot}"
[sections]
include = ["trajectory"]
[output]
formats = ["md"]
animation = false
[[motion]]
name = "{name}"
{motion}
"""


def analyze(capsys, tmp_path, code, robot, motion, name="pick"):
    study = tmp_path / "study.toml"
    study.write_text(STUDY.format(robot=robot, motion=motion, name=name))
    return fails(capsys, code, "analyze", study, "-o", tmp_path / "out").replace(f"{tmp_path}/", "")


def test_a_degree_study_s_to_q_past_a_limit(capsys, tmp_path, arm):
    err = analyze(capsys, tmp_path, 2, arm.name, 'kind = "joint"\nduration = 1.0\nfrom_q = [0, 30, -60, 0]\n'
                  'to_q = [0, 30, -60, 200]')
    assert err == ("study.toml: motion 1: pick: to_q is outside joint 4's limits [-180, 180] deg: q4 = 200 deg "
                   "(-160 deg, the same angle 1 turn less, is within them)")
    assert not (tmp_path / "out").exists()


def test_a_radian_study_s_points_q_past_a_limit(capsys, tmp_path):
    err = analyze(capsys, tmp_path, 2, "puma560", 'kind = "via"\ndurations = [1.0, 1.0]\n'
                  "points_q = [[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 2, 0], [0, 0, 0, 0, 0, 0]]")
    assert err == ("study.toml: motion 1: pick: points_q point 2 of 3 is outside joint 5's limits "
                   "[-1.74533, 1.74533] rad: q5 = 2 rad")


def test_a_degree_study_s_line_from_q_past_a_limit_is_bad_input_too(capsys, tmp_path, arm):
    """As --line --from-q is on the command line (it said start_q, in rad, and exited 1)."""
    err = analyze(capsys, tmp_path, 2, arm.name, 'kind = "line"\nduration = 1.0\nfrom_q = [0, 30, -60, 200]\n'
                  "to = [0.3, 0.1, 0.1]")
    assert err.startswith("study.toml: motion 1: pick: from_q is outside joint 4's limits [-180, 180] deg: "
                          "q4 = 200 deg")


# ------------------------------------------------------------------------------------------- in between
OVER = [[0, 30, -60, 0], [0, 30, -60, 175], [0, 30, -60, 175], [0, 30, -60, 0]]  # deg; equal segments


def test_a_spline_that_overshoots_a_limit_is_refused_at_its_peak(capsys, tmp_path, arm):
    """Through 175, 175 deg, the clamped spline of equal segments swings to 218.75 deg (5/4 of 175: its
    middle piece is the parabola through both points with the end slopes the spline gives)."""
    flat = [str(v) for p in OVER for v in p]
    argv = ["traj", "--robot", arm, "--from-q", *flat[:4], "--via-q", *flat[4:8], "--via-q", *flat[8:12],
            "--to-q", *flat[12:]]
    err = fails(capsys, 1, *argv)
    assert err == ("the cubic spline through the points leaves joint 4's limits [-180, 180] deg, though every point "
                   "is within them: q4 = 218.75 deg at t = 0.5 s (move the via points away from the limit, or time "
                   "the segments otherwise)")
    rad = [repr(math.radians(float(v))) for v in flat]
    err = fails(capsys, 1, "traj", "--robot", arm, "--rad", "--from-q", *rad[:4], "--via-q", *rad[4:8], "--via-q",
                *rad[8:12], "--to-q", *rad[12:])
    assert "leaves joint 4's limits [-3.14159, 3.14159] rad" in err and f"q4 = {math.radians(218.75):.6g} rad" in err


def test_the_spline_s_peak_is_the_sampled_one():
    robot = kd.load_robot(DATA / "engineer_arm.toml")
    q = np.radians(OVER)
    with pytest.raises(PathError) as info:
        kd.plan(robot, start_q=q[0], via_q=q[1:-1], end_q=q[-1])
    e = info.value
    assert e.reason == "leaves the joint limits" and e.time == pytest.approx(0.5)
    # the same spline without limits, sampled densely: its peak is the one reported
    free = robot.replace(links=[lk.replace(limits=(-10.0, 10.0)) for lk in robot.links])
    p = kd.plan(free, start_q=q[0], via_q=q[1:-1], end_q=q[-1])
    t = np.linspace(0, 1, 20001)
    qs = p.trajectory.sample(t)[0][:, 3]
    assert e.values[1].value == pytest.approx(qs.max(), abs=1e-9)
    assert math.degrees(qs.max()) == pytest.approx(218.75, abs=1e-9)


def test_a_degree_study_s_spline_over_a_limit(capsys, tmp_path, arm):
    err = analyze(capsys, tmp_path, 1, arm.name, 'kind = "via"\ndurations = [0.4, 0.4, 0.4]\n'
                  f"points_q = {OVER}")
    assert err == ("study.toml: motion 1: pick: the cubic spline through the points leaves joint 4's limits "
                   "[-180, 180] deg, though every point is within them: q4 = 218.75 deg at t = 0.6 s (move the via "
                   "points away from the limit, or time the segments otherwise)")


def test_a_spline_within_the_limits_is_planned(capsys, arm):
    code = main(["traj", "--robot", str(arm), "--from-q", "0", "30", "-60", "0", "--via-q", "0", "30", "-60", "170",
                 "--to-q", "0", "30", "-60", "20"])
    assert code == 0, capsys.readouterr().err


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=12, max_size=12), st.sampled_from(["cubic", "quintic"]),
       st.lists(st.floats(0.2, 2.0), min_size=3, max_size=3))
def test_joint_extremes_equal_dense_sampling(values, profile, durations):
    """The exact extremes (roots of q' per piece) against 40001 samples of the same motion."""
    pts = np.array(values).reshape(4, 3)
    rrr = kd.rrr()
    robot = rrr.replace(links=[lk.replace(limits=(-100.0, 100.0)) for lk in rrr.links])
    plan = kd.plan(robot, start_q=pts[0], via_q=pts[1:-1], end_q=pts[-1], profile=profile, durations=durations)
    low, t_low, high, t_high = joint_extremes(plan.trajectory)
    t = np.linspace(0, plan.duration, 40001)
    q = plan.trajectory.sample(t)[0]
    step = np.abs(plan.trajectory.sample(t)[1]).max() * (t[1] - t[0]) + 1e-12
    assert np.all(low <= q.min(0) + 1e-12) and np.all(low >= q.min(0) - step)
    assert np.all(high >= q.max(0) - 1e-12) and np.all(high <= q.max(0) + step)
    for i in range(3):  # the reported times give the reported values
        np.testing.assert_allclose(plan.trajectory.sample(t_low[i])[0][i], low[i], atol=1e-12)
        np.testing.assert_allclose(plan.trajectory.sample(t_high[i])[0][i], high[i], atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=12, max_size=12), st.sampled_from(["cubic", "quintic", "trapezoidal"]))
def test_one_segment_between_ends_within_the_limits_is_never_refused(values, profile):
    """Rest to rest, every profile is monotonic per joint: it stays in the box of its ends (here at the PUMA's
    limits themselves, scaled into them)."""
    lim = np.asarray(PUMA.joint_limits)
    u = (np.array(values).reshape(2, 6) + 1) / 2
    q0, q1 = lim[:, 0] + u * (lim[:, 1] - lim[:, 0])
    plan = kd.plan(PUMA, start_q=q0, end_q=q1, profile=profile)
    low, _, high, _ = joint_extremes(plan.trajectory)
    assert np.all(low >= np.minimum(q0, q1) - 1e-12) and np.all(high <= np.maximum(q0, q1) + 1e-12)


# ------------------------------------------------------------------------------ noticed in another lane
def test_a_study_line_from_q_alone_is_reported(capsys, tmp_path, arm):
    study = tmp_path / "study.toml"
    study.write_text(STUDY.format(robot=arm.name, name="from q", motion='kind = "line"\nduration = 1.0\n'
                                  'from_q = [0, 30, -60, 0]\nto = [0.2, 0.1, 0.1]'))
    assert main(["analyze", str(study), "-o", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "report.md").exists()
