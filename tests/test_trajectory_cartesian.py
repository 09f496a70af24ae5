"""Cartesian lines and arcs through the IK: on the path, on one branch, exact rates, failures,
warnings near singularities."""

import subprocess
import sys

import numpy as np
import pytest

from kinedyn import fk, rrr
from kinedyn.kinematics import ik, singular_values
from kinedyn.trajectory import (
    CartesianTrajectory,
    PathError,
    PathWarning,
    cartesian_arc,
    cartesian_arc_through,
    cartesian_line,
    cubic,
    quintic,
    scale_to_limits,
)
from kinedyn.trajectory.cartesian import circle_through

ROBOT = rrr()
LABELS = ("front-up", "front-down", "back-up", "back-down")


def assert_on_branch(traj, q):
    """Each sample is, up to 2 pi, the IK solution of the kept branch at its hand position."""
    p = fk(ROBOT, q)[:, :3, 3]
    qb, ok = ik(ROBOT, p).branch(traj.branch)
    assert ok.all()
    d = np.remainder(q - qb + np.pi, 2 * np.pi) - np.pi
    np.testing.assert_allclose(d, 0, atol=1e-9)


def assert_exact_rates(traj, t, h=1e-5):
    q, qd, qdd = traj.sample(t)
    qd_fd = (traj(t + h) - traj(t - h)) / (2 * h)
    qdd_fd = (traj(t + h) - 2 * q + traj(t - h)) / h**2
    np.testing.assert_allclose(qd, qd_fd, atol=1e-7)
    np.testing.assert_allclose(qdd, qdd_fd, atol=2e-4)
    # and the hand velocity / acceleration they give match the path's (chain rule through FK)
    p, pd, pdd = traj.sample_path(t)
    p_fd = (fk(ROBOT, traj(t + h))[:, :3, 3] - fk(ROBOT, traj(t - h))[:, :3, 3]) / (2 * h)
    np.testing.assert_allclose(pd, p_fd, atol=1e-7)


@pytest.mark.parametrize("label", LABELS)
def test_line_follows_the_path_on_its_branch(label):
    a, b = np.array([1.3, 1.3, 1.3]), np.array([2.0, 2.5, 2.5])
    tr = cartesian_line(ROBOT, a, b, 2.0, profile="quintic", branch=label)
    assert tr.branch == label
    t = np.linspace(0, 2, 2001)
    q, qd, qdd = tr.sample(t)
    p = fk(ROBOT, q)[:, :3, 3]
    s = quintic([0.0], [1.0], 2.0)(t)
    np.testing.assert_allclose(p, a + s * (b - a), atol=1e-9)
    assert_on_branch(tr, q)
    assert np.abs(np.diff(q, axis=0)).max() < 0.01  # no jumps
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-12)  # rest to rest
    assert_exact_rates(tr, np.linspace(0.05, 1.95, 23))


def test_line_ends_are_the_ik_solutions():
    tr = cartesian_line(ROBOT, [1.3, 1.3, 1.3], [2, 2.5, 2.5], 1.0, profile="cubic",
                        branch="front-down")
    # DESIGN errata 5: the correct angles on the report's branch
    np.testing.assert_allclose(tr(0.0), [0.7854, -2.6642, 2.5102], atol=1e-4)
    np.testing.assert_allclose(tr(1.0), [0.8961, -2.0733, 1.8813], atol=1e-4)


def test_circle_on_the_path_no_wraps_and_closed():
    c, r, nrm = np.array([1.5, 1.5, 2.0]), 0.3, np.array([0.0, 0.0, 1.0])
    tr = cartesian_arc(ROBOT, c, r, nrm, 4.0, branch="front-down")
    t = np.linspace(0, 4, 4001)
    q = tr(t)
    p = fk(ROBOT, q)[:, :3, 3]
    np.testing.assert_allclose(np.linalg.norm(p - c, axis=1), r, atol=1e-9)
    np.testing.assert_allclose((p - c) @ nrm, 0, atol=1e-9)
    # the hand at the profile's angle
    phi = 2 * np.pi * quintic([0.0], [1.0], 4.0)(t)[:, 0]
    np.testing.assert_allclose(p, c + r * np.column_stack([np.cos(phi), np.sin(phi), 0 * phi]),
                               atol=1e-9)
    assert_on_branch(tr, q)
    np.testing.assert_allclose(q[-1], q[0], atol=1e-9)  # full circle: the arm comes back
    assert np.abs(np.diff(q, axis=0)).max() < 0.01
    assert_exact_rates(tr, np.linspace(0.1, 3.9, 17))


def test_circle_around_the_waist_unwraps_q1():
    # a horizontal circle around the waist axis: q1 turns a full 2 pi, never wrapped back
    tr = cartesian_arc(ROBOT, [0, 0, 3], 2.0, [0, 0, 1], 6.0, start_angle=3.0, branch="front-up")
    q = tr(np.linspace(0, 6, 3001))
    assert np.abs(np.diff(q, axis=0)).max() < 0.02
    assert q[-1, 0] - q[0, 0] == pytest.approx(2 * np.pi, abs=1e-9)
    np.testing.assert_allclose(q[-1, 1:], q[0, 1:], atol=1e-9)


def test_arc_through_three_points():
    p0, p1, p2 = np.array([1.0, 1.0, 2.0]), np.array([1.5, 1.6, 2.3]), np.array([2.2, 1.2, 2.6])
    arc = circle_through(p0, p1, p2)
    tr = cartesian_arc_through(ROBOT, p0, p1, p2, 3.0, profile="trapezoidal", branch="back-up")
    q = tr(np.linspace(0, 3, 3001))
    p = fk(ROBOT, q)[:, :3, 3]
    np.testing.assert_allclose(p[0], p0, atol=1e-9)
    np.testing.assert_allclose(p[-1], p2, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(p - arc.center, axis=1), arc.radius, atol=1e-9)
    assert np.min(np.linalg.norm(p - p1, axis=1)) < 1e-3  # passes the via point
    # the via point comes before the end: it is hit at a sweep fraction inside (0, 1)
    v = p1 - arc.center
    frac = np.arctan2(v @ arc.e2, v @ arc.e1) % (2 * np.pi) / arc.sweep
    assert 0 < frac < 1
    with pytest.raises(ValueError, match="collinear"):
        circle_through([0, 0, 0], [1, 1, 1], [2, 2, 2])


def _exit_time(a, b, T, profile):
    """Independent: when the line leaves the ball |p - shoulder| <= L2 + L3 (the workspace
    of the report's arm, L2 = L3 so there is no hole), from the profile polynomial's roots."""
    S = np.array([0.0, 0.0, 1.0])
    d, e = b - a, a - S
    # |e + s d|^2 = 36: s^2 |d|^2 + 2 s e.d + |e|^2 - 36 = 0
    s_exit = max(np.roots([d @ d, 2 * e @ d, e @ e - 36.0]).real)
    c = profile([0.0], [1.0], T).coefficients[0].copy()
    c[0] -= s_exit
    r = np.polynomial.polynomial.polyroots(c)
    r = r.real[(abs(r.imag) < 1e-9) & (r.real > 0) & (r.real < T)]
    return float(r.min()), a + s_exit * d


@pytest.mark.parametrize("profile", [cubic, quintic])
def test_leaving_the_workspace_is_reported_at_the_right_time(profile):
    a, b = np.array([1.0, 1.0, 2.0]), np.array([10.0, 1.0, 2.0])
    with pytest.raises(PathError, match="leaves the workspace") as info:
        cartesian_line(ROBOT, a, b, 2.0, profile=profile.__name__, branch="front-up")
    t_exit, p_exit = _exit_time(a, b, 2.0, profile)
    assert info.value.time == pytest.approx(t_exit, abs=1e-9)
    np.testing.assert_allclose(info.value.position, p_exit, atol=1e-8)
    assert isinstance(info.value, ValueError)


def test_unreachable_end_point_fails_at_the_end():
    with pytest.raises(PathError, match="leaves the workspace") as info:
        cartesian_line(ROBOT, [1, 1, 2], [7, 1, 2], 1.0)  # |end - shoulder| = 7.14 > 6
    assert 0 < info.value.time < 1.0
    with pytest.raises(PathError, match=r"t = 0 s") as info:
        cartesian_line(ROBOT, [9, 0, 0], [1, 1, 2], 1.0)
    assert info.value.time == 0.0


def test_crossing_the_waist_axis_is_a_singularity_at_its_time():
    # the line passes the waist axis (x = y = 0) half way; quintic is symmetric, so at t = T/2
    with pytest.raises(PathError, match="singularity") as info:
        cartesian_line(ROBOT, [1, 1, 3], [-1, -1, 3], 2.0, branch="front-down")
    assert info.value.time == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(info.value.position[:2], 0, atol=1e-6)
    assert "passes through the waist axis" in str(info.value)
    assert "q1 is undetermined" in str(info.value)
    assert info.value.reason == "passes through the waist axis"


# the line from (1, 1, 3) to (-1, -1, 3), moved sideways by d: it passes the waist axis at the
# distance d, at s = 1/2 (t = T/2 for the symmetric quintic), at the point d * SIDE
SIDE = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
A, B = np.array([1.0, 1.0, 3.0]), np.array([-1.0, -1.0, 3.0])


def near_axis(d, T=2.0, **kw):
    return cartesian_line(ROBOT, A + d * SIDE, B + d * SIDE, T, **kw)


@pytest.mark.parametrize("branch", ["front-down", None])
def test_a_line_a_micrometre_from_the_waist_axis_names_the_axis(branch):
    with pytest.raises(PathError) as info:
        near_axis(1e-6, branch=branch)
    e = info.value
    msg = str(e)
    assert "jumps between IK solutions" not in msg
    assert "passes 1e-06 m from the waist axis" in msg and "q1 is undetermined" in msg
    assert e.reason == "passes near the waist axis"
    assert e.time == pytest.approx(1.0, abs=1e-9)  # the closest approach
    np.testing.assert_allclose(e.position, [*(1e-6 * SIDE[:2]), 3.0], atol=1e-12)
    assert "t = 1 s" in msg and "p = (7.07107e-07, -7.07107e-07, 3)" in msg


def test_a_line_a_centimetre_from_the_waist_axis_is_followed_with_a_warning():
    T, d = 2.0, 0.01
    tr = near_axis(d, T, branch="front-down")
    assert isinstance(tr, CartesianTrajectory)
    (w,) = tr.warnings
    assert isinstance(w, PathWarning) and w.waist and w.joint == 1
    assert w.time == pytest.approx(T / 2, abs=1e-6)
    assert w.axis_distance == pytest.approx(d, rel=1e-6)
    # q1 = atan2(y, x) for this arm, so at the closest approach |q1'| = v / d exactly, with the
    # quintic's peak hand speed v = 1.875 L / T
    v = 1.875 * np.linalg.norm(B - A) / T
    assert w.speed == pytest.approx(v / d, rel=1e-9)
    assert tr.peak_velocity()[0] == pytest.approx(v / d, rel=1e-9)
    # the mean joint speed is the joint-space path length over T (> pi / T from q1 alone)
    t = np.linspace(0, T, 200001)
    qd = tr.sample(t)[1]
    mean = np.mean(np.linalg.norm(qd, axis=1))
    assert w.ratio == pytest.approx(v / d / mean, rel=1e-3) and w.ratio > 100
    msg = str(w)
    assert "passes 0.01 m from the waist axis" in msg and "q1 is undetermined" in msg
    assert "t = 1 s" in msg and "265.2 rad/s" in msg
    # played twice as slow: the same passage at twice the time and half the speed
    (w2,) = tr.scaled(2.0).warnings
    assert w2.time == pytest.approx(2 * w.time) and w2.speed == pytest.approx(w.speed / 2)
    assert w2.interval == pytest.approx((2 * w.interval[0], 2 * w.interval[1]))
    assert w2.ratio == w.ratio
    # 20 cm away the peak is 13 rad/s, 6 x the mean: no warning
    far = near_axis(0.2, T, branch="front-down")
    assert far.warnings == () and far.peak_velocity()[0] == pytest.approx(v / 0.2, rel=1e-9)


def test_small_singular_value_alone_warns():
    # a short line 5 mm from the axis: q1' is only ~10 x the mean joint speed, but the smallest
    # singular value of J_v (the distance from the axis, here) is 5 mm < 1e-3 of the 7 m reach
    a, b = np.array([0.03, 0.03, 3.0]), np.array([-0.03, -0.03, 3.0])
    tr = cartesian_line(ROBOT, a + 0.005 * SIDE, b + 0.005 * SIDE, 2.0)
    (w,) = tr.warnings
    assert w.waist and w.ratio < 20
    assert w.sigma == pytest.approx(0.005, rel=1e-6) and w.reach == ROBOT.reach == 7.0
    assert w.sigma == pytest.approx(singular_values(ROBOT, tr(w.time))[..., -1], rel=1e-9)


def test_arm_nearly_stretched_warns_of_a_singularity_not_the_waist():
    # the hand on a horizontal arc 10 um inside the 6 m sphere the shoulder reaches: elbow
    # nearly straight, q3 = 2 acos(r / 6) all along. The shoulder-elbow block of J_v (columns
    # of norms r and L3 = 3, determinant L2 L3 sin q3) has sigma^4 - (r^2 + 9) sigma^2 + det^2 = 0
    r = 6 - 1e-5
    tr = cartesian_arc(ROBOT, [0, 0, 1], r, [0, 0, 1], 4.0, start_angle=0.3, sweep=1.0)
    (w,) = tr.warnings
    q3 = 2 * np.arccos(r / 6)
    F, det = r**2 + 9, 9 * np.sin(q3)
    sigma = np.sqrt(2 * det**2 / (F + np.sqrt(F**2 - 4 * det**2)))
    assert not w.waist and w.axis_distance == pytest.approx(r)
    assert w.sigma == pytest.approx(sigma, rel=1e-6) and w.sigma < 1e-3 * ROBOT.reach
    assert w.interval == (0.0, 4.0)
    assert "passes near a singularity" in str(w) and "waist" not in str(w)


def test_ordinary_paths_have_no_warnings():
    assert cartesian_line(ROBOT, [1.3, 1.3, 1.3], [2, 2.5, 2.5], 1.0).warnings == ()
    assert cartesian_arc(ROBOT, [1.5, 1.5, 2], 0.3, [0, 0, 1], 4.0).warnings == ()


def test_cartesian_api_is_exported_from_kinedyn_trajectory():
    import kinedyn.trajectory as tr
    from kinedyn.trajectory import cartesian as c

    for name in ("cartesian_line", "cartesian_arc", "cartesian_arc_through", "PathError",
                 "PathWarning", "CartesianTrajectory"):
        assert getattr(tr, name) is getattr(c, name) and name in tr.__all__
    code = ("import sys, kinedyn.trajectory; "
            "print([m for m in ('matplotlib', 'sympy', 'scipy.integrate') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_branch_by_joint_values_and_default():
    a, b = [1.3, 1.3, 1.3], [2, 2.5, 2.5]
    tr = cartesian_line(ROBOT, a, b, 1.0, branch=[0.8, -2.6, 2.5])
    assert tr.branch == "front-down"
    assert cartesian_line(ROBOT, a, b, 1.0).branch in LABELS
    with pytest.raises(ValueError, match="branch must be one of"):
        cartesian_line(ROBOT, a, b, 1.0, branch="elbow-upp")
    up = cartesian_line(ROBOT, a, b, 1.0, branch="elbow-up")  # the textbook alias of front-up
    assert up.branch == "front-up"
    np.testing.assert_array_equal(up.sample(0.3)[0], cartesian_line(ROBOT, a, b, 1.0, branch="front-up").sample(0.3)[0])


def test_scaling_a_cartesian_path():
    tr = cartesian_line(ROBOT, [1.3, 1.3, 1.3], [2, 2.5, 2.5], 1.0, branch="front-down")
    s = scale_to_limits(tr, vmax=0.2, amax=0.5)
    pv, pa = s.peak_velocity(), s.peak_acceleration()
    assert np.all(pv <= 0.2 * (1 + 1e-7)) and np.all(pa <= 0.5 * (1 + 1e-7))
    assert max(pv.max() / 0.2, pa.max() / 0.5) == pytest.approx(1, rel=1e-6)
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(s(t * s.duration), tr(t), atol=1e-12)


@pytest.mark.parametrize("call, match", [
    (lambda: cartesian_line(ROBOT, [1, 1, 2], [1, np.nan, 2], 1), "end must be finite"),
    (lambda: cartesian_line(ROBOT, [1, 1], [1, 1, 2], 1), "start must have shape"),
    (lambda: cartesian_line(ROBOT, [1, 1, 2], [1, 1.2, 2], 0), "duration"),
    (lambda: cartesian_line(ROBOT, [1, 1, 2], [1, 1.2, 2], 1, profile="linear"), "profile"),
    (lambda: cartesian_arc(ROBOT, [1, 1, 2], 0, [0, 0, 1], 1), "radius"),
    (lambda: cartesian_arc(ROBOT, [1, 1, 2], 0.2, [0, 0, 0], 1), "normal"),
    (lambda: cartesian_arc(ROBOT, [1, 1, 2], 0.2, [0, 0, 1], 1, sweep=0), "sweep"),
])
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_joint_rates_in_chunks_equal_one_pass(rng, monkeypatch):
    """Long paths are solved a chunk at a time, the chunk sized by the joint count (a budget shrunk to
    50 joint values: 16 samples of 3 joints a chunk): the same numbers as one pass, for the joint rates
    and the Jacobian's derivative."""
    import kinedyn as kd
    from kinedyn import _batch
    from kinedyn.kinematics import differential as C

    robot = rrr()
    N = 123
    q = rng.uniform([-np.pi, -2.5, 0.5], [np.pi, -0.5, 2.5], (N, 3))  # away from the singular poses
    qd, pd, pdd = rng.normal(size=(N, 3)), rng.normal(size=(N, 3)), rng.normal(size=(N, 3))
    one_rates, one_jdot = C._joint_rates(robot, q, pd, pdd), C._jacobian_dot(robot, q, qd)
    sizes = []
    real = _batch.chunks

    def spy(count, size=None, *, width=1):
        out = list(real(count, size, width=width))
        sizes.append([s.stop - s.start for s in out])
        return iter(out)

    monkeypatch.setattr(C, "chunks", spy)
    monkeypatch.setattr(_batch, "BUDGET", 50)
    rates, jdot = C.joint_rates(robot, q, pd, pdd), C.jacobian_dot(robot, q, qd)
    assert sizes == [[16] * 7 + [11]] * 2
    for a, b in zip(rates, one_rates, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(jdot, one_jdot, rtol=1e-12, atol=1e-12)
    J = kd.jacobian(robot, q[-5:])[:, :3]  # and they solve J qd = pd
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, rates[0][-5:]), pd[-5:], atol=1e-8)


@pytest.mark.parametrize("kind", ["line", "arc"])
def test_hand_peaks_and_hand_limits_against_finite_differences_of_fk(kind):
    from kinedyn.trajectory import hand_limit_factor, scale_to_hand_limits

    robot = rrr()
    if kind == "line":
        traj = cartesian_line(robot, [1.3, 1.3, 1.3], [2.0, 2.5, 2.5], 1.0, branch="front-down")
    else:
        traj = cartesian_arc(robot, [1.5, 1.5, 2.0], 1.0, [0, 0, 1], 4.0, profile="quintic", branch="front-up")
    v, a = traj.hand_peaks()
    # independent route: the hand from forward kinematics of the joint samples, differentiated
    t = np.linspace(0.0, traj.duration, 200_001)
    q, _, _ = traj.sample(t)
    p = fk(robot, q)[:, :3, 3]
    pd = np.gradient(p, t, axis=0)
    pdd = np.gradient(pd, t, axis=0)
    np.testing.assert_allclose(v, np.linalg.norm(pd, axis=1).max(), rtol=1e-6)
    np.testing.assert_allclose(a, np.linalg.norm(pdd, axis=1)[3:-3].max(), rtol=1e-4)
    slow = scale_to_hand_limits(traj, speed=0.5, acceleration=1.0)
    v2, a2 = slow.hand_peaks()
    assert max(v2 / 0.5, a2 / 1.0) == pytest.approx(1.0, rel=1e-9)  # the binding limit met exactly
    assert v2 <= 0.5 * (1 + 1e-9) and a2 <= 1.0 * (1 + 1e-9)
    assert hand_limit_factor(slow, 0.5, 1.0) == pytest.approx(1.0)
    assert scale_to_hand_limits(slow, speed=10.0, stretch_only=True) is slow
    with pytest.raises(ValueError, match="speed must be a hand speed > 0"):
        scale_to_hand_limits(traj, speed=0.0)
    with pytest.raises(ValueError, match="hand limits apply to Cartesian paths"):
        scale_to_hand_limits(cubic([0, 0, 0], [1, 1, 1], 1.0), speed=1.0)


@pytest.mark.parametrize("profile", ["cubic", "quintic", "trapezoidal"])
def test_hand_limited_duration_is_the_scaled_paths(profile):
    """Two routes to the same time: from the path's length and time law alone, before any IK, and by
    scaling a built path with its hand peaks."""
    from kinedyn.trajectory import hand_limited_duration, scale_to_hand_limits

    robot = rrr()
    a, b = np.array([1.3, 1.3, 1.3]), np.array([2.0, 2.5, 2.5])
    line = cartesian_line(robot, a, b, 1.0, profile=profile, branch="front-down")
    T = hand_limited_duration(np.linalg.norm(b - a), profile, speed=0.4, acceleration=0.3)
    assert T == pytest.approx(scale_to_hand_limits(line, speed=0.4, acceleration=0.3).duration, rel=1e-12)
    arc = cartesian_arc(robot, [1.5, 1.5, 2.0], 1.0, [0, 0, 1], 1.0, profile=profile, branch="front-up")
    T = hand_limited_duration(2 * np.pi, profile, acceleration=0.8, radius=1.0)
    assert T == pytest.approx(scale_to_hand_limits(arc, acceleration=0.8).duration, rel=1e-9)
    with pytest.raises(ValueError, match="the hand does not move"):
        hand_limited_duration(0.0, speed=1.0)
    with pytest.raises(ValueError, match="speed must be a hand speed > 0"):
        hand_limited_duration(1.0, speed=True)


def test_cartesian_paths_keep_to_the_joint_limits():
    a, b = [2.0, 1.0, 3.0], [1.0, -2.0, 4.0]
    tight = rrr(limits=[(-1.0, 1.0)] * 3)
    with pytest.raises(PathError, match=r"leaves joint 1's limits \[-1, 1\]") as info:
        cartesian_line(tight, a, b, 1.0, branch="front-down")
    assert info.value.reason == "leaves the joint limits"
    q_bad = ik(tight, info.value.position).branch("front-down")[0]
    assert abs(q_bad[0]) == pytest.approx(1.0, abs=1e-3)  # where it fails, q1 is at its limit
    # a limit range that holds the path only a whole turn up: the joint path is moved into it
    turned = rrr(limits=[(0.0, 2 * np.pi), (-10.0, 10.0), (-10.0, 10.0)])
    line = cartesian_line(turned, [1.3, -1.3, 1.3], [2.0, -2.5, 2.5], 1.0, branch="front-down")
    q = line.sample(np.linspace(0, 1, 101))[0]
    assert np.all((q[:, 0] >= 0) & (q[:, 0] <= 2 * np.pi))
    np.testing.assert_allclose(fk(turned, q[[0, -1]])[:, :3, 3], [[1.3, -1.3, 1.3], [2.0, -2.5, 2.5]], atol=1e-9)
    # with no branch given, the first branch that keeps to the limits is taken: q3 in [0, 3] rules out
    # front-up (q3 = -2.51 at the start) and leaves front-down
    elbow = rrr(limits=[(-10.0, 10.0), (-10.0, 10.0), (0.0, 3.0)])
    some = cartesian_line(elbow, [1.3, 1.3, 1.3], [2.0, 2.5, 2.5], 1.0)
    assert some.branch == "front-down"
    qs = some.sample(np.linspace(0, 1, 51))[0]
    assert np.all((qs[:, 2] >= 0) & (qs[:, 2] <= 3))
