"""``kinedyn init-study FILE --robot ARM``: a commented study of that arm, which loads back to the
study model's defaults for it (the IK points chosen for the arm: tool poses on an arm of 6 joints or
more) with one motion the planner carries out, the robot named so that the study finds it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io import save_robot
from kinedyn.io.study import load_study
from kinedyn.planning import default_ik_points, plan_study


@pytest.mark.parametrize("name, kind", [("ur5e", "line"), ("kr6_r900", "line"), ("panda", "line"),
                                        ("rrr", "joint")])
def test_a_study_of_a_built_in_arm(tmp_path, capsys, name, kind):
    path = tmp_path / "s.toml"
    assert main(["init-study", str(path), "--robot", name]) == 0
    arm = getattr(kd, name)()
    assert capsys.readouterr().out.strip() == f"wrote {path}: a study of the {arm.name}; edit it, then run: " \
                                              f"kinedyn analyze {path}"
    text = path.read_text()
    assert f'robot = "{name}"' in text
    st = load_study(path)
    assert st.robot == arm and st.sweep_to == pytest.approx((np.pi / 3,) * arm.dof)
    points, rpy = default_ik_points(arm)
    assert st.ik_points == points and st.ik_rpy == rpy  # the defaults, written out
    assert (rpy is not None) == (arm.dof >= 6)
    (plan,) = plan_study(st)
    assert st.motions[0].kind == plan.kind == kind
    q = plan.trajectory.sample(np.array([0.0, plan.duration]))[0]
    F = kd.fk(arm, q)
    for T, target in zip(F, st.ik_targets, strict=True):  # the motion goes from the first point to the second
        np.testing.assert_allclose(T[:3, 3], np.asarray(target)[..., :3, 3] if target.shape == (4, 4) else target,
                                   atol=1e-9)
        if target.shape == (4, 4):
            np.testing.assert_allclose(T[:3, :3], target[:3, :3], atol=1e-9)


def test_a_robot_file_is_named_from_the_studys_folder(tmp_path, capsys):
    (tmp_path / "arms").mkdir()
    (tmp_path / "studies").mkdir()
    arm = kd.rrr(0.4, 1.2, 0.9)
    save_robot(arm, tmp_path / "arms" / "mine.toml")
    path = tmp_path / "studies" / "s.toml"
    assert main(["init-study", str(path), "--robot", str(tmp_path / "arms" / "mine.toml")]) == 0
    assert 'robot = "../arms/mine.toml"' in path.read_text()
    st = load_study(path)
    assert st.robot == kd.load_robot(tmp_path / "arms" / "mine.toml") and len(plan_study(st)) == 1


@pytest.mark.parametrize("argv, words", [
    (["--robot", "ur6"], "ur6: no such file, and not a built-in arm"),
    (["--robot", "ur5e", "--tip", "tool0"], "--tip is for URDF robots"),
])
def test_bad_robot_is_one_line_exit_2_nothing_written(tmp_path, capsys, argv, words):
    path = tmp_path / "s.toml"
    assert main(["init-study", str(path), *argv]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1 and not path.exists()


def test_an_existing_file_is_refused_before_any_work(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text("mine")
    assert main(["init-study", str(path), "--robot", "ur5e"]) == 2
    assert f"{path} exists; use --force to overwrite it" in capsys.readouterr().err
    assert path.read_text() == "mine"
    assert main(["init-study", str(path), "--robot", "ur5e", "--force"]) == 0
    assert load_study(path).robot == kd.ur5e()


def test_a_urdf_with_its_tip(tmp_path, capsys):
    from pathlib import Path

    urdf = Path(__file__).parent / "data" / "ur5e.urdf"
    path = tmp_path / "s.toml"
    assert main(["init-study", str(path), "--robot", str(urdf), "--tip", "tool0"]) == 0
    text = path.read_text()
    assert "[robot]" in text and 'tip = "tool0"' in text
    st = load_study(path)
    assert st.robot == kd.load_robot(urdf, tip="tool0") and st.ik_rpy is not None and len(plan_study(st)) == 1


# ---------------------------------------------------------------------------- arms of every kind
DATA = Path(__file__).parent / "data"
KINDS = [("scara", str(DATA / "scara_cobra_like.urdf")), ("gantry", str(DATA / "gantry_xyz.urdf")),
         ("pitch arm", str(DATA / "engineer_arm.toml")), ("puma560", "puma560"), ("ur5e", "ur5e"),
         ("panda", "panda"), ("planar 2R", "planar_2r")]


def _inside_limits(robot, q):
    lim = np.asarray(robot.joint_limits)
    return bool(np.all(q >= lim[:, 0] - 1e-12) and np.all(q <= lim[:, 1] + 1e-12))


@pytest.mark.parametrize("kind, arm", KINDS, ids=[k for k, _ in KINDS])
def test_init_study_writes_a_motion_every_kind_of_arm_can_do(tmp_path, capsys, kind, arm):
    """The study's motion plans with the study's own planner, stays inside the joint limits at every sample,
    starts and ends at the study's IK points (FK), and those points are reachable (IK valid); the sweep stays
    inside the limits of the prismatic joints. (The SCARA, the gantry and the planar 2R arm used to get no motion:
    the report's points scaled to their reach lie above a SCARA's 0.21 m quill travel, off a gantry's box, out of a
    planar arm's plane.)"""
    path = tmp_path / "s.toml"
    assert main(["init-study", str(path), "--robot", arm]) == 0
    capsys.readouterr()
    text = path.read_text()
    assert "could be planned" not in text and "[[motion]]\nname =" in text
    st = load_study(path)
    robot = st.robot
    (plan,) = plan_study(st)
    t = np.linspace(0.0, plan.duration, 401)
    q = plan.trajectory.sample(t)[0]
    assert _inside_limits(robot, q), kind
    ends = kd.fk(robot, q[[0, -1]])
    for T, target in zip(ends, st.ik_targets, strict=True):
        target = np.asarray(target)
        np.testing.assert_allclose(T[:3, 3], target[:3, 3] if target.shape == (4, 4) else target, atol=1e-9)
    for target in st.ik_targets:
        assert np.asarray(kd.ik(robot, np.asarray(target)).valid).any()
    sweep = np.asarray(st.sweep_to)
    lim = np.asarray(robot.joint_limits)
    slide = ~np.asarray(robot.revolute, dtype=bool)
    assert np.all(sweep[slide] >= lim[slide, 0]) and np.all(sweep[slide] <= lim[slide, 1])
    if slide.any():  # the commented screw a slider needs before it can be sized
        assert "# [[sizing.transmission]]\n# joint = " in text


def test_a_scara_gets_two_points_in_front_of_it_and_a_motion_on_one_elbow(tmp_path, capsys):
    """The SCARA (joint 3 its quill, 0 to 0.21 m down): the points are the hand at each joint at 0.35 and 0.65 of its
    range (q4 without limits at -pi/2 + (0.35, 0.65) pi), mirrored left and right of x; the motion keeps the elbow
    (q2 constant) and lowers the quill, inside its travel."""
    path = tmp_path / "s.toml"
    assert main(["init-study", str(path), "--robot", str(DATA / "scara_cobra_like.urdf")]) == 0
    st = load_study(path)
    robot = st.robot
    lim = np.asarray(robot.joint_limits)
    lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], -np.pi / 2)
    hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.pi / 2)
    want = [np.round(kd.fk(robot, lo + f * (hi - lo))[:3, 3], 3) for f in (0.35, 0.65)]
    np.testing.assert_allclose(np.asarray(st.ik_points), want, atol=0)
    a, b = want
    assert a[0] == b[0] and a[1] == -b[1] and a[0] > 0.3      # in front, mirrored
    # by hand: the quill at 0.35 and 0.65 of 0.21 m, under the 0.167 m flange offset
    assert a[2] == pytest.approx(0.167 - 0.35 * 0.21, abs=1e-3) and b[2] == pytest.approx(0.167 - 0.65 * 0.21, abs=1e-3)
    (plan,) = plan_study(st)
    q = plan.trajectory.sample(np.linspace(0, plan.duration, 201))[0]
    assert np.ptp(q[:, 1]) < 1e-9 and q[0, 2] < q[-1, 2] and 0 <= q[:, 2].min() and q[:, 2].max() <= 0.21
    assert st.sweep_to[2] == pytest.approx(0.105)


@pytest.mark.parametrize("arm", [str(DATA / "scara_cobra_like.urdf"), str(DATA / "engineer_arm.toml"), "ur5e"])
def test_the_written_study_analyzes(tmp_path, capsys, arm):
    """The study init-study writes runs through the report (its IK, motion, dynamics and motor selection)."""
    from dataclasses import replace

    from kinedyn.report.build import build_report

    path = tmp_path / "s.toml"
    assert main(["init-study", str(path), "--robot", arm]) == 0
    st = replace(load_study(path), sections=("ik", "trajectory", "dynamics", "sizing"), formats=("md",))
    md = (build_report(st, tmp_path / "r", animation=False, parallel=False) / "report.md").read_text()
    assert "## 4. Trajectory" in md or "Trajectory" in md
    assert "Motion 1" in md and "Motor selection" in md
    if "scara" in arm:  # its quill is not sized without its screw, and the row says what to give
        assert "joint 3 is prismatic (its force in N is no motor's torque)" in md


def test_the_study_models_default_points_are_reachable_on_a_scara():
    robot = kd.load_robot(DATA / "scara_cobra_like.urdf")
    points, _ = default_ik_points(robot)
    assert all(np.asarray(kd.ik(robot, np.asarray(p)).valid).any() for p in points)
