"""Audit 3: the dynamics of arms read from URDF files written here at random, against Pinocchio's own URDF
reader on the same text (the optional oracle ``pinocchio``: these tests fail, not skip, without it).

The files are built from a world-level geometry chosen here, joint by joint: each axis is random, or
parallel, opposite or collinear to the one before, or meets it (at a right angle or not); joints are
revolute, continuous or prismatic with axes along any direction (not unit, negative), every joint
origin has a random rpy, fixed joints with their own masses sit between moving ones, the tool link
carries a mass, every inertial is off its link's origin and turned (rpy). The imported arm's link frames,
tool, the tool's Jacobian and its rate, the energies, rnea, M(q), g(q), C(q, qd) qd, forward dynamics,
a simulated motion and a tool wrench all equal Pinocchio's (frame Jacobians, energies, rnea, crba,
computeGeneralizedGravity, nonLinearEffects, aba and an integration of aba done here, rnea with the
wrench's reaction as an external force) to 1e-10 (the simulation to its integrator's tolerance); and
kinedyn's URDF export of the imported arm, read by Pinocchio, gives the same dynamics again.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pinocchio as pin
import pytest
from audit_arms import friction
from cli_run import cli
from robots import pin_q
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

import kinedyn as kd
from kinedyn.io.urdf import to_urdf
from kinedyn.io.urdf_read import robot_from_urdf
from kinedyn.kinematics.differential import jacobian_dot

TOL = 1e-10
RELATIONS = ("random", "parallel", "opposite", "collinear", "meets", "meets at right angles", "axis")


def _f(x):
    return " ".join(repr(float(v)) for v in np.atleast_1d(x))


def _pose(xyz, rpy):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()  # URDF rpy: fixed axes x, y, z
    T[:3, 3] = xyz
    return T


def _unit(v):
    return v / np.linalg.norm(v)


def _perpendicular(rng, a):
    v = np.cross(a, rng.normal(size=3))
    return _unit(v)


def _rpy(rng):
    kind = rng.integers(3)
    if kind == 0:
        return np.zeros(3)
    if kind == 1:
        return rng.integers(-2, 3, 3) * np.pi / 2  # quarter turns: exact zeros in the rotation
    return rng.uniform(-np.pi, np.pi, 3)


def _inertial(rng, mass_range=(0.2, 3.0)):
    m = rng.uniform(*mass_range)
    d = rng.uniform(0.05, 0.4, 3)
    I = np.diag([d[1] ** 2 + d[2] ** 2, d[0] ** 2 + d[2] ** 2, d[0] ** 2 + d[1] ** 2]) * m / 12
    Q = Rotation.random(random_state=int(rng.integers(2**31))).as_matrix()
    I = Q @ I @ Q.T
    return (f'<inertial><origin xyz="{_f(rng.uniform(-0.2, 0.2, 3))}" rpy="{_f(_rpy(rng))}"/>'
            f'<mass value="{float(m)!r}"/><inertia '
            + " ".join(f'{k}="{float(I[i, j])!r}"' for k, (i, j) in
                       (("ixx", (0, 0)), ("ixy", (0, 1)), ("ixz", (0, 2)), ("iyy", (1, 1)), ("iyz", (1, 2)),
                        ("izz", (2, 2))))
            + "/></inertial>")


def random_urdf(rng, n, relations=None):
    """A URDF text of a serial arm of n moving joints (see the module docstring); ``relations`` (n - 1
    names from RELATIONS) says how each axis sits to the one before (default: drawn at random)."""
    links = ['<link name="base">' + _inertial(rng) + "</link>"]
    joints = []
    parent, P = "base", np.eye(4)  # the parent link and its world pose at q = 0
    prev = None  # (point, axis) of the previous moving joint, in the world
    k = 0

    def joint(name, kind, child, T_world, axis_world=None, extra=""):
        nonlocal parent, P
        T = np.linalg.inv(P) @ T_world
        with warnings.catch_warnings():  # a quarter turn in gimbal lock: the angles still give the rotation
            warnings.simplefilter("ignore", UserWarning)
            xyz, rpy = T[:3, 3], Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
        T = _pose(xyz, rpy)  # what the file says, exactly
        ax = ""
        if axis_world is not None:
            a = T_world[:3, :3].T @ axis_world * rng.choice([1.0, 2.5])  # not always unit
            ax = f'<axis xyz="{_f(a)}"/>'
        joints.append(f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                      f'<origin xyz="{_f(xyz)}" rpy="{_f(rpy)}"/>{ax}{extra}</joint>')
        parent, P = child, P @ T
        return P

    for i in range(n):
        if i and rng.uniform() < 0.3:  # a fixed joint with a massive (or massless) link between two moving ones
            k += 1
            name = f"bracket{k}"
            links.append(f'<link name="{name}">' + (_inertial(rng) if rng.uniform() < 0.7 else "") + "</link>")
            joint(f"fix{k}", "fixed", name, P @ _pose(rng.uniform(-0.2, 0.2, 3), _rpy(rng)))
        relation = "random" if prev is None else (relations[i - 1] if relations else rng.choice(RELATIONS))
        if prev is None or relation == "random":
            point, axis = rng.uniform(-0.4, 0.4, 3) + P[:3, 3], _unit(rng.normal(size=3))
        else:
            p0, a0 = prev
            off = _perpendicular(rng, a0) * rng.uniform(0.05, 0.4)
            point, axis = {
                "parallel": (p0 + off + a0 * rng.uniform(-0.3, 0.3), a0),
                "opposite": (p0 + off, -a0),
                "collinear": (p0 + a0 * rng.uniform(-0.3, 0.3), a0 * rng.choice([-1, 1])),
                "meets": (p0 + a0 * rng.uniform(-0.3, 0.3), _unit(rng.normal(size=3))),
                "meets at right angles": (p0 + a0 * rng.uniform(-0.3, 0.3), _perpendicular(rng, a0)),
                "axis": (p0 + off, np.eye(3)[rng.integers(3)] * rng.choice([-1, 1])),  # a world axis
            }[relation]
        kind = rng.choice(["revolute", "revolute", "continuous", "prismatic"])
        T_world = _pose(point, rng.uniform(-np.pi, np.pi, 3))
        extra = "" if kind == "continuous" else '<limit lower="-3" upper="3" effort="50" velocity="2"/>'
        if rng.uniform() < 0.5:
            extra += f'<dynamics damping="{float(rng.uniform(0, 0.3))!r}" friction="{float(rng.uniform(0, 0.2))!r}"/>'
        links.append(f'<link name="l{i + 1}">' + _inertial(rng) + "</link>")
        joint(f"j{i + 1}", kind, f"l{i + 1}", T_world, axis, extra)
        prev = (point, axis)
    links.append('<link name="tool0">' + _inertial(rng, (0.1, 1.0)) + "</link>")  # a tool with a mass
    joint("flange", "fixed", "tool0", P @ _pose(rng.uniform(-0.2, 0.2, 3), _rpy(rng)))
    return "\n".join(['<?xml version="1.0"?>', '<robot name="fuzz">', *links, *joints, "</robot>"])


def nums(x):
    return [repr(float(v)) for v in x]


def states(rng, robot, count):
    span = np.where(robot.revolute, 3.0, 0.5)
    q = rng.uniform(-1, 1, (count, robot.dof)) * span
    return q, rng.normal(size=q.shape), rng.normal(size=q.shape)


def assert_dynamics_equal_pinocchio(robot, model, rng, count=8, link_poses=None):
    data = model.createData()
    q, qd, qdd = states(rng, robot, count)
    tau = kd.rnea(robot, q, qd, qdd) - friction(robot, qd)
    M, g = kd.mass_matrix(robot, q), kd.gravity_torque(robot, q)
    Cqd = np.einsum("sij,sj->si", kd.coriolis_matrix(robot, q, qd), qd)
    tool = kd.fk(robot, q)
    J, Jd = kd.jacobian(robot, q), jacobian_dot(robot, q, qd)
    kinetic, potential = kd.kinetic_energy(robot, q, qd), kd.potential_energy(robot, q)
    pin_potential = []
    applied = rng.normal(size=q.shape) * 5
    qdd_fd = kd.forward_dynamics(robot, q, qd, applied)
    poses = link_poses(q) if link_poses else {}
    for s in range(count):
        qp = pin_q(model, q[s])
        pin.framesForwardKinematics(model, data, qp)
        for name, T in poses.items():
            np.testing.assert_allclose(T[s], data.oMf[model.getFrameId(name, pin.FrameType.BODY)].homogeneous,
                                       rtol=0, atol=TOL, err_msg=name)
        np.testing.assert_allclose(tool[s], data.oMf[model.getFrameId("tool0", pin.FrameType.BODY)].homogeneous,
                                   rtol=0, atol=TOL)
        # the tool point's Jacobian and its rate, world axes (Pinocchio's LOCAL_WORLD_ALIGNED)
        tool0 = model.getFrameId("tool0", pin.FrameType.BODY)
        pin.computeJointJacobiansTimeVariation(model, data, qp, qd[s])
        np.testing.assert_allclose(J[s], pin.getFrameJacobian(model, data, tool0, pin.LOCAL_WORLD_ALIGNED)
                                   .reshape(6, -1), rtol=0, atol=TOL)
        np.testing.assert_allclose(Jd[s], pin.getFrameJacobianTimeVariation(model, data, tool0,
                                                                            pin.LOCAL_WORLD_ALIGNED).reshape(6, -1),
                                   rtol=0, atol=TOL)
        assert kinetic[s] == pytest.approx(pin.computeKineticEnergy(model, data, qp, qd[s]), abs=TOL)
        pin_potential.append(pin.computePotentialEnergy(model, data, qp))
        np.testing.assert_allclose(tau[s], pin.rnea(model, data, qp, qd[s], qdd[s]), rtol=0, atol=TOL)
        Mp = pin.crba(model, data, qp)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        np.testing.assert_allclose(M[s], Mp, rtol=0, atol=TOL)
        gp = pin.computeGeneralizedGravity(model, data, qp)
        np.testing.assert_allclose(g[s], gp, rtol=0, atol=TOL)
        np.testing.assert_allclose(Cqd[s], pin.nonLinearEffects(model, data, qp, qd[s]) - gp, rtol=0, atol=TOL)
        # aba has no friction: the torque that reaches the links is applied - friction
        expected = pin.aba(model, data, qp, qd[s], applied[s] - friction(robot, qd[s]))
        np.testing.assert_allclose(qdd_fd[s], expected, rtol=0, atol=1e-9 * max(1.0, np.max(np.abs(expected))))
    # the potential energies differ by one constant (their zero levels)
    assert np.ptp(potential - np.array(pin_potential)) < TOL


@pytest.mark.parametrize("seed", range(6))
def test_random_urdf_arms_dynamics_equal_pinocchios_urdf_reader(seed):
    rng = np.random.default_rng(7000 + seed)
    n = int(rng.integers(2, 8))
    text = random_urdf(rng, n)
    arm = robot_from_urdf(text, source="fuzz.urdf")
    robot = arm.robot
    assert robot.dof == n and arm.tip == "tool0"
    model = pin.buildModelFromXML(text)
    assert list(model.names[1:]) == [f"j{i + 1}" for i in range(n)]
    assert_dynamics_equal_pinocchio(robot, model, rng, link_poses=arm.link_poses)


@pytest.mark.parametrize("k", range(1, len(RELATIONS)), ids=RELATIONS[1:])
def test_each_axis_relation_on_every_joint(k):
    """The same relation between every pair of consecutive axes (the DH fit's special cases, all at once)."""
    relation = RELATIONS[k]
    rng = np.random.default_rng(7050 + k)
    n = 5
    text = random_urdf(rng, n, relations=[relation] * (n - 1))
    arm = robot_from_urdf(text, source="fuzz.urdf")
    model = pin.buildModelFromXML(text)
    assert_dynamics_equal_pinocchio(arm.robot, model, rng, count=6, link_poses=arm.link_poses)


@pytest.mark.parametrize("seed", range(3))
def test_kinedyns_export_of_an_imported_arm_reads_the_same_in_pinocchio(seed):
    rng = np.random.default_rng(7100 + seed)
    robot = robot_from_urdf(random_urdf(rng, int(rng.integers(3, 7)))).robot
    if seed:  # a payload on top of the file's tool mass
        m, (a, b, c) = rng.uniform(0.2, 2.0), rng.uniform(0.05, 0.3, 3)  # a box of that mass
        I = m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
        robot = robot.with_payload(m, rng.uniform(-0.1, 0.1, 3), I)
    text = to_urdf(robot)
    assert 'name="tool0"' in text
    model = pin.buildModelFromXML(text)
    back = robot_from_urdf(text).robot
    assert_dynamics_equal_pinocchio(robot, model, rng, count=5)
    q, qd, qdd = states(rng, robot, 5)
    np.testing.assert_allclose(kd.rnea(back, q, qd, qdd), kd.rnea(robot, q, qd, qdd), rtol=0, atol=TOL)


def test_a_simulated_motion_is_pinocchios_aba_integrated():
    """simulate (scipy's DOP853 on kinedyn's forward dynamics) against an RK45 integration written here of
    Pinocchio's aba on the same file, with a torque that depends on time and state, the joints' damping included."""
    rng = np.random.default_rng(7200)
    text = random_urdf(rng, 4)
    robot = robot_from_urdf(text).robot
    model = pin.buildModelFromXML(text)
    data = model.createData()
    viscous = np.array([lk.viscous for lk in robot.links])
    assert np.any(viscous > 0) and not np.all(robot.revolute)  # the file's damping and a slider are in play

    def torque(t, q, qd):
        return 2.0 * np.sin(3 * t + np.arange(robot.dof)) - 1.5 * q

    def f(t, x):
        q, qd = x[:robot.dof], x[robot.dof:]
        # Coulomb friction is smooth here only if qd keeps its sign; keep the check on the viscous part
        tau = torque(t, q, qd) - viscous * qd
        return np.r_[qd, pin.aba(model, data, pin_q(model, q), qd, tau)]

    robot = robot.replace(links=tuple(lk.replace(coulomb=0.0, coulomb_negative=0.0) for lk in robot.links))
    q0 = rng.uniform(-1, 1, robot.dof) * np.where(robot.revolute, 1.0, 0.1)
    qd0 = rng.normal(size=robot.dof) * 0.5
    res = kd.simulate(robot, q0, qd0, duration=0.5, torque=torque, dt=0.05, rtol=1e-11, atol=1e-12)
    ref = solve_ivp(f, (0, 0.5), np.r_[q0, qd0], t_eval=res.t, rtol=1e-11, atol=1e-12, method="RK45")
    np.testing.assert_allclose(res.t, np.linspace(0, 0.5, 11), atol=1e-12)
    np.testing.assert_allclose(res.q, ref.y[:robot.dof].T, rtol=0, atol=1e-7)
    np.testing.assert_allclose(res.qd, ref.y[robot.dof:].T, rtol=0, atol=1e-7)
    # the samples' accelerations and torques are the equation of motion at those samples
    np.testing.assert_allclose(kd.rnea(robot, res.q, res.qd, res.qdd), res.tau, rtol=0, atol=1e-9)


def pin_tau_with_tool_wrench(model, data, qp, qd, qdd, wrench):
    """Pinocchio's rnea with the reaction of the wrench [f; m] (world frame, moment about the tool point)
    that the tool exerts on its environment: -f, -m on the tool link, given to its joint as a local force."""
    pin.framesForwardKinematics(model, data, qp)
    p = data.oMf[model.getFrameId("tool0", pin.FrameType.BODY)].translation
    f, m = -wrench[:3], -wrench[3:]
    on_body = pin.Force(f, m + np.cross(p, f))  # about the world origin
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    last = model.njoints - 1
    fext[last] = data.oMi[last].actInv(on_body)
    return pin.rnea(model, data, qp, qd, qdd, fext)


@pytest.mark.parametrize("seed", range(4))
def test_a_tool_wrench_on_a_urdf_arm_is_pinocchios_external_force(seed, tmp_path, capsys):
    """rnea's f_tip, and ``kinedyn dynamics --f-tip`` on the file, against Pinocchio with the reaction on
    the tool link (the tool sits on fixed links past the last joint, with turned frames)."""
    rng = np.random.default_rng(7300 + seed)
    text = random_urdf(rng, int(rng.integers(2, 7)))
    robot = robot_from_urdf(text).robot
    model = pin.buildModelFromXML(text)
    data = model.createData()
    q, qd, qdd = states(rng, robot, 5)
    wrench = rng.normal(size=(5, 6)) * [10, 10, 10, 1, 1, 1]
    tau = kd.rnea(robot, q, qd, qdd, f_tip=wrench) - friction(robot, qd)
    for s in range(5):
        expected = pin_tau_with_tool_wrench(model, data, pin_q(model, q[s]), qd[s], qdd[s], wrench[s])
        np.testing.assert_allclose(tau[s], expected, rtol=0, atol=TOL)
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    code, out, err = cli(capsys, "dynamics", "--robot", path, "--rad", "--q", *nums(q[0]), "--qd", *nums(qd[0]),
                         "--qdd", *nums(qdd[0]), "--f-tip", *nums(wrench[0]), "--json")
    assert code == 0, err
    d = json.loads(out)
    expected = pin_tau_with_tool_wrench(model, data, pin_q(model, q[0]), qd[0], qdd[0], wrench[0])
    np.testing.assert_allclose(np.array(d["tau"]) - friction(robot, qd[0]), expected, rtol=0, atol=TOL)
    pin.framesForwardKinematics(model, data, pin_q(model, q[0]))
    M = pin.crba(model, data, pin_q(model, q[0]))
    np.testing.assert_allclose(d["M"], np.triu(M) + np.triu(M, 1).T, rtol=0, atol=TOL)
    np.testing.assert_allclose(d["g"], pin.computeGeneralizedGravity(model, data, pin_q(model, q[0])), rtol=0,
                               atol=TOL)
