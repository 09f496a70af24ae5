"""Arms with every feature at once, and oracles written here from the definitions, for the audit tests
(tests/test_audit_*.py).

``mixed_arm`` mixes standard or modified DH, prismatic joints (with a fixed theta), joints that turn the
other way (``direction = -1``), joint offsets, base and tool frames, gravity in a random direction,
viscous and (asymmetric) Coulomb friction, rotor inertia through a gear ratio of either sign and a
payload. ``dh_fk`` and ``pin_model`` rebuild the chain from the DH definitions with rotation and
translation matrices written here (not kinedyn's ``dh_matrix`` nor its joint-frame chain), so a
misreading of a DH column in kinedyn shows as a disagreement.
"""

from __future__ import annotations

import numpy as np

from kinedyn import Frame, Inertial, Link, Robot


def rx(a):
    c, s = np.cos(a), np.sin(a)
    T = np.eye(4)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def rz(a):
    c, s = np.cos(a), np.sin(a)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    return T


def tx(a):
    T = np.eye(4)
    T[0, 3] = a
    return T


def tz(d):
    T = np.eye(4)
    T[2, 3] = d
    return T


def box_inertia(rng, mass):
    """A physically valid inertia tensor about the com: a random box, randomly turned."""
    d = rng.uniform(0.05, 0.5, 3)
    I = np.diag([d[1] ** 2 + d[2] ** 2, d[0] ** 2 + d[2] ** 2, d[0] ** 2 + d[1] ** 2]) * mass / 12
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    I = Q @ I @ Q.T
    return 0.5 * (I + I.T)


def mixed_arm(rng, n, convention, prismatic=0.3, friction=True, rotors=True, payload=True) -> Robot:
    """A random arm of n joints with every feature mixed (see the module docstring)."""
    links = []
    for _ in range(n):
        m = rng.uniform(0.2, 4.0)
        extra = {}
        if friction:
            extra.update(viscous=rng.uniform(0, 0.5), coulomb=rng.uniform(0, 0.3),
                         coulomb_negative=rng.uniform(0, 0.3))
        if rotors:
            extra.update(motor_inertia=rng.uniform(0, 1e-3), gear_ratio=rng.uniform(-80, 80))
        links.append(Link(alpha=rng.uniform(-np.pi, np.pi), a=rng.uniform(-0.5, 0.5), d=rng.uniform(-0.5, 0.5),
                          theta=rng.uniform(-np.pi, np.pi), offset=rng.uniform(-1, 1),
                          joint="prismatic" if rng.uniform() < prismatic else "revolute",
                          direction=int(rng.choice([-1, 1])),
                          inertial=Inertial(m, rng.uniform(-0.3, 0.3, 3), box_inertia(rng, m)), **extra))
    g = rng.normal(size=3)
    robot = Robot(links, convention=convention,
                  tool=Frame.from_xyz_rpy(rng.uniform(-0.3, 0.3, 3), rng.uniform(-3, 3, 3)),
                  base=Frame.from_xyz_rpy(rng.uniform(-0.5, 0.5, 3), rng.uniform(-3, 3, 3)),
                  gravity=g * 9.81 / np.linalg.norm(g), name=f"mixed {convention} {n}")
    if payload:
        m = rng.uniform(0.1, 2.0)
        robot = robot.with_payload(m, rng.uniform(-0.2, 0.2, 3), box_inertia(rng, m))
    return robot


def dh_joint_value(link, q):
    """The DH joint variable of ``link`` at its joint position q: theta (revolute) or d (prismatic)."""
    return (link.theta if link.is_revolute else link.d) + link.offset + link.direction * q


def dh_step(link, convention, x):
    """Link frame i - 1 -> link frame i, from the DH definition, at the DH joint variable x."""
    th, d = (x, link.d) if link.is_revolute else (link.theta, x)
    if convention == "mdh":  # Craig: Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)
        return rx(link.alpha) @ tx(link.a) @ rz(th) @ tz(d)
    return rz(th) @ tz(d) @ tx(link.a) @ rx(link.alpha)  # standard: Rz Tz Tx Rx


def dh_frames(robot, q):
    """World poses (4, 4) of link frames 1..n at one q (n,)."""
    T = np.array(robot.T_world_base)
    out = []
    for lk, qi in zip(robot.links, q, strict=True):
        T = T @ dh_step(lk, robot.convention, dh_joint_value(lk, qi))
        out.append(T)
    return out


def dh_fk(robot, q):
    """World pose (4, 4) of the tool at one q (n,)."""
    return dh_frames(robot, q)[-1] @ np.array(robot.T_tool)


def friction(robot, qd):
    """Joint friction at qd (..., n): viscous qd + coulomb (qd > 0) - coulomb_negative (qd < 0)."""
    qd = np.asarray(qd, dtype=float)
    out = np.zeros_like(qd)
    for i, lk in enumerate(robot.links):
        neg, pos = lk.coulomb_pair
        v = qd[..., i]
        out[..., i] = lk.viscous * v + np.where(v > 0, pos, 0.0) - np.where(v < 0, neg, 0.0)
    return out


def pin_model(robot, gravity=None):
    """A Pinocchio model built joint by joint from the DH definition: each joint placed where its axis
    is (turning about or sliding along +-z, the link's direction), the link's body in its own frame,
    the payload and a "tool" frame on the last joint, the reflected rotor inertia as armature."""
    import pinocchio as pin

    def se3(T):
        return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))

    model = pin.Model()
    model.gravity.linear = np.array(robot.gravity if gravity is None else gravity, dtype=float)
    parent, prev = 0, np.array(robot.T_world_base)  # prev: link frame i - 1 in the parent joint's frame
    for i, lk in enumerate(robot.links):
        fixed, after = ((rx(lk.alpha) @ tx(lk.a), np.eye(4)) if robot.convention == "mdh"
                        else (np.eye(4), tx(lk.a) @ rx(lk.alpha)))
        axis = np.array([0.0, 0.0, float(lk.direction)])
        if lk.is_revolute:
            before, body = fixed @ rz(lk.theta + lk.offset), tz(lk.d) @ after
            joint = pin.JointModelRevoluteUnaligned(axis)
        else:
            before, body = fixed @ rz(lk.theta) @ tz(lk.d + lk.offset), after
            joint = pin.JointModelPrismaticUnaligned(axis)
        jid = model.addJoint(parent, joint, se3(prev @ before), f"j{i + 1}")
        I = lk.inertial
        model.appendBodyToJoint(jid, pin.Inertia(I.mass, np.array(I.com), np.array(I.inertia)), se3(body))
        model.armature[jid - 1] = lk.motor_inertia * lk.gear_ratio**2
        parent, prev = jid, body
    tool = prev @ np.array(robot.T_tool)
    if robot.payload is not None:
        P = robot.payload
        model.appendBodyToJoint(parent, pin.Inertia(P.mass, np.array(P.com), np.array(P.inertia)), se3(tool))
    model.addFrame(pin.Frame("tool", parent, 0, se3(tool), pin.FrameType.OP_FRAME))
    return model


def pin_kinetic_energy(model, data, q, qd):
    """Kinetic energy from Pinocchio's body velocities (sum of v^T I v / 2) plus the armature's
    qd^T diag(armature) qd / 2. (``pin.computeKineticEnergy`` is not used: pinocchio 4.1 counts the
    armature of an unaligned prismatic joint in it but not that of an unaligned revolute one.)"""
    import pinocchio as pin

    pin.forwardKinematics(model, data, q, qd)
    ke = sum(0.5 * float(data.v[i].np @ (model.inertias[i].matrix() @ data.v[i].np))
             for i in range(1, model.njoints))
    return ke + 0.5 * float(np.sum(np.asarray(model.armature) * np.asarray(qd) ** 2))
