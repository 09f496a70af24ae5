"""Torque-limited time scaling, checked by bisection with inverse dynamics (an independent route)."""

import dataclasses

import numpy as np
import pytest

from kinedyn import puma560, rrr
from kinedyn.dynamics import rnea
from kinedyn.trajectory import cubic, quintic_blend, scale_to_torque_limits, torque_limit_factor


def peak_ratio(robot, traj, tau_max, k, samples=2001):
    t = np.linspace(0, traj.duration, samples)
    q, qd, qdd = traj.sample(t)
    tau = rnea(robot, q, qd / k, qdd / k**2)  # the same instants played k times slower
    return np.max(np.abs(tau) / tau_max)


def bisect_k(robot, traj, tau_max):
    lo, hi = 1e-3, 1e3
    for _ in range(200):
        mid = np.sqrt(lo * hi)
        if peak_ratio(robot, traj, tau_max, mid) <= 1:
            hi = mid
        else:
            lo = mid
    return hi


@pytest.mark.parametrize("friction", [False, True])
def test_report_arm_matches_bisection(friction):
    robot = rrr()
    if friction:  # viscous scales with 1/k, Coulomb not at all: still exact
        robot = robot.replace(links=[dataclasses.replace(lk, viscous=0.3, coulomb=0.02)
                                     for lk in robot.links])
    traj = cubic([0.7854, -2.6642, 2.5102], [0.8961, -2.0733, 1.8813], 1.0)
    tau_max = [0.5, 5.0, 2.0]
    k = torque_limit_factor(robot, traj, tau_max)
    assert k == pytest.approx(bisect_k(robot, traj, tau_max), rel=1e-9)
    s = scale_to_torque_limits(robot, traj, tau_max)
    assert s.duration == pytest.approx(k)
    t = np.linspace(0, s.duration, 2001)
    tau = rnea(robot, *s.sample(t))
    assert np.max(np.abs(tau) / tau_max) == pytest.approx(1.0, abs=1e-9)


def test_puma_via_points_matches_bisection(rng):
    robot = puma560()
    P = rng.uniform(-1, 1, (4, 6))
    traj = quintic_blend(P, durations=[0.5, 0.5, 0.5])
    tau_max = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]
    k = torque_limit_factor(robot, traj, tau_max)
    assert k == pytest.approx(bisect_k(robot, traj, tau_max), rel=1e-9)


def test_gravity_beyond_the_limit_is_reported():
    traj = cubic([0.0, -1.0, 0.5], [0.5, -1.2, 0.7], 1.0)
    with pytest.raises(ValueError, match="no time scaling helps"):
        torque_limit_factor(rrr(), traj, [1e-4, 1e-4, 1e-4])
