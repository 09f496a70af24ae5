"""Cartesian lines and arcs on arms without a closed-form pose IK, by numeric continuation: the 7-joint
Panda (redundant: the least joint velocity), a random 6R arm and 5-axis arms given an orientation they
can hold; the failures (out of reach, joint limits, a fold of the solution followed, an orientation a
5-axis arm cannot hold) said with their reason and time; the elbow-over-the-head check on lines.

Independent routes: forward kinematics of every sample (not the corrector that made it), scipy's Slerp
for the orientation, finite differences of the sampled joint path for the rates (not the Jacobian
formulas that made them), the null space of J by an SVD for the least-norm rule, the 5-axis arm's
closed-form IK (every sample is one of its solutions), kinedyn.ik's numeric solver at the end pose.
"""

import numpy as np
import pytest
from rates import assert_exact_rates
from robots import random_robot
from scipy.spatial.transform import Rotation, Slerp
from test_ik_lowdof import pitch_arm

import kinedyn as kd
from kinedyn import Frame, Link, Robot, fk
from kinedyn.errors import InputError
from kinedyn.kinematics import joint_axes
from kinedyn.trajectory import PathError, cartesian_arc, cartesian_line

PANDA_Q = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8])


def _s(traj, t):
    return traj.profile.sample(t)[0][:, 0]


def assert_on_line(traj, A, B, t):
    """The hand on the line from A to B (poses, or B a position) and the orientation on scipy's
    slerp (held where B is a position), to 1e-9, at every t."""
    T = fk(traj.robot, traj(t))
    s = _s(traj, t)
    b = B[:3, 3] if np.shape(B) == (4, 4) else np.asarray(B)
    np.testing.assert_allclose(T[:, :3, 3], A[:3, 3] + s[:, None] * (b - A[:3, 3]), rtol=0, atol=1e-9)
    RB = B[:3, :3] if np.shape(B) == (4, 4) else A[:3, :3]
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([A[:3, :3], RB])))
    np.testing.assert_allclose(T[:, :3, :3], slerp(s).as_matrix(), rtol=0, atol=1e-9)


def assert_continuous(traj, samples=4001, bound=0.01):
    q = traj(np.linspace(0.0, traj.duration, samples))
    assert np.all(np.isfinite(q))
    assert np.abs(np.diff(q, axis=0)).max() < bound


# ------------------------------------------------------------------------------------ the Panda
@pytest.fixture(scope="module")
def panda_line():
    robot = kd.panda()
    A = fk(robot, PANDA_Q)
    B = fk(robot, PANDA_Q + [0.3, 0.2, -0.2, 0.3, 0.2, -0.3, 0.4])
    return robot, A, B, cartesian_line(robot, A, B, 2.0, branch=PANDA_Q)


def test_panda_line_holds_the_hand_on_the_line_and_the_orientation_on_the_slerp(panda_line):
    robot, A, B, tr = panda_line
    assert tr.task.numeric and tr.branch == "numeric" and tr.warnings == ()
    np.testing.assert_allclose(tr(0.0), PANDA_Q, atol=1e-12)  # the start: the given joints' solution
    t = np.linspace(0.0, 2.0, 2001)
    assert_on_line(tr, A, B, t)
    assert_continuous(tr)
    assert_exact_rates(tr, np.linspace(0.05, 1.95, 25))
    q, qd, qdd = tr.sample(t)
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-12)  # rest to rest
    # the twist the rates give: J q' = [p'; w]
    _, pd, _ = tr.sample_path(t)
    w = tr.sample_orientation(t)[1]
    np.testing.assert_allclose(np.einsum("nij,nj->ni", kd.jacobian(robot, q), qd), np.concatenate([pd, w], 1),
                               atol=1e-9)
    lim = robot.joint_limits
    assert np.all((q >= lim[:, 0]) & (q <= lim[:, 1]))


def test_panda_takes_the_least_joint_velocity(panda_line):
    """The redundancy rule: q' has no part along the self-motion (the null vector of J, by an SVD),
    so of the family of solutions at t + dt the path takes the one nearest the solution at t."""
    robot, _, _, tr = panda_line
    t = np.linspace(0.1, 1.9, 19)
    q, qd, _ = tr.sample(t)
    null = np.linalg.svd(kd.jacobian(robot, q))[2][:, -1]  # (N, 7): J null = 0
    np.testing.assert_allclose(np.einsum("ni,ni->n", null, qd), 0, atol=1e-10)
    assert np.linalg.norm(qd, axis=1).min() > 1e-2  # the test means something: the arm moves
    # nearest the instant before: the sample at t + dt against other solutions there (the self-motion
    # moved by +-0.01 along the null vector, put back on the pose by the corrector)
    dt = 1e-3
    st = tr.task
    q1 = tr(t + dt)
    from kinedyn.trajectory.cartesian.timing import _state

    s1 = _state(tr.path, tr.profile, t + dt).s
    for sign in (-1, 1):
        other, ok, _, _ = st.correct(q1 + sign * 0.01 * null, s1)
        assert ok.all()
        assert np.all(np.linalg.norm(other - q, axis=1) > np.linalg.norm(q1 - q, axis=1))


def test_panda_retimed_for_limits_keeps_its_joint_path(panda_line):
    robot, A, B, tr = panda_line
    slow = tr.scaled(2.5)
    t = np.linspace(0.0, 2.0, 51)
    np.testing.assert_allclose(slow(2.5 * t), tr(t), atol=1e-12)
    np.testing.assert_allclose(slow.sample(2.5 * t)[1], tr.sample(t)[1] / 2.5, atol=1e-12)


def test_panda_circle_and_the_planner():
    robot = kd.panda()
    A = fk(robot, PANDA_Q)
    c = A[:3, 3] + [0.0, 0.08, 0.0]
    R1 = Rotation.from_rotvec([0.0, 0.0, 0.5]).as_matrix() @ A[:3, :3]
    tr = cartesian_arc(robot, c, 0.08, [0, 0, 1], 3.0, start_angle=-np.pi / 2, sweep=2 * np.pi,
                       orientation=A[:3, :3], end_orientation=R1, branch=PANDA_Q)
    t = np.linspace(0, 3, 1501)
    T = fk(robot, tr(t))
    np.testing.assert_allclose(np.linalg.norm(T[:, :3, 3] - c, axis=1), 0.08, atol=1e-9)
    np.testing.assert_allclose(T[:, 2, 3], c[2], atol=1e-9)
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([A[:3, :3], R1])))
    np.testing.assert_allclose(T[:, :3, :3], slerp(_s(tr, t)).as_matrix(), atol=1e-9)
    assert_continuous(tr)
    assert_exact_rates(tr, np.linspace(0.1, 2.9, 15))
    # the planner: the start's solution nearest the rest pose, said in the reason; a label is refused
    plan = kd.plan_line(robot, A, A[:3, 3] + [0.0, 0.1, -0.05], hand_speed=0.2)
    assert plan.branch == "numeric" and "nearest the rest pose" in plan.branch_reason
    assert "least joint velocity" in plan.branch_reason
    start = kd.ik(robot, A, q0=kd.planning.rest_pose(robot))
    np.testing.assert_allclose(plan.q0, start.nearest(kd.planning.rest_pose(robot))[0], atol=1e-9)
    assert plan.trajectory.hand_peaks()[0] == pytest.approx(0.2, rel=1e-9)
    with pytest.raises(InputError, match="numeric continuation .* without branch labels: leave branch out"):
        kd.plan_line(robot, A, A[:3, 3] + [0.0, 0.1, 0.0], branch="front-up-noflip")


# ------------------------------------------------------------------- a 6R arm with no closed form
@pytest.mark.parametrize("seed", [0, 2])
def test_random_6r_arm_line(seed):
    rng = np.random.default_rng(seed)
    robot = random_robot(rng, 6, prismatic=False, inertia=False)
    assert robot.ik_geometry.pose is None  # no closed form: numeric
    q0 = rng.uniform(-2, 2, 6)
    q1 = q0 + rng.uniform(-0.2, 0.2, 6)
    A, B = fk(robot, q0), fk(robot, q1)
    tr = cartesian_line(robot, A, B, 1.0, branch=q0)
    assert_on_line(tr, A, B, np.linspace(0, 1, 2001))
    assert_continuous(tr)
    assert_exact_rates(tr, np.linspace(0.05, 0.95, 19))
    # the end is one of the end pose's solutions (kinedyn.ik's numeric search, from random starts)
    sol = kd.ik(robot, B)
    d = np.abs(np.remainder(sol.q - tr(1.0) + np.pi, 2 * np.pi) - np.pi).max(axis=-1)
    assert d[sol.reaches].min() < 1e-8


def test_random_6r_arm_line_across_a_fold_fails_there():
    """This line leaves the solution it follows where that solution meets another (6 solutions before,
    4 after, kinedyn.ik says): a singularity of the path, with its time."""
    rng = np.random.default_rng(1)
    robot = random_robot(rng, 6, prismatic=False, inertia=False)
    q0 = rng.uniform(-2, 2, 6)
    q1 = q0 + rng.uniform(-0.2, 0.2, 6)
    A, B = fk(robot, q0), fk(robot, q1)
    with pytest.raises(PathError) as e:
        cartesian_line(robot, A, B, 1.0, branch=q0)
    assert e.value.reason == "crosses a singularity" and e.value.time == pytest.approx(0.0511, abs=1e-3)
    assert "the solution followed from the start ends there (it meets another solution)" in str(e.value)
    before, after = (kd.ik(robot, _pose(A, B, s)) for s in (0.001, 0.003))
    assert before.reaches.sum() == after.reaches.sum() + 2


def test_a_line_through_a_wrist_singularity_of_a_6r_arm_without_a_closed_form_fails_there():
    """The KR6 with axis 3 tilted by 0.05 rad off axis 2 (no closed form any more), its spherical wrist
    kept: the line's midpoint is a pose with q5 = 0, where axes 4 and 6 line up."""
    base = kd.kr6_r900()
    links = list(base.links)
    links[2] = links[2].replace(alpha=links[2].alpha + 0.05)
    robot = base.replace(links=tuple(links))
    assert robot.ik_geometry.pose is None
    q_mid = np.array([0.3, -0.8, 0.9, 0.4, 0.0, 0.2])
    M = fk(robot, q_mid)
    A = M.copy()
    A[:3, 3] -= [0.05, 0.02, 0.0]
    near = q_mid + [0, 0, 0, 0, 0.05, 0]
    start = kd.ik(robot, A, q0=near).nearest(near)[0]
    with pytest.raises(PathError) as e:
        cartesian_line(robot, A, M[:3, 3] + [0.05, 0.02, 0.0], 1.0, branch=start)
    assert e.value.reason == "crosses a singularity" and abs(e.value.time - 0.5) < 1e-5
    assert str(e.value).endswith("where the tool stands still for a motion of q4, q6")
    np.testing.assert_allclose(e.value.position, M[:3, 3], atol=1e-5)


def _pose(A, B, s):
    """The line's pose at path parameter s."""
    T = np.eye(4)
    T[:3, 3] = A[:3, 3] + s * (B[:3, 3] - A[:3, 3])
    T[:3, :3] = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([A[:3, :3], B[:3, :3]])))([s]).as_matrix()[0]
    return T


# ----------------------------------------------------------------------------------- 5-axis arms
@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_5_axis_arm_line_with_an_orientation_it_can_hold(convention):
    """A line across the pitch axes (in the arm's plane) with the orientation held, and one whose
    orientation turns about the pitch axis: both poses the arm can take all along. Every sample is one
    of the closed form's solutions."""
    rng = np.random.default_rng(3)
    robot = pitch_arm(rng, convention, dof=5)
    q0 = rng.uniform(-1, 1, 5)
    A = fk(robot, q0)
    z2 = joint_axes(robot, q0)[0][1]
    d = np.cross(z2, rng.normal(size=3))
    d /= np.linalg.norm(d)
    B = A.copy()
    B[:3, 3] += 0.05 * d
    B[:3, :3] = Rotation.from_rotvec(0.2 * z2).as_matrix() @ A[:3, :3]
    for end in (B[:3, 3], B):
        tr = cartesian_line(robot, A, end, 1.0, branch=q0)
        t = np.linspace(0, 1, 2001)
        assert_on_line(tr, A, end, t)
        assert_continuous(tr)
        assert_exact_rates(tr, np.linspace(0.05, 0.95, 19))
        q = tr(t[::50])
        sol = kd.ik(robot, fk(robot, q))
        assert sol.method == "analytic"
        d_cf = np.abs(np.remainder(sol.q - q[:, None] + np.pi, 2 * np.pi) - np.pi).max(-1).min(-1)
        assert d_cf.max() < 1e-9


def test_5_axis_arm_refuses_an_orientation_it_cannot_hold(capsys):
    """Held orientation, the line along the pitch axis (out of the arm's plane): no pose of the path
    after the start can be taken. Refused from the start, with the closed form's closest pose."""
    rng = np.random.default_rng(3)
    robot = pitch_arm(rng, "mdh", dof=5)
    q0 = rng.uniform(-1, 1, 5)
    A = fk(robot, q0)
    z2 = joint_axes(robot, q0)[0][1]
    with pytest.raises(PathError) as e:
        cartesian_line(robot, A, A[:3, 3] + 0.05 * z2, 1.0, branch=q0)
    msg = str(e.value)
    assert e.value.reason == "pose not held" and e.value.time < 1e-3
    assert msg.startswith("the line asks for tool poses this 5-joint arm cannot take (the orientation with that "
                          "position) from t = ")
    end = A.copy()
    end[:3, 3] += 0.05 * z2
    assert msg.endswith(f"at t = 1 s: {kd.ik(robot, end).reason}")
    assert "\n" not in msg


def _five_axis_desk_arm():
    """The engineer's 4-axis desktop arm (tests/data/engineer_arm.toml) with a wrist roll."""
    r = np.radians
    links = [Link(alpha=0, a=0, d=0.25), Link(alpha=r(90), a=0, d=0), Link(alpha=0, a=0.30, d=0),
             Link(alpha=0, a=0.25, d=0), Link(alpha=r(90), a=0.10, d=0)]
    return Robot(links, convention="mdh", tool=Frame.from_xyz_rpy((0, 0, 0.05), (0, 0, 0)), name="5-axis desk arm")


def test_a_line_over_the_head_warns():
    """The tool pitched down and forward, held, the hand moved from in front of the waist to behind
    it: the orientation fixes the waist, so the arm turns over, the elbow over the shoulder (the upper
    arm vertical, q2 = pi/2, 0.30 m above the shoulder on the waist axis)."""
    robot = _five_axis_desk_arm()
    A = fk(robot, np.array([0.0, 1.2, -1.4, -0.9, 0.3]))
    A[:3, 3] = [0.25, 0.0, 0.35]
    plan = kd.plan_line(robot, A, [-0.25, 0.0, 0.35], duration=2)
    assert [c.kind for c in plan.checks] == ["elbow-over-head"]
    elbow = plan.checks[0]
    assert plan.warnings[-1] == elbow.message and "the elbow passes over the head" in elbow.message
    assert elbow.distance == pytest.approx(0.30, abs=1e-4)
    np.testing.assert_allclose(elbow.point, (0.0, 0.0, 0.55), atol=1e-3)
    assert plan.trajectory(elbow.t)[1] == pytest.approx(np.pi / 2, abs=2e-3)
    # the same line the other way is a line too, and half of it (the hand stays in front) does not warn
    assert kd.plan_line(robot, A, [0.05, 0.0, 0.35], duration=2).checks == ()


# -------------------------------------------------------------------------------------- failures
def test_panda_line_out_of_reach_and_past_a_joint_limit():
    robot = kd.panda()
    A = fk(robot, PANDA_Q)
    with pytest.raises(PathError) as e:
        cartesian_line(robot, A, A[:3, 3] + [1.5, 0.0, 0.0], 1.0, branch=PANDA_Q)
    assert e.value.reason == "leaves the workspace" and 0 < e.value.time < 1
    assert "the line leaves the workspace at t = " in str(e.value)
    # kinedyn.ik (its own numeric search) reaches the line's pose a little before, not a little after
    s = [float(_s_of(robot, e.value.time + dt)) for dt in (-0.02, 0.02)]
    before, after = (kd.ik(robot, _pose(A, np.r_[np.c_[A[:3, :3], A[:3, 3] + [1.5, 0, 0]], [[0, 0, 0, 1]]], x))
                     for x in s)
    assert before.reachable and not after.reachable
    R = np.diag([1.0, -1.0, -1.0])
    S = np.eye(4)
    S[:3, :3], S[:3, 3] = R, [0.35, 0.0, 0.7]
    with pytest.raises(PathError) as e:
        cartesian_line(robot, S, [-0.35, 0.0, 0.7], 3.0, profile="cubic", branch=[1.404, 1.146, -2.508, -1.814, 0.751,
                                                                                  0.911, -0.924])
    assert e.value.reason == "leaves the joint limits"
    msg = str(e.value)  # q3 turns down to its limit as the hand passes over the waist
    assert msg.startswith("the line leaves joint ") and " s of 3 s, at p = (" in msg
    j = int(msg.split("joint ")[1].split("'")[0]) - 1
    lim = robot.joint_limits[j]
    tr_q = float(msg.split(f"(q{j + 1} = ")[1].rstrip(")").removesuffix(" rad"))
    assert min(abs(tr_q - lim[0]), abs(tr_q - lim[1])) < 1e-6  # bisected to the limit


def _s_of(robot, t):
    """The path parameter of a 1 s quintic line (cartesian_line's default profile) at t."""
    from kinedyn.trajectory.cartesian.timing import _profile

    return _profile("quintic", 1.0).sample(np.array([t]))[0][0, 0]


def test_cli_line_on_the_panda(capsys, tmp_path):
    from kinedyn.cli import main
    from kinedyn.transforms import rpy_to_matrix

    csv = tmp_path / "line.csv"
    argv = ["traj", "--robot", "panda", "--line", "0.4", "-0.2", "0.5", "0.4", "0.2", "0.5", "--rpy", "3.14159", "0",
            "0", "--duration", "2", "--csv", str(csv)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "joints continued numerically from the start's solution nearest the rest pose" in out
    assert "least joint velocity" in out and "q' = J+ [p'; w]" in out
    data = np.genfromtxt(csv, delimiter=",", names=True)
    q = np.column_stack([data[f"q{i}"] for i in range(1, 8)])
    T = fk(kd.panda(), q)
    a, b = np.array([0.4, -0.2, 0.5]), np.array([0.4, 0.2, 0.5])
    # the CSV's 10 significant digits leave ~1e-10 rad in each joint, so 1e-8 here (1e-9 in the library above)
    np.testing.assert_allclose(np.cross(T[:, :3, 3] - a, b - a), 0, atol=1e-8)
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(rpy_to_matrix([3.14159, 0, 0]), (len(q), 3, 3)),
                               atol=1e-8)
    # refusals: no orientation (bad input, exit 2); out of reach (exit 1); one line each, no file
    bad = tmp_path / "bad.csv"
    assert main(argv[:9] + ["--csv", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--line on this 7-joint arm holds the tool's orientation too" in err
    far = ["traj", "--robot", "panda", "--line", "0.4", "-0.2", "0.5", "1.9", "-0.2", "0.5", "--rpy", "3.14159", "0",
           "0", "--csv", str(bad)]
    assert main(far) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "the line leaves the workspace at t = " in err and "Traceback" not in err
    assert not bad.exists()


def test_study_line_on_the_panda(tmp_path):
    from kinedyn.io import ConfigError
    from kinedyn.io.study import study_from_toml
    from kinedyn.planning import plan_study
    from kinedyn.transforms import rpy_to_matrix

    text = ('robot = "panda"\n[[motion]]\nkind = "line"\nfrom = [0.4, -0.1, 0.5]\nto = [0.45, 0.1, 0.45]\n'
            'rpy = [3.14159, 0.0, 0.0]\nto_rpy = [3.0, 0.1, 0.2]\nduration = 1.5\n')
    (line,) = plan_study(study_from_toml(text, source=str(tmp_path / "s.toml")))
    assert line.branch == "numeric"
    T = fk(kd.panda(), line.trajectory(np.array([0.0, 1.5])))
    np.testing.assert_allclose(T[:, :3, 3], [[0.4, -0.1, 0.5], [0.45, 0.1, 0.45]], atol=1e-9)
    np.testing.assert_allclose(T[0, :3, :3], rpy_to_matrix([3.14159, 0.0, 0.0]), atol=1e-9)
    np.testing.assert_allclose(T[1, :3, :3], rpy_to_matrix([3.0, 0.1, 0.2]), atol=1e-9)
    with pytest.raises(ConfigError, match='motion 1: branch "front-up-noflip": this arm\'s lines and circles are '
                                          'followed by numeric continuation'):
        study_from_toml(text + 'branch = "front-up-noflip"\n', source=str(tmp_path / "s.toml"))
