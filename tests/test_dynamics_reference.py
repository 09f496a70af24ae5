"""The fast batched dynamics against the plain reference recursion (kinedyn.dynamics.reference,
Featherstone's RNEA on 6x6 spatial matrices, one state at a time) on random modified- and
standard-DH arms with prismatic joints, a payload, rotor inertia and friction: 1e-12 relative."""

import numpy as np
import pytest
from robots import random_robot

import kinedyn as kd
from kinedyn.dynamics import (
    coriolis_matrix,
    forward_dynamics,
    gravity_torque,
    kinetic_energy,
    mass_matrix,
    rnea,
)
from kinedyn.dynamics import reference as ref

RTOL = 1e-12
CASES = [(conv, prism) for conv in ("mdh", "dh") for prism in (False, True, None)]


def _arm(rng, conv, prism, n):
    """A random arm with a base and tool transform, friction (Coulomb differing by direction) and
    rotors on every other joint, and a payload."""
    robot = random_robot(rng, n=n, convention=conv, prismatic=prism, base=True)
    links = [lk.replace(viscous=rng.uniform(0, 0.5), coulomb=rng.uniform(0, 0.3),
                        coulomb_negative=rng.uniform(0, 0.3), motor_inertia=rng.uniform(0, 1e-3),
                        gear_ratio=rng.uniform(-80, 80))
             if i % 2 else lk for i, lk in enumerate(robot.links)]
    robot = robot.replace(links=links).with_payload(0.7, rng.uniform(-0.1, 0.1, 3),
                                                    np.diag([0.003, 0.002, 0.004]))
    assert any(lk.motor_inertia > 0 for lk in robot.links)
    return robot


def _close(fast, plain):
    """Equal to RTOL relative to the reference's largest entry."""
    fast, plain = np.asarray(fast), np.asarray(plain)
    scale = np.max(np.abs(plain))
    assert scale > 0
    err = np.max(np.abs(fast - plain))
    assert err <= RTOL * scale, f"error {err:.3g} against scale {scale:.3g} ({err / scale:.2g} relative)"


@pytest.mark.parametrize("conv,prism", CASES)
def test_fast_rnea_m_c_g_and_forward_dynamics_equal_the_reference(rng, conv, prism):
    for n in (2, 3, 6):
        robot = _arm(rng, conv, prism, n)
        q, qd, qdd = rng.uniform(-2, 2, size=(3, 4, n))
        tau = rnea(robot, q, qd, qdd)  # one batched call: the chunked path
        M, C = mass_matrix(robot, q), coriolis_matrix(robot, q, qd)
        g, fd = gravity_torque(robot, q), forward_dynamics(robot, q, qd, tau)
        for k in range(4):
            _close(tau[k], ref.rnea(robot, q[k], qd[k], qdd[k]))
            Mr = ref.mass_matrix(robot, q[k])
            _close(M[k], Mr)
            _close(C[k], ref.coriolis_matrix(robot, q[k], qd[k]))
            _close(g[k], ref.gravity_torque(robot, q[k]))
            _close(fd[k], ref.forward_dynamics(robot, q[k], qd[k], tau[k]))
            _close(fd[k], qdd[k])
            _close(kinetic_energy(robot, q[k], qd[k]), 0.5 * qd[k] @ Mr @ qd[k])


@pytest.mark.parametrize("conv", ["mdh", "dh"])
def test_fast_rnea_with_a_tool_wrench_equals_the_reference(rng, conv):
    robot = _arm(rng, conv, None, 5)
    q, qd, qdd = rng.uniform(-2, 2, size=(3, 3, 5))
    w = rng.normal(size=(3, 6)) * 10
    tau = rnea(robot, q, qd, qdd, f_tip=w)
    for k in range(3):
        _close(tau[k], ref.rnea(robot, q[k], qd[k], qdd[k], f_tip=w[k]))


def test_single_state_paths_equal_the_reference(rng):
    """The simulator's one-state float path (the same recursion and LDL on Python floats)."""
    from kinedyn.dynamics.forward import _Scalar

    for conv in ("mdh", "dh"):
        robot = _arm(rng, conv, None, 4)
        q, qd, qdd = rng.uniform(-2, 2, size=(3, 4))
        dyn = _Scalar(robot)
        tau = ref.rnea(robot, q, qd, qdd)
        _close(dyn.rnea(q, qd, qdd), tau)
        _close(dyn.gravity(q), ref.gravity_torque(robot, q))
        _close(dyn.forward(q, qd, tau), ref.forward_dynamics(robot, q, qd, tau))
        _close(rnea(robot, q, qd, qdd), tau)  # an unbatched call


def test_reference_against_a_point_mass_pendulum_by_hand():
    """A check of the reference itself: one revolute joint about the world's y axis carrying a
    point mass m at distance l along the link's x axis. The mass is at l (cos q, 0, -sin q), so
    V = -m g l sin q and tau = (m l^2 + J_m G^2) qdd - m g l cos q (no velocity term)."""
    m, l, g, Jm, G = 2.0, 0.7, 9.81, 1e-4, 50.0
    base = kd.Frame.from_xyz_rpy(rpy=(-np.pi / 2, 0.0, 0.0), where="base")  # joint axis = world y
    link = kd.Link(alpha=0.0, a=0.0, d=0.0, inertial=kd.Inertial(m, (l, 0.0, 0.0), np.zeros((3, 3))),
                   motor_inertia=Jm, gear_ratio=G)
    robot = kd.Robot([link], base=base, gravity=(0.0, 0.0, -g))
    np.testing.assert_allclose(kd.fk(robot, [0.3])[:3, 3], [0, 0, 0], atol=1e-15)
    for q, qd, qdd in ((0.0, 0.0, 0.0), (0.4, 1.5, -2.0), (-1.2, -0.3, 3.0)):
        expect = (m * l**2 + Jm * G**2) * qdd - m * g * l * np.cos(q)
        np.testing.assert_allclose(ref.rnea(robot, [q], [qd], [qdd]), [expect], rtol=1e-13, atol=1e-13)
