"""Audit: kinematics and dynamics of arms with every feature at once (tests/audit_arms.py: both DH
conventions, prismatic joints, direction -1, offsets, base and tool, gravity in any direction,
viscous and asymmetric Coulomb friction, rotors through gear ratios, a payload) against oracles that
share no code with kinedyn: Pinocchio on a model placed joint by joint from the DH definitions written
here, the Robotics Toolbox's own DH links, finite differences of an FK written here, and the
identities of the equation of motion."""

import numpy as np
import pinocchio as pin
import pytest
from audit_arms import dh_fk, dh_frames, friction, mixed_arm, pin_kinetic_energy, pin_model
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import kinedyn as kd
from kinedyn.dynamics import (
    coriolis_matrix,
    forward_dynamics,
    gravity_torque,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    rnea,
    simulate,
    torque_components,
)
from kinedyn.kinematics.differential import jacobian_dot

SEEDS = st.integers(0, 2**32 - 1)


def _close(a, b, tol):
    b = np.asarray(b, dtype=float)
    np.testing.assert_allclose(a, b, rtol=0, atol=tol * (1.0 + np.abs(b).max()))


@settings(max_examples=30, deadline=None)
@given(SEEDS)
def test_everything_mixed_matches_pinocchio_built_from_the_dh_definitions(seed):
    """FK, J, J', rnea, M, C, g, forward dynamics and both energies, at random states, against a
    Pinocchio model placed from the DH definitions here (friction added by hand: Pinocchio has none)."""
    rng = np.random.default_rng(seed)
    robot = mixed_arm(rng, int(rng.integers(1, 8)), "mdh" if seed % 2 else "dh")
    n = robot.dof
    model = pin_model(robot)
    data = model.createData()
    tool = model.getFrameId("tool")
    q, qd, qdd = rng.uniform(-2, 2, (3, n))
    T = kd.fk(robot, q)
    _close(T, dh_fk(robot, q), 1e-13)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    _close(T, data.oMf[tool].homogeneous, 1e-13)
    J = pin.computeFrameJacobian(model, data, q, tool, pin.LOCAL_WORLD_ALIGNED).reshape(6, n)
    _close(kd.jacobian(robot, q), J, 1e-13)
    pin.computeJointJacobiansTimeVariation(model, data, q, qd)
    Jd = pin.getFrameJacobianTimeVariation(model, data, tool, pin.LOCAL_WORLD_ALIGNED).reshape(6, n)
    _close(jacobian_dot(robot, q, qd), Jd, 1e-12)
    tau = rnea(robot, q, qd, qdd)
    _close(tau, pin.rnea(model, data, q, qd, qdd) + friction(robot, qd), 1e-12)
    M = pin.crba(model, data, q)
    _close(mass_matrix(robot, q), np.triu(M) + np.triu(M, 1).T, 1e-12)
    _close(coriolis_matrix(robot, q, qd), pin.computeCoriolisMatrix(model, data, q, qd), 1e-12)
    _close(gravity_torque(robot, q), pin.computeGeneralizedGravity(model, data, q), 1e-12)
    tau_in = rng.uniform(-5, 5, n)
    _close(forward_dynamics(robot, q, qd, tau_in), pin.aba(model, data, q, qd, tau_in - friction(robot, qd)),
           1e-9)
    assert kinetic_energy(robot, q, qd) == pytest.approx(pin_kinetic_energy(model, data, q, qd), rel=1e-12,
                                                         abs=1e-12)
    assert potential_energy(robot, q) == pytest.approx(pin.computePotentialEnergy(model, data, q), rel=1e-12,
                                                       abs=1e-12)
    # gravity passed per call, not the robot's
    g2 = rng.normal(size=3) * 5
    model2 = pin_model(robot, gravity=g2)
    data2 = model2.createData()
    _close(rnea(robot, q, qd, qdd, gravity=g2), pin.rnea(model2, data2, q, qd, qdd) + friction(robot, qd), 1e-12)
    _close(gravity_torque(robot, q, gravity=g2), pin.computeGeneralizedGravity(model2, data2, q), 1e-12)
    assert potential_energy(robot, q, gravity=g2) == pytest.approx(
        pin.computePotentialEnergy(model2, data2, q), rel=1e-12, abs=1e-12)


def _fd_jacobian(robot, q, h=1e-6):
    """[v; w] columns from central differences of the FK written here (angular part: the rotation vector
    of R(q + h) R(q - h)^T over 2 h)."""
    J = np.zeros((6, robot.dof))
    for i in range(robot.dof):
        e = np.zeros(robot.dof)
        e[i] = h
        Tp, Tm = dh_fk(robot, q + e), dh_fk(robot, q - e)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        J[3:, i] = Rotation.from_matrix(Tp[:3, :3] @ Tm[:3, :3].T).as_rotvec() / (2 * h)
    return J


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_jacobian_and_its_rate_are_derivatives_of_the_fk_written_here(rng, convention):
    for _ in range(6):
        robot = mixed_arm(rng, int(rng.integers(2, 8)), convention)
        q, qd = rng.uniform(-2, 2, (2, robot.dof))
        np.testing.assert_allclose(kd.jacobian(robot, q), _fd_jacobian(robot, q), atol=2e-9)
        h = 1e-6
        Jd = (_fd_jacobian(robot, q + h * qd, 1e-5) - _fd_jacobian(robot, q - h * qd, 1e-5)) / (2 * h)
        np.testing.assert_allclose(jacobian_dot(robot, q, qd), Jd, atol=1e-5 * (1 + np.abs(Jd).max()))


def test_fk_frames_are_the_dh_link_frames(rng):
    """fk_frames: base, link frames 1..n as the DH table defines them, tool."""
    for convention in ("mdh", "dh"):
        robot = mixed_arm(rng, 5, convention)
        q = rng.uniform(-2, 2, 5)
        F = kd.fk_frames(robot, q)
        assert F.shape == (7, 4, 4)
        _close(F[0], robot.T_world_base, 1e-15)
        for i, T in enumerate(dh_frames(robot, q), 1):
            _close(F[i], T, 1e-13)
        _close(F[-1], dh_fk(robot, q), 1e-13)


def _rtb_robot(robot):
    """The same arm in the Robotics Toolbox, from its own DH link classes (flip = direction -1)."""
    import roboticstoolbox as rtb
    from spatialmath import SE3

    links = []
    mdh = robot.convention == "mdh"
    for lk in robot.links:
        kw = dict(alpha=lk.alpha, a=lk.a, flip=lk.direction < 0)
        if lk.is_revolute:
            links.append((rtb.RevoluteMDH if mdh else rtb.RevoluteDH)(d=lk.d, offset=lk.theta + lk.offset, **kw))
        else:
            links.append((rtb.PrismaticMDH if mdh else rtb.PrismaticDH)(theta=lk.theta, offset=lk.d + lk.offset,
                                                                        **kw))
    return rtb.DHRobot(links, base=SE3(np.array(robot.T_world_base), check=False),
                       tool=SE3(np.array(robot.T_tool), check=False))


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_fk_and_jacobian_agree_with_the_robotics_toolbox(rng, convention):
    """The Toolbox reads the DH columns, offsets and flipped joints by its own code. (Its dynamics are
    not used here: roboticstoolbox-python 1.5.0 ignores flip and the base in rne, and gets the gravity
    load of a non-vertical gravity and the inertia of a modified-DH arm whose first joint is prismatic
    wrong; Pinocchio above is the dynamics oracle.)"""
    for _ in range(5):
        robot = mixed_arm(rng, int(rng.integers(1, 8)), convention)
        tb = _rtb_robot(robot)
        for q in rng.uniform(-2, 2, (3, robot.dof)):
            _close(kd.fk(robot, q), tb.fkine(q).A, 1e-13)
            _close(kd.jacobian(robot, q), tb.jacob0(q), 1e-13)


@settings(max_examples=25, deadline=None)
@given(SEEDS)
def test_equation_of_motion_identities_on_mixed_arms(seed):
    """M symmetric positive definite; C from the Christoffel symbols of finite differences of M;
    M' - 2 C skew; g = dV/dq; rnea = M q'' + C q' + g + friction; torque_components adds up."""
    rng = np.random.default_rng(seed)
    robot = mixed_arm(rng, int(rng.integers(1, 6)), "dh" if seed % 2 else "mdh")
    n = robot.dof
    q, qd, qdd = rng.uniform(-2, 2, (3, n))
    M = mass_matrix(robot, q)
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0
    h = 1e-6
    E = np.eye(n) * h
    dM = np.stack([(mass_matrix(robot, q + e) - mass_matrix(robot, q - e)) / (2 * h) for e in E])  # dM[k]=dM/dq_k
    Gam = 0.5 * (np.einsum("kij->ijk", dM) + np.einsum("jik->ijk", dM) - dM)  # Gamma_ijk
    C_fd = Gam @ qd
    C = coriolis_matrix(robot, q, qd)
    _close(C, C_fd, 1e-7)
    Mdot = np.einsum("kij,k->ij", dM, qd)
    _close(Mdot - 2 * C, -(Mdot - 2 * C).T, 1e-7)
    g_fd = np.array([(potential_energy(robot, q + e) - potential_energy(robot, q - e)) / (2 * h) for e in E])
    _close(gravity_torque(robot, q), g_fd, 1e-7)
    tau = rnea(robot, q, qd, qdd)
    _close(tau, M @ qdd + C @ qd + gravity_torque(robot, q) + friction(robot, qd), 1e-12)
    parts = torque_components(robot, q, qd, qdd)
    _close(parts["friction"], friction(robot, qd), 1e-15)
    rotor = np.array([lk.motor_inertia * lk.gear_ratio**2 for lk in robot.links])
    _close(parts["rotor"], rotor * qdd, 1e-15)
    _close(parts["inertial"] + parts["rotor"], M @ qdd, 1e-12)
    _close(parts["coriolis"], C @ qd, 1e-12)
    assert kinetic_energy(robot, q, qd) == pytest.approx(0.5 * qd @ M @ qd, rel=1e-12)
    w = rng.normal(size=6)  # a wrench the tool exerts, world frame, about the tool point: J^T w more torque
    _close(rnea(robot, q, qd, qdd, f_tip=w) - tau, kd.jacobian(robot, q).T @ w, 1e-12)
    _close(torque_components(robot, q, qd, qdd, f_tip=w)["external"], kd.jacobian(robot, q).T @ w, 1e-12)


def test_free_simulation_of_a_mixed_arm_keeps_its_energy(rng):
    """No torque, no friction: kinetic + potential energy (rotors, payload, any gravity) stays constant."""
    robot = mixed_arm(rng, 3, "mdh", friction=False)
    res = simulate(robot, rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), 2.0, rtol=1e-11, atol=1e-12, dt=0.02)
    E = kinetic_energy(robot, res.q, res.qd) + potential_energy(robot, res.q)
    assert np.ptp(kinetic_energy(robot, res.q, res.qd)) > 0.1  # it moved
    assert np.abs(E - E[0]).max() <= 1e-7 * (1 + np.abs(E).max())


def test_viscous_friction_dissipates_exactly_its_power(rng):
    """With viscous friction only and no torque, E(t) - E(0) = -integral of sum b_i qd_i^2 dt."""
    from scipy.integrate import simpson

    base = mixed_arm(rng, 3, "dh", friction=False)
    b = np.array([0.3, 0.1, 0.2])
    robot = base.replace(links=[lk.replace(viscous=float(v)) for lk, v in zip(base.links, b, strict=True)])
    res = simulate(robot, rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), 1.5, rtol=1e-11, atol=1e-12, dt=1e-3)
    E = kinetic_energy(robot, res.q, res.qd) + potential_energy(robot, res.q)
    lost = simpson(np.sum(b * res.qd**2, axis=1), x=res.t)
    assert lost > 0.05
    assert E[-1] - E[0] == pytest.approx(-lost, rel=1e-6)


@pytest.mark.parametrize("duration, dt", [(1.2, 0.05), (0.3, 0.1), (0.7, 0.01), (1.0, 0.3)])
def test_a_simulation_samples_up_to_its_duration_whatever_the_step(rng, duration, dt):
    """24 * 0.05 is a hair past 1.2 in floats: the last sample time used to fall outside the integration
    span, and solve_ivp refused the run ("Values in t_eval are not within t_span")."""
    robot = mixed_arm(rng, 2, "mdh", friction=False)
    res = simulate(robot, [0.3, -0.2], None, duration, dt=dt)
    assert res.t[0] == 0.0 and res.t[-1] == duration and np.all(np.diff(res.t) > 0)
    assert res.t.size == int(np.ceil(duration / dt - 1e-9)) + 1
    np.testing.assert_allclose(np.diff(res.t)[:-1], dt, rtol=1e-12)


def test_the_simulate_command_runs_a_duration_that_is_not_a_float_multiple_of_its_step(capsys):
    from kinedyn.cli import main

    assert main(["simulate", "--q0", "0.3", "-0.2", "0.1", "--duration", "1.2", "--dt", "0.05"]) == 0
    assert "q'(T)" in capsys.readouterr().out


def test_an_overflowing_result_is_an_input_error_of_the_family():
    """Too large finite inputs are bad input (exit 2), raised as kinedyn's InputError, not a plain ValueError."""
    from kinedyn.errors import InputError

    robot = kd.rrr()
    q, big = np.array([0.1, 0.2, 0.3]), np.full(3, 1e200)
    for call in (lambda: rnea(robot, q, big, 0 * q), lambda: coriolis_matrix(robot, q, big),
                 lambda: kinetic_energy(robot, q, big), lambda: forward_dynamics(robot, q, big, 0 * q),
                 lambda: torque_components(robot, q, big, 0 * q)):
        with pytest.raises(InputError, match=r"overflowed at state index \(\): .*too large \(\|qd\| up to 1e\+200\)"):
            call()


FUNCTIONS = {
    "fk": (kd.fk, 1), "fk_frames": (kd.fk_frames, 1), "jacobian": (kd.jacobian, 1),
    "jacobian_dot": (jacobian_dot, 2), "manipulability": (kd.manipulability, 1),
    "singularity_measure": (kd.singularity_measure, 1), "rnea": (rnea, 3), "mass_matrix": (mass_matrix, 1),
    "coriolis_matrix": (coriolis_matrix, 2), "gravity_torque": (gravity_torque, 1),
    "forward_dynamics": (forward_dynamics, 3), "kinetic_energy": (kinetic_energy, 2),
    "potential_energy": (potential_energy, 1),
    "torque_components": (lambda r, q, qd, qdd: torque_components(r, q, qd, qdd)["total"], 3),
    "rnea_f_tip": (lambda r, q, qd, qdd: rnea(r, q, qd, qdd, f_tip=[1.0, -2.0, 0.5, 0.1, 0.3, -0.2]), 3),
}


@pytest.mark.parametrize("name", list(FUNCTIONS))
@pytest.mark.parametrize("shape", [(), (5,), (2, 3)])
def test_batches_equal_a_loop_over_single_states(rng, name, shape):
    """q of shape (..., n): the result for each leading index is the result for that state alone, and
    the shape is the leading shape plus the single state's."""
    robot = mixed_arm(rng, 4, "dh" if len(shape) % 2 else "mdh")
    f, k = FUNCTIONS[name]
    args = [rng.uniform(-2, 2, shape + (4,)) for _ in range(k)]
    out = f(robot, *args)
    first = np.asarray(f(robot, *[a[(0,) * len(shape)] for a in args]))
    assert out.shape == shape + first.shape
    for idx in np.ndindex(*shape):
        single = f(robot, *[a[idx] for a in args])
        np.testing.assert_allclose(out[idx], single, rtol=0, atol=1e-12 * (1 + np.abs(single).max()))
    if shape == (2, 3) and k > 1:  # joint arrays broadcast: q (2, 3, n) against qd (3, n), qdd (n,)
        rest = [args[1][0]] + ([args[2][0, 0]] if k > 2 else [])
        out = f(robot, args[0], *rest)
        for idx in np.ndindex(*shape):
            single = f(robot, args[0][idx], *([rest[0][idx[1]]] + rest[1:]))
            np.testing.assert_allclose(out[idx], single, rtol=0, atol=1e-12 * (1 + np.abs(single).max()))
