"""Cartesian lines and arcs on 4-axis pitch arms (a waist and three parallel pitch axes): the tool
point on the path and the tool's pitch held or interpolated, to 1e-9, by forward kinematics
(``tool_pitch`` reads the pitch from FK, not from the IK that made the joints), exact joint rates
against finite differences, and the failures said with their reason and place."""

import math

import numpy as np
import pytest
from rates import assert_exact_rates

import kinedyn as kd
from kinedyn import Frame, Link, Robot, fk
from kinedyn.errors import InputError
from kinedyn.kinematics.inverse_lowdof import tool_pitch
from kinedyn.trajectory import PathError, cartesian_arc, cartesian_line

PI = math.pi


def desk_arm():
    """The engineer's 4-axis desktop arm of issue 15: waist on a 0.25 m column, 0.30 m upper arm,
    0.25 m forearm, 0.10 m hand to the gripper point (its x axis the approach direction)."""
    links = [Link(alpha=0.0, a=0.0, d=0.25), Link(alpha=PI / 2, a=0.0, d=0.0), Link(alpha=0.0, a=0.30, d=0.0),
             Link(alpha=0.0, a=0.25, d=0.0)]
    return Robot(links, convention="mdh", tool=Frame.from_xyz_rpy((0.10, 0.0, 0.0)), name="desk arm")


def odd_arm():
    """Another arm of the family, everything the closed form allows off: standard DH, a shoulder and
    a lateral offset, joint offsets, two joints reversed, a tilted and shifted base, a tool frame
    whose z axis is the approach direction."""
    links = [Link(alpha=PI / 2, a=0.05, d=0.3, offset=0.2),
             Link(alpha=0.0, a=0.35, d=0.04, offset=-0.4, direction=-1),
             Link(alpha=PI, a=0.28, d=0.0, offset=0.3),
             Link(alpha=0.0, a=0.08, d=0.0, offset=0.1, direction=-1)]
    return Robot(links, convention="dh", tool=Frame.from_xyz_rpy((0.06, 0.0, 0.01), (0.0, PI / 2, 0.3)),
                 base=Frame.from_xyz_rpy((0.1, -0.2, 0.05), (0.1, -0.05, 0.4)), name="odd arm")


def _wrap(x):
    return np.remainder(x + np.pi, 2 * np.pi) - np.pi


# (arm, start joints, end joints): ordinary poses, away from the waist axis and the stretched arm
CASES = [
    (desk_arm, [0.3, 0.7, -1.9, -0.4], [-0.6, 0.4, -1.5, -0.5]),
    (desk_arm, [0.2, 0.9, -2.2, -0.3], [1.1, 0.5, -1.2, -0.8]),
    (odd_arm, [0.3, 0.5, 1.0, -0.4], [0.8, 0.3, 1.3, -0.9]),
]


@pytest.mark.parametrize("make, qa, qb", CASES, ids=["desk", "desk-2", "odd"])
@pytest.mark.parametrize("held", [True, False], ids=["held", "interpolated"])
def test_line_holds_the_hand_on_the_line_and_the_pitch(make, qa, qb, held):
    robot = make()
    qa, qb = np.array(qa), np.array(qb)
    a, b = fk(robot, qa)[:3, 3], fk(robot, qb)[:3, 3]
    pa, pb = float(tool_pitch(robot, qa)), float(tool_pitch(robot, qb))
    pitch = pa if held else (pa, pb)
    tr = cartesian_line(robot, a, b, 2.0, pitch=pitch, branch=qa)
    np.testing.assert_allclose(_wrap(tr(0.0) - qa), 0, atol=1e-9)
    if not held:
        np.testing.assert_allclose(_wrap(tr(2.0) - qb), 0, atol=1e-9)
    t = np.linspace(0, 2.0, 2001)
    q, qd, qdd = tr.sample(t)
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(qd)) and np.all(np.isfinite(qdd))
    s = tr.profile.sample(t)[0][:, 0]
    np.testing.assert_allclose(fk(robot, q)[:, :3, 3], a + s[:, None] * (b - a), rtol=0, atol=1e-9)
    want = np.full_like(s, pa) if held else pa + s * math.remainder(pb - pa, 2 * PI)
    np.testing.assert_allclose(_wrap(tool_pitch(robot, q) - want), 0, atol=1e-9)
    assert np.abs(np.diff(q, axis=0)).max() < 0.01
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-12)
    assert_exact_rates(tr, np.linspace(0.05, 1.95, 20))
    # the trajectory's own account of the pitch: phi, phi', phi''
    ph, phd, phdd = tr.sample_pitch(t)
    np.testing.assert_allclose(ph, want, atol=1e-12)
    np.testing.assert_allclose(phd[1:-1], np.gradient(ph, t)[1:-1], atol=1e-5)


def test_arc_with_the_gripper_down():
    robot = desk_arm()
    c = np.array([0.32, 0.0, 0.08])
    tr = cartesian_arc(robot, c, 0.06, [0, 0, 1], 3.0, pitch=-PI / 2, branch="front-up")
    t = np.linspace(0, 3, 1501)
    q = tr(t)
    T = fk(robot, q)
    np.testing.assert_allclose(np.linalg.norm(T[:, :3, 3] - c, axis=1), 0.06, atol=1e-9)
    np.testing.assert_allclose(T[:, :3, 0], np.broadcast_to([0.0, 0.0, -1.0], (len(t), 3)), atol=1e-9)  # down
    np.testing.assert_allclose(q[-1], q[0], atol=1e-9)  # a full circle: the arm comes back
    assert_exact_rates(tr, np.linspace(0.1, 2.9, 15))


def test_a_line_out_of_reach_fails_where_it_leaves_the_workspace():
    robot = desk_arm()
    with pytest.raises(PathError, match="leaves the workspace") as info:
        cartesian_line(robot, [0.35, 0.1, 0.05], [0.9, 0.3, 0.05], 1.0, pitch=-PI / 2, branch="front-up")
    e = info.value
    # independent: the wrist (0.10 m above the gripper point) is at the reach of upper arm + forearm
    wrist = e.position + [0.0, 0.0, 0.10]
    shoulder = np.array([0.0, 0.0, 0.25])
    assert np.linalg.norm(wrist - shoulder) == pytest.approx(0.55, abs=1e-9)


def test_a_line_through_the_waist_axis_is_refused_there():
    robot = desk_arm()
    with pytest.raises(PathError, match="passes through the waist axis") as info:
        cartesian_line(robot, [0.3, 0.0, 0.1], [-0.3, 0.0, 0.1], 1.0, pitch=-PI / 2, branch="front-up")
    assert info.value.time == pytest.approx(0.5, abs=1e-8)
    np.testing.assert_allclose(info.value.position, [0.0, 0.0, 0.1], atol=1e-8)


def test_a_line_past_a_joint_limit_names_the_joint():
    robot = desk_arm()
    lim = np.array([[-PI, PI], [-PI, PI], [-PI, PI], [-1.0, 1.0]])
    robot = robot.replace(links=[lk.replace(limits=tuple(lim[i])) for i, lk in enumerate(robot.links)])
    with pytest.raises(PathError, match="leaves joint 4's limits") as info:
        cartesian_line(robot, [0.35, 0.1, 0.05], [0.35, 0.1, 0.05 + 0.1], 1.0, pitch=(-PI / 2, 0.3),
                       branch="front-up")
    assert info.value.reason == "leaves the joint limits"


def test_pitch_is_required_on_a_pitch_arm_and_refused_elsewhere():
    with pytest.raises(InputError, match="give pitch="):
        cartesian_line(desk_arm(), [0.35, 0.1, 0.05], [0.3, 0.1, 0.05], 1.0)
    with pytest.raises(InputError, match="drop pitch"):
        cartesian_line(kd.rrr(), [1.3, 1.3, 1.3], [2, 2.5, 2.5], 1.0, pitch=0.0)
    with pytest.raises(InputError, match="pitch must be"):
        cartesian_line(desk_arm(), [0.35, 0.1, 0.05], [0.3, 0.1, 0.05], 1.0, pitch=(0.0, 1.0, 2.0))
    with pytest.raises(InputError, match="positions"):
        cartesian_line(desk_arm(), np.eye(4), [0.3, 0.1, 0.05], 1.0, pitch=0.0)


def test_plan_line_and_circle_on_a_pitch_arm():
    robot = desk_arm()
    a, b = [0.35, 0.10, 0.05], [0.20, -0.25, 0.15]
    plan = kd.plan_line(robot, a, b, pitch=-PI / 2, hand_speed=0.2)
    # the default branch: the start's solution nearest the rest pose (q = 0), as plan() takes
    sol = kd.ik(robot, np.array(a), pitch=-PI / 2)
    d = np.linalg.norm(_wrap(np.asarray(sol.q)), axis=1)
    d[~np.asarray(sol.valid)] = np.inf
    assert plan.branch == sol.branches[int(np.argmin(d))]
    assert "rest pose" in plan.branch_reason
    assert plan.trajectory.hand_peaks()[0] == pytest.approx(0.2, rel=1e-9)
    T = fk(robot, plan.trajectory(np.linspace(0, plan.duration, 301)))
    np.testing.assert_allclose(T[:, :3, 0], np.broadcast_to([0.0, 0.0, -1.0], (301, 3)), atol=1e-9)
    turned = kd.plan_line(robot, a, b, pitch=(-PI / 2, -PI / 4), branch="elbow-up", vmax=1.0)
    assert turned.branch == "front-up" and turned.branch_reason == "as given"
    assert turned.trajectory.peaks(1)[0].max() == pytest.approx(1.0, rel=1e-6)
    assert float(tool_pitch(robot, turned.qf)) == pytest.approx(-PI / 4, abs=1e-9)
    circ = kd.plan_circle(robot, [0.32, 0.0, 0.08], 0.06, pitch=-PI / 2, duration=3.0)
    assert circ.kind == "circle" and len(circ.waypoints) == 2
    from kinedyn.planning import PlanError

    with pytest.raises(PlanError, match="branch must be one of front-up"):
        kd.plan_line(robot, a, b, pitch=-PI / 2, branch="front-up-flip")
    with pytest.raises(PlanError, match="pitch must be"):
        kd.plan_line(robot, a, b, pitch=(0.0, 1.0, 2.0))
    # no pitch: the planner holds the start's as kinedyn ik solves the point (here -90 deg, the same path);
    # the trajectory layer itself still needs one
    alone = kd.plan_line(robot, a, b, hand_speed=0.2)
    t = np.linspace(0, plan.duration, 31)
    np.testing.assert_allclose(alone.trajectory(t), plan.trajectory(t), atol=1e-12)
    with pytest.raises(InputError, match="give pitch="):
        kd.trajectory.cartesian_line(robot, a, b, 1.0)


def test_cli_line_on_a_4_axis_arm(capsys, tmp_path):
    from kinedyn.cli import main

    arm, csv = tmp_path / "desk.toml", tmp_path / "line.csv"
    kd.save_robot(desk_arm(), arm)
    argv = ["traj", "--robot", str(arm), "--line", "0.35", "0.10", "0.05", "0.20", "-0.25", "0.15", "--pitch", "-90",
            "-45", "--deg", "--duration", "2", "--csv", str(csv)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "tool pitch from -90 to -45 deg" in out and "[J_v; n J_w] q' = [p'; pitch']" in out
    data = np.genfromtxt(csv, delimiter=",", names=True)
    q = np.column_stack([data[c] for c in data.dtype.names if c.startswith("q") and c[1:].isdigit()])
    robot = kd.load_robot(arm)
    T = fk(robot, q)
    a, b = np.array([0.35, 0.10, 0.05]), np.array([0.20, -0.25, 0.15])
    np.testing.assert_allclose(np.cross(T[:, :3, 3] - a, b - a), 0, atol=1e-9)
    ph = tool_pitch(robot, q)
    assert ph[0] == pytest.approx(-PI / 2, abs=1e-9) and ph[-1] == pytest.approx(-PI / 4, abs=1e-9)
    # pitch linear in the hand's progress along the line
    frac = (T[:, :3, 3] - a) @ (b - a) / ((b - a) @ (b - a))
    np.testing.assert_allclose(ph, -PI / 2 + frac * PI / 4, atol=1e-9)


def test_study_lines_and_circles_on_a_4_axis_arm(tmp_path):
    from kinedyn.io import ConfigError
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study

    arm = tmp_path / "desk.toml"
    kd.save_robot(desk_arm(), arm)
    text = (f'robot = "{arm}"\n[[motion]]\nkind = "line"\nfrom = [0.35, 0.10, 0.05]\nto = [0.20, -0.25, 0.15]\n'
            'pitch = [-1.5707963267948966, -0.7853981633974483]\nduration = 2.0\nbranch = "elbow-up"\n'
            '[[motion]]\nkind = "circle"\ncenter = [0.32, 0.0, 0.08]\nradius = 0.06\nnormal = [0, 0, 1]\n'
            'pitch = -1.5707963267948966\nhand_speed = 0.1\n')
    line, circle = plan_study(study_from_toml(text, source=str(tmp_path / "s.toml")))
    robot = kd.load_robot(arm)
    q = line.trajectory(np.linspace(0, 2, 201))
    ph = tool_pitch(robot, q)
    assert ph[0] == pytest.approx(-PI / 2, abs=1e-9) and ph[-1] == pytest.approx(-PI / 4, abs=1e-9)
    np.testing.assert_allclose(fk(robot, q[-1])[:3, 3], [0.20, -0.25, 0.15], atol=1e-9)
    assert line.branch == "front-up"
    T = fk(robot, circle.trajectory(np.linspace(0, circle.duration, 101)))
    np.testing.assert_allclose(T[:, :3, 0], np.broadcast_to([0.0, 0.0, -1.0], (101, 3)), atol=1e-9)
    assert circle.trajectory.hand_peaks()[0] == pytest.approx(0.1, rel=1e-9)
    # a circle without its pitch: the start's as kinedyn ik solves the point, -90 deg here, held
    _, alone = plan_study(study_from_toml(text.replace("pitch = -1.5707963267948966\n", ""), source="s.toml"))
    t = np.linspace(0, circle.duration, 31)
    np.testing.assert_allclose(alone.trajectory(t), circle.trajectory(t), atol=1e-12)
    for bad, words in [
        (text.replace('branch = "elbow-up"', 'branch = "front-up-flip"'), "unknown branch"),
        (text.replace("pitch = [-1.5707963267948966, -0.7853981633974483]", "pitch = [1, 2, 3]"),
         "pitch must be one angle or two"),
        (text.replace("pitch = -1.5707963267948966\n", "rpy = [0, 0, 0]\n"), "rpy sets the tool's orientation"),
        ('[[motion]]\nkind = "line"\nfrom = [1.3, 1.3, 1.3]\nto = [2, 2.5, 2.5]\npitch = 0.0\nduration = 1.0\n',
         "pitch is the tool's pitch of a 4-axis arm"),
    ]:
        with pytest.raises(ConfigError, match=words.replace("[", r"\[")):
            study_from_toml(bad, source="s.toml")
