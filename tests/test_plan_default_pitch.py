"""A pitch arm's motion to a point given without a pitch is planned as ``kinedyn ik X Y Z`` (and the
report's IK table) solves the point: in closed form at the default tool pitch, -90 deg (a branch that
cannot point down there takes the nearest pitch it can), four labelled solutions. The motion's end
pose is the IK table's row with the same label; ``near`` (``--near``) keeps the nearest of the whole
family over the pitch.

Independent routes: forward kinematics of the motion's ends against the IK table's rows; the tool
pitch by hand from the tool frame (tests/test_planning_family.py's ``_pitch_of``); the choice of
branch by brute force over the table's valid rows; the command line's JSON against the library.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from cli_run import cli, ok
from test_ik_lowdof import LABELS, pitch_arm

import kinedyn as kd
from kinedyn.kinematics import nearest_turn, tool_position
from kinedyn.kinematics.inverse_lowdof import tool_pitch
from kinedyn.planning import rest_pose
from kinedyn.planning.points import DEFAULT_PITCH_REASON, NEAR_PITCH_REASON

ARM = Path(__file__).parent / "data" / "engineer_arm.toml"
PICK, PLACE = (0.30, 0.20, 0.05), (0.10, -0.35, 0.05)
POINT = (0.3, 0.1, 0.3)          # the point of the note: the old rule gave tool pitch 102 deg there
STRETCHED = (0.6, 0.0, 0.25)     # at shoulder height, stretched out: no branch can point down


@pytest.fixture(scope="module")
def arm():
    return kd.load_robot(ARM)


def _pitch_of(arm, q):
    """The engineer arm's tool pitch (rad) by hand: the approach direction is the tool's x axis; its
    angle from the horizontal direction pointing away from the waist axis through the tool point."""
    T = kd.fk(arm, q)
    x, p = T[..., :3, 0], T[..., :3, 3]
    out = p[..., :2] / np.linalg.norm(p[..., :2], axis=-1, keepdims=True)
    return np.arctan2(x[..., 2], np.einsum("...i,...i->...", x[..., :2], out))


def _same_pose(robot, q, q_table, atol=1e-9):
    """The tool poses at q and at the table's row agree (position and orientation)."""
    np.testing.assert_allclose(kd.fk(robot, q), kd.fk(robot, q_table), atol=atol)


def _nearest_row(robot, sol, ref):
    """The label of the valid row of ``sol`` nearest ``ref``, by brute force (each angle at its turn within the
    limits nearest ref, as the planner measures)."""
    best, label = np.inf, None
    for k, lab in enumerate(sol.branches):
        if not sol.valid[k]:
            continue
        q = nearest_turn(robot, sol.q[k], ref)
        d = float(np.linalg.norm(q - ref))
        if d < best:
            best, label = d, lab
    return label


def test_the_notes_point_ends_on_the_ik_tables_row_with_the_tool_down(arm):
    """(0.3, 0.1, 0.3): the old rule took tool pitch 102 deg here as the first point; now the start is the
    IK table's row nearest the rest pose, at -90 deg (by hand from the tool frame), and each label's
    motion ends on that label's row."""
    table = kd.ik(arm, np.array(POINT))
    assert table.method == "analytic" and table.branches == LABELS and table.valid.all()
    plan = kd.plan(arm, POINT, PICK)
    assert plan.start.branch == _nearest_row(arm, table, rest_pose(arm)) == "front-up"
    assert not plan.start.family and DEFAULT_PITCH_REASON in plan.start.how
    _same_pose(arm, plan.q0, table.branch("front-up")[0])
    assert plan.start.pitch == pytest.approx(-math.pi / 2, abs=1e-12)
    assert _pitch_of(arm, plan.q0) == pytest.approx(-math.pi / 2, abs=1e-12)
    old = kd.plan(arm, POINT, PICK, near=True)
    assert old.start.family and abs(math.degrees(old.start.pitch)) > 100   # the old answer, kept by near
    for lab in LABELS:
        to_point = kd.plan(arm, PICK, POINT, branch=lab)
        assert [w.branch for w in to_point.waypoints] == [lab, lab]
        _same_pose(arm, to_point.qf, table.branch(lab)[0])
        _same_pose(arm, to_point.q0, kd.ik(arm, np.array(PICK)).branch(lab)[0])
        np.testing.assert_allclose(tool_pitch(arm, to_point.points_q), -math.pi / 2, atol=1e-12)


def test_the_default_branch_is_nearest_the_rest_pose_then_the_point_before(arm):
    """Random reachable points: the start takes the table's valid row nearest the rest pose, each later point
    the row nearest the point before (brute force over the four rows); every end reaches its table row."""
    rng = np.random.default_rng(5)
    lim = arm.joint_limits
    checked = 0
    while checked < 15:
        pts = tool_position(arm, rng.uniform(lim[:, 0], lim[:, 1], (3, 4)))
        tables = [kd.ik(arm, p) for p in pts]
        if not all(t.valid.any() for t in tables):
            continue
        plan = kd.plan(arm, pts[0], pts[2], via=[pts[1]], duration=2.0)
        ref = rest_pose(arm)
        for w, table in zip(plan.waypoints, tables, strict=True):
            assert w.branch == _nearest_row(arm, table, ref)
            _same_pose(arm, w.q, table.branch(w.branch)[0])
            assert w.pitch == pytest.approx(float(tool_pitch(arm, w.q)), abs=1e-12)
            ref = w.q
        checked += 1


def test_a_branch_that_cannot_point_down_takes_the_ik_tables_nearest_pitch(arm):
    """Stretched out at shoulder height no branch points down: the motion takes the pitch the IK table
    takes there (nearer -90 deg is out of reach), and says so."""
    table = kd.ik(arm, np.array(STRETCHED))
    assert table.valid.all()
    got = _pitch_of(arm, table.q)
    assert np.all(got > -math.pi / 2 + 0.1)
    for lab in LABELS:
        plan = kd.plan(arm, PICK, STRETCHED, branch=lab)
        _same_pose(arm, plan.qf, table.branch(lab)[0])
        assert plan.end.pitch == pytest.approx(float(_pitch_of(arm, table.branch(lab)[0])), abs=1e-12)
        assert NEAR_PITCH_REASON in plan.end.how
        assert DEFAULT_PITCH_REASON in plan.start.how


@pytest.mark.parametrize("dof", [4, 5])
def test_random_pitch_arms_end_on_the_ik_tables_rows(dof):
    """Random 4- and 5-axis pitch arms (both conventions, offsets, base, tool, reversed joints): for every
    label valid at both ends the motion's end poses are the IK table's rows of that label (the 5-axis arm's
    roll at 0, as the table has it)."""
    rng = np.random.default_rng(70 + dof)
    checked = 0
    for convention in ("mdh", "dh"):
        for _ in range(4):
            robot = pitch_arm(rng, convention, dof=dof, tool="approach")
            q = rng.uniform(-math.pi, math.pi, (2, dof))
            if dof == 5:
                q[:, 4] = 0.0
            a, b = kd.fk(robot, q)[:, :3, 3]
            ta, tb = kd.ik(robot, a), kd.ik(robot, b)
            for k, lab in enumerate(LABELS):
                if not (ta.valid[k] and tb.valid[k]):
                    continue
                plan = kd.plan(robot, a, b, branch=lab)
                _same_pose(robot, plan.q0, ta.q[k])
                _same_pose(robot, plan.qf, tb.q[k])
                checked += 1
            plan = kd.plan(robot, a, b)
            assert plan.start.branch == _nearest_row(robot, ta, rest_pose(robot))
            _same_pose(robot, plan.qf, tb.branch(plan.end.branch)[0])
    assert checked >= 20


def test_an_end_next_to_given_joints_is_the_tables_row_nearest_them(arm):
    rng = np.random.default_rng(3)
    lim = arm.joint_limits
    for _ in range(10):
        q_start = rng.uniform(lim[:, 0], lim[:, 1])
        table = kd.ik(arm, np.array(PLACE))
        plan = kd.plan(arm, start_q=q_start, end=PLACE)
        assert plan.end.branch == _nearest_row(arm, table, q_start)
        _same_pose(arm, plan.qf, table.branch(plan.end.branch)[0])
        back = kd.plan(arm, start=PLACE, end_q=q_start)
        assert back.start.branch == plan.end.branch


def test_near_with_joint_values_is_the_family_nearest_them(arm):
    """near = q: the first point is the family's solution nearest q (the numeric redundant solver's nearest,
    kinedyn ik --near), then each nearest the point before."""
    q = np.array([0.5, 1.0, -1.5, -0.5])
    plan = kd.plan(arm, PICK, PLACE, near=q)
    assert plan.start.family and plan.end.family
    assert "nearest the reference given (near)" in plan.start.how
    np.testing.assert_allclose(tool_position(arm, plan.points_q), [PICK, PLACE], atol=1e-9)
    nearest = kd.ik(arm, np.array(PICK), q0=q)
    assert np.linalg.norm(plan.q0 - q) <= np.linalg.norm(nearest.q[0] - q) + 1e-6


@pytest.mark.parametrize("kwargs, words", [
    ({"near": True, "branch": "front-up"}, "give branch (a labelled solution at every hand point) or near"),
    ({"near": [0.0, 0.0]}, "near needs 4 finite joint values"),
])
def test_bad_near_is_refused(arm, kwargs, words):
    with pytest.raises(kd.planning.PlanError, match=words.replace("(", r"\(").replace(")", r"\)")):
        kd.plan(arm, PICK, PLACE, **kwargs)


def test_near_next_to_joints(arm):
    with pytest.raises(kd.planning.PlanError, match="near chooses the hand points' solutions; start_q and end_q"):
        kd.plan(arm, start_q=np.zeros(4), end_q=np.ones(4), near=True)
    with pytest.raises(kd.planning.PlanError, match="give near = True"):
        kd.plan(arm, start_q=np.zeros(4), end=PLACE, near=np.zeros(4))
    plan = kd.plan(arm, start_q=np.zeros(4), end=PLACE, near=True)
    assert plan.end.family


# ------------------------------------------------------------------------------------- command line
def _json(capsys, *argv):
    return json.loads(ok(capsys, *argv, "--json"))


def test_cli_ik_and_traj_end_on_the_same_row(arm, capsys):
    """kinedyn ik X Y Z --json and kinedyn traj --to X Y Z --branch LAB --json on the engineer arm: the
    motion's last sample is the IK row of that label (FK to 1e-9); torques plans the same motion."""
    rows = {s["branch"]: np.array(s["q"]) for s in _json(capsys, "ik", *POINT, "--robot", ARM)["solutions"]}
    assert list(rows) == list(LABELS)
    for lab in LABELS:
        doc = _json(capsys, "traj", "--robot", ARM, "--from", *PICK, "--to", *POINT, "--branch", lab)
        q_end = np.array(doc["q"][-1])
        _same_pose(arm, q_end, rows[lab])
        assert doc["end"]["pitch"] == pytest.approx(-math.pi / 2, abs=1e-12) and doc["end"]["family"] is False
        np.testing.assert_allclose(doc["end"]["solutions"][lab]["q"], rows[lab], atol=1e-12)
    doc = _json(capsys, "traj", "--robot", ARM, "--from", *POINT, "--to", *PICK)
    _same_pose(arm, np.array(doc["q"][0]), rows["front-up"])
    out = ok(capsys, "torques", "--robot", ARM, "--from", *PICK, "--to", *POINT, "--branch", "back-down")
    assert "IK branch back-down" in out


def test_cli_near_gives_the_old_answer(arm, capsys):
    old = kd.plan(arm, POINT, PICK, near=True)
    doc = _json(capsys, "traj", "--robot", ARM, "--from", *POINT, "--to", *PICK, "--near")
    np.testing.assert_allclose(np.array(doc["q"])[[0, -1]], old.points_q, atol=1e-12)
    assert doc["start"]["family"] is True
    ref = [30.0, 60.0, -90.0, -60.0]                      # the arm file's unit: degrees
    doc = _json(capsys, "traj", "--robot", ARM, "--from", *POINT, "--to", *PICK, "--near", *ref)
    lib = kd.plan(arm, POINT, PICK, near=np.radians(ref))
    np.testing.assert_allclose(np.array(doc["q"])[[0, -1]], lib.points_q, atol=1e-12)


@pytest.mark.parametrize("extra, words", [
    (("--near", "--branch", "front-up"), "give --branch (a labelled solution at every hand point) or --near"),
    (("--near", "1", "2"), "--near needs 4 values"),
    (("--near", "nan", "0", "0", "0"), "--near must be finite"),
])
def test_cli_bad_near_is_one_line_exit_2(capsys, extra, words, tmp_path):
    out_file = tmp_path / "m.csv"
    code, out, err = cli(capsys, "traj", "--robot", ARM, "--from", *PICK, "--to", *PLACE, *extra, "--csv", out_file)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not out_file.exists()


def test_cli_near_with_joint_values_or_a_line_is_refused(capsys):
    code, _, err = cli(capsys, "traj", "--robot", ARM, "--from-q", 0, 0, 0, 0, "--to-q", 1, 1, 1, 1, "--near")
    assert code == 2 and "--near chooses the solutions of hand points" in err
    code, _, err = cli(capsys, "traj", "--robot", ARM, "--line", *PICK, *PLACE, "--pitch", -90, "--near")
    assert code == 2 and "--near chooses the solutions of a joint-space motion's hand points" in err


# ------------------------------------------------------------------------------------------- study
STUDY = f'''angle_unit = "rad"
robot = "{ARM}"
[[motion]]
name = "to the point"
from = {list(PICK)}
to = {list(POINT)}
duration = 1.0
[[motion]]
name = "named"
from = {list(PICK)}
to = {list(POINT)}
branch = "back-down"
duration = 1.0
[[motion]]
name = "nearest"
from = {list(POINT)}
to = {list(PICK)}
near = true
duration = 1.0
'''


def test_study_motions_plan_as_the_library_does(arm):
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study

    a, b, c = plan_study(study_from_toml(STUDY, "s.toml"))
    np.testing.assert_array_equal(a.points_q, kd.plan(arm, PICK, POINT).points_q)
    np.testing.assert_array_equal(b.points_q, kd.plan(arm, PICK, POINT, branch="back-down").points_q)
    _same_pose(arm, b.qf, kd.ik(arm, np.array(POINT)).branch("back-down")[0])
    np.testing.assert_array_equal(c.points_q, kd.plan(arm, POINT, PICK, near=True).points_q)
    assert c.start.family


@pytest.mark.parametrize("old, new, words", [
    ('near = true', 'near = true\nbranch = "front-up"', 'motion 3: branch "front-up": give branch'),
    ('near = true', 'near = "yes"', "motion 3: near must be true, false or a list of 4 joint values"),
    ('near = true', 'near = [0, 0]', "motion 3: near must be a list of 4 numbers"),
])
def test_bad_near_in_a_study_is_one_line(old, new, words):
    from kinedyn.io.config import ConfigError
    from kinedyn.io.study import study_from_toml

    with pytest.raises(ConfigError) as info:
        study_from_toml(STUDY.replace(old, new), "s.toml")
    assert str(info.value).startswith(f"s.toml: {words}")


def test_study_near_needs_hand_points():
    from kinedyn.io.config import ConfigError
    from kinedyn.io.study import study_from_toml

    text = STUDY.replace(f"from = {list(POINT)}\nto = {list(PICK)}\nnear = true",
                         "from_q = [0, 0.4, -1.5, -0.5]\nto_q = [1, 0.4, -1.5, -0.5]\nnear = true")
    with pytest.raises(ConfigError, match="motion 3: near chooses the hand points' solutions"):
        study_from_toml(text, "s.toml")


def test_a_hand_start_with_a_joint_end_plans():
    """start (a hand position) with end_q: the start is solved nearest end_q (this used to fail with a
    TypeError, the end taken for a hand point)."""
    robot = kd.rrr()
    q_end = np.array([0.3, -0.4, 0.9])
    plan = kd.plan(robot, start=(1.3, 1.3, 1.3), end_q=q_end)
    np.testing.assert_allclose(tool_position(robot, plan.q0), (1.3, 1.3, 1.3), atol=1e-9)
    np.testing.assert_array_equal(plan.qf, q_end)
    table = kd.ik(robot, np.array([1.3, 1.3, 1.3]))
    assert plan.start.branch == _nearest_row(robot, table, q_end)


# ------------------------------------------------------------------------------- lines and circles
def test_a_line_without_a_pitch_holds_the_ik_tables_pitch_at_its_start(arm):
    """A 4-axis arm's line given no pitch starts on the IK table's row of the start point (its branch named,
    else the row nearest the rest pose) and holds that row's pitch, -90 deg here (by hand from the tool
    frame); the same as asking for -90 deg."""
    table = kd.ik(arm, np.array(PICK))
    for branch in (None, "front-down"):
        line = kd.plan_line(arm, PICK, PLACE, branch=branch)
        lab = branch or _nearest_row(arm, table, rest_pose(arm))
        assert line.branch == lab
        _same_pose(arm, line.q0, table.branch(lab)[0])
        t = np.linspace(0.0, line.duration, 41)
        q = line.trajectory.sample(t)[0]
        np.testing.assert_allclose(_pitch_of(arm, q), -math.pi / 2, atol=1e-9)
        asked = kd.plan_line(arm, PICK, PLACE, branch=branch, pitch=-math.pi / 2)
        np.testing.assert_allclose(q, asked.trajectory.sample(t)[0], atol=1e-12)
        assert "held at the start's tool pitch as kinedyn ik solves the point" in line.branch_reason
    circle = kd.plan_circle(arm, (0.3, 0.0, 0.1), 0.05)
    _same_pose(arm, circle.q0, kd.ik(arm, np.array([0.35, 0.0, 0.1])).branch(circle.branch)[0])


def test_a_line_from_joints_without_a_pitch_holds_their_pitch(arm):
    q0 = np.radians([20.0, 50.0, -100.0, -20.0])     # pitch 50 - 100 - 20 = -70 deg
    line = kd.plan_line(arm, None, PLACE, start_q=q0)
    np.testing.assert_allclose(line.q0, q0, atol=1e-9)
    np.testing.assert_allclose(_pitch_of(arm, line.points_q), math.radians(-70.0), atol=1e-9)


def test_cli_and_study_lines_without_a_pitch(arm, capsys, tmp_path):
    doc = _json(capsys, "traj", "--robot", ARM, "--line", *PICK, *PLACE)
    lib = kd.plan_line(arm, PICK, PLACE)
    np.testing.assert_allclose(np.array(doc["q"])[[0, -1]], lib.points_q, atol=1e-12)
    out = ok(capsys, "traj", "--robot", ARM, "--line", *PICK, *PLACE)
    assert "tool pitch held at -90 deg" in out
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study

    text = (f'angle_unit = "rad"\nrobot = "{ARM}"\n[[motion]]\nname = "line"\nkind = "line"\nfrom = {list(PICK)}\n'
            f"to = {list(PLACE)}\nduration = 1.0\n")
    (plan,) = plan_study(study_from_toml(text, "s.toml"))
    np.testing.assert_array_equal(plan.points_q, lib.points_q)
