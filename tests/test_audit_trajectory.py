"""Audit: joint and Cartesian profiles against conditions worked out here: a trapezoid for every way of
calling it (a duration, limits, both) either refused exactly when no trapezoid can do it or inside its
limits with exact ends; torque scaling of an arm with every feature; Cartesian lines and arcs of each
profile against the hand's time law written here, through the Jacobian and its rate."""

import math

import numpy as np
import pytest
from audit_arms import mixed_arm
from hypothesis import given, settings
from hypothesis import strategies as st

import kinedyn as kd
from kinedyn import Frame
from kinedyn.dynamics import rnea
from kinedyn.errors import InputError
from kinedyn.kinematics.differential import jacobian_dot
from kinedyn.trajectory import (
    cartesian_arc,
    cartesian_line,
    quintic,
    scale_to_limits,
    scale_to_torque_limits,
    trapezoidal,
)


def test_a_duration_too_short_for_both_limits_is_refused_not_broken():
    """1 rad with vmax = amax = 1 needs 2 s. Given 1.5 s, the trapezoid used to keep vmax and blend at
    2 rad/s^2 (past amax); given 0.5 s it had negative blend times and stopped at 0.75 rad."""
    for T in (1.5, 0.5):
        with pytest.raises(InputError, match=r"^joint 1 cannot move 1 in .* vmax = 1 and amax = 1: "
                                             r"needs at least 2 s$"):
            trapezoidal([0.0], [1.0], T, vmax=1.0, amax=1.0)
    with pytest.raises(InputError, match="joint 2 cannot move 2 in 2.5 s"):  # the joint that cannot
        trapezoidal([0.0, 0.0], [0.1, 2.0], 2.5, vmax=1.0, amax=1.0)
    tr = trapezoidal([0.0], [1.0], 2.0, vmax=1.0, amax=1.0)  # exactly its shortest time: at both limits
    assert tr.peak_velocity()[0] == pytest.approx(1.0) and tr.peak_acceleration()[0] == pytest.approx(1.0)
    assert tr.sample(2.0)[0][0] == pytest.approx(1.0, abs=1e-12)


def _can(D, T, vmax, amax):
    """Whether a rest-to-rest trapezoid moves D in T within the limits given (None: no limit)."""
    if D == 0:
        return True
    if vmax is not None and amax is not None:
        return T >= float(kd.trajectory.minimum_time(D, vmax, amax))
    if vmax is not None:
        return vmax > D / T
    if amax is not None:
        return T >= 2 * math.sqrt(D / amax)
    return True


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=3, max_size=3), st.floats(0.2, 5), st.sampled_from(["v", "a", "va"]),
       st.lists(st.floats(0.2, 3), min_size=3, max_size=3), st.lists(st.floats(0.2, 3), min_size=3, max_size=3),
       st.booleans())
def test_trapezoid_with_a_duration_is_refused_exactly_when_impossible(dq, T, which, vmax, amax, still):
    q0 = np.array([0.4, -1.0, 2.0])
    dq = np.array(dq)
    if still:
        dq[1] = 0.0
    vmax = np.array(vmax) if "v" in which else None
    amax = np.array(amax) if "a" in which else None
    ok = [_can(abs(d), T, None if vmax is None else vmax[i], None if amax is None else amax[i])
          for i, d in enumerate(dq)]
    # away from the boundary (1e-9 relative), where rounding may decide either way
    near = [_can(abs(d), T * (1 + 1e-9), None if vmax is None else vmax[i], None if amax is None else amax[i])
            != _can(abs(d), T * (1 - 1e-9), None if vmax is None else vmax[i], None if amax is None else amax[i])
            for i, d in enumerate(dq)]
    if any(near):
        return
    try:
        tr = trapezoidal(q0, q0 + dq, T, vmax=vmax, amax=amax)
    except InputError as exc:
        bad = [i for i, o in enumerate(ok) if not o]
        assert bad, f"refused a possible motion: {exc}"
        assert str(exc).startswith(f"joint {bad[0] + 1} cannot move")
        return
    assert all(ok), "a trapezoid was built where none can exist"
    assert tr.duration == T
    q, qd, qdd = tr.sample([0.0, T])
    np.testing.assert_allclose(q, [q0, q0 + dq], atol=1e-12)
    np.testing.assert_allclose(qd, 0.0, atol=1e-12)
    if vmax is not None:
        assert np.all(tr.peak_velocity() <= vmax * (1 + 1e-9))
    if amax is not None:
        assert np.all(tr.peak_acceleration() <= amax * (1 + 1e-9))
    # q and q' continuous at every breakpoint, q'' the blend acceleration or 0, never more
    P, h = tr.pieces, np.diff(tr.breakpoints)  # each piece's end (its local time h) is the next one's start
    for k in range(P.shape[0] - 1):
        end = P[k] @ h[k] ** np.arange(3)
        rate = P[k, :, 1:] @ (np.arange(1, 3) * h[k] ** np.arange(2))
        np.testing.assert_allclose(end, P[k + 1, :, 0], atol=1e-12 * (1 + np.abs(q0).max() + np.abs(dq).max()))
        np.testing.assert_allclose(rate, P[k + 1, :, 1], atol=1e-12 * (1 + np.abs(P[:, :, 1]).max()))
    t = np.linspace(0, T, 401)
    acc = np.abs(tr.sample(t)[2])
    assert np.all((acc <= tr.acceleration * (1 + 1e-9)) | (acc < 1e-12))


def test_torque_scaling_of_a_mixed_arm_meets_its_limit_exactly(rng):
    """scale_to_torque_limits on an arm with friction (viscous + Coulomb), rotors, a payload, prismatic
    and reversed joints and tilted gravity: at the scaled motion's samples the binding joint meets
    tau_max, no joint exceeds it; any slower playback stays inside, 1 % faster does not."""
    robot = mixed_arm(rng, 4, "mdh")
    q0, qf = rng.uniform(-1.5, 1.5, (2, 4))
    traj = quintic(q0, qf, 1.0)
    slow = traj.scaled(50.0)
    t = np.linspace(0.0, slow.duration, 2001)
    tau_max = 1.3 * np.abs(rnea(robot, *slow.sample(t))).max(axis=0) + 2.0
    fast = scale_to_torque_limits(robot, traj, tau_max)

    def worst(tr):
        t = np.linspace(0.0, tr.duration, 2001)
        return float(np.max(np.abs(rnea(robot, *tr.sample(t))) / tau_max))

    assert worst(fast) == pytest.approx(1.0, abs=1e-9)
    for k in (1.01, 1.5, 4.0):
        assert worst(fast.scaled(k)) <= 1.0 + 1e-12
    assert worst(fast.scaled(0.99)) > 1.0


def _arm():
    """The report's arm with a reversed elbow, joint offsets, a tilted base and a tool that keeps its reach."""
    base = kd.rrr()
    links = [lk.replace(direction=s, offset=o) for lk, s, o in zip(base.links, (1, -1, -1), (0.2, -0.3, 0.4),
                                                                     strict=True)]
    return base.replace(links=links, base=Frame.from_xyz_rpy([0.2, -0.1, 0.3], [0.1, -0.2, 0.3]),
                        tool=Frame.from_xyz_rpy([3.1, 0.1, -0.15], [0.0, 0.0, 0.0]))


def _law(profile, T, t):
    """s(t), s'(t), s''(t) of the rest-to-rest time law from 0 to 1 in T, worked out here: cubic
    3 u^2 - 2 u^3, quintic 10 u^3 - 15 u^4 + 6 u^5, trapezoid with blends of T/3 (cruise 1.5 / T)."""
    u = t / T
    if profile == "cubic":
        return 3 * u**2 - 2 * u**3, (6 * u - 6 * u**2) / T, (6 - 12 * u) / T**2
    if profile == "quintic":
        return (10 * u**3 - 15 * u**4 + 6 * u**5, (30 * u**2 - 60 * u**3 + 30 * u**4) / T,
                (60 * u - 180 * u**2 + 120 * u**3) / T**2)
    a, tb = 4.5 / T**2, T / 3
    s = np.where(t < tb, a * t**2 / 2, np.where(t > T - tb, 1 - a * (T - t) ** 2 / 2, a * tb**2 / 2
                                                 + 1.5 / T * (t - tb)))
    sd = np.where(t < tb, a * t, np.where(t > T - tb, a * (T - t), 1.5 / T))
    sdd = np.where(t < tb, a, np.where(t > T - tb, -a, 0.0))
    return s, sd, sdd


def _check_hand(robot, tr, p, pd, pdd, t):
    q, qd, qdd = tr.sample(t)
    np.testing.assert_allclose(kd.fk(robot, q)[:, :3, 3], p, atol=1e-9)
    J = kd.jacobian(robot, q)[:, :3]
    np.testing.assert_allclose(np.einsum("kij,kj->ki", J, qd), pd, atol=1e-9)
    acc = np.einsum("kij,kj->ki", J, qdd) + np.einsum("kij,kj->ki", jacobian_dot(robot, q, qd)[:, :3], qd)
    np.testing.assert_allclose(acc, pdd, atol=1e-8)
    np.testing.assert_allclose(tr.sample([0.0, tr.duration])[1], 0.0, atol=1e-12)  # rest to rest


@pytest.mark.parametrize("profile", ["cubic", "quintic", "trapezoidal"])
def test_cartesian_line_and_arc_follow_the_time_law_worked_out_here(profile):
    robot = _arm()
    T = 1.7
    t = np.concatenate([np.linspace(0.0, T, 41), [T / 3 - 1e-7, T / 3 + 1e-7]])  # both sides of a blend end
    s, sd, sdd = (x[:, None] for x in _law(profile, T, t))
    a = kd.fk(robot, np.array([0.6, -2.2, -2.0]))[:3, 3]
    b = a + np.array([0.3, -0.25, 0.2])
    tr = cartesian_line(robot, a, b, T, profile=profile)
    _check_hand(robot, tr, a + s * (b - a), sd * (b - a), sdd * (b - a), t)
    # a half circle about a horizontal-plane normal: e1 = world x, e2 = world y (docs of cartesian_arc)
    c, r, phi0, sweep = a + np.array([-0.3, 0.0, 0.0]), 0.3, 0.0, math.pi
    arc = cartesian_arc(robot, c, r, [0, 0, 1], T, start_angle=phi0, sweep=sweep, profile=profile)
    phi, w, al = phi0 + sweep * s, sweep * sd, sweep * sdd
    e = np.hstack([np.cos(phi), np.sin(phi), 0 * phi])
    et = np.hstack([-np.sin(phi), np.cos(phi), 0 * phi])
    _check_hand(robot, arc, c + r * e, r * w * et, r * al * et - r * w**2 * e, t)
    # the hand's peaks against dense samples of the law worked out here
    tt = np.concatenate([np.linspace(0.0, T, 20001), [T / 3 * (1 - 1e-14)]])  # the trapezoid's peak: a blend end
    _, sd2, sdd2 = _law(profile, T, tt)
    v, acc = arc.hand_peaks()
    assert v == pytest.approx(r * sweep * np.abs(sd2).max(), rel=1e-9)
    assert acc == pytest.approx(np.hypot(r * sweep * sdd2, r * (sweep * sd2) ** 2).max(), rel=1e-12)
    # retimed for joint limits: every sample inside them, one joint at a limit
    vmax, amax = np.array([0.8, 0.5, 0.9]), np.array([2.0, 1.0, 3.0])
    fit = scale_to_limits(tr, vmax=vmax, amax=amax)
    _, qd, qdd = fit.sample(np.linspace(0.0, fit.duration, 4001))
    ratio = max(np.max(np.abs(qd).max(axis=0) / vmax), np.max(np.abs(qdd).max(axis=0) / amax))
    assert 0.999 <= ratio <= 1.0 + 1e-9


@pytest.mark.parametrize("profile", ["cubic", "quintic", "trapezoidal"])
def test_an_arc_timed_for_a_hand_acceleration_meets_it_exactly(profile):
    """hand_limited_duration on an arc: the peak of |p''| = hypot(L s'', (L s')^2 / R) under the time law
    worked out here is the limit. On a trapezoid that peak is the one-sided limit at a blend end (where s''
    jumps), which the sampled search used to miss by 3e-8 relative, so the limit was passed."""
    from kinedyn.trajectory import hand_limited_duration

    for L, R, acc in ((2.0, 0.3, 0.8), (6.0, 0.5, 3.0), (0.4, 0.2, 5.0)):
        T = hand_limited_duration(L, profile, acceleration=acc, radius=R)
        t = np.concatenate([np.linspace(0.0, T, 20001), [T / 3 * (1 - 1e-14)]])
        _, sd, sdd = _law(profile, T, t)
        peak = np.hypot(L * sdd, (L * sd) ** 2 / R).max()
        assert peak == pytest.approx(acc, rel=1e-12)
        assert peak <= acc * (1 + 1e-12)


def test_joint_peaks_of_a_trapezoid_timed_line_count_the_blend_ends():
    """A line timed by a trapezoid: q'' jumps at the blend ends, and a joint's peak |q''| can be the
    one-sided limit there, between two of the uniform samples (it was missed by 2e-9 relative, so a
    retimed path could pass amax)."""
    robot = _arm()
    a = kd.fk(robot, np.array([0.6, -2.2, -2.0]))[:3, 3]
    tr = cartesian_line(robot, a, a + np.array([-0.5, 0.2, 0.4]), 1.7, profile="trapezoidal")
    T = tr.duration
    t = np.concatenate([np.linspace(0.0, T, 40001), [T / 3 * (1 - 1e-14), 2 * T / 3 * (1 + 1e-14)]])
    dense = np.abs(tr.sample(t)[2]).max(axis=0)
    peak, when = tr.peaks(2)
    assert np.all(peak >= dense * (1 - 1e-13))
    np.testing.assert_allclose(peak, dense, rtol=1e-9)
    np.testing.assert_allclose(np.abs(tr.sample(when)[2]).diagonal(), peak, rtol=1e-12)
    fit = scale_to_limits(tr, amax=0.5)
    tf = np.concatenate([np.linspace(0.0, fit.duration, 40001), [fit.duration / 3 * (1 - 1e-14)]])
    assert np.abs(fit.sample(tf)[2]).max() <= 0.5 * (1 + 1e-12)


def test_a_spline_timed_from_limits_keeps_its_end_velocities_or_is_refused():
    """Timing from vmax/amax scales the spline uniformly, which divides its end velocities by the factor:
    qd0 = 0.5 came out as 0.46. Rest-to-rest ends survive any scaling; other ones are refused."""
    from kinedyn.trajectory import spline

    P = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0]])
    with pytest.raises(InputError, match="^timing from vmax/amax keeps end velocities of 0 only"):
        spline(P, vmax=1.0, amax=1.0, qd0=[0.5, 0.5], qdf=[0.2, -0.1])
    s = spline(P, vmax=1.0, amax=1.0, qd0=0.0, qdf=[0.0, 0.0])
    np.testing.assert_allclose(s.sample([0.0, s.duration])[1], 0.0, atol=1e-14)
    assert max(np.max(s.peak_velocity()), np.max(s.peak_acceleration())) == pytest.approx(1.0, rel=1e-12)
    given = spline(P, durations=[2.0, 3.0], qd0=[0.5, 0.5], qdf=[0.2, -0.1])  # with times they are kept
    np.testing.assert_allclose(given.sample([0.0, 5.0])[1], [[0.5, 0.5], [0.2, -0.1]], atol=1e-12)
