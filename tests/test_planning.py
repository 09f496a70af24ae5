"""The planning layer: kinedyn.plan / plan_line / plan_circle / plan_study, the one default branch
policy, and the commands (traj, torques) and study motions that go through it."""

import dataclasses
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io.robot_write import robot_to_toml
from kinedyn.io.study import study_from_toml
from kinedyn.io.study_template import study_template
from kinedyn.planning import DEFAULT_BRANCH, PlanError, StudyError, plan_study
from kinedyn.trajectory import PathError

A, B, VIA = (1.3, 1.3, 1.3), (2.0, 2.5, 2.5), (1.6, 1.9, 2.2)
DOCS = Path(__file__).resolve().parents[1] / "docs" / "conventions.md"


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def shoulder_offset_arm():
    """The report's arm with a shoulder offset d2 = 0.4 m: front is no longer theta1 = atan2(y, x)."""
    r = kd.rrr()
    return r.replace(links=(r.links[0], r.links[1].replace(d=0.4), r.links[2]), name="offset arm")


def _hand(robot, q):
    return kd.fk(robot, np.asarray(q))[..., :3, 3]


# ------------------------------------------------------------------------------ the Plan value
def test_plan_is_a_frozen_value_with_branch_reason_ends_and_trajectory():
    robot = kd.rrr()
    p = kd.plan(robot, A, B)
    assert isinstance(p, kd.Plan) and p.kind == "joint" and p.profile == "cubic" and p.duration == 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.branch = "front-up"
    assert p.branch == DEFAULT_BRANCH and "default" in p.branch_reason and p.warnings == ()
    # the ends: FK lands on the targets, the chosen label is the IK's own solution (DESIGN.md erratum 5)
    np.testing.assert_allclose(_hand(robot, [p.q0, p.qf]), [A, B], atol=1e-12)
    np.testing.assert_allclose(p.q0, [0.7854, -2.6642, 2.5102], atol=1e-4)
    assert p.start.position == A and p.end.branch == "front-down"
    np.testing.assert_array_equal(p.q0, kd.ik(robot, A).branch("front-down")[0])
    # the trajectory goes from q0 to qf at rest
    q, qd, _ = p.trajectory.sample(np.array([0.0, 1.0]))
    np.testing.assert_allclose(q, [p.q0, p.qf], atol=1e-15)
    np.testing.assert_allclose(qd, 0, atol=1e-15)
    t, q, qd, qdd = p.sample(0.01)
    assert t.shape == (101,) and q.shape == qd.shape == qdd.shape == (101, 3)


def test_plan_branch_given_and_the_report_rule():
    robot = kd.rrr()
    up = kd.plan(robot, A, B, branch="front-up")
    assert up.branch == "front-up" and up.branch_reason == "as given"
    np.testing.assert_allclose(_hand(robot, [up.q0, up.qf]), [A, B], atol=1e-12)
    # the docs' rule: on the report's arm the default is the solution with q3 > 0 and theta1 = atan2(y, x)
    for p, q in ((A, kd.plan(robot, A, B).q0), (B, kd.plan(robot, A, B).qf)):
        assert q[2] > 0 and math.isclose(q[0], math.atan2(p[1], p[0]), abs_tol=1e-12)
    with pytest.raises(PlanError, match="branch must be one of"):
        kd.plan(robot, A, B, branch="sideways")


def test_plan_ends_the_short_way_and_via_points_on_one_branch():
    robot = kd.rrr()
    p = kd.plan(robot, A, B, via=[VIA], durations=[0.4, 0.6])
    assert p.kind == "via" and len(p.waypoints) == 3 and p.branch == "front-down"
    assert all(w.branch == "front-down" for w in p.waypoints)
    np.testing.assert_allclose(_hand(robot, p.points_q), [A, VIA, B], atol=1e-12)
    np.testing.assert_allclose(p.trajectory.times, [0, 0.4, 1.0])
    # whole turns: a start just past pi and an end just before -pi are 0.2 rad apart, not 2 pi - 0.2
    q0, qf = np.array([3.04, -1.0, 1.0]), np.array([-3.04, -1.0, 1.0])
    a, b = _hand(robot, q0), _hand(robot, qf)
    p = kd.plan(robot, a, b, branch="front-down")
    assert abs(p.qf[0] - p.q0[0]) < 0.21
    np.testing.assert_allclose(_hand(robot, p.qf), b, atol=1e-12)


def test_plan_in_joints_and_mixed_ends():
    robot = kd.rrr()
    p = kd.plan(robot, start_q=[0, -1, 1], end_q=[0.5, -0.5, 1.2], via_q=[[0.2, -0.8, 1.1]], profile="quintic")
    assert p.kind == "via" and p.branch is None
    np.testing.assert_allclose(p.points_q, [[0, -1, 1], [0.2, -0.8, 1.1], [0.5, -0.5, 1.2]])
    # from joint values to a hand position: the end solution nearest the start (the arm keeps its shape)
    q0 = np.array([0.8, -0.2, -2.0])
    p = kd.plan(robot, start_q=q0, end=B)
    sol = kd.ik(robot, B)
    nearest = min(sol.q, key=lambda q: np.abs(q - q0).max())
    np.testing.assert_allclose(p.qf, nearest, atol=1e-12)
    assert p.end.branch == "front-up" and "nearest" in p.end.how


def test_plan_timing_profiles_and_limits():
    robot = kd.rrr()
    p = kd.plan(robot, A, B, profile="trapezoidal", vmax=0.5, amax=1.0)
    assert p.trajectory.kind == "trapezoidal"
    assert np.max(p.trajectory.peaks(1)[0]) <= 0.5 * (1 + 1e-9)
    p = kd.plan(robot, A, B, vmax=0.2)  # a cubic slowed to the limit
    assert math.isclose(np.max(p.trajectory.peaks(1)[0]), 0.2, rel_tol=1e-9)
    with pytest.raises(PlanError, match="give one or the other"):
        kd.plan(robot, A, B, duration=2.0, vmax=0.2)
    with pytest.raises(PlanError, match="single segment"):
        kd.plan(robot, A, B, via=[VIA], profile="trapezoidal")
    with pytest.raises(PlanError, match="durations needs 2 values"):
        kd.plan(robot, A, B, via=[VIA], durations=[1.0])
    with pytest.raises(PlanError, match="profile must be one of"):
        kd.plan(robot, A, B, profile="septic")
    with pytest.raises(PlanError, match="start"):
        kd.plan(robot, end=B)


def test_plan_out_of_reach_is_a_path_error_naming_the_point():
    with pytest.raises(PathError, match=r"the end point \(9, 9, 9\) cannot be reached: out of reach"):
        kd.plan(kd.rrr(), A, (9, 9, 9))
    with pytest.raises(PathError, match=r"via point 1 \(9, 0, 1\) cannot be reached"):
        kd.plan(kd.rrr(), A, B, via=[(9, 0, 1)])


def test_numerically_solved_arm_each_point_nearest_the_one_before():
    robot = kd.puma560()
    a, v, b = (0.5, 0.0, 0.5), (0.45, 0.15, 0.55), (0.4, 0.3, 0.6)
    p = kd.plan(robot, a, b, via=[v])
    np.testing.assert_allclose(_hand(robot, p.points_q), [a, v, b], atol=1e-8)
    # a position on a 6-joint arm: a family of solutions, the first point's the one nearest the rest pose
    assert p.start.family and p.start.how.endswith("the one nearest the rest pose, q = 0 within the joint limits")
    for before, w in zip(p.waypoints, p.waypoints[1:], strict=False):
        dist = [np.abs(q - before.q).max() for q, ok in zip(w.solutions.q, w.solutions.valid, strict=True) if ok]
        assert np.abs(w.q - before.q).max() <= min(dist) + 1e-9
    with pytest.raises(PlanError, match="has a family of solutions .* not numbered ones"):
        kd.plan(robot, a, b, branch="solution 1")  # a position on a 6-joint arm: no numbered solutions
    with pytest.raises(PlanError, match="numeric"):
        kd.plan(robot, a, b, branch="front-up")


def test_plan_line_and_circle():
    robot = kd.rrr()
    p = kd.plan_line(robot, A, B, hand_speed=0.5)
    assert p.kind == "line" and p.branch == DEFAULT_BRANCH
    assert math.isclose(p.trajectory.hand_peaks()[0], 0.5, rel_tol=1e-9)
    np.testing.assert_allclose(_hand(robot, [p.q0, p.qf]), [A, B], atol=1e-9)
    assert p.start.position == pytest.approx(A) and p.end.position == pytest.approx(B)
    c = kd.plan_circle(robot, (1.5, 1.5, 2.0), 1.0, duration=4.0, branch="front-up")
    assert c.kind == "circle" and c.branch == "front-up" and c.duration == 4.0
    np.testing.assert_allclose(np.linalg.norm(_hand(robot, c.q0) - [1.5, 1.5, 2.0]), 1.0, atol=1e-9)
    with pytest.raises(PlanError, match="not both"):
        kd.plan_line(robot, A, B, duration=1.0, hand_speed=0.5)
    with pytest.raises(PathError, match="leaves the workspace"):
        kd.plan_line(robot, (1, 1, 2), (10, 1, 2))


# ------------------------------------------------------------------- one default branch policy
def test_docs_state_the_default_branch_policy():
    text = DOCS.read_text(encoding="utf-8")
    section = text.split("### The default branch", 1)[1].split("\n#", 1)[0]
    assert f"**{DEFAULT_BRANCH}**" in section
    for entry in ("kinedyn.plan", "kinedyn traj", "kinedyn torques", "study"):
        assert entry in section


STUDY_MOTIONS = """
[[motion]]
name = "joint"
from = [1.3, 1.3, 1.3]
to = [2.0, 2.5, 2.5]
duration = 1.0

[[motion]]
name = "via"
kind = "via"
points = [[1.3, 1.3, 1.3], [1.6, 1.9, 2.2], [2.0, 2.5, 2.5]]
durations = [0.5, 0.5]

[[motion]]
name = "line"
kind = "line"
from = [1.3, 1.3, 1.3]
to = [2.0, 2.5, 2.5]
duration = 1.0

[[motion]]
name = "circle"
kind = "circle"
center = [1.5, 1.5, 2.0]
radius = 0.5
normal = [0.0, 0.0, 1.0]
duration = 2.0
"""

CLI_MOTIONS = {
    "joint": ["--from", *A, "--to", *B],
    "via": ["--from", *A, "--to", *B, "--via", *VIA, "--durations", 0.5, 0.5],
    "line": ["--line", *A, *B],
    "circle": ["--circle", "--center", 1.5, 1.5, 2.0, "--radius", 0.5, "--duration", 2],
}


@pytest.mark.parametrize("make_robot", [kd.rrr, shoulder_offset_arm], ids=["report arm", "shoulder offset"])
def test_study_motion_without_branch_takes_the_branch_the_cli_and_docs_say(capsys, tmp_path, make_robot):
    robot = make_robot()
    path = tmp_path / "arm.toml"
    path.write_text(robot_to_toml(robot))
    study = study_from_toml(f'robot = "{path}"\n' + STUDY_MOTIONS, source="s.toml", folder=tmp_path)
    plans = plan_study(study)
    assert [p.name for p in plans] == ["joint", "via", "line", "circle"]
    for p in plans:
        code, out, err = _run(capsys, "traj", "--robot", path, *CLI_MOTIONS[p.name], "--json")
        assert code == 0, err
        doc = json.loads(out)
        assert p.branch == doc["branch"] == DEFAULT_BRANCH, p.name  # study == CLI == docs/conventions.md
        np.testing.assert_allclose(doc["q"][0], p.q0, atol=1e-12)
        np.testing.assert_allclose(doc["q"][-1], p.qf, atol=1e-9)
        # the same branch's own IK solution at the start
        np.testing.assert_allclose(p.q0, kd.ik(robot, p.start.position).branch(DEFAULT_BRANCH)[0], atol=1e-9)
    if make_robot is shoulder_offset_arm:  # front is not theta1 = atan2(y, x) here: the label decides
        assert not math.isclose(plans[0].q0[0], math.atan2(A[1], A[0]), abs_tol=1e-3)


def test_deleting_the_branch_line_of_the_study_template_changes_nothing():
    from kinedyn.report.compute import compute_study

    text = study_template()
    line = re.search(r'^branch = "front-down".*\n', text, flags=re.M)
    assert line is not None
    peaks = []
    for t in (text, text.replace(line.group(0), "")):
        study = study_from_toml(t)
        data = compute_study(dataclasses.replace(study, circle=None))
        peaks.append(data.motions[0].peak_tau)
        assert data.motions[0].branch_start == "front-down"
    np.testing.assert_array_equal(peaks[0], peaks[1])
    assert round(float(peaks[0][1]), 2) == 2.62  # the joint-2 peak torque, N m


def test_plan_study_names_the_motion_that_cannot_be_done():
    study = study_from_toml("[[motion]]\nfrom = [1.3, 1.3, 1.3]\nto = [2, 2.5, 2.5]\nduration = 1\n"
                            "[[motion]]\nname = \"far\"\nfrom = [1.3, 1.3, 1.3]\nto = [9, 9, 9]\nduration = 1\n")
    with pytest.raises(StudyError, match=r"^motion 2: far: the end point \(9, 9, 9\) cannot be reached"):
        plan_study(study)
    # a cubic with a duration and a velocity limit is no longer silently timed by the duration alone
    from kinedyn.io import ConfigError

    text = "[[motion]]\nfrom_q = [0, 0, 0]\nto_q = [1, 1, 1]\nduration = 2\nvmax = [1, 1, 1]\n"
    with pytest.raises(ConfigError, match="motion 1: give duration or vmax .* not both"):
        study_from_toml(text)
    (p,) = plan_study(study_from_toml(text.replace("\nvmax", "\nprofile = 'trapezoidal'\nvmax")))
    assert p.duration == 2 and np.max(p.trajectory.peaks(1)[0]) <= 1 + 1e-12
    study = study_from_toml("[[motion]]\nfrom_q = [0, 0, 0]\nto_q = [1, 1, 1]\nvmax = [1, 1, 1]\n")
    (p,) = plan_study(study)
    assert math.isclose(np.max(p.trajectory.peaks(1)[0]), 1.0, rel_tol=1e-9)


# --------------------------------------------------------------------- torques = traj + dynamics
TORQUE_CASES = {
    "default": [],
    "profile": ["--profile", "quintic"],
    "trapezoid": ["--profile", "trapezoidal", "--vmax", 0.4, "--amax", 1.0],
    "joints": ["--from-q", 0, -1, 1, "--to-q", 0.4, -0.6, 0.7, "--duration", 2],
    "via": ["--via", *VIA],
    "via-q": ["--from-q", 0, -1, 1, "--to-q", 0.4, -0.6, 0.7, "--via-q", 0.2, -0.9, 0.8, "--durations", 0.6, 0.9],
    "vmax": ["--vmax", 0.3],
    "amax": ["--amax", 1, 2, 3],
    "line": ["--line", *A, *B],
    "circle": ["--circle", "--center", 1.5, 1.5, 2.0, "--radius", 0.5, "--duration", 2],
    "hand": ["--line", *A, *B, "--hand-speed", 0.6, "--hand-acc", 1.5],
    "branch": ["--branch", "front-up", "--dt", 0.02],
}


@pytest.mark.parametrize("options", list(TORQUE_CASES.values()), ids=list(TORQUE_CASES))
def test_torques_with_each_motion_option_equals_traj_plus_dynamics(capsys, options):
    code, out, err = _run(capsys, "traj", *options, "--json")
    assert code == 0, err
    traj = json.loads(out)
    code, out, err = _run(capsys, "torques", *options, "--json")
    assert code == 0, err
    tau = json.loads(out)
    assert tau["duration"] == traj["duration"] and tau["t"] == traj["t"]
    for key in ("q", "qd", "qdd"):
        np.testing.assert_array_equal(tau[key], traj[key])
    if "branch" in traj and traj["motion"] != "joint" or "branch" in tau:
        assert tau.get("branch") == traj["branch"]
    for k in (0, len(traj["t"]) // 3, len(traj["t"]) - 1):  # kinedyn dynamics at samples of the motion
        state = [a for key in ("q", "qd", "qdd") for a in (f"--{key}", *traj[key][k])]
        code, out, err = _run(capsys, "dynamics", *state, "--json")
        assert code == 0, err
        np.testing.assert_allclose(tau["tau_total"][k], json.loads(out)["tau"], rtol=1e-12, atol=1e-12)


def test_torques_takes_the_motion_options_from_the_one_definition():
    import argparse

    from kinedyn.cli import cmd_torques, cmd_traj

    def options(module):
        sub = argparse.ArgumentParser().add_subparsers()
        module.add_parser(sub)
        parser = next(iter(sub.choices.values()))
        return {o for a in parser._actions for o in a.option_strings}

    motion = {"--from", "--to", "--from-q", "--to-q", "--via", "--via-q", "--line", "--circle", "--center", "--radius",
              "--normal", "--start-angle", "--sweep", "--profile", "--duration", "--durations", "--vmax", "--amax",
              "--hand-speed", "--hand-acc", "--dt", "--branch"}
    assert motion <= options(cmd_torques) and motion <= options(cmd_traj)
    src = Path(cmd_torques.__file__).read_text() + Path(cmd_traj.__file__).read_text()
    assert "cmd_traj" not in Path(cmd_torques.__file__).read_text()
    assert "report" not in re.findall(r"from \.\.(\w+)", src)  # the CLI plans through the library's planner


def test_plan_is_the_function_and_planning_the_package():
    import kinedyn.planning

    assert kd.plan is kinedyn.planning.plan and callable(kd.plan)
    assert kd.plan_study is plan_study and kd.Plan is kinedyn.planning.Plan


def test_study_motions_on_a_numerically_solved_arm_and_from_joint_values():
    study = study_from_toml('robot = "puma560"\n'
                            "[[motion]]\nfrom = [0.5, 0.0, 0.5]\nto = [0.4, 0.3, 0.6]\nduration = 1\n"
                            "[[motion]]\nfrom_q = [0, -0.5, 0.5, 0, 0.3, 0]\nto = [0.4, 0.3, 0.6]\nduration = 1\n")
    a, b = plan_study(study)
    robot = study.robot
    np.testing.assert_allclose(_hand(robot, [a.q0, a.qf]), [(0.5, 0, 0.5), (0.4, 0.3, 0.6)], atol=1e-8)
    assert a.start.family and a.start.how.endswith("nearest the rest pose, q = 0 within the joint limits")
    assert a.end.family and a.end.how.endswith("the one nearest the start")
    np.testing.assert_allclose(_hand(robot, b.qf), (0.4, 0.3, 0.6), atol=1e-8)
    sol = b.end.solutions
    best = min(np.abs(q - b.q0).max() for q, ok in zip(sol.q, sol.valid, strict=True) if ok)
    assert np.abs(b.qf - b.q0).max() <= best + 1e-9


@settings(max_examples=25, deadline=None)
@given(st.floats(0.1, 1.0), st.floats(-math.pi, math.pi), st.floats(-0.9, 0.9), st.booleans())
def test_default_branch_ends_land_on_their_targets(frac, azimuth, elevation, offset):
    """Random reachable targets: FK of the planned ends is the target, both on one branch, the
    default one wherever it has a solution (no joint limits here: always)."""
    robot = shoulder_offset_arm() if offset else kd.rrr()
    r = 0.6 + 4.6 * frac  # inside the report arm's reach, |L2 - L3| = 0 to L2 + L3 = 6 m, from the shoulder
    shoulder = np.array([0.0, 0.0, 1.0])
    d = np.array([math.cos(azimuth) * math.cos(elevation), math.sin(azimuth) * math.cos(elevation),
                  math.sin(elevation)])
    a, b = shoulder + r * d, shoulder + 0.8 * r * d[[1, 0, 2]]
    try:
        p = kd.plan(robot, a, b)
    except PathError:  # the offset arm cannot reach every point the report's can
        assert offset
        return
    np.testing.assert_allclose(_hand(robot, [p.q0, p.qf]), [a, b], atol=1e-9)
    assert p.branch == p.start.branch == p.end.branch == DEFAULT_BRANCH


def test_a_study_of_another_arm_fits_the_default_points_to_it():
    """A study that names only its robot gets a title naming the arm and points it can reach: an arm
    of fewer than 6 joints the report's points scaled to its reach and carried by its base (the
    report's own 2.25 m and 4.06 m points are out of reach of a 1.3 m UR5e); the report's arm keeps
    its points."""
    import numpy as np

    import kinedyn as kd
    from kinedyn.planning.study import REPORT_END, REPORT_START, Study, default_study

    ref = default_study()
    assert ref.ik_points == (REPORT_START, REPORT_END) and ref.points_scale is None and ref.ik_rpy is None
    assert ref.title == "RRR arm: kinematics, trajectory and dynamics" and not ref.points_posed
    for arm in (kd.rrr(0.4, 1.2, 0.9), kd.load_robot(Path(__file__).parent / "data" / "engineer_arm.toml")):
        st = Study(robot=arm)
        assert st.title == f"{arm.name}: kinematics, trajectory and dynamics"
        k = arm.reach / 7.0
        assert st.points_scale == pytest.approx(k) and st.ik_rpy is None and not st.points_posed
        T = arm.T_world_base
        for p, p_report in zip(st.ik_points, (REPORT_START, REPORT_END), strict=True):
            local = T[:3, :3].T @ (np.array(p) - T[:3, 3])
            assert np.allclose(local, k * np.array(p_report), atol=5e-4 * np.sqrt(3))  # mm rounding
        sol = kd.ik(arm, np.array(st.ik_points))
        assert sol.valid.any(axis=-1).all(), arm.name
        assert st.circle.radius == pytest.approx(k * 1.0)
    given = Study(robot=kd.ur5e(), ik_points=((0.3, 0.1, 0.4),), title="mine")
    assert given.ik_points == ((0.3, 0.1, 0.4),) and given.points_scale is None and given.title == "mine"
