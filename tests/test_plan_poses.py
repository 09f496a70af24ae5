"""A joint-space motion between two tool poses: ``kd.plan(robot, T0, T1)``, ``kinedyn traj|torques --from X Y Z
--rpy R P Y --to X Y Z [--to-rpy R P Y]`` and a study's joint motion with ``rpy`` / ``to_rpy``.

Independent routes: forward kinematics of the motion's ends against the target poses (1e-9); the IK's own
labelled solutions for the branch rules, the choice checked by brute force (the start's valid solution
nearest the rest pose, the end's nearest the start); scipy's rotation for the roll-pitch-yaw convention.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from cli_run import cli, ok
from scipy.spatial.transform import Rotation
from test_ik_lowdof import pitch_arm

import kinedyn as kd
from kinedyn.kinematics import nearest_turn
from kinedyn.kinematics.inverse_pose import POSE_BRANCHES
from kinedyn.planning import rest_pose
from kinedyn.trajectory import PathError

ARM = Path(__file__).parent / "data" / "engineer_arm.toml"
A, RPY_A = (0.4, 0.2, 0.5), (180.0, 0.0, 90.0)
B, RPY_B = (0.3, -0.3, 0.4), (180.0, 0.0, 0.0)


def pose(p, rpy_deg):
    """T_world_tool from a position and URDF roll, pitch, yaw in degrees (fixed axes x, y, z: scipy's 'xyz')."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy_deg, degrees=True).as_matrix()
    T[:3, 3] = p
    return T


def _nearest_label(robot, sol, ref):
    best, label = np.inf, None
    for k, lab in enumerate(sol.branches):
        if sol.valid[k]:
            d = float(np.linalg.norm(nearest_turn(robot, sol.q[k], ref) - ref))
            if d < best:
                best, label = d, lab
    return label


@pytest.mark.parametrize("name", ["ur5e", "kr6_r900", "puma560"])
def test_six_axis_ends_reach_the_poses_and_the_branch_rules_hold(name):
    robot = kd.load_robot(name)
    rng = np.random.default_rng(1)
    lim = robot.joint_limits
    for _ in range(6):
        T0, T1 = kd.fk(robot, rng.uniform(np.maximum(lim[:, 0], -2.5), np.minimum(lim[:, 1], 2.5), (2, 6)))
        plan = kd.plan(robot, T0, T1)
        assert plan.kind == "joint"
        np.testing.assert_allclose(kd.fk(robot, plan.q0), T0, atol=1e-9)
        np.testing.assert_allclose(kd.fk(robot, plan.qf), T1, atol=1e-9)
        s0, s1 = kd.ik(robot, T0), kd.ik(robot, T1)
        assert s0.branches == POSE_BRANCHES
        assert plan.start.branch == _nearest_label(robot, s0, rest_pose(robot))
        assert plan.end.branch == _nearest_label(robot, s1, plan.q0)
        assert plan.start.orientation is not None and plan.start.position == tuple(T0[:3, 3])
        for lab in ("front-up-noflip", "back-down-flip"):
            if not (s0.branch(lab)[1] and s1.branch(lab)[1]):
                continue
            named = kd.plan(robot, T0, T1, branch=lab)
            assert [w.branch for w in named.waypoints] == [lab, lab]
            np.testing.assert_allclose(kd.fk(robot, named.points_q), [T0, T1], atol=1e-9)
            # the IK's angles, up to whole turns (the short way from the point before)
            d = named.qf - np.asarray(s1.branch(lab)[0])
            np.testing.assert_allclose(np.remainder(d + np.pi, 2 * np.pi) - np.pi, 0.0, atol=1e-9)


def test_a_redundant_arm_takes_the_family_nearest_the_rest_pose_then_the_start():
    robot = kd.panda()
    T0, T1 = pose(A, RPY_A), pose(B, RPY_B)
    plan = kd.plan(robot, T0, T1)
    assert plan.start.family and plan.end.family
    np.testing.assert_allclose(kd.fk(robot, plan.points_q), [T0, T1], atol=1e-9)
    near = kd.ik(robot, T1, q0=plan.q0)
    np.testing.assert_allclose(plan.qf, near.q[0], atol=1e-9)


def test_a_five_axis_pitch_arm_holds_a_pose_it_can_take():
    rng = np.random.default_rng(9)
    robot = pitch_arm(rng, "mdh", dof=5, tool="approach")
    T0, T1 = kd.fk(robot, rng.uniform(-2.0, 2.0, (2, 5)))
    plan = kd.plan(robot, T0, T1, branch=kd.ik(robot, T0).branches[int(np.argmax(kd.ik(robot, T0).valid))])
    np.testing.assert_allclose(kd.fk(robot, plan.points_q), [T0, T1], atol=1e-9)


def test_a_four_axis_arm_holds_a_pose_it_can_take_and_refuses_another_with_the_closest(capsys):
    arm = kd.load_robot(ARM)
    q = np.array([[0.3, 0.9, -1.4, -1.0], [-0.4, 0.7, -1.2, -0.6]])
    T0, T1 = kd.fk(arm, q)
    plan = kd.plan(arm, T0, T1)
    np.testing.assert_allclose(kd.fk(arm, plan.points_q), [T0, T1], atol=1e-9)
    with pytest.raises(PathError, match="cannot be reached with this orientation: the closest pose is 90 deg"):
        kd.plan(arm, pose((0.3, 0.1, 0.3), (180, 0, 0)), T1)
    code, out, err = cli(capsys, "traj", "--robot", ARM, "--from", 0.3, 0.1, 0.3, "--rpy", 180, 0, 0, "--to", 0.3, -0.1,
                         0.3)
    assert code == 1 and out == "" and len(err.strip().splitlines()) == 1
    assert "rpy (180, 0, 0) deg cannot be reached with this orientation" in err and "give the pitch instead" in err


def test_library_errors():
    ur = kd.ur5e()
    T0, T1 = pose(A, RPY_A), pose(B, RPY_B)
    with pytest.raises(kd.planning.PlanError, match="branch must be one of front-up-noflip"):
        kd.plan(ur, T0, T1, branch="front-up")
    with pytest.raises(kd.planning.PlanError, match="give both as tool poses"):
        kd.plan(ur, T0, B)
    with pytest.raises(kd.planning.PlanError, match="via takes hand positions"):
        kd.plan(ur, T0, T1, via=[(0.4, 0.0, 0.5)])
    with pytest.raises(kd.planning.PlanError, match="pitch goes with hand positions"):
        kd.plan(ur, T0, T1, pitch=-1.0)
    with pytest.raises(kd.planning.PlanError, match="3-joint arm places its tool point only"):
        kd.plan(kd.rrr(), pose((1.3, 1.3, 1.3), (0, 0, 0)), pose((2, 2.5, 2.5), (0, 0, 0)))
    bad = T0.copy()
    bad[3, 0] = 1.0
    with pytest.raises(kd.planning.PlanError, match="start must be a pose"):
        kd.plan(ur, bad, T1)
    with pytest.raises(PathError, match="the end point .* cannot be reached"):
        kd.plan(ur, T0, pose((3.0, 0.0, 0.4), RPY_B))
    # one end a pose, the other joint values: the pose is solved nearest them
    q = kd.plan(ur, T0, T1).q0
    mixed = kd.plan(ur, start_q=q, end=T1)
    np.testing.assert_allclose(kd.fk(ur, mixed.qf), T1, atol=1e-9)
    assert mixed.end.branch == _nearest_label(ur, kd.ik(ur, T1), q)


# ------------------------------------------------------------------------------------- command line
def _argv(*extra):
    return ("--robot", "ur5e", "--from", *A, "--rpy", *RPY_A, "--to", *B, "--to-rpy", *RPY_B, "--deg", *extra)


def test_cli_traj_ends_at_the_poses(capsys):
    ur = kd.ur5e()
    doc = json.loads(ok(capsys, "traj", *_argv("--json")))
    q = np.array(doc["q"])
    np.testing.assert_allclose(kd.fk(ur, q[[0, -1]]), [pose(A, RPY_A), pose(B, RPY_B)], atol=1e-9)
    np.testing.assert_allclose(doc["end"]["rpy"], np.radians(RPY_B), atol=1e-12)
    lib = kd.plan(ur, pose(A, RPY_A), pose(B, RPY_B))
    np.testing.assert_allclose(q[[0, -1]], lib.points_q, atol=1e-12)
    out = ok(capsys, "traj", *_argv("--branch", "back-up-flip"))
    assert "IK at the start (0.4000, 0.2000, 0.5000) m, rpy (180.0000, 0.0000, 90.0000) deg: chosen branch " \
           "back-up-flip" in out
    assert "-> back-up-flip      q = " in out
    out = ok(capsys, "torques", *_argv())
    assert f"tool rpy (180, 0, 90) to (180, 0, 0) deg, IK branch {lib.branch}" in out


def test_cli_end_keeps_the_start_orientation_without_to_rpy(capsys):
    ur = kd.ur5e()
    doc = json.loads(ok(capsys, "traj", "--robot", "ur5e", "--from", *A, "--rpy", *RPY_A, "--to", *B, "--deg",
                        "--json"))
    np.testing.assert_allclose(kd.fk(ur, np.array(doc["q"][-1])), pose(B, RPY_A), atol=1e-9)


@pytest.mark.parametrize("argv, code, words", [
    (("--robot", "ur5e", "--from", *A, "--rpy", 180, 0, "--to", *B, "--deg"), 2, "--rpy needs 3 values"),
    (("--robot", "ur5e", "--from", *A, "--to-rpy", *RPY_B, "--to", *B, "--deg"), 2,
     "--to-rpy is the end's orientation; give the start's with --rpy too"),
    (("--robot", "ur5e", "--rpy", *RPY_A, "--deg"), 2, "give the positions too, --from X Y Z --rpy R P Y --to X Y Z"),
    (("--robot", "ur5e", "--from", *A, "--rpy", *RPY_A, "--to", *B, "--via", 0.4, 0, 0.5, "--deg"), 2,
     "--via takes hand positions; a motion between two tool poses"),
    (("--robot", "ur5e", "--from", *A, "--rpy", *RPY_A, "--to", *B, "--pitch", -90, "--deg"), 2,
     "--pitch and --rpy both give the tool's orientation"),
    (("--robot", "ur5e", "--from-q", 0, 0, 0, 0, 0, 0, "--to-q", 1, 1, 1, 1, 1, 1, "--rpy", *RPY_A), 2,
     "--from-q/--to-q are joint values: drop --rpy/--to-rpy"),
    (("--robot", "ur5e", "--from", *A, "--rpy", *RPY_A, "--to", *B, "--branch", "front-up", "--deg"), 2,
     "--branch must be one of front-up-noflip"),
    (("--robot", "ur5e", "--from", *A, "--rpy", "nan", 0, 0, "--to", *B), 2, "--rpy must be 3 finite angles"),
    (("--from", 1.3, 1.3, 1.3, "--rpy", 0, 0, 0, "--to", 2, 2.5, 2.5), 2,
     "--rpy: this 3-joint arm places its tool point only"),
    (("--robot", "ur5e", "--from", *A, "--rpy", *RPY_A, "--to", 3, 0, 0.4, "--deg"), 1,
     "the end point (3, 0, 0.4) rpy (180, 0, 90) deg cannot be reached"),
])
@pytest.mark.parametrize("command", ["traj", "torques"])
def test_cli_errors_are_one_line_and_write_nothing(capsys, tmp_path, argv, code, words, command):
    target = tmp_path / "out.csv"
    got, out, err = cli(capsys, command, *argv, "--csv", target)
    assert got == code and words in err, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not target.exists()


# ------------------------------------------------------------------------------------------- study
STUDY = f'''angle_unit = "deg"
robot = "ur5e"
[[motion]]
name = "pose to pose"
from = {list(A)}
rpy = {list(RPY_A)}
to = {list(B)}
to_rpy = {list(RPY_B)}
duration = 1.0
[[motion]]
name = "named"
from = {list(A)}
rpy = {list(RPY_A)}
to = {list(B)}
branch = "back-up-flip"
duration = 1.0
[sections]
include = ["trajectory"]
[output]
formats = ["md"]
animation = false
'''


def test_study_pose_motions_plan_as_the_library_does(tmp_path, capsys):
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study

    ur = kd.ur5e()
    a, b = plan_study(study_from_toml(STUDY, "s.toml"))
    np.testing.assert_allclose(a.points_q, kd.plan(ur, pose(A, RPY_A), pose(B, RPY_B)).points_q, atol=1e-12)
    np.testing.assert_allclose(kd.fk(ur, a.points_q), [pose(A, RPY_A), pose(B, RPY_B)], atol=1e-9)
    np.testing.assert_allclose(kd.fk(ur, b.points_q), [pose(A, RPY_A), pose(B, RPY_A)], atol=1e-9)
    assert [w.branch for w in b.waypoints] == ["back-up-flip", "back-up-flip"]
    path = tmp_path / "s.toml"
    path.write_text(STUDY)
    ok(capsys, "analyze", path, "-o", tmp_path / "out", "-q")
    assert (tmp_path / "out" / "report.md").exists()


@pytest.mark.parametrize("old, new, words", [
    ("rpy = [180.0, 0.0, 90.0]\nto", "rpy = [180.0, 0.0]\nto", "motion 1: rpy must be a list of 3 numbers"),
    ('robot = "ur5e"', 'robot = "rrr"', "motion 1: rpy: this 3-joint arm places its tool point only"),
    ("rpy = [180.0, 0.0, 90.0]\nto", "to", "motion 1: to_rpy is the end's orientation; from is a hand position"),
    (f"from = {list(A)}\nrpy = [180.0, 0.0, 90.0]", "from_q = [0, -90, 90, 0, 90, 0]\nrpy = [180.0, 0.0, 90.0]",
     "motion 1: rpy is the tool's orientation at the start, a hand position"),
    ('branch = "back-up-flip"', 'branch = "back-up"', 'motion 2: branch: unknown branch "back-up"'),
])
def test_bad_pose_keys_in_a_study_are_one_line(old, new, words):
    from kinedyn.io.config import ConfigError
    from kinedyn.io.study import study_from_toml

    with pytest.raises(ConfigError) as info:
        study_from_toml(STUDY.replace(old, new, 1), "s.toml")
    assert str(info.value).startswith(f"s.toml: {words}"), str(info.value)


def test_study_unreachable_pose_is_exit_1_and_writes_nothing(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(STUDY.replace(f"to = {list(B)}\nto_rpy", "to = [3.0, 0.0, 0.4]\nto_rpy", 1))
    code, out, err = cli(capsys, "analyze", path, "-o", tmp_path / "out", "-q")
    assert code == 1 and "motion 1: pose to pose: the end point (3, 0, 0.4) rpy" in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_rpy_of_the_tool_pose_is_urdfs():
    """The CLI reads --rpy as kinedyn.transforms.rpy_to_matrix does: URDF's fixed-axis x, y, z (scipy 'xyz')."""
    from kinedyn.transforms import rpy_to_matrix

    np.testing.assert_allclose(rpy_to_matrix(np.radians(RPY_A)), pose(A, RPY_A)[:3, :3], atol=1e-15)
    assert math.isclose(np.radians(RPY_B)[0], math.pi)


def test_cli_echoes_the_rpy_as_typed(capsys):
    """3.1416 rad (beyond pi) is echoed as typed, not as the wrapped -3.1416 the pose's matrix gives back."""
    argv = ("--robot", "ur5e", "--from", *A, "--rpy", 3.1416, 0, 1.5708, "--to", *B, "--to-rpy", 3.1416, 0, 0)
    out = ok(capsys, "traj", *argv)
    assert "m, rpy (3.1416, 0.0000, 1.5708) rad: chosen branch" in out
    assert "m, rpy (3.1416, 0.0000, 0.0000) rad: chosen branch" in out
    assert "tool rpy (3.142, 0, 1.571) to (3.142, 0, 0) rad" in ok(capsys, "torques", *argv)
