"""Simulation: energy conservation, work-energy, controllers, divergence and bad inputs."""

import numpy as np
import pytest
from robots import random_robot

import kinedyn
from kinedyn.dynamics import gravity_torque, kinetic_energy, potential_energy, rnea
from kinedyn.dynamics.forward import (
    PD,
    ComputedTorque,
    GravityCompensation,
    SimulationError,
    ZeroTorque,
    simulate,
)
from kinedyn.trajectory import cubic


def _energy(robot, res):
    return kinetic_energy(robot, res.q, res.qd) + potential_energy(robot, res.q)


def test_unforced_frictionless_motion_keeps_energy(rng):
    robot = random_robot(rng, n=2, convention="mdh", prismatic=False)
    res = simulate(robot, [0.4, -1.0], [1.5, -0.5], 10.0, rtol=1e-11, atol=1e-12, dt=0.05)
    assert res.t[-1] == pytest.approx(10.0) and res.q.shape == (201, 2) and res.tau.shape == (201, 2)
    E = _energy(robot, res)
    swing = np.ptp(kinetic_energy(robot, res.q, res.qd))
    assert swing > 1.0  # the arm really moved: energy went back and forth between the two kinds
    assert np.abs(E - E[0]).max() <= 1e-7 * np.abs(E).max()
    np.testing.assert_array_equal(res.tau, 0.0)


def test_energy_change_equals_work_done(rng):
    from scipy.integrate import simpson

    robot = random_robot(rng, n=3, convention="dh", prismatic=None)

    def torque(t, q, qd):
        return np.array([0.8 * np.sin(3 * t), -0.5 * np.cos(2 * t), 0.3])

    res = simulate(robot, [0.1, 0.2, -0.3], None, 2.0, torque=torque, rtol=1e-11, atol=1e-12, dt=1e-3)
    E = _energy(robot, res)
    power = np.sum(res.tau * res.qd, axis=1)
    work = simpson(power, x=res.t)
    assert abs(E[-1] - E[0]) > 0.05
    assert E[-1] - E[0] == pytest.approx(work, rel=1e-7, abs=1e-9)
    # the recorded accelerations and torques satisfy the equation of motion
    np.testing.assert_allclose(rnea(robot, res.q, res.qd, res.qdd), res.tau, atol=1e-9)


def test_viscous_friction_only_loses_energy(rng):
    base = random_robot(rng, n=2, convention="mdh", prismatic=False)
    robot = base.replace(links=[lk.replace(viscous=0.3) for lk in base.links])
    res = simulate(robot, [0.5, 0.5], [1.0, 0.0], 3.0, dt=0.01)
    assert np.all(np.diff(_energy(robot, res)) <= 1e-9)


def test_gravity_compensation_holds_still_and_pd_reaches_its_target():
    robot = kinedyn.rrr()
    q0 = np.array([0.2, -0.9, 1.3])
    res = simulate(robot, q0, None, 1.0, controller=GravityCompensation())
    np.testing.assert_allclose(res.q, np.broadcast_to(q0, res.q.shape), atol=1e-9)
    np.testing.assert_allclose(res.tau[0], gravity_torque(robot, q0))
    res2 = simulate(robot, q0, None, 1.0, controller="gravity")
    np.testing.assert_array_equal(res2.q, res.q)
    target = np.array([0.5, -0.4, 0.8])
    pd = simulate(robot, q0, None, 6.0, controller=PD(kp=20.0, kd=[4.0, 4.0, 3.0], target=target))
    np.testing.assert_allclose(pd.q[-1], target, atol=1e-4)
    free = simulate(robot, q0, None, 0.3, controller=ZeroTorque())
    assert free.q[-1, 1] != pytest.approx(q0[1])  # without torque the arm falls


def test_computed_torque_tracks_a_trajectory():
    robot = kinedyn.puma560()
    q0, qf = np.zeros(6), np.array([0.5, -0.3, 0.4, 0.2, -0.4, 0.6])
    traj = cubic(q0, qf, 1.0)
    ct = ComputedTorque(traj, kp=100.0, kd=20.0)
    exact = simulate(robot, q0, None, 1.5, controller=ct, dt=0.05)
    ref, _, _ = traj.sample(exact.t)
    np.testing.assert_allclose(exact.q, ref, atol=1e-6)
    # from an offset start the error obeys e'' + 20 e' + 100 e = 0: e(t) = e0 (1 + 10 t) exp(-10 t)
    e0 = 0.05
    off = simulate(robot, q0 + e0, None, 1.0, controller=ct, dt=0.05, rtol=1e-10, atol=1e-12)
    ref, _, _ = traj.sample(off.t)
    expected = e0 * (1 + 10 * off.t) * np.exp(-10 * off.t)
    np.testing.assert_allclose(off.q - ref, np.broadcast_to(expected[:, None], off.q.shape), atol=1e-7)


def test_divergence_and_singularity_stop_with_a_message():
    robot = kinedyn.rrr()
    with pytest.raises(SimulationError, match=r"diverged at t = .* joint speed reached 100") as info:
        simulate(robot, [0, 0.5, 0], None, 5.0, torque=lambda t, q, qd: [50.0, 0, 0], max_speed=100)
    partial = info.value.result
    assert partial is not None and 0 < partial.t[-1] < 5.0 and np.all(np.isfinite(partial.q))
    rod = kinedyn.rrr(inertia="rod")
    with pytest.raises(SimulationError, match=r"stopped at t = 0 s: mass matrix is singular"):
        simulate(rod, [0, 0, 0], None, 1.0)


def test_simulate_rejects_bad_input():
    robot = kinedyn.rrr()
    with pytest.raises(ValueError, match="duration must be a positive"):
        simulate(robot, [0, 0, 0], None, 0.0)
    with pytest.raises(ValueError, match="either torque or controller"):
        simulate(robot, [0, 0, 0], None, 1.0, torque=[0, 0, 0], controller="zero")
    with pytest.raises(ValueError, match=r"q0 must be a number or a vector of 3 values"):
        simulate(robot, [0, 0], None, 1.0)
    with pytest.raises(ValueError, match=r"must return shape \(3,\)"):
        simulate(robot, [0, 0, 0], None, 1.0, torque=lambda t, q, qd: [0.0])
    with pytest.raises(ValueError, match="controller must be one of"):
        simulate(robot, [0, 0, 0], None, 1.0, controller="pid")
    with pytest.raises(ValueError, match=r"no inertial"):
        simulate(kinedyn.rrr(masses=None), [0, 0, 0], None, 1.0)
    res = simulate(robot, [0, 0.1, 0], None, 0.1, dt=0.03)
    np.testing.assert_allclose(res.t, [0, 0.03, 0.06, 0.09, 0.1])
    with pytest.raises(AttributeError):
        res.t = None
    with pytest.raises(ValueError):
        res.q[0, 0] = 1.0
