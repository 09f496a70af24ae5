"""Audit 2: what ``kinedyn traj --json`` writes, against routes worked out here: the profiles' formulas
(end conditions, peaks), finite differences of the written samples, and for Cartesian lines the
DH forward kinematics of tests/audit_arms.py along the samples (the hand on the straight segment, at the
profile's time law), the orientation against scipy's Slerp and the joint rates against a finite-
difference Jacobian of that FK (J q' = [p'; w])."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from audit_arms import dh_fk
from cli_run import cli
from scipy.spatial.transform import Rotation, Slerp

import kinedyn as kd

PI = math.pi
LAW = {  # s(tau), s'(tau), s''(tau) on tau in [0, 1]
    "cubic": (lambda u: 3 * u**2 - 2 * u**3, lambda u: 6 * u - 6 * u**2, lambda u: 6 - 12 * u),
    "quintic": (lambda u: 10 * u**3 - 15 * u**4 + 6 * u**5, lambda u: 30 * u**2 - 60 * u**3 + 30 * u**4,
                lambda u: 60 * u - 180 * u**2 + 120 * u**3),
}
PEAK = {"cubic": (1.5, 6.0), "quintic": (1.875, 10 / math.sqrt(3))}   # peak s' and |s''|


def _traj(capsys, *args):
    code, out, err = cli(capsys, "traj", *args, "--json")
    assert code == 0, err
    d = json.loads(out)
    return d, np.array(d["t"]), np.array(d["q"]), np.array(d["qd"]), np.array(d["qdd"])


def _fd(y, t):
    """Central differences on a uniform grid (interior samples)."""
    return (y[2:] - y[:-2]) / (t[2:] - t[:-2])[:, None]


def _check_rates(t, q, qd, qdd, smooth=True):
    """The written q', q'' are the written q's and q''s derivatives: central differences, to their own
    truncation error (dt^2 / 4 times the next derivative, estimated from the samples; a jump of q'' by
    da between samples costs dt da / 4). ``smooth``: q'' is continuous, so it is checked the same way."""
    dt = t[1] - t[0]
    tol1 = dt * np.abs(np.diff(qdd, axis=0)).max() / 4 + 1e-12
    np.testing.assert_array_less(np.abs(qd[1:-1] - _fd(q, t)), tol1)
    assert tol1 < 1e-3 * np.abs(qd).max()          # the check has teeth: a 0.1 % error in q' fails it
    if smooth:
        tol2 = np.abs(np.diff(qdd, 2, axis=0)).max() / 2 + 1e-12
        np.testing.assert_array_less(np.abs(qdd[1:-1] - _fd(qd, t)), tol2)
        assert tol2 < 1e-2 * np.abs(qdd).max()         # (a 1 % error in q'' fails it)


def _fd_jacobian(robot, q, h=1e-6):
    """(6, n) geometric Jacobian of the DH FK written here: [p'; w] per unit q'_i, by central differences."""
    n = len(q)
    J = np.zeros((6, n))
    for i in range(n):
        e = np.zeros(n)
        e[i] = h
        Tp, Tm = dh_fk(robot, q + e), dh_fk(robot, q - e)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ dh_fk(robot, q)[:3, :3].T
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


@pytest.mark.parametrize("profile", ["cubic", "quintic", "trapezoidal"])
def test_joint_profiles_end_conditions_peaks_and_rates(capsys, profile):
    q0, qf, T = np.array([0.2, -0.7, 1.1]), np.array([1.4, 0.3, -0.9]), 1.6
    d, t, q, qd, qdd = _traj(capsys, "--from-q", *q0, "--to-q", *qf, "--profile", profile, "--duration", T,
                             "--dt", 0.001)
    assert t[0] == 0 and t[-1] == pytest.approx(T, abs=1e-12)
    np.testing.assert_allclose(q[[0, -1]], [q0, qf], atol=1e-12)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)
    D = qf - q0
    if profile in LAW:
        s, sd, sdd = LAW[profile]
        u = t[:, None] / T
        np.testing.assert_allclose(q, q0 + D * s(u), atol=1e-12)
        np.testing.assert_allclose(qd, D * sd(u) / T, atol=1e-12)
        np.testing.assert_allclose(qdd, D * sdd(u) / T**2, atol=1e-11)
        v, a = PEAK[profile]
    else:   # the default trapezoid: cruise at 1.5 x the mean speed, blends of T / 3
        v, a = 1.5, 4.5
        tb = T / 3
        inside = (t > tb + 1e-9) & (t < T - tb - 1e-9)
        np.testing.assert_allclose(qd[inside], np.broadcast_to(1.5 * D / T, qd[inside].shape), atol=1e-12)
        blend = (t > 1e-9) & (t < tb - 1e-9)
        np.testing.assert_allclose(qdd[blend], np.broadcast_to(4.5 * D / T**2, qdd[blend].shape), atol=1e-11)
    np.testing.assert_allclose(d["peak_velocity"], v * np.abs(D) / T, rtol=1e-9)
    np.testing.assert_allclose(d["peak_acceleration"], a * np.abs(D) / T**2, rtol=1e-9)
    _check_rates(t, q, qd, qdd, smooth=profile != "trapezoidal")   # (the trapezoid's q'' jumps)


def test_a_spline_through_via_points_passes_them_at_their_times(capsys):
    q0, v1, v2, qf = [0.0, 0.5, -0.3], [0.6, 0.9, 0.1], [1.0, 0.2, 0.4], [1.5, -0.2, 0.9]
    durations = [0.6, 0.9, 0.5]
    d, t, q, qd, qdd = _traj(capsys, "--from-q", *q0, "--via-q", *v1, "--via-q", *v2, "--to-q", *qf,
                             "--durations", *durations, "--dt", 0.001)
    knots = np.cumsum([0.0, *durations])
    for tk, qk in zip(knots, [q0, v1, v2, qf], strict=True):
        k = int(np.argmin(np.abs(t - tk)))
        assert t[k] == pytest.approx(tk, abs=1e-12)
        np.testing.assert_allclose(q[k], qk, atol=1e-12)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)       # clamped, at rest at both ends
    _check_rates(t, q, qd, qdd)         # C2: q'' continuous at the via points too
    assert np.all(np.abs(qd).max(0) <= np.array(d["peak_velocity"]) + 1e-12)


LINES = {
    "ur5e": ("ur5e", [-0.568, -0.163, 0.197], [3.1416, 0.0, -2.8623], [-0.319, -0.33, 0.394], [3.1416, 0.0, -2.3387]),
    "puma560": ("puma560", [0.45, -0.15, 0.1], [PI, 0.1, 0.3], [0.5, 0.15, 0.3], [2.6, -0.2, 0.9]),
}


@pytest.mark.parametrize("name, profile", [("ur5e", "quintic"), ("puma560", "cubic"), ("puma560", "quintic")])
def test_a_line_keeps_the_hand_on_the_segment_and_the_tool_on_the_slerp(capsys, name, profile):
    robot_name, A, rpyA, B, rpyB = LINES[name]
    robot = getattr(kd, robot_name)()
    T = 2.0
    d, t, q, qd, qdd = _traj(capsys, "--robot", robot_name, "--line", *A, *B, "--rpy", *rpyA, "--to-rpy", *rpyB,
                             "--profile", profile, "--duration", T)
    A, B = np.array(A), np.array(B)
    RA, RB = (Rotation.from_euler("xyz", r).as_matrix() for r in (rpyA, rpyB))   # URDF: Rz(y) Ry(p) Rx(r)
    s, sd, _ = LAW[profile]
    u = t / T
    F = np.array([dh_fk(robot, x) for x in q])
    L = np.linalg.norm(B - A)
    np.testing.assert_allclose(F[:, :3, 3], A + s(u)[:, None] * (B - A), atol=1e-9 * (1 + L))
    np.testing.assert_allclose(np.array(d["hand"]), F[:, :3, 3], atol=1e-12)
    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([RA, RB])))
    np.testing.assert_allclose(F[:, :3, :3], slerp(s(u)).as_matrix(), atol=1e-9)
    # the joint rates give the hand's and the tool's rates: J q' = [s' (B - A); s' theta axis] / T
    rotvec = Rotation.from_matrix(RB @ RA.T).as_rotvec()
    for k in range(0, len(t), 20):
        twist = _fd_jacobian(robot, q[k]) @ qd[k]
        np.testing.assert_allclose(twist, np.r_[(B - A), rotvec] * sd(u[k]) / T, atol=1e-7)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)
    vpk, apk = PEAK[profile]
    assert d["peak_hand_speed"] == pytest.approx(vpk * L / T, rel=1e-9)
    assert d["peak_hand_acceleration"] == pytest.approx(apk * L / T**2, rel=1e-9)
    # the refined joint peaks are at least the sampled ones, and close to them on this smooth motion
    samp = np.abs(qd).max(0)
    assert np.all(np.array(d["peak_velocity"]) >= samp - 1e-12)
    np.testing.assert_allclose(d["peak_velocity"], samp, rtol=2e-3, atol=1e-12)


@pytest.mark.parametrize("make", ["cubic", "quintic", "trapezoidal", "spline", "scaled quintic"])
def test_a_rest_end_is_exactly_at_rest_and_at_its_end_point(make):
    """The sample at t = duration (and after it) gives the stated end exactly: q' = 0 at a rest end, not the
    last polynomial's rounded 4e-15 rad/s, and q = qf."""
    q0, qf = np.array([0.1, -0.4, 0.3, 0.2, -0.5, 0.1]), np.array([1.0, 0.3, -0.6, 1.2, 0.4, -0.8])
    traj = {"cubic": lambda: kd.cubic(q0, qf, 1.5), "quintic": lambda: kd.quintic(q0, qf, 1.5),
            "trapezoidal": lambda: kd.trapezoidal(q0, qf, duration=1.5),
            "spline": lambda: kd.spline(np.array([q0, (q0 + qf) / 2 + 0.1, qf]), times=[0.0, 0.7, 1.5]),
            "scaled quintic": lambda: kd.quintic(q0, qf, 1.3).scaled(1.5 / 1.3)}[make]()
    q, qd, _ = traj.sample(np.linspace(0.0, traj.duration, 151))
    assert np.array_equal(qd[-1], np.zeros(6)) and np.array_equal(q[-1], qf)
    q, qd, _ = traj.sample(traj.duration + 0.5)
    assert np.array_equal(qd, np.zeros(6)) and np.array_equal(q, qf)


def test_a_moving_end_keeps_its_velocity_exactly():
    q0, qf, vf = np.zeros(3), np.array([1.0, -0.5, 0.2]), np.array([0.3, 0.0, -0.7])
    slow = kd.quintic(q0, qf, 2.0, qdf=vf).scaled(2.0)
    for traj in (kd.cubic(q0, qf, 2.0, qdf=vf), kd.quintic(q0, qf, 2.0, qdf=vf), slow):
        _, qd, _ = traj.sample(traj.duration)
        np.testing.assert_array_equal(qd, vf / (traj.duration / 2.0))
