"""Dynamics identities on random arms, the report's arm against a sympy Lagrange derivation done
here, the PUMA 560 against the Robotics Toolbox, and bad inputs."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from robots import random_robot

import kinedyn
from kinedyn.dynamics import (
    SingularMassMatrixError,
    coriolis_matrix,
    forward_dynamics,
    gravity_torque,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    rnea,
    torque_components,
)
from kinedyn.kinematics import jacobian

CASES = [(conv, prism) for conv in ("mdh", "dh") for prism in (False, True, None)]


def _arm(rng, conv, prism, n=None, extras=True):
    robot = random_robot(rng, n=n or int(rng.integers(2, 7)), convention=conv, prismatic=prism,
                         base=True)
    if extras:  # friction and rotors on some joints
        links = [lk.replace(viscous=rng.uniform(0, 0.5), coulomb=rng.uniform(0, 0.3),
                            motor_inertia=rng.uniform(0, 1e-3), gear_ratio=rng.uniform(-80, 80))
                 if i % 2 else lk for i, lk in enumerate(robot.links)]
        robot = robot.replace(links=links).with_payload(0.7, rng.uniform(-0.1, 0.1, 3),
                                                        np.diag([0.003, 0.002, 0.004]))
    return robot


def _states(rng, robot, k=5):
    return rng.uniform(-2, 2, size=(3, k, robot.dof))


@pytest.mark.parametrize("conv,prism", CASES)
def test_rnea_equals_m_qdd_plus_c_qd_plus_g(rng, conv, prism):
    for _ in range(3):
        robot = _arm(rng, conv, prism)
        q, qd, qdd = _states(rng, robot)
        tau = rnea(robot, q, qd, qdd)
        M, C, g = mass_matrix(robot, q), coriolis_matrix(robot, q, qd), gravity_torque(robot, q)
        lk = robot.links
        fric = np.array([l.viscous for l in lk]) * qd + np.array([l.coulomb for l in lk]) * np.sign(qd)
        rebuilt = (M @ qdd[..., None])[..., 0] + (C @ qd[..., None])[..., 0] + g + fric
        scale = np.abs(tau).max(axis=-1, keepdims=True) + 1.0
        assert np.all(np.abs(tau - rebuilt) <= 1e-10 * scale)
        parts = torque_components(robot, q, qd, qdd)
        np.testing.assert_allclose(parts["total"], tau, rtol=0, atol=1e-10 * scale.max())
        rotor = np.array([l.motor_inertia * l.gear_ratio**2 for l in lk]) * qdd
        np.testing.assert_array_equal(parts["rotor"], rotor)  # the rotors' part of M(q) qdd, split off
        np.testing.assert_allclose(parts["inertial"] + parts["rotor"], (M @ qdd[..., None])[..., 0],
                                   atol=1e-10 * scale.max())
        np.testing.assert_allclose(parts["coriolis"], (C @ qd[..., None])[..., 0], atol=1e-10 * scale.max())
        np.testing.assert_allclose(parts["gravity"], g, atol=1e-12 * scale.max())
        np.testing.assert_array_equal(parts["friction"], fric)


@pytest.mark.parametrize("conv,prism", CASES)
def test_mass_matrix_spd_columns_and_kinetic_energy(rng, conv, prism):
    robot = _arm(rng, conv, prism)
    q, qd, _ = _states(rng, robot)
    M = mass_matrix(robot, q)
    np.testing.assert_array_equal(M, np.swapaxes(M, -1, -2))
    assert np.all(np.linalg.eigvalsh(M) > 0)
    n = robot.dof
    # columns from unit accelerations at rest, no gravity (friction is zero at rest)
    cols = rnea(robot, q[:, None, :], 0.0 * q[:, None, :], np.eye(n), gravity=np.zeros(3))
    np.testing.assert_allclose(M, np.swapaxes(cols, -1, -2), rtol=0, atol=1e-12 * np.abs(M).max())
    # kinetic energy from link velocities is qd^T M qd / 2
    ke = kinetic_energy(robot, q, qd)
    np.testing.assert_allclose(ke, 0.5 * np.einsum("ki,kij,kj->k", qd, M, qd), rtol=1e-12)


@pytest.mark.parametrize("conv,prism", CASES)
def test_mdot_minus_2c_is_skew_and_matches_finite_differences(rng, conv, prism):
    robot = _arm(rng, conv, prism, extras=False)
    q, qd, _ = _states(rng, robot, 3)
    h = 1e-6
    Mdot = (mass_matrix(robot, q + h * qd) - mass_matrix(robot, q - h * qd)) / (2 * h)
    C = coriolis_matrix(robot, q, qd)
    S = Mdot - 2 * C
    assert np.abs(S + np.swapaxes(S, -1, -2)).max() <= 1e-6 * (1 + np.abs(Mdot).max())
    # and C + C^T = dM/dt, which pins down the symmetric part
    np.testing.assert_allclose(C + np.swapaxes(C, -1, -2), Mdot, rtol=0, atol=1e-6 * (1 + np.abs(Mdot).max()))


@pytest.mark.parametrize("conv,prism", CASES)
def test_gravity_is_the_gradient_of_potential_energy(rng, conv, prism):
    robot = _arm(rng, conv, prism)
    q = rng.uniform(-2, 2, size=(4, robot.dof))
    g = gravity_torque(robot, q)
    h = 1e-6
    E = np.eye(robot.dof)
    grad = np.stack([(potential_energy(robot, q + h * E[j]) - potential_energy(robot, q - h * E[j]))
                     / (2 * h) for j in range(robot.dof)], -1)
    np.testing.assert_allclose(g, grad, rtol=0, atol=1e-6 * (1 + np.abs(g).max()))
    # and rnea at rest is g; custom gravity is used when given
    np.testing.assert_allclose(rnea(robot, q, 0 * q, 0 * q), g, atol=1e-12 * (1 + np.abs(g).max()))
    g2 = np.array([1.0, -2.0, 3.0])
    np.testing.assert_allclose(gravity_torque(robot, q, gravity=g2),
                               rnea(robot, q, 0 * q, 0 * q, gravity=g2), atol=1e-12 * (1 + np.abs(g).max()))


@pytest.mark.parametrize("conv,prism", CASES)
def test_forward_dynamics_undoes_rnea(rng, conv, prism):
    robot = _arm(rng, conv, prism)
    q, qd, qdd = _states(rng, robot, 6)
    tau = rnea(robot, q, qd, qdd)
    np.testing.assert_allclose(forward_dynamics(robot, q, qd, tau), qdd, rtol=1e-9, atol=1e-9)


@settings(deadline=None, max_examples=25)
@given(st.integers(0, 2**32 - 1))
def test_property_random_arm_identities(seed):
    rng = np.random.default_rng(seed)
    robot = _arm(rng, "mdh" if seed % 2 else "dh", None, n=int(rng.integers(1, 5)))
    q, qd, qdd = rng.uniform(-3, 3, size=(3, robot.dof))
    tau = rnea(robot, q, qd, qdd)
    M = mass_matrix(robot, q)
    fric = torque_components(robot, q, qd, qdd)["friction"]
    np.testing.assert_allclose(
        tau, M @ qdd + coriolis_matrix(robot, q, qd) @ qd + gravity_torque(robot, q) + fric,
        rtol=0, atol=1e-10 * (1 + np.abs(tau).max()))
    np.testing.assert_allclose(forward_dynamics(robot, q, qd, tau), qdd, rtol=1e-8, atol=1e-8)


def test_batches_broadcast_and_chunks_agree_with_single_states(rng, monkeypatch):
    import sys

    robot = _arm(rng, "dh", None, n=4)
    q = rng.normal(size=(7, 3, 4))
    qd = rng.normal(size=(3, 4))          # broadcasts against q
    qdd = rng.normal(size=(4,))
    monkeypatch.setattr(sys.modules["kinedyn._batch"], "CHUNK", 5)  # chunk boundaries inside the batch
    tau = rnea(robot, q, qd, qdd)
    M = mass_matrix(robot, q)
    fd = forward_dynamics(robot, q, qd, tau)
    assert tau.shape == (7, 3, 4) and M.shape == (7, 3, 4, 4) and fd.shape == (7, 3, 4)
    for i in (0, 3, 6):
        for j in range(3):
            np.testing.assert_array_equal(tau[i, j], rnea(robot, q[i, j], qd[j], qdd))
            np.testing.assert_array_equal(M[i, j], mass_matrix(robot, q[i, j]))
    assert kinetic_energy(robot, q, qd).shape == (7, 3)
    assert potential_energy(robot, q).shape == (7, 3)
    assert coriolis_matrix(robot, q, qd).shape == (7, 3, 4, 4)


def test_tool_wrench_is_jacobian_transpose(rng):
    for conv in ("mdh", "dh"):
        robot = _arm(rng, conv, None, n=5)
        q, qd, qdd = _states(rng, robot, 3)
        w = rng.normal(size=(3, 6))
        extra = rnea(robot, q, qd, qdd, f_tip=w) - rnea(robot, q, qd, qdd)
        J = jacobian(robot, q)
        np.testing.assert_allclose(extra, np.einsum("kji,kj->ki", J, w), rtol=0, atol=1e-11)


def test_torque_components_with_a_tool_wrench(rng):
    """The "external" part is J^T f_tip (from the Jacobian, not the recursion), the total is rnea's
    with the wrench, and the other parts do not change; the wrench broadcasts over the batch."""
    robot = _arm(rng, "mdh", None, n=4)
    q, qd, qdd = _states(rng, robot, 5)
    w = rng.normal(size=(5, 6))
    parts = torque_components(robot, q, qd, qdd, f_tip=w)
    plain = torque_components(robot, q, qd, qdd)
    J = jacobian(robot, q)
    np.testing.assert_allclose(parts["external"], np.einsum("kji,kj->ki", J, w), rtol=0, atol=1e-11)
    np.testing.assert_allclose(parts["total"], rnea(robot, q, qd, qdd, f_tip=w), rtol=0, atol=1e-10)
    for k in ("inertial", "coriolis", "gravity", "friction", "rotor"):
        np.testing.assert_array_equal(parts[k], plain[k])
    assert "external" not in plain
    one = torque_components(robot, q, qd, qdd, f_tip=w[0])  # one wrench for every state
    np.testing.assert_allclose(one["external"], np.einsum("kji,j->ki", J, w[0]), rtol=0, atol=1e-11)
    with pytest.raises(ValueError, match=r"f_tip must have shape \(\.\.\., 6\)"):
        torque_components(robot, q, qd, qdd, f_tip=[1, 2, 3])
    with pytest.raises(ValueError, match=r"batch shapes do not broadcast: .*f_tip \(4, 6\)"):
        torque_components(robot, q, qd, qdd, f_tip=np.zeros((4, 6)))


def test_payload_weight_is_held_through_the_jacobian(rng):
    """A point payload at the tool point costs J_v^T (-m gravity) at rest."""
    robot = _arm(rng, "mdh", None, n=4, extras=False)
    q = rng.normal(size=(3, 4))
    heavy = robot.with_payload(2.5)
    J = jacobian(robot, q)
    force = -2.5 * np.asarray(robot.gravity)
    np.testing.assert_allclose(gravity_torque(heavy, q) - gravity_torque(robot, q),
                               np.einsum("kji,j->ki", J[:, :3], force), atol=1e-11)
    assert robot.payload is None  # with_payload made a new robot


def test_friction_and_reflected_rotor_inertia(rng):
    base = random_robot(rng, n=3, convention="mdh", prismatic=False)
    links = [lk.replace(viscous=0.2 * (i + 1), coulomb=0.1, motor_inertia=2e-4, gear_ratio=-50.0)
             for i, lk in enumerate(base.links)]
    robot = base.replace(links=links)
    q, qd, qdd = rng.normal(size=(3, 3))
    qd[1] = 0.0
    delta = rnea(robot, q, qd, qdd) - rnea(base, q, qd, qdd)
    expected = 2e-4 * 2500.0 * qdd + np.array([0.2, 0.4, 0.6]) * qd + 0.1 * np.sign(qd)
    np.testing.assert_allclose(delta, expected, rtol=1e-12, atol=1e-13)
    assert delta[1] == pytest.approx(0.5 * qdd[1])  # no Coulomb torque at zero speed
    np.testing.assert_allclose(mass_matrix(robot, q) - mass_matrix(base, q), 0.5 * np.eye(3), atol=1e-13)
    np.testing.assert_allclose(forward_dynamics(robot, q, qd, rnea(robot, q, qd, qdd)), qdd, rtol=1e-10)


# --------------------------------------------------------------------------------------------
# The report's arm: an independent Lagrange derivation with sympy, from the report's own equations


@pytest.fixture(scope="module")
def lagrange_rrr():
    import sympy as sp

    L1, L2, L3, m, grav = 1.0, 3.0, 3.0, 0.05, 9.81
    q = sp.symbols("q1:4")
    qd = sp.symbols("qd1:4")
    qdd = sp.symbols("qdd1:4")
    c1, s1, c2, s2 = sp.cos(q[0]), sp.sin(q[0]), sp.cos(q[1]), sp.sin(q[1])
    s23, c23 = sp.sin(q[1] + q[2]), sp.cos(q[1] + q[2])
    # centres of mass from the report's hand-position equations (DESIGN.md section 5)
    p1 = sp.Matrix([0, 0, L1 / 2])
    p2 = sp.Matrix([-c1 * L2 / 2 * s2, -s1 * L2 / 2 * s2, L1 + L2 / 2 * c2])
    r3 = L2 * s2 + L3 / 2 * s23
    p3 = sp.Matrix([-c1 * r3, -s1 * r3, L1 + L2 * c2 + L3 / 2 * c23])
    # world-frame angular velocities: the waist turns about z; shoulder and elbow about the
    # horizontal axis (-s1, c1, 0) ... the direction follows from d p / d q2 of the arm
    z = sp.Matrix([0, 0, 1])
    axis = sp.Matrix([s1, -c1, 0])  # dp/dq2 = axis x (p - shoulder) for the report's x, y, z
    w1 = z * qd[0]
    w2 = z * qd[0] + axis * qd[1]
    w3 = z * qd[0] + axis * (qd[1] + qd[2])
    # isotropic inertia m L^2/12 (the report's model) is the same in every frame
    I = [m * L**2 / 12 for L in (L1, L2, L3)]
    T = 0
    for p, w, Ii in ((p1, w1, I[0]), (p2, w2, I[1]), (p3, w3, I[2])):
        v = p.jacobian(q) * sp.Matrix(qd)
        T += m * (v.T * v)[0] / 2 + Ii * (w.T * w)[0] / 2
    V = m * grav * (p1[2] + p2[2] + p3[2])
    M = sp.hessian(T, qd)
    g = sp.Matrix([sp.diff(V, qi) for qi in q])
    dLdqd = sp.Matrix([sp.diff(T, v) for v in qd])
    ddt = dLdqd.jacobian(q) * sp.Matrix(qd) + dLdqd.jacobian(qd) * sp.Matrix(qdd)
    tau = ddt - sp.Matrix([sp.diff(T, qi) for qi in q]) + g
    f_M = sp.lambdify([q], M, "numpy")
    f_tau = sp.lambdify([q, qd, qdd], tau, "numpy")
    f_g = sp.lambdify([q], g, "numpy")
    return f_M, f_tau, f_g


def test_axis_used_by_the_lagrange_check_is_the_shoulder_axis():
    """The sympy derivation's shoulder axis (s1, -c1, 0) is what the Jacobian says."""
    robot = kinedyn.rrr()
    q = np.array([0.4, -0.9, 1.2])
    J = jacobian(robot, q)
    np.testing.assert_allclose(J[3:, 1], [np.sin(0.4), -np.cos(0.4), 0.0], atol=1e-15)
    np.testing.assert_allclose(J[3:, 2], J[3:, 1], atol=1e-15)


def test_report_arm_matches_lagrange(rng, lagrange_rrr):
    f_M, f_tau, f_g = lagrange_rrr
    robot = kinedyn.rrr()
    for _ in range(5):
        q, qd, qdd = rng.uniform(-3, 3, size=(3, 3))
        M = mass_matrix(robot, q)
        np.testing.assert_allclose(M, np.array(f_M(q), dtype=float), rtol=0, atol=1e-13)
        np.testing.assert_array_equal(M, M.T)  # the report's printed M is not symmetric (erratum 6)
        np.testing.assert_allclose(gravity_torque(robot, q), np.array(f_g(q), float).ravel(), atol=1e-13)
        np.testing.assert_allclose(rnea(robot, q, qd, qdd), np.array(f_tau(q, qd, qdd), float).ravel(),
                                   rtol=0, atol=1e-12)


def test_report_motion_torques_match_lagrange(lagrange_rrr):
    """Torques along the report's corrected motion (DESIGN.md erratum 5), every 0.01 s."""
    _, f_tau, _ = lagrange_rrr
    robot = kinedyn.rrr()
    q0 = np.array([0.7854, -2.6642, 2.5102])
    qf = np.array([0.8961, -2.0733, 1.8813])
    t = np.linspace(0.0, 1.0, 101)[:, None]
    a2, a3 = 3 * (qf - q0), -2 * (qf - q0)
    q = q0 + a2 * t**2 + a3 * t**3
    qd = 2 * a2 * t + 3 * a3 * t**2
    qdd = 2 * a2 + 6 * a3 * t
    np.testing.assert_allclose(q[:, 1], -2.6642 + 1.7727 * t[:, 0]**2 - 1.1818 * t[:, 0]**3, atol=2e-4)
    tau = rnea(robot, q, qd, qdd)
    expected = np.stack([np.array(f_tau(*s), float).ravel() for s in zip(q, qd, qdd, strict=True)])
    np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-12)
    # the waist axis is vertical: joint 1 carries no gravity torque
    parts = torque_components(robot, q, qd, qdd)
    np.testing.assert_allclose(parts["gravity"][:, 0], 0.0, atol=1e-15)


def test_puma560_matches_robotics_toolbox_values():
    """Literal values from roboticstoolbox-python 1.x, computed once on this machine with
    ``p = roboticstoolbox.models.DH.Puma560().nofriction(coulomb=True, viscous=True)``,
    ``p.rne(q, qd, qdd)``, ``p.inertia(q)`` and ``p.gravload(q)`` (motor inertia Jm G^2 included)."""
    robot = kinedyn.puma560()
    q = np.array([0.1, -0.4, 0.7, 0.3, -0.5, 0.9])
    qd = np.array([0.5, -0.3, 0.8, -0.6, 0.4, 0.2])
    qdd = np.array([1.0, -0.5, 0.3, 0.7, -0.2, 0.4])
    rne = [3.1002533841168844, 30.409071041945005, -2.1618724816771233, 0.13508999340690794,
           -0.028744512972453701, 0.07771339255927498]
    diag = [3.5332504695311231, 3.9547820836047092, 0.93838902099541732, 0.19247709236660285,
            0.17134845165700002, 0.19410450566800005]
    row0 = [3.5332504695311231, 0.11327074020777414, -0.13363558068572057, 0.0019105132053330136,
            -0.00056749840551146679, 3.8949546182292633e-05]
    grav = [1.9810575833649871e-15, 32.353125566396393, -2.3411673823467121, -0.0011829244914123632,
            0.0059402223029805688, 0]
    np.testing.assert_allclose(rnea(robot, q, qd, qdd), rne, rtol=1e-12, atol=1e-13)
    M = mass_matrix(robot, q)
    np.testing.assert_allclose(np.diag(M), diag, rtol=1e-12)
    np.testing.assert_allclose(M[0], row0, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(gravity_torque(robot, q), grav, rtol=1e-12, atol=1e-13)


# --------------------------------------------------------------------------------------------
# Bad inputs


def test_missing_mass_names_the_link():
    robot = kinedyn.rrr(masses=None)
    for fn, args in ((rnea, ([0, 0, 0],) * 3), (mass_matrix, ([0, 0, 0],)),
                     (gravity_torque, ([0, 0, 0],)), (forward_dynamics, ([0, 0, 0],) * 3),
                     (kinetic_energy, ([0, 0, 0],) * 2), (potential_energy, ([0, 0, 0],))):
        with pytest.raises(ValueError, match=r"link 1 .*no inertial"):
            fn(robot, *args)
    partial = kinedyn.rrr().replace(links=[*kinedyn.rrr().links[:2],
                                           kinedyn.rrr().links[2].replace(inertial=None)])
    with pytest.raises(ValueError, match="link 3"):
        rnea(partial, [0, 0, 0], [0, 0, 0], [0, 0, 0])


def test_bad_states_are_rejected():
    robot = kinedyn.rrr()
    with pytest.raises(ValueError, match=r"qd must be finite"):
        rnea(robot, [0, 0, 0], [0, np.nan, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"qdd must have shape \(\.\.\., 3\)"):
        rnea(robot, [0, 0, 0], [0, 0, 0], [0, 0])
    with pytest.raises(ValueError, match="do not broadcast"):
        rnea(robot, np.zeros((4, 3)), np.zeros((5, 3)), np.zeros(3))
    with pytest.raises(ValueError, match="tau must be finite"):
        forward_dynamics(robot, [0, 0, 0], [0, 0, 0], [np.inf, 0, 0])
    with pytest.raises(ValueError, match=r"f_tip must have shape \(\.\.\., 6\)"):
        rnea(robot, [0, 0, 0], [0, 0, 0], [0, 0, 0], f_tip=[1, 2, 3])
    with pytest.raises(ValueError, match="gravity must be"):
        gravity_torque(robot, [0, 0, 0], gravity=[0, 0])
    with pytest.raises(ValueError, match="q must have shape"):
        mass_matrix(robot, 1.0)


def test_singular_mass_matrix_names_the_state():
    """Slender rods standing on the waist axis have no inertia about it (DESIGN.md section 5)."""
    robot = kinedyn.rrr(inertia="rod")
    q = np.array([[0.3, -0.5, 0.4], [0.2, 0.0, 0.0], [0.1, 0.2, 0.3]])
    pattern = r"singular at q = \[0\.2, 0, 0\] \(state index \(1,\)\)"
    with pytest.raises(SingularMassMatrixError, match=pattern):
        forward_dynamics(robot, q, np.zeros(3), np.zeros(3))
    assert issubclass(SingularMassMatrixError, ValueError)
    # the same arm is fine away from the axis, and the report's isotropic model everywhere
    assert np.all(np.isfinite(forward_dynamics(robot, q[[0, 2]], np.zeros(3), np.zeros(3))))
    assert np.all(np.isfinite(forward_dynamics(kinedyn.rrr(), q, np.zeros(3), np.zeros(3))))


# --------------------------------------------------------------------------------------------
# Finite but huge inputs: a ValueError naming the function and the state, never NaN/inf, no warning

BIG = 1e200
_Z = np.zeros(3)
_HUGE_QD = np.array([BIG, 0.0, 0.0])
OVERFLOW_CASES = [
    (rnea, (_Z, _HUGE_QD, _Z), "q, qd, qdd", "qd"),
    (rnea, (_Z, _Z, np.array([0.0, 1e308, -1e308])), "q, qd, qdd", "qdd"),
    (torque_components, (_Z, _HUGE_QD, _Z), "q, qd, qdd", "qd"),
    (coriolis_matrix, (_Z, _HUGE_QD), "q, qd", "qd"),
    (kinetic_energy, (_Z, _HUGE_QD), "q, qd", "qd"),
    (forward_dynamics, (_Z, _HUGE_QD, _Z), "q, qd, tau", "qd"),
    (forward_dynamics, (_Z, _Z, np.array([1e308, -1e308, 1e308])), "q, qd, tau", "tau"),
]


@pytest.mark.parametrize("fn,args,names,who", OVERFLOW_CASES)
def test_huge_finite_inputs_raise_instead_of_returning_nan(fn, args, names, who):
    import warnings

    robot = kinedyn.rrr()
    # the values really overflow: |x|^2 alone is past the largest float
    assert float(np.max(np.abs(np.concatenate(args)))) > np.sqrt(np.finfo(float).max)
    pattern = (rf"^{fn.__name__}: the result overflowed at state index \(\): {names} are too large "
               rf"\(\|{who}\| up to 1e\+(200|308)\)$")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning leaks out either
        with pytest.raises(ValueError, match=pattern):
            fn(robot, *args)


def test_overflow_names_the_batch_index_and_spares_the_other_states():
    import warnings

    robot = kinedyn.rrr()
    qd = np.full((2, 4, 3), 0.5)
    qd[1, 2, 1] = -BIG
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"state index \(1, 2\).*\|qd\| up to 1e\+200"):
            rnea(robot, np.zeros(3), qd, np.zeros(3))
        with pytest.raises(ValueError, match=r"^coriolis_matrix: .*state index \(1, 2\)"):
            coriolis_matrix(robot, np.zeros(3), qd)
        qd[1, 2, 1] = 0.5  # the same batch, all modest: finite, as before
        assert np.isfinite(rnea(robot, np.zeros(3), qd, np.zeros(3))).all()


def test_overflow_from_a_huge_prismatic_q_gravity_or_robot():
    import warnings

    rng = np.random.default_rng(4)
    arm = random_robot(rng, n=3, convention="mdh", prismatic=True)
    assert not all(arm.revolute)
    q = np.where(arm.revolute, 0.3, BIG)  # prismatic offsets of 1e200 m: M ~ m d^2 overflows
    report = kinedyn.rrr()
    # a robot whose own numbers would overflow is refused when it is built (|value| <= 1e12, SI units)
    with pytest.raises(kinedyn.ModelError, match=r"mass must be within \+-1e\+12"):
        report.links[0].inertial.__class__.from_spec(1e307, report.links[0].inertial.com, "isotropic")
    heavy = report.replace(links=[lk.replace(inertial=lk.inertial.__class__.from_spec(
        1e12, lk.inertial.com, "isotropic")) for lk in report.links])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"^mass_matrix: .* q is too large \(\|q\| up to 1e\+200\)"):
            mass_matrix(arm, q)
        # an overflowed M is reported as such, not as a singular one
        with pytest.raises(ValueError, match=r"^forward_dynamics: the result overflowed") as err:
            forward_dynamics(arm, q, np.zeros(3), np.zeros(3))
        assert not isinstance(err.value, SingularMassMatrixError)
        with pytest.raises(ValueError, match=r"^potential_energy: .*q, gravity are too large"):
            potential_energy(report, [0.3, -0.7, 1.1], gravity=[0, 0, -1e308])
        with pytest.raises(ValueError, match=r"^gravity_torque: .*q, gravity are too large"):
            gravity_torque(heavy, [0.3, -0.7, 1.1], gravity=[0, -1e308, -1e308])
        with pytest.raises(ValueError, match=r"^rnea: .*are too large \(\|qd\| up to 1e\+150\)"):
            rnea(heavy, [0.3, -0.7, 1.1], [1e150, 1, 1], [0, 0, 0])


def test_chunks_shrink_with_the_joint_count(monkeypatch):
    import sys

    from kinedyn._batch import chunks

    b = sys.modules["kinedyn._batch"]
    monkeypatch.setattr(b, "CHUNK", 8)
    monkeypatch.setattr(b, "BUDGET", 30)
    assert [(s.start, s.stop) for s in chunks(20)] == [(0, 8), (8, 16), (16, 20)]          # capped by CHUNK
    assert [s.stop - s.start for s in chunks(20, width=7)] == [4] * 5                       # 30 // 7 states
    assert [s.stop - s.start for s in chunks(3, width=100)] == [1, 1, 1]                    # at least one
    assert [s.stop - s.start for s in chunks(20, 6, width=7)] == [6, 6, 6, 2]               # explicit size wins
    with pytest.raises(kinedyn.InputError, match="chunk width must be >= 1"):
        list(chunks(5, width=0))


def test_a_small_value_budget_gives_the_same_numbers_as_one_chunk(rng, monkeypatch):
    import sys

    robot = _arm(rng, "mdh", None, n=6)
    q, qd, qdd = (rng.uniform(-2, 2, (37, 6)) for _ in range(3))
    tau = rng.uniform(-5, 5, (37, 6))
    funcs = {"rnea": lambda: rnea(robot, q, qd, qdd), "M": lambda: mass_matrix(robot, q),
             "g": lambda: gravity_torque(robot, q), "C": lambda: coriolis_matrix(robot, q, qd),
             "K": lambda: kinetic_energy(robot, q, qd), "fd": lambda: forward_dynamics(robot, q, qd, tau),
             "J": lambda: jacobian(robot, q),
             "parts": lambda: np.stack(list(torque_components(robot, q, qd, qdd).values()))}
    one = {k: f() for k, f in funcs.items()}                    # 37 states: one chunk
    monkeypatch.setattr(sys.modules["kinedyn._batch"], "BUDGET", 6 * 5)  # 5 states per chunk
    for k, f in funcs.items():
        np.testing.assert_allclose(f(), one[k], rtol=1e-13, atol=1e-13, err_msg=k)


def test_memory_of_a_long_chain_is_bounded_by_the_budget(monkeypatch):
    import sys
    import tracemalloc

    n, N, per_chunk = 200, 1000, 100
    robot = random_robot(np.random.default_rng(3), n=n)
    q, qd, qdd = (np.random.default_rng(k).uniform(-1, 1, (N, n)) for k in range(3))
    monkeypatch.setattr(sys.modules["kinedyn._batch"], "BUDGET", n * per_chunk)
    tracemalloc.start()
    try:
        rnea(robot, q, qd, qdd)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    arrays = 4 * N * n * 8                    # the checked copies of q, qd, qdd and the result
    # Per chunk the recursion holds ~120 bytes per state and joint; 400 is generous. One chunk of
    # all 1000 states (the old fixed chunk) peaks near 30 MB, over this bound of 14 MB.
    assert peak < arrays + 400 * n * per_chunk, peak
