"""Pinocchio as the oracle for dynamics: tau, M, C, g and forward dynamics on random arms, for
models built (a) by parsing our URDF export and (b) directly from the DH tables here."""

import numpy as np
import pinocchio as pin  # a test dependency: a missing oracle fails, it does not skip
import pytest
from robots import pin_q, random_robot

import kinedyn
from kinedyn.dynamics import (
    coriolis_matrix,
    forward_dynamics,
    gravity_torque,
    mass_matrix,
    rnea,
)
from kinedyn.io.urdf import to_urdf
from kinedyn.transforms import dh_matrix


def _se3(T):
    return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))


def pin_from_dh(robot):
    """A Pinocchio model built from the DH table with pin.Model.addJoint / appendBodyToJoint.

    Joint frames are placed by DH matrices computed here; for standard DH the link's inertia is
    handed to Pinocchio in the link's own (far-end) frame, with that frame's placement, so
    Pinocchio moves it.
    """
    model = pin.Model()
    model.gravity.linear = np.array(robot.gravity)
    parent, prev = 0, np.array(robot.T_world_base)
    mdh = robot.convention == "mdh"
    for i, lk in enumerate(robot.links):
        rev = lk.is_revolute
        th0 = lk.theta + (lk.offset if rev else 0.0)
        d0 = lk.d + (0.0 if rev else lk.offset)
        if mdh:
            placement = prev @ dh_matrix(lk.alpha, lk.a, th0, d0, "mdh")
            body = np.eye(4)
        else:
            placement = prev @ dh_matrix(0.0, 0.0, th0, d0, "dh")
            body = dh_matrix(lk.alpha, lk.a, 0.0, 0.0, "dh")
        jid = model.addJoint(parent, pin.JointModelRZ() if rev else pin.JointModelPZ(),
                             _se3(placement), f"j{i + 1}")
        I = lk.inertial
        model.appendBodyToJoint(jid, pin.Inertia(I.mass, np.array(I.com), np.array(I.inertia)),
                                _se3(body))
        model.armature[model.joints[jid].idx_v] = lk.motor_inertia * lk.gear_ratio**2
        parent, prev = jid, body
    if robot.payload is not None:
        P = robot.payload
        model.appendBodyToJoint(parent, pin.Inertia(P.mass, np.array(P.com), np.array(P.inertia)),
                                _se3(prev @ np.array(robot.T_tool)))
    return model


def pin_from_urdf(robot):
    model = pin.buildModelFromXML(to_urdf(robot))
    model.gravity.linear = np.array(robot.gravity)
    for i, lk in enumerate(robot.links):
        jid = model.getJointId(f"joint_{i + 1}")
        model.armature[model.joints[jid].idx_v] = lk.motor_inertia * lk.gear_ratio**2
    return model


def _full(M):
    return np.triu(M) + np.triu(M, 1).T


def _compare(robot, model, rng, states=4):
    data = model.createData()
    n = robot.dof
    assert model.nv == n
    q, qd, qdd = rng.uniform(-2, 2, size=(3, states, n))
    tau = rnea(robot, q, qd, qdd)
    M, C, g = mass_matrix(robot, q), coriolis_matrix(robot, q, qd), gravity_torque(robot, q)
    fd = forward_dynamics(robot, q, qd, tau)
    for k in range(states):
        pq = pin_q(model, q[k])
        scale = 1.0 + np.abs(tau[k]).max()
        np.testing.assert_allclose(tau[k], pin.rnea(model, data, pq, qd[k], qdd[k]),
                                   rtol=0, atol=1e-11 * scale)
        Mp = _full(pin.crba(model, data, pq))
        np.testing.assert_allclose(M[k], Mp, rtol=0, atol=1e-12 * (1 + np.abs(Mp).max()))
        Cp = pin.computeCoriolisMatrix(model, data, pq, qd[k])
        np.testing.assert_allclose(C[k], Cp, rtol=0, atol=1e-11 * (1 + np.abs(Cp).max()))
        gp = pin.computeGeneralizedGravity(model, data, pq)
        np.testing.assert_allclose(g[k], gp, rtol=0, atol=1e-11 * (1 + np.abs(gp).max()))
        ap = pin.aba(model, data, pq, qd[k], tau[k])
        np.testing.assert_allclose(fd[k], ap, rtol=1e-8, atol=1e-8)
        np.testing.assert_allclose(fd[k], qdd[k], rtol=1e-8, atol=1e-8)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
@pytest.mark.parametrize("build", [pin_from_dh, pin_from_urdf], ids=["dh-table", "urdf"])
def test_random_arms_agree_with_pinocchio(rng, convention, build):
    for k in range(6):
        robot = random_robot(rng, n=int(rng.integers(1, 7)), convention=convention,
                             prismatic=None if k % 2 else True, base=bool(k % 3))
        if k % 2:  # limits make the URDF joints "revolute" instead of "continuous"
            robot = robot.replace(links=[lk.replace(limits=(-3.0, 3.0)) for lk in robot.links])
        if k == 4:
            robot = robot.with_payload(1.3, (0.05, -0.02, 0.1), np.diag([0.01, 0.02, 0.015]))
        if k == 5:
            robot = robot.replace(links=[lk.replace(motor_inertia=1e-4 * (i + 1), gear_ratio=50.0)
                                         for i, lk in enumerate(robot.links)])
        _compare(robot, build(robot), rng)


@pytest.mark.parametrize("make", [kinedyn.rrr, kinedyn.puma560, lambda: kinedyn.rrr(inertia="rod")
                                  .with_payload(0.2, (0.1, 0, 0))], ids=["rrr", "puma560", "rrr-rod-payload"])
@pytest.mark.parametrize("build", [pin_from_dh, pin_from_urdf], ids=["dh-table", "urdf"])
def test_presets_agree_with_pinocchio(rng, make, build):
    robot = make()
    _compare(robot, build(robot), rng)


def test_tool_wrench_matches_pinocchio_external_force(rng):
    """f_tip against Pinocchio's rnea with an external force on the last joint."""
    robot = random_robot(rng, n=4, convention="dh", base=True)
    model = pin_from_dh(robot)
    data = model.createData()
    q, qd, qdd = rng.normal(size=(3, 4))
    wrench = rng.normal(size=6)  # what the tool exerts on the environment, world frame, about tool
    tau = rnea(robot, q, qd, qdd, f_tip=wrench)
    T = kinedyn.fk(robot, q)
    pin.forwardKinematics(model, data, q)
    oMj = data.oMi[model.njoints - 1]
    # the environment acts on the tool with -wrench; as a spatial force at the tool point (world)
    f_world = pin.Force(-wrench[:3], -wrench[3:])
    tool_in_world = pin.SE3(np.eye(3), T[:3, 3])
    f_joint = oMj.actInv(tool_in_world.act(f_world))
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[-1] = f_joint
    expected = pin.rnea(model, data, q, qd, qdd, fext)
    np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-10 * (1 + np.abs(expected).max()))


def test_puma_pose_ik_solutions_by_pinocchio_forward_kinematics(rng):
    """Each of the eight closed-form solutions, put through Pinocchio's forward kinematics (a model built
    from the DH table here, not through kinedyn's FK), lands on the target pose."""
    robot = kinedyn.puma560()
    model = pin_from_dh(robot)
    data = model.createData()
    T_last_tool = np.array(robot.T_tool) if robot.convention == "mdh" else \
        dh_matrix(robot.links[-1].alpha, robot.links[-1].a, 0.0, 0.0, "dh") @ np.array(robot.T_tool)
    for q in rng.uniform(-2.5, 2.5, (5, 6)):
        pin.forwardKinematics(model, data, pin_q(model, q))
        target = data.oMi[model.njoints - 1].homogeneous @ T_last_tool
        sol = kinedyn.ik(robot, target)
        assert sol.method == "analytic" and sol.reaches.sum() == 8   # the geometry: Pinocchio knows no limits
        for qs in sol.q:
            pin.forwardKinematics(model, data, pin_q(model, qs))
            got = data.oMi[model.njoints - 1].homogeneous @ T_last_tool
            np.testing.assert_allclose(got, target, atol=1e-9)
