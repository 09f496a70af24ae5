"""Redundant targets and motion warnings, on the engineer's 4-axis desktop arm of issue 15 (waist,
shoulder, elbow, wrist pitch; 0.25 / 0.30 / 0.25 / 0.10 m, 0.5 kg payload: tests/data/engineer_arm.toml).

Independent routes: the arm's whole family of solutions for a hand point, written here from its
geometry (tool pitch phi as the family's parameter, the planar 2-link solution for the wrist), checked
by forward kinematics; many numeric IK samples of the family; the plain Newton-Euler recursion
(dynamics/reference.py) for the torques; the holding torque of the shoulder by hand (weights times
lever arms).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.dynamics import reference, torque_components
from kinedyn.kinematics import tool_position
from kinedyn.planning import motion_warnings, rest_pose

ARM = Path(__file__).parent / "data" / "engineer_arm.toml"
D1, A2, A3, A4 = 0.25, 0.30, 0.25, 0.10
MASS = (0.6, 0.4, 0.3, 0.1)
PAYLOAD = 0.5
PICK, PLACE = (0.30, 0.20, 0.05), (0.10, -0.35, 0.05)


@pytest.fixture(scope="module")
def arm():
    return kd.load_robot(ARM)


def family(p, count=20001):
    """Every solution of the hand point p (3,), sampled over the tool pitch phi: (k, 4), angles in
    (-pi, pi] (the arm's limits)."""
    x, y, z = p
    out = []
    for q1, r in ((np.arctan2(y, x), np.hypot(x, y)), (np.arctan2(y, x) + np.pi, -np.hypot(x, y))):
        phi = np.linspace(-np.pi, np.pi, count)
        wr, wz = r - A4 * np.cos(phi), z - D1 - A4 * np.sin(phi)      # the wrist point in the arm's plane
        c3 = (wr**2 + wz**2 - A2**2 - A3**2) / (2 * A2 * A3)
        ok = np.abs(c3) <= 1
        for sign in (1, -1):
            q3 = sign * np.arccos(np.clip(c3, -1, 1))
            q2 = np.arctan2(wz, wr) - np.arctan2(A3 * np.sin(q3), A2 + A3 * np.cos(q3))
            q = np.stack([np.full_like(phi, q1), q2, q3, phi - q2 - q3], -1)[ok]
            out.append(q)
    q = np.concatenate(out)
    return np.pi - np.mod(np.pi - q, 2 * np.pi)


def test_the_family_written_here_reaches_the_point(arm):
    for p in (PICK, PLACE):
        F = family(p)
        assert len(F) > 10000
        np.testing.assert_allclose(tool_position(arm, F), np.broadcast_to(p, F.shape[:1] + (3,)), atol=1e-12)


def test_a_redundant_target_is_a_family_and_the_plan_takes_the_nearest_solution(arm):
    """With near (a point alone searched over its whole family, as kinedyn ik --near; without it the point
    is solved at the default pitch, tests/test_plan_default_pitch.py): start, the solution nearest the
    rest pose (q = 0, inside these limits); end, nearest the start. Checked against the whole family (the
    nearest on a fine grid of its parameter) and against 400 numeric IK solutions from random starts:
    none is nearer."""
    plan = kd.plan(arm, PICK, PLACE, near=True)
    assert plan.start.family and plan.end.family
    assert "the one nearest the rest pose, q = 0 within the joint limits; tool pitch -103.2 deg" in plan.start.how
    assert "the one nearest the start; tool pitch -102.5 deg" in plan.end.how
    np.testing.assert_allclose(_pitch_of(arm, plan.points_q), [plan.start.pitch, plan.end.pitch], atol=1e-12)
    assert plan.start.how.startswith("one of a family of solutions")
    np.testing.assert_array_equal(rest_pose(arm), np.zeros(4))
    np.testing.assert_allclose(tool_position(arm, plan.points_q), [PICK, PLACE], atol=1e-9)
    lim = arm.joint_limits
    assert np.all((plan.points_q >= lim[:, 0]) & (plan.points_q <= lim[:, 1]))
    rng = np.random.default_rng(7)
    for w, ref in ((plan.start, np.zeros(4)), (plan.end, plan.q0)):
        chosen = np.linalg.norm(w.q - ref)
        grid = np.linalg.norm(family(w.position) - ref, axis=1).min()
        assert chosen <= grid + 1e-6 and chosen >= grid - 1e-3   # the grid's step is 3e-4 rad in phi
        starts = rng.uniform(lim[:, 0], lim[:, 1], (400, 4))
        samples = kd.ik(arm, np.broadcast_to(w.position, (400, 3)), q0=starts)
        q = samples.q[:, 0][samples.valid[:, 0]]
        assert len(q) > 300
        np.testing.assert_allclose(tool_position(arm, q), np.broadcast_to(w.position, q.shape[:1] + (3,)), atol=1e-9)
        assert chosen <= np.linalg.norm(q - ref, axis=1).min() + 1e-9
    # one policy, no random pick: planned again, the same joints
    again = kd.plan(arm, PICK, PLACE, near=True)
    np.testing.assert_array_equal(again.points_q, plan.points_q)
    np.testing.assert_array_equal(kd.plan(arm, PICK, PLACE, near=np.zeros(4)).points_q, plan.points_q)
    assert plan.warnings == () and plan.checks == ()


def test_rest_pose_is_zero_moved_into_the_limits(arm):
    lim = np.array([[-1.0, 1.0], [0.2, 2.0], [-2.0, -0.5], [-3.0, 3.0]])
    links = tuple(lk.replace(limits=tuple(row)) for lk, row in zip(arm.links, lim, strict=True))
    np.testing.assert_array_equal(rest_pose(arm.replace(links=links)), [0.0, 0.2, -0.5, 0.0])


def _over_the_head(arm):
    """The old default's case: the place point reached over the head, the waist half a turn round
    (106 deg) and the upper arm leaning back, the gripper pointing down (the solution of the family
    whose tool x axis points down most)."""
    F = family(PLACE)
    back = F[np.abs(F[:, 0] - np.arctan2(PLACE[1], PLACE[0])) > 1]
    down = back[np.argmin(kd.fk(arm, back)[:, 2, 0])]
    assert abs(np.degrees(down[0]) - 105.95) < 0.01 and down[1] > np.pi / 2
    return down


def test_the_over_the_head_motion_warns_and_the_nearest_one_does_not(arm):
    near = kd.plan(arm, PICK, PLACE)
    over = kd.plan(arm, start_q=near.q0, end_q=_over_the_head(arm))
    kinds = [c.kind for c in over.checks]
    assert kinds == ["hand-detour", "elbow-over-head"]
    assert over.warnings == tuple(c.message for c in over.checks)
    detour, elbow = over.checks
    # the hand's excursion, by hand: height z and distance from the waist axis (the world z axis)
    t = np.linspace(0.0, over.duration, 401)
    hand = tool_position(arm, over.trajectory.sample(t)[0])
    h, r = hand[:, 2], np.hypot(hand[:, 0], hand[:, 1])
    ends = np.array([PICK, PLACE])
    hb, rb = ends[:, 2], np.hypot(ends[:, 0], ends[:, 1])
    outside = np.hypot(np.maximum(hb.min() - h, 0) + np.maximum(h - hb.max(), 0),
                       np.maximum(rb.min() - r, 0) + np.maximum(r - rb.max(), 0))
    assert detour.distance == pytest.approx(outside.max(), abs=1e-12)
    assert detour.margin == pytest.approx(max(0.1 * np.linalg.norm(np.subtract(PICK, PLACE)), 0.05 * arm.reach))
    assert hand[:, 2].max() > 0.85 and detour.distance > 0.8       # the hand goes up over the arm
    np.testing.assert_allclose(tool_position(arm, over.trajectory.sample(detour.t)[0]), detour.point, atol=1e-12)
    # the elbow crosses over the shoulder with the upper arm vertical: a2 = 0.30 m above it, at the waist axis
    assert elbow.distance == pytest.approx(A2, abs=1e-4)
    np.testing.assert_allclose(elbow.point, (0.0, 0.0, D1 + A2), atol=1e-3)
    q2 = over.trajectory.sample(elbow.t)[0][1]
    assert q2 == pytest.approx(np.pi / 2, abs=1e-3)
    assert "the elbow passes over the head" in elbow.message and "0.3 m above the shoulder" in elbow.message
    assert motion_warnings(arm, over) == over.checks


def test_the_nearest_motion_needs_the_smaller_shoulder_motor(arm):
    """The shoulder's peak torque on the chosen motion is the low one: the over-the-head motion
    needs 2.6 times more. Both by the batched RNEA and the plain Newton-Euler recursion; the
    holding torque at the end by hand."""
    near = kd.plan(arm, PICK, PLACE, near=True)
    over = kd.plan(arm, start_q=near.q0, end_q=_over_the_head(arm))
    peaks = []
    for p in (near, over):
        t, q, qd, qdd = p.sample(0.01)
        tau = torque_components(arm, q, qd, qdd)["total"]
        ref = np.array([reference.rnea(arm, *x) for x in zip(q, qd, qdd, strict=True)])
        np.testing.assert_allclose(tau, ref, atol=1e-10)
        peaks.append(np.abs(tau[:, 1]).max())
    assert peaks[0] == pytest.approx(3.660, abs=1e-3) and peaks[1] == pytest.approx(9.631, abs=1e-3)
    # held still at the end pose, the shoulder carries weights times their reach in the arm's plane
    q1, q2, q3, q4 = near.qf
    c2, c23, c234 = np.cos(q2), np.cos(q2 + q3), np.cos(q2 + q3 + q4)
    wrist = A2 * c2 + A3 * c23
    lever = (0.15 * c2, A2 * c2 + 0.125 * c23, wrist + 0.05 * c234, wrist + A4 * c234)
    hold = 9.81 * (sum(m * x for m, x in zip(MASS[1:], lever, strict=False)) + PAYLOAD * lever[-1])
    zero = np.zeros(4)
    assert reference.rnea(arm, near.qf, zero, zero)[1] == pytest.approx(hold, abs=1e-12)
    assert torque_components(arm, near.qf, zero, zero)["total"][1] == pytest.approx(hold, abs=1e-12)


def test_the_report_motion_does_not_warn():
    assert kd.plan(kd.rrr(), (1.3, 1.3, 1.3), (2.0, 2.5, 2.5)).checks == ()


def test_a_waist_swing_is_no_detour_but_a_detour_through_a_via_point_is(arm):
    """The same arm shape half a turn round the waist: the hand's arc keeps its height and distance
    from the waist axis, so no warning. Through a via point that reaches the place point over the
    head and back, the hand leaves the box of the three waypoints (the elbow turns over and back: the
    hand ends on its side, so no elbow warning)."""
    q0 = np.array([0.0, 0.4, -1.5, -0.5])
    swing = kd.plan(arm, start_q=q0, end_q=q0 + [np.pi - 0.1, 0, 0, 0])
    assert swing.checks == ()
    near = kd.plan(arm, PICK, PLACE)
    there_and_back = kd.plan(arm, start_q=near.q0, via_q=[_over_the_head(arm)], end_q=near.qf, duration=2.0)
    assert [c.kind for c in there_and_back.checks] == ["hand-detour"]
    assert there_and_back.warnings[0].startswith("the hand leaves the box of its 3 waypoints by ")


def _cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_prints_each_warning_on_one_line_naming_the_motion(arm, capsys):
    near = kd.plan(arm, PICK, PLACE, near=True)
    q0 = [f"{x:.12f}" for x in near.q0]
    qf = [f"{x:.12f}" for x in _over_the_head(arm)]
    for command in ("traj", "torques"):
        code, out, err = _cli(capsys, command, "--robot", str(ARM), "--from-q", *q0, "--to-q", *qf, "--rad")
        lines = err.splitlines()
        assert code == 0 and len(lines) == 2, err
        assert lines[0].startswith("kinedyn: warning: the motion from q = (0.588, ") and "the hand leaves" in lines[0]
        assert "the elbow passes over the head at t = 0.505 s, 0.3 m above the shoulder" in lines[1]
    code, out, err = _cli(capsys, "traj", "--robot", str(ARM), "--from", *map(str, PICK), "--to", *map(str, PLACE))
    assert code == 0 and err == ""
    assert "IK at the start (0.3000, 0.2000, 0.0500) m, tool pitch -90 deg: chosen branch front-up" in out
    code, out, err = _cli(capsys, "traj", "--robot", str(ARM), "--from", *map(str, PICK), "--to", *map(str, PLACE),
                          "--near")
    assert code == 0 and err == ""
    assert "IK at the start (0.3000, 0.2000, 0.0500) m: one of a family of solutions" in out
    for near in ((), ("--near",)):
        code, out, err = _cli(capsys, "traj", "--robot", str(ARM), "--from", *map(str, PICK), "--to",
                              *map(str, PLACE), "--json", *near)
        doc = json.loads(out)
        assert doc["start"]["family"] is bool(near) and doc["warnings"] == []


def test_the_report_shows_the_warnings_of_its_motions(arm, tmp_path):
    from kinedyn.io.study import load_study
    from kinedyn.report.build import build_report

    near = kd.plan(arm, PICK, PLACE, near=True)
    qf = _over_the_head(arm)
    study = tmp_path / "study.toml"
    study.write_text(f'angle_unit = "rad"\nrobot = "{ARM}"\n'
                     f'[[motion]]\nname = "place over the head"\nfrom_q = {near.q0.tolist()}\n'
                     f"to_q = {qf.tolist()}\nduration = 1.0\n[[motion]]\nname = \"place\"\nfrom = {list(PICK)}\n"
                     f'to = {list(PLACE)}\nduration = 1.0\n[sections]\ninclude = ["trajectory"]\n'
                     '[output]\nformats = ["md"]\nanimation = false\n')
    build_report(load_study(study), tmp_path / "out")
    md = (tmp_path / "out" / "report.md").read_text()
    assert md.count("Warning: the elbow passes over the head at t = 0.505 s") == 1
    assert md.count("Warning: the hand leaves the box of its end points") == 1


# ----------------------------------------------------------------------------------- tool pitch
def _pitch_of(arm, q):
    """The tool's pitch (rad) at q (..., 4) by hand: the approach direction is the tool's x axis (its z
    axis lies along the pitch axes); its angle from the horizontal direction pointing away from the
    waist axis (the world z axis) through the tool point."""
    T = kd.fk(arm, q)
    x, p = T[..., :3, 0], T[..., :3, 3]
    out = p[..., :2] / np.linalg.norm(p[..., :2], axis=-1, keepdims=True)
    return np.arctan2(x[..., 2], np.einsum("...i,...i->...", x[..., :2], out))


def test_pick_and_place_with_the_gripper_down_stays_in_its_box_and_needs_the_low_shoulder_torque(arm):
    """Issue 15's case: pitch = -90 deg at both ends. The plan takes the front-up solution at both ends
    (nearest the rest pose, then nearest the start), the hand stays inside the box of its ends plus the
    margin (no warning), and the shoulder's peak torque is the low one: the over-the-head solution of the
    same place point (waist half a turn round, back-up) needs 2.6 times more (plain Newton-Euler)."""
    plan = kd.plan(arm, PICK, PLACE, pitch=-np.pi / 2)
    assert [w.branch for w in plan.waypoints] == ["front-up", "front-up"]
    assert [w.pitch for w in plan.waypoints] == [-np.pi / 2, -np.pi / 2]
    assert not plan.start.family
    assert plan.start.how == "the solution nearest the rest pose, q = 0 within the joint limits"
    np.testing.assert_allclose(tool_position(arm, plan.points_q), [PICK, PLACE], atol=1e-12)
    np.testing.assert_allclose(_pitch_of(arm, plan.points_q), -np.pi / 2, atol=1e-12)
    np.testing.assert_allclose(plan.points_q[:, 1:].sum(1), -np.pi / 2, atol=1e-12)   # q2 + q3 + q4, by hand
    assert plan.checks == () and plan.warnings == ()
    t = np.linspace(0, 1, 1001)
    hand = tool_position(arm, plan.trajectory.sample(t)[0])
    margin = max(0.1 * np.linalg.norm(np.subtract(PICK, PLACE)), 0.05 * arm.reach)
    r = np.hypot(hand[:, 0], hand[:, 1])
    rb = np.hypot([PICK[0], PLACE[0]], [PICK[1], PLACE[1]])
    assert np.all(np.abs(hand[:, 2] - 0.05) <= margin) and np.all((r >= rb.min() - margin) & (r <= rb.max() + margin))
    # every solution at the place point with the gripper down; the over-the-head one is back-up
    at_place = plan.end.solutions
    back = np.asarray(at_place.branch("back-up")[0])
    np.testing.assert_allclose(back, _over_the_head(arm), atol=1e-3)   # the family's grid point nearest it
    over = kd.plan(arm, start_q=plan.q0, end_q=back)
    assert [c.kind for c in over.checks] == ["hand-detour", "elbow-over-head"]
    peak = []
    for p in (plan, over):
        _, q, qd, qdd = p.sample(0.01)
        tau = np.array([reference.rnea(arm, *x) for x in zip(q, qd, qdd, strict=True)])
        peak.append(np.abs(tau[:, 1]).max())
    assert peak[0] == pytest.approx(3.602, abs=1e-3) and peak[1] > 2.5 * peak[0]
    # the low one is about the weights' holding torque at the place point (where the shoulder peaks), by hand
    q1, q2, q3, q4 = plan.qf
    c2, c23, c234 = np.cos(q2), np.cos(q2 + q3), np.cos(q2 + q3 + q4)
    wrist = A2 * c2 + A3 * c23
    lever = (0.15 * c2, A2 * c2 + 0.125 * c23, wrist + 0.05 * c234, wrist + A4 * c234)
    hold = 9.81 * (sum(m * x for m, x in zip(MASS[1:], lever, strict=False)) + PAYLOAD * lever[-1])
    assert reference.rnea(arm, plan.qf, np.zeros(4), np.zeros(4))[1] == pytest.approx(hold, abs=1e-12)
    assert hold == pytest.approx(3.604, abs=1e-3) and abs(peak[0] - hold) < 0.01


def test_without_a_pitch_the_nearest_solution_of_the_family_is_the_global_one(arm):
    """A position alone on the pitch arm with near: the planner searches the whole family (every pitch,
    every branch) for the solution nearest the given joints; brute force over the family agrees for random
    points and random start joints, within the grid's resolution. Without near the end is the IK table's
    solution (default pitch) nearest the given joints: never nearer than the family's nearest."""
    rng = np.random.default_rng(11)
    lim = arm.joint_limits
    for _ in range(12):
        p = tool_position(arm, rng.uniform(-2.5, 2.5, 4))
        q_start = rng.uniform(lim[:, 0], lim[:, 1])
        plan = kd.plan(arm, start_q=q_start, end=p, near=True)
        assert plan.end.family and plan.end.how.startswith("one of a family of solutions")
        np.testing.assert_allclose(tool_position(arm, plan.qf), p, atol=1e-9)
        chosen = np.linalg.norm(plan.qf - q_start)
        grid = np.linalg.norm(family(p) - q_start, axis=1).min()
        assert grid - 1e-3 <= chosen <= grid + 1e-9
        table = kd.plan(arm, start_q=q_start, end=p)
        assert not table.end.family and table.end.branch in kd.ik(arm, p).branches
        np.testing.assert_allclose(kd.fk(arm, table.qf), kd.fk(arm, kd.ik(arm, p).branch(table.end.branch)[0]),
                                   atol=1e-12)
        assert np.linalg.norm(table.qf - q_start) >= chosen - 1e-9


def test_a_named_branch_is_the_ik_tables_with_or_without_a_pitch_but_not_with_near(arm):
    """A named branch takes that label at every hand point, at the pitch given or, without one, at the
    default pitch as kinedyn ik solves the point (the same as asking for -90 deg where the branch can point
    down). Near searches a point without a pitch over its family, which has no labels: not with a branch."""
    plan = kd.plan(arm, PICK, PLACE, pitch=-np.pi / 2, branch="front-down")
    assert [w.branch for w in plan.waypoints] == ["front-down", "front-down"]
    assert plan.branch_reason == "as given"
    alone = kd.plan(arm, PICK, PLACE, branch="front-down")
    assert [w.branch for w in alone.waypoints] == ["front-down", "front-down"]
    np.testing.assert_allclose(alone.points_q, plan.points_q, atol=1e-12)
    with pytest.raises(kd.planning.PlanError, match="give branch .* or near .*, not both"):
        kd.plan(arm, PICK, PLACE, branch="front-down", near=True)
    with pytest.raises(kd.planning.PlanError, match="give branch .* or near .*, not both"):
        kd.plan(arm, PICK, PLACE, pitch=[-np.pi / 2, None], branch="front-down", near=True)
    mixed = kd.plan(arm, PICK, PLACE, pitch=[-np.pi / 2, None])
    assert not mixed.start.family and not mixed.end.family
    np.testing.assert_allclose(mixed.points_q, kd.plan(arm, PICK, PLACE, pitch=-np.pi / 2).points_q, atol=1e-12)
    mixed = kd.plan(arm, PICK, PLACE, pitch=[-np.pi / 2, None], near=True)
    assert not mixed.start.family and mixed.end.family


@pytest.mark.parametrize("pitch, words", [
    (-90.0, "pitch must be within +-pi rad (+-180 deg), got -90"),
    (float("nan"), "pitch must be a finite angle (rad), got nan"),
    ((0.1, 0.2, 0.3),
     "pitch needs 1 value (every hand point) or 2 (one per hand point: start, via points, end), got 3"),
    ("down", "pitch must be an angle (rad) or one per hand point, got 'down'"),
    ([None, "x"], "pitch must be a finite angle (rad), got 'x'"),
])
def test_bad_pitch_values_are_refused_naming_pitch(arm, pitch, words):
    with pytest.raises(kd.planning.PlanError) as info:
        kd.plan(arm, PICK, PLACE, pitch=pitch)
    assert str(info.value) == words


def test_pitch_on_an_arm_that_cannot_take_one_is_refused():
    with pytest.raises(kd.planning.PlanError, match="pitch: this 3-joint arm places its tool point only"):
        kd.plan(kd.rrr(), (1.3, 1.3, 1.3), (2.0, 2.5, 2.5), pitch=0.0)
    arm = kd.load_robot(ARM)
    skew = arm.replace(links=(*arm.links[:2], arm.links[2].replace(alpha=np.pi / 2), arm.links[3]))
    with pytest.raises(kd.planning.PlanError, match="a tool pitch needs an arm with a waist and three parallel"):
        kd.plan(skew, PICK, PLACE, pitch=0.0)


def test_a_pitch_on_a_six_joint_arm_is_a_family_solved_nearest_the_rest_pose_then_the_start():
    from kinedyn.kinematics.inverse_lowdof import tool_pitch

    ur = kd.ur5e()
    a, b = (0.4, 0.2, 0.3), (0.3, -0.3, 0.4)
    plan = kd.plan(ur, a, b, pitch=-np.pi / 2)
    assert plan.start.family and plan.end.family and plan.end.how.endswith("the one nearest the start")
    np.testing.assert_allclose(tool_position(ur, plan.points_q), [a, b], atol=1e-9)
    np.testing.assert_allclose(tool_pitch(ur, plan.points_q), -np.pi / 2, atol=1e-9)


STUDY = f'''angle_unit = "rad"
robot = "{ARM}"
[[motion]]
name = "pick to place"
from = {list(PICK)}
to = {list(PLACE)}
pitch = -1.5707963267948966
duration = 1.0
[[motion]]
name = "over a via point"
kind = "via"
points = [{list(PICK)}, [0.3, 0.0, 0.2], {list(PLACE)}]
pitch = [-1.5707963267948966, -0.5, -1.5707963267948966]
durations = [0.5, 0.5]
branch = "front-up"
'''


def test_study_motions_with_pitch_plan_as_the_library_does():
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study

    study = study_from_toml(STUDY, "pitch.toml")
    assert study.motions[0].pitch == -np.pi / 2 and study.motions[1].pitch == (-np.pi / 2, -0.5, -np.pi / 2)
    a, b = plan_study(study)
    arm = study.robot
    np.testing.assert_array_equal(a.points_q, kd.plan(arm, PICK, PLACE, pitch=-np.pi / 2).points_q)
    ref = kd.plan(arm, PICK, PLACE, via=[(0.3, 0.0, 0.2)], pitch=[-np.pi / 2, -0.5, -np.pi / 2], branch="front-up",
                  durations=[0.5, 0.5])
    np.testing.assert_array_equal(b.points_q, ref.points_q)
    np.testing.assert_allclose(_pitch_of(arm, b.points_q), [-np.pi / 2, -0.5, -np.pi / 2], atol=1e-12)


@pytest.mark.parametrize("line, words", [
    ("pitch = -90", 'motion 1: pitch must be within +-3.14159 rad, got -90 (an angle in degrees? then write '
                    'angle_unit = "deg" at the top)'),
    ("pitch = [1.0, 2.0, 3.0]", "motion 1: pitch must be an angle (rad) or a list of 2 (one per hand point), got "
                                "[1.0, 2.0, 3.0]"),
    ('pitch = "down"', 'motion 1: pitch must be an angle (rad) or a list of 2 (one per hand point), got "down"'),
    ("pitch = nan", "motion 1: pitch must be finite angles (rad), got nan"),
])
def test_bad_pitch_in_a_study_file_is_one_line(line, words):
    from kinedyn.io.config import ConfigError
    from kinedyn.io.study import study_from_toml

    text = STUDY.replace("pitch = -1.5707963267948966", line, 1)
    with pytest.raises(ConfigError) as info:
        study_from_toml(text, "pitch.toml")
    assert str(info.value) == f"pitch.toml: {words}"


def test_study_pitch_needs_hand_positions_and_a_pitch_arm():
    from kinedyn.io.config import ConfigError
    from kinedyn.io.study import study_from_toml

    joints = "from_q = [0, 0.4, -1.5, -0.5]\nto_q = [1, 0.4, -1.5, -0.5]"
    text = STUDY.replace(f"from = {list(PICK)}\nto = {list(PLACE)}", joints, 1)
    with pytest.raises(ConfigError, match="motion 1: pitch sets the tool's pitch at hand positions"):
        study_from_toml(text, "pitch.toml")
    text = STUDY.replace(f'robot = "{ARM}"', 'robot = "rrr"').replace(", [0.3, 0.0, 0.2]", "")
    with pytest.raises(ConfigError, match="motion 1: pitch: this 3-joint arm places its tool point only"):
        study_from_toml(text, "pitch.toml")


def test_cli_pitch_in_degrees(arm, capsys):
    argv = ["--robot", str(ARM), "--from", *map(str, PICK), "--to", *map(str, PLACE)]
    code, out, err = _cli(capsys, "traj", *argv, "--pitch", "-90", "--json")
    assert code == 0 and err == ""
    q = np.array(json.loads(out)["q"])
    np.testing.assert_allclose(q[[0, -1]], kd.plan(arm, PICK, PLACE, pitch=-np.pi / 2).points_q, atol=1e-12)
    code, out, err = _cli(capsys, "torques", *argv, "--pitch", "-90", "-80")
    assert code == 0 and err == "" and "IK branch front-up" in out
    code, out, err = _cli(capsys, "traj", *argv, "--pitch", "-90")
    assert code == 0 and "IK at the start (0.3000, 0.2000, 0.0500) m, tool pitch -90 deg: chosen branch front-up" in out


def test_a_study_in_degrees_with_pitch_equals_its_radian_twin():
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study

    rad = study_from_toml(STUDY, "rad.toml")
    text = STUDY.replace("-1.5707963267948966", "-90").replace("-0.5,", "-28.64788975654116,")
    deg = study_from_toml(text.replace('angle_unit = "rad"', 'angle_unit = "deg"'), "deg.toml")
    assert deg.motions[0].pitch == rad.motions[0].pitch == -np.pi / 2
    np.testing.assert_allclose(deg.motions[1].pitch, rad.motions[1].pitch, rtol=0, atol=1e-15)
    for a, b in zip(plan_study(rad), plan_study(deg), strict=True):
        np.testing.assert_allclose(a.points_q, b.points_q, rtol=0, atol=1e-12)
