"""Cartesian lines and arcs on 6-joint arms (the tool pose held by the closed-form IK): the hand on
the path and the orientation on the slerp to 1e-9, exact joint rates, the branch kept, and the
failures (a wrist singularity, out of reach, joint limits) said with their reason and place.

Independent routes: forward kinematics of every sample (not the IK that made it), scipy's Slerp for
the orientation (not our Rodrigues formula), finite differences of the joint path for the rates
(not the Jacobian that made them)."""

import numpy as np
import pytest
from rates import assert_exact_rates
from scipy.spatial.transform import Rotation, Slerp

import kinedyn as kd
from kinedyn import fk
from kinedyn.errors import InputError
from kinedyn.trajectory import PathError, cartesian_arc, cartesian_arc_through, cartesian_line

# (arm, start joints, end joints): ordinary poses away from singularities and limits
ARMS = [
    ("ur5e", [0.3, -1.2, 1.4, -1.8, -1.5, 0.2], [0.9, -1.0, 1.0, -1.5, -1.3, 0.8]),
    ("puma560", [0.3, 0.4, -0.5, 0.2, 0.7, 0.2], [0.8, 0.6, -0.9, 0.6, 1.0, -0.3]),
    ("kr6_r900", [0.3, -0.8, 0.9, 0.4, 0.7, 0.2], [0.8, -0.5, 0.6, 0.8, 1.0, -0.3]),
]
T_END = 2.0


def _arm(name):
    return getattr(kd, name)()


def _s(traj, t):
    return traj.profile.sample(t)[0][:, 0]


def _wrap(x):
    return np.remainder(x + np.pi, 2 * np.pi) - np.pi


@pytest.mark.parametrize("name, qa, qb", ARMS, ids=[a[0] for a in ARMS])
@pytest.mark.parametrize("profile", ["cubic", "quintic", "trapezoidal"])
def test_line_holds_the_hand_on_the_line_and_the_orientation_on_the_slerp(name, qa, qb, profile):
    robot = _arm(name)
    A, B = fk(robot, np.array(qa)), fk(robot, np.array(qb))
    tr = cartesian_line(robot, A, B, T_END, profile=profile, branch=np.array(qa))
    # the branch of the start joints, and both ends are those joint vectors (up to whole turns)
    np.testing.assert_allclose(_wrap(tr(0.0) - qa), 0, atol=1e-9)
    np.testing.assert_allclose(_wrap(tr(T_END) - qb), 0, atol=1e-9)
    t = np.linspace(0.0, T_END, 2001)
    q, qd, qdd = tr.sample(t)
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(qd)) and np.all(np.isfinite(qdd))
    T = fk(robot, q)
    s = _s(tr, t)
    np.testing.assert_allclose(T[:, :3, 3], A[:3, 3] + s[:, None] * (B[:3, 3] - A[:3, 3]), rtol=0, atol=1e-9)
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([A[:3, :3], B[:3, :3]])))
    np.testing.assert_allclose(T[:, :3, :3], slerp(s).as_matrix(), rtol=0, atol=1e-9)
    # what the trajectory says of its orientation is what FK gives
    R, w, wd = tr.sample_orientation(t)
    np.testing.assert_allclose(R, T[:, :3, :3], atol=1e-9)
    # one branch all along: each sample is the kept label's IK solution, no jumps
    qb_ik, ok = kd.ik(robot, T).branch(tr.branch)
    assert ok.all()
    np.testing.assert_allclose(_wrap(q - qb_ik), 0, atol=1e-9)
    assert np.abs(np.diff(q, axis=0)).max() < 0.01
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-12)  # rest to rest
    assert_exact_rates(tr, np.linspace(0.05, T_END - 0.05, 25))
    # the tool's twist from the joint rates: J q' = [p'; w] (w the slerp's constant-axis rate)
    J = kd.jacobian(robot, q)
    _, pd, _ = tr.sample_path(t)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, qd), np.concatenate([pd, w], 1), atol=1e-9)
    axis = Rotation.from_matrix(B[:3, :3] @ A[:3, :3].T).as_rotvec()  # world axis times angle
    sd = tr.profile.sample(t)[1][:, 0]
    np.testing.assert_allclose(w, np.outer(sd, axis), atol=1e-12)
    assert tr.warnings == ()


@pytest.mark.parametrize("name, qa, qb", ARMS, ids=[a[0] for a in ARMS])
def test_line_to_a_position_holds_the_start_orientation(name, qa, qb):
    robot = _arm(name)
    A, B = fk(robot, np.array(qa)), fk(robot, np.array(qb))
    tr = cartesian_line(robot, A, B[:3, 3], 1.5, branch=np.array(qa))
    t = np.linspace(0, 1.5, 1501)
    T = fk(robot, tr(t))
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(A[:3, :3], T[:, :3, :3].shape), atol=1e-9)
    np.testing.assert_allclose(T[-1, :3, 3], B[:3, 3], atol=1e-9)
    np.testing.assert_allclose(tr.sample_orientation(t)[1], 0, atol=0)
    assert_exact_rates(tr, np.linspace(0.05, 1.45, 15))


def test_arc_holds_the_orientation_or_turns_it_to_the_end():
    robot = kd.ur5e()
    A = fk(robot, np.array(ARMS[0][1]))
    R0, c = A[:3, :3], A[:3, 3] + [0.0, -0.08, 0.0]
    held = cartesian_arc(robot, c, 0.08, [0, 0, 1], 3.0, start_angle=np.pi / 2, sweep=np.pi, orientation=R0,
                         branch=np.array(ARMS[0][1]))
    t = np.linspace(0, 3, 1501)
    T = fk(robot, held(t))
    np.testing.assert_allclose(np.linalg.norm(T[:, :3, 3] - c, axis=1), 0.08, atol=1e-9)
    np.testing.assert_allclose(T[:, 2, 3], c[2], atol=1e-9)
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(R0, (len(t), 3, 3)), atol=1e-9)
    R1 = Rotation.from_rotvec([0.0, 0.0, 0.4]).as_matrix() @ R0
    turned = cartesian_arc(robot, c, 0.08, [0, 0, 1], 3.0, start_angle=np.pi / 2, sweep=np.pi, orientation=R0,
                           end_orientation=R1, branch=held.branch)
    T = fk(robot, turned(t))
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([R0, R1])))
    np.testing.assert_allclose(T[:, :3, :3], slerp(_s(turned, t)).as_matrix(), atol=1e-9)
    assert_exact_rates(turned, np.linspace(0.1, 2.9, 15))
    # through three points, the start a pose
    via = c + [0.08, 0.0, 0.0]
    end = c + [0.0, -0.08, 0.0]
    thr = cartesian_arc_through(robot, A, via, end, 2.0, branch=held.branch)
    T = fk(robot, thr(np.linspace(0, 2, 801)))
    np.testing.assert_allclose(np.linalg.norm(T[:, :3, 3] - c, axis=1), 0.08, atol=1e-9)
    np.testing.assert_allclose(T[-1, :3, 3], end, atol=1e-9)
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(R0, T[:, :3, :3].shape), atol=1e-9)


# --------------------------------------------------------------------------------- failures
@pytest.mark.parametrize("name, q_mid", [("puma560", [0.3, 0.4, -0.5, 0.2, 0.0, 0.2]),
                                         ("kr6_r900", [0.3, -0.8, 0.9, 0.4, 0.0, 0.2]),
                                         ("ur5e", [0.3, -1.2, 1.4, -1.8, 0.0, 0.2])])
def test_a_line_through_a_wrist_singularity_fails_there(name, q_mid):
    """The line's midpoint is a pose with q5 = 0 (axes 4 and 6 in line): the branch of that pose
    cannot follow the line through it, and the error says when (half way) and where (that pose)."""
    robot = _arm(name)
    Tm = fk(robot, np.array(q_mid))
    d = np.array([0.1, 0.05, 0.02])
    A, B = Tm.copy(), Tm.copy()
    A[:3, 3] -= d
    B[:3, 3] += d
    sol = kd.ik(robot, Tm)
    k = int(np.argmin(np.linalg.norm(_wrap(np.asarray(sol.q) - q_mid), axis=1)))
    label = sol.branches[k]
    with pytest.raises(PathError) as info:
        cartesian_line(robot, A, B, 2.0, branch=label)
    e = info.value
    assert e.reason == "crosses a singularity", str(e)
    assert e.time == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(e.position, Tm[:3, 3], atol=1e-6)
    assert "crosses a singularity at t = " in str(e) and "q6" in str(e)
    assert "\n" not in str(e)


def test_a_line_out_of_reach_fails_where_it_leaves_the_workspace():
    robot = kd.puma560()
    A = fk(robot, np.array(ARMS[1][1]))
    B = A.copy()
    B[:3, 3] = A[:3, 3] + 2.0 * A[:3, 3] / np.linalg.norm(A[:3, 3])
    with pytest.raises(PathError, match="leaves the workspace") as info:
        cartesian_line(robot, A, B, 1.0)
    e = info.value
    # the boundary: reachable just before, not just after (independent of the path's own check)
    s = np.array([e.time - 1e-7, e.time + 1e-7])
    tr_prof = kd.trajectory.cartesian.timing._profile("quintic", 1.0)
    frac = tr_prof.sample(s)[0][:, 0]
    for f, ok in zip(frac, (True, False), strict=True):
        T = A.copy()
        T[:3, 3] = A[:3, 3] + f * (B[:3, 3] - A[:3, 3])
        assert bool(kd.ik(robot, T).reachable) is ok
    np.testing.assert_allclose(e.position, A[:3, 3] + frac.mean() * (B[:3, 3] - A[:3, 3]), atol=1e-6)


def test_a_line_past_a_joint_limit_names_the_joint():
    robot = kd.puma560()
    Tm = fk(robot, np.array([0.3, 0.4, -0.5, 0.2, 0.0, 0.2]))
    A, B = Tm.copy(), Tm.copy()
    A[:3, 3] -= [0.1, 0.05, 0.02]
    B[:3, 3] += [0.1, 0.05, 0.02]
    with pytest.raises(PathError, match="leaves joint 1's limits") as info:
        cartesian_line(robot, A, B, 2.0, branch="back-up-noflip")
    assert info.value.reason == "leaves the joint limits"
    lim = robot.joint_limits[0]
    assert f"[{lim[0]:.6g}, {lim[1]:.6g}]" in str(info.value)


def test_a_near_miss_of_the_wrist_singularity_is_followed_with_a_warning():
    """A line along which q5 stays 0.002 rad (to first order: its direction has no q5 component
    through J^-1): followable, q4 and q6 fast, and a warning names the near-singular passage."""
    robot = kd.puma560()
    q_mid = np.array([0.3, 0.4, -0.5, 0.2, 0.002, 0.2])
    Tm = fk(robot, q_mid)
    row = np.linalg.inv(kd.jacobian(robot, q_mid))[4, :3]
    d = np.cross(row, [0.3, 0.2, 1.0])
    d /= np.linalg.norm(d)
    A, B = Tm.copy(), Tm.copy()
    A[:3, 3] -= 0.05 * d
    B[:3, 3] += 0.05 * d
    tr = cartesian_line(robot, A, B, 1.0, branch=q_mid)
    q, qd, _ = tr.sample(np.linspace(0, 1, 2001))
    assert np.abs(q[:, 4]).min() > 0.0019 and np.all(np.isfinite(qd))
    assert tr.warnings, "expected a near-singular passage"
    w = tr.warnings[0]
    assert w.sigma < 1e-3 * robot.reach and w.task == "pose"
    assert "near a singularity" in str(w) and "angular rows times the reach" in str(w)


def test_arms_without_a_closed_form_for_the_target_are_refused():
    with pytest.raises(InputError, match="give the start as a pose"):
        cartesian_line(kd.ur5e(), [0.3, 0.3, 0.3], [0.4, 0.3, 0.3], 1.0)
    with pytest.raises(InputError, match="places its tool point only"):
        cartesian_line(kd.rrr(), np.eye(4), [2.0, 2.5, 2.5], 1.0)
    with pytest.raises(InputError, match="this 7-joint arm holds the tool's orientation too: give the start as a pose"):
        cartesian_line(kd.panda(), [0.3, 0.3, 0.3], [0.4, 0.3, 0.3], 1.0)
    with pytest.raises(InputError, match="orientation"):
        cartesian_arc(kd.puma560(), [0.4, 0.1, 0.3], 0.05, [0, 0, 1], 1.0)
    with pytest.raises(InputError, match="rotation"):
        cartesian_arc(kd.puma560(), [0.4, 0.1, 0.3], 0.05, [0, 0, 1], 1.0, orientation=2 * np.eye(3))


# ------------------------------------------------------------------------------ the planner
def test_plan_line_on_a_6_joint_arm():
    robot = kd.ur5e()
    qa, qb = np.array(ARMS[0][1]), np.array(ARMS[0][2])
    A, B = fk(robot, qa), fk(robot, qb)
    plan = kd.plan_line(robot, A, B, hand_speed=0.25)
    assert plan.kind == "line" and plan.branch in kd.ik(robot, A).branches
    assert plan.trajectory.hand_peaks()[0] == pytest.approx(0.25, rel=1e-9)
    np.testing.assert_allclose(fk(robot, plan.qf)[:3, :3], B[:3, :3], atol=1e-9)
    # the UR's work-pose shape (q1 near 0, elbow up: front-up since front is the side its zero pose reaches to)
    named = kd.plan_line(robot, A, B, branch="front-up-noflip", vmax=0.5)
    assert named.branch == "front-up-noflip" and named.branch_reason == "as given"
    assert named.trajectory.peaks(1)[0].max() == pytest.approx(0.5, rel=1e-6)
    with pytest.raises(InputError, match="pose labels"):
        kd.plan_line(robot, A, B, branch="front-up")
    circ = kd.plan_circle(robot, A[:3, 3] + [0, -0.05, 0], 0.05, start_angle=np.pi / 2, sweep=np.pi,
                          orientation=A[:3, :3], duration=2.0)
    T = fk(robot, circ.trajectory(np.linspace(0, 2, 201)))
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(A[:3, :3], (201, 3, 3)), atol=1e-9)


# ------------------------------------------------------------------------ the command line
def test_cli_line_on_6_joint_arms(capsys, tmp_path):
    from kinedyn.cli import main
    from kinedyn.transforms import rpy_to_matrix

    csv = tmp_path / "line.csv"
    argv = ["traj", "--robot", "ur5e", "--line", "-0.57", "-0.32", "0.38", "-0.32", "-0.66", "0.42",
            "--rpy", "3.14159", "0", "1.67", "--to-rpy", "2.9", "0.13", "1.64", "--duration", "2", "--csv", str(csv)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "Cartesian line" in out and "slerp" in out and "J q' = [p'; w]" in out
    data = np.genfromtxt(csv, delimiter=",", names=True)
    qcols = [c for c in data.dtype.names if c.startswith("q") and c[1:].isdigit()]
    q = np.column_stack([data[c] for c in qcols])
    T = fk(kd.ur5e(), q)
    a, b = np.array([-0.57, -0.32, 0.38]), np.array([-0.32, -0.66, 0.42])
    d = T[:, :3, 3] - a
    np.testing.assert_allclose(np.cross(d, b - a), 0, atol=1e-9)  # on the line
    R0, R1 = rpy_to_matrix([3.14159, 0, 1.67]), rpy_to_matrix([2.9, 0.13, 1.64])
    np.testing.assert_allclose(T[0, :3, :3], R0, atol=1e-9)
    np.testing.assert_allclose(T[-1, :3, :3], R1, atol=1e-9)


def test_the_general_rate_solve_equals_the_3_joint_fast_path(rng):
    """kinematics.differential: the 3-joint joint_rates (its own 3 x 3 Cramer solve) against the
    plain route, J_v and Jdot_v from jacobian / jacobian_dot and a general linear solve."""
    from kinedyn.kinematics.differential import jacobian_dot, joint_rates, solve_square

    robot = kd.rrr()
    q = rng.uniform(-2, 2, (50, 3))
    q[:, 2] = np.where(np.abs(q[:, 2]) < 0.3, 0.3, q[:, 2])  # away from the stretched arm
    pd, pdd = rng.normal(size=(50, 3)), rng.normal(size=(50, 3))
    qd, qdd = joint_rates(robot, q, pd, pdd)
    Jv = kd.jacobian(robot, q)[:, :3, :]
    qd_ref = solve_square(Jv, pd)
    Jd = jacobian_dot(robot, q, qd_ref)[:, :3, :]
    qdd_ref = solve_square(Jv, pdd - np.einsum("nij,nj->ni", Jd, qd_ref))
    np.testing.assert_allclose(qd, qd_ref, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(qdd, qdd_ref, rtol=1e-8, atol=1e-8)


# ------------------------------------------------------------------------------ study files
def test_study_lines_and_circles_on_a_6_joint_arm(tmp_path):
    from kinedyn.io import ConfigError
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study
    from kinedyn.transforms import rpy_to_matrix

    head = 'robot = "puma560"\n'
    text = head + ('[[motion]]\nkind = "line"\nfrom = [0.4, 0.1, 0.3]\nto = [0.45, -0.05, 0.35]\n'
                   'rpy = [0.0, 3.0, 0.0]\nto_rpy = [0.1, 2.9, 0.0]\nduration = 1.0\nbranch = "front-up-flip"\n'
                   '[[motion]]\nkind = "circle"\ncenter = [0.45, 0.0, 0.3]\nradius = 0.04\nnormal = [0, 0, 1]\n'
                   'rpy = [0.0, 3.0, 0.0]\nduration = 2.0\n')
    study = study_from_toml(text, source=str(tmp_path / "s.toml"))
    line, circle = plan_study(study)
    robot = kd.puma560()
    T = fk(robot, line.trajectory(np.array([0.0, 1.0])))
    np.testing.assert_allclose(T[0, :3, :3], rpy_to_matrix([0.0, 3.0, 0.0]), atol=1e-9)
    np.testing.assert_allclose(T[1, :3, :3], rpy_to_matrix([0.1, 2.9, 0.0]), atol=1e-9)
    np.testing.assert_allclose(T[1, :3, 3], [0.45, -0.05, 0.35], atol=1e-9)
    assert line.branch == "front-up-flip"
    T = fk(robot, circle.trajectory(np.linspace(0, 2, 101)))
    np.testing.assert_allclose(np.linalg.norm(T[:, :3, 3] - [0.45, 0.0, 0.3], axis=1), 0.04, atol=1e-9)
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(rpy_to_matrix([0.0, 3.0, 0.0]), (101, 3, 3)), atol=1e-9)
    for bad, words in [
        (text.replace('branch = "front-up-flip"', 'branch = "front-up"'), "unknown branch"),
        (text.replace("rpy = [0.0, 3.0, 0.0]\nto_rpy", "to_rpy"), "give rpy = [roll, pitch, yaw]"),
        ('[[motion]]\nkind = "line"\nfrom = [1.3, 1.3, 1.3]\nto = [2, 2.5, 2.5]\nrpy = [0, 0, 0]\nduration = 1.0\n',
         "rpy sets the tool's orientation"),
        ('robot = "panda"\n[[motion]]\nkind = "line"\nfrom = [0.3, 0.3, 0.3]\nto = [0.4, 0.3, 0.3]\n'
         'duration = 1.0\n', "a line on this 7-joint arm holds the tool's orientation too: give rpy"),
    ]:
        with pytest.raises(ConfigError, match=words.replace("[", r"\[")):
            study_from_toml(bad, source="s.toml")
