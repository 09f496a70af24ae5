"""Audit 3: time derivatives of every trajectory kinedyn builds, against routes worked out here.

- Every joint profile (cubic and quintic with moving ends, the trapezoid called three ways, the clamped and
  natural splines, the quintic blend with given and default via velocities, each played slower with
  ``scaled`` and fitted to limits with ``scale_to_limits``): q' and q'' are central differences of
  ``traj(t)`` at random instants; at every breakpoint the pieces (evaluated here by Horner's rule from
  ``pieces``) meet in q and q' and, for the C2 kinds, in q''; the end conditions asked for hold exactly.
- The splines equal scipy's ``CubicSpline`` with the same boundary conditions; the quintic blend passes
  each via point at its time with the velocity of Craig's heuristic (written here) and the central-
  difference acceleration its docstring states.
- A limit given is never passed (dense samples and the pieces' own extrema, found here from the roots
  of the derivative polynomial) and is met by some joint (the motion is not slower than it must be).
- Cartesian lines, arcs and pose motions: the joint velocities and accelerations they sample are the
  time derivatives of their joint positions, and the hand velocity J(q) q' is the derivative of the hand
  position (and, on 6-joint arms, of its orientation: R' R^T), for a 3-joint arm, a 4-axis pitch arm and 6-joint arms.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import kinedyn as kd
from kinedyn.trajectory import quintic_blend, scale_to_limits, spline, trapezoidal

H = 1e-5  # central differences: error ~ H^2 q''' / 6, rounding ~ 1e-16 q / H


def fd_check(traj, rng, count=40, rtol=2e-6):
    """q' and q'' of ``traj.sample`` against central differences of ``traj(t)`` and of its q'."""
    T = traj.duration
    knots = np.asarray(getattr(traj, "breakpoints", [0.0, T]))
    t = rng.uniform(2 * H, T - 2 * H, count)
    t = t[np.min(np.abs(t[:, None] - knots[None, :]), axis=1) > 2 * H]  # not across a join
    q, qd, qdd = traj.sample(t)
    scale_v = max(1.0, float(np.max(np.abs(qd))))
    scale_a = max(1.0, float(np.max(np.abs(qdd))))
    fd_v = (traj(t + H) - traj(t - H)) / (2 * H)
    fd_a = (traj.sample(t + H)[1] - traj.sample(t - H)[1]) / (2 * H)
    np.testing.assert_allclose(qd, fd_v, rtol=0, atol=rtol * scale_v * 10, err_msg="q' is not dq/dt")
    np.testing.assert_allclose(qdd, fd_a, rtol=0, atol=rtol * scale_a * 10, err_msg="q'' is not dq'/dt")


def horner(c, x, order=0):
    """The ``order``-th derivative of the polynomial with ascending coefficients c (..., d + 1) at x."""
    c = np.asarray(c, dtype=float)
    for _ in range(order):
        c = c[..., 1:] * np.arange(1, c.shape[-1])
    out = np.zeros(c.shape[:-1])
    for k in range(c.shape[-1] - 1, -1, -1):
        out = out * x + c[..., k]
    return out


def joins(traj, orders):
    """At every inner breakpoint: the left piece at its end and the right piece at 0, per order."""
    b, P = np.asarray(traj.breakpoints), np.asarray(traj.pieces)
    scale = max(1.0, float(np.max(np.abs(P[..., 0]))))
    for k in range(1, len(b) - 1):
        h = b[k] - b[k - 1]
        for order in orders:
            left, right = horner(P[k - 1], h, order), horner(P[k], 0.0, order)
            np.testing.assert_allclose(left, right, rtol=0, atol=1e-9 * scale * (1 + 1 / h) ** order,
                                       err_msg=f"derivative {order} jumps at t = {b[k]}")


def extrema(traj, order):
    """max |q^(order)| per joint over the whole motion, from the pieces: their ends and the real roots
    of the next derivative inside each piece."""
    b, P = np.asarray(traj.breakpoints), np.asarray(traj.pieces)
    out = np.zeros(P.shape[1])
    for k in range(P.shape[0]):
        h = b[k + 1] - b[k]
        for j in range(P.shape[1]):
            c = P[k, j]
            for _ in range(order):
                c = c[1:] * np.arange(1, len(c))
            xs = [0.0, h]
            if len(c) > 1:
                dc = c[1:] * np.arange(1, len(c))
                if np.any(dc):
                    r = np.roots(dc[::-1])
                    xs += [x.real for x in r if abs(x.imag) < 1e-12 and 0 < x.real < h]
            out[j] = max(out[j], max(abs(horner(c, x)) for x in xs))
    return out


def random_points(rng, m, n):
    return np.cumsum(rng.uniform(-1, 1, (m + 1, n)), axis=0)


def profiles(rng):
    n = 3
    q0, qf = rng.uniform(-2, 2, (2, n))
    v0, vf, a0, af = rng.uniform(-1, 1, (4, n))
    P = random_points(rng, 4, n)
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.4, 1.5, 4))])
    V = rng.uniform(-1, 1, P.shape)
    return {
        "cubic, moving ends": (kd.cubic(q0, qf, 1.7, qd0=v0, qdf=vf), (0, 1, 2)),
        "quintic, moving ends": (kd.quintic(q0, qf, 1.3, qd0=v0, qdf=vf, qdd0=a0, qddf=af), (0, 1, 2)),
        "trapezoid, duration": (trapezoidal(q0, qf, duration=2.0), (0, 1)),
        "trapezoid, limits": (trapezoidal(q0, qf, vmax=[1.0, 0.8, 1.5], amax=[2.0, 3.0, 1.0]), (0, 1)),
        "trapezoid, both": (trapezoidal(q0, qf, duration=6.0, vmax=1.0, amax=1.2), (0, 1)),
        "clamped spline": (spline(P, times=times, qd0=v0, qdf=vf), (0, 1, 2)),
        "natural spline": (spline(P, times=times, bc="natural"), (0, 1, 2)),
        "quintic blend, given velocities": (quintic_blend(P, times=times, velocities=V), (0, 1, 2)),
        "quintic blend, default": (quintic_blend(P, durations=np.diff(times)), (0, 1, 2)),
        "spline played 2.5 times slower": (spline(P, times=times).scaled(2.5), (0, 1, 2)),
        "quintic blend fitted to limits": (scale_to_limits(quintic_blend(P, durations=np.ones(4)), vmax=1.0,
                                                           amax=2.0), (0, 1, 2)),
    }


NAMES = list(profiles(np.random.default_rng(0)))


@pytest.mark.parametrize("name", NAMES)
def test_rates_are_derivatives_and_pieces_meet(name):
    rng = np.random.default_rng(9000 + NAMES.index(name))
    traj, orders = profiles(rng)[name]
    fd_check(traj, rng)
    if hasattr(traj, "pieces") and traj.pieces is not None:
        joins(traj, orders)
    # outside [0, T] the arm stands at its ends
    q, qd, qdd = traj.sample(np.array([-1.0, traj.duration + 1.0]))
    np.testing.assert_array_equal(q, np.stack([traj.q_start, traj.q_end]))
    assert not np.any(qd) and not np.any(qdd)


def test_end_conditions_asked_for_hold_exactly(rng):
    q0, qf = rng.uniform(-2, 2, (2, 3))
    v0, vf, a0, af = rng.uniform(-1, 1, (4, 3))
    for traj, want in ((kd.cubic(q0, qf, 1.7, qd0=v0, qdf=vf), ((q0, v0, None), (qf, vf, None))),
                       (kd.quintic(q0, qf, 1.3, qd0=v0, qdf=vf, qdd0=a0, qddf=af), ((q0, v0, a0), (qf, vf, af))),
                       (trapezoidal(q0, qf, duration=2.0), ((q0, 0 * q0, None), (qf, 0 * qf, None)))):
        for t, (q, v, a) in zip((0.0, traj.duration), want, strict=True):
            got = traj.sample(t)
            np.testing.assert_allclose(got[0], q, rtol=0, atol=1e-14)
            np.testing.assert_allclose(got[1], v, rtol=0, atol=1e-13)
            if a is not None:
                np.testing.assert_allclose(got[2], a, rtol=0, atol=1e-12)
    # a rest end is exactly at rest (no 1e-15 rad/s that would switch Coulomb friction on)
    for traj in (kd.cubic(q0, qf, 1.7), kd.quintic(q0, qf, 1.3), trapezoidal(q0, qf, duration=2.0),
                 spline(random_points(rng, 3, 3), durations=[1, 2, 1]),
                 quintic_blend(random_points(rng, 3, 3), durations=[1, 2, 1])):
        assert not np.any(traj.sample(traj.duration)[1]) and not np.any(traj.sample(0.0)[1]), traj


@pytest.mark.parametrize("bc", ["clamped", "natural"])
def test_splines_are_scipys_cubic_spline(bc, rng):
    P = random_points(rng, 5, 2)
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 2.0, 5))])
    if bc == "clamped":
        v0, vf = rng.uniform(-1, 1, (2, 2))
        ours, ref = spline(P, times=times, qd0=v0, qdf=vf), CubicSpline(times, P, bc_type=((1, v0), (1, vf)))
    else:
        ours, ref = spline(P, times=times, bc="natural"), CubicSpline(times, P, bc_type="natural")
    t = np.linspace(0, times[-1], 301)
    q, qd, qdd = ours.sample(t)
    np.testing.assert_allclose(q, ref(t), rtol=0, atol=1e-11)
    np.testing.assert_allclose(qd, ref(t, 1), rtol=0, atol=1e-10)
    np.testing.assert_allclose(qdd, ref(t, 2), rtol=0, atol=1e-9)


def test_quintic_blend_passes_each_via_point_with_craigs_velocity(rng):
    P = np.array([[0.0, 1.0], [1.0, 0.5], [2.5, 0.8], [2.0, 1.5], [3.0, -1.0]])
    times = np.array([0.0, 1.0, 1.8, 3.0, 4.1])
    traj = quintic_blend(P, times=times)
    slope = np.diff(P, axis=0) / np.diff(times)[:, None]
    V = np.zeros_like(P)
    for k in range(1, len(P) - 1):
        for j in range(P.shape[1]):  # the mean of the slopes, 0 where the joint turns back
            same_way = np.sign(slope[k - 1, j]) == np.sign(slope[k, j])
            V[k, j] = (slope[k - 1, j] + slope[k, j]) / 2 if same_way else 0.0
    assert V[1, 1] == 0.0 and V[2, 0] == 0.0 and V[2, 1] != 0.0  # turning back, and not
    A = np.zeros_like(P)
    A[1:-1] = (V[2:] - V[:-2]) / (times[2:] - times[:-2])[:, None]
    q, qd, qdd = traj.sample(times)
    np.testing.assert_allclose(q, P, rtol=0, atol=1e-12)
    np.testing.assert_allclose(qd, V, rtol=0, atol=1e-12)
    np.testing.assert_allclose(qdd, A, rtol=0, atol=1e-11)
    joins(traj, (0, 1, 2))


@pytest.mark.parametrize("make", ["trapezoid", "spline", "quintic blend", "scaled quintic", "scaled cubic"])
def test_a_limit_given_is_kept_and_met(make, rng):
    q0, qf = rng.uniform(-2, 2, (2, 3))
    P = random_points(rng, 3, 3)
    vmax, amax = np.array([1.0, 0.7, 1.3]), np.array([2.0, 1.1, 0.9])
    traj = {"trapezoid": lambda: trapezoidal(q0, qf, vmax=vmax, amax=amax),
            "spline": lambda: spline(P, vmax=vmax, amax=amax),
            "quintic blend": lambda: quintic_blend(P, vmax=vmax, amax=amax),
            "scaled quintic": lambda: scale_to_limits(kd.quintic(q0, qf, 1.0), vmax=vmax, amax=amax),
            "scaled cubic": lambda: scale_to_limits(kd.cubic(q0, qf, 1.0), vmax=vmax, amax=amax)}[make]()
    peak_v, peak_a = extrema(traj, 1), extrema(traj, 2)
    _, qd, qdd = traj.sample(np.linspace(0, traj.duration, 4001))
    assert np.all(np.max(np.abs(qd), axis=0) <= peak_v * (1 + 1e-12))  # the extrema found here are the peaks
    assert np.all(np.max(np.abs(qdd), axis=0) <= peak_a * (1 + 1e-12))
    assert np.all(peak_v <= vmax * (1 + 1e-9)) and np.all(peak_a <= amax * (1 + 1e-9))
    assert max(np.max(peak_v / vmax), np.max(peak_a / amax)) == pytest.approx(1.0, abs=1e-9)


# -- Cartesian motions ----------------------------------------------------------------------------------
def cartesian_cases():
    from kinedyn.kinematics.inverse_lowdof import tool_pitch

    rrr = kd.rrr()
    arm4 = kd.load_robot(Path(__file__).parent / "data" / "engineer_arm.toml")  # waist + three pitch axes
    qa, qb = np.array([0.2, 0.5, -0.8, 0.3]), np.array([0.6, 0.7, -1.1, 0.5])
    pitch = (float(tool_pitch(arm4, qa)), float(tool_pitch(arm4, qb)))
    ur5e = kd.ur5e()
    puma = kd.puma560()
    T_ur = kd.fk(ur5e, np.array([0.3, -1.2, 1.4, -1.6, -1.5, 0.2]))
    T_ur_end = kd.fk(ur5e, np.array([0.8, -1.0, 1.1, -1.3, -1.7, 0.9]))
    T_pu = kd.fk(puma, np.array([0.2, -0.5, 0.3, 0.4, 0.6, -0.3]))
    return {
        "rrr line": lambda: kd.cartesian_line(rrr, (1.3, 1.3, 1.3), (2.0, 2.5, 2.5), 1.0, profile="quintic"),
        "rrr line, trapezoid": lambda: kd.cartesian_line(rrr, (1.3, 1.3, 1.3), (2.0, 2.5, 2.5), 1.2,
                                                        profile="trapezoidal"),
        "rrr arc": lambda: kd.cartesian_arc(rrr, (1.5, 1.5, 2.0), 0.4, (0.2, 0.1, 1.0), 2.0, sweep=math.pi,
                                            profile="cubic"),
        "pitch arm line, pitch turning": lambda: kd.cartesian_line(arm4, kd.fk(arm4, qa)[:3, 3], kd.fk(arm4, qb)[:3, 3],
                                                                  1.0, pitch=pitch),
        "ur5e pose line": lambda: kd.cartesian_line(ur5e, T_ur, T_ur_end, 1.5),
        "ur5e arc through, turning": lambda: kd.trajectory.cartesian_arc_through(
            ur5e, T_ur, (T_ur[:3, 3] + T_ur_end[:3, 3]) / 2 + (0, 0, 0.05), T_ur_end, 1.5),
        "puma arc, held orientation": lambda: kd.cartesian_arc(puma, T_pu[:3, 3] + (0, 0.05, 0), 0.05,
                                                               (0, 0, 1), 1.0, start_angle=-math.pi / 2,
                                                               sweep=math.pi, orientation=T_pu[:3, :3]),
    }


CARTESIAN = list(cartesian_cases())


@pytest.mark.parametrize("name", CARTESIAN)
def test_cartesian_joint_rates_and_hand_velocity_are_derivatives(name):
    rng = np.random.default_rng(9100 + CARTESIAN.index(name))
    traj = cartesian_cases()[name]()
    robot = traj.robot
    fd_check(traj, rng, count=12, rtol=1e-5)
    t = rng.uniform(0.05, traj.duration - 0.05, 6)
    q, qd, _ = traj.sample(t)
    J = kd.jacobian(robot, q)
    plus, minus, now = kd.fk(robot, traj(t + H)), kd.fk(robot, traj(t - H)), kd.fk(robot, q)
    v = np.einsum("sij,sj->si", J[:, :3], qd)
    np.testing.assert_allclose(v, (plus[:, :3, 3] - minus[:, :3, 3]) / (2 * H), rtol=0, atol=1e-6)
    if robot.dof == 6:  # the tool's angular velocity: R' R^T = [w]x
        W = np.einsum("sij,skj->sik", (plus[:, :3, :3] - minus[:, :3, :3]) / (2 * H), now[:, :3, :3])
        w = np.stack([W[:, 2, 1] - W[:, 1, 2], W[:, 0, 2] - W[:, 2, 0], W[:, 1, 0] - W[:, 0, 1]], axis=1) / 2
        np.testing.assert_allclose(np.einsum("sij,sj->si", J[:, 3:], qd), w, rtol=0, atol=1e-6)
    # ends at rest, exactly
    assert not np.any(traj.sample(0.0)[1]) and not np.any(traj.sample(traj.duration)[1])
