"""The plain reference dynamics: the recursive Newton-Euler algorithm as Featherstone writes it
(Rigid Body Dynamics Algorithms, 2008, Table 5.1), for one configuration, to read next to the
equations. The fast batched functions (:func:`kinedyn.dynamics.rnea` and the rest) are tested
against these on random arms; use them for teaching and checking, not for speed.

Spatial vectors are 6-vectors ``[angular; linear]`` in the coordinates of one body frame: a
velocity ``v = [w; v_O]`` (v_O the velocity of the body point at the frame origin), a force
``f = [n_O; f]`` (n_O the moment about the origin). Body i's frame is link i's frame as the DH
table defines it (frame i of :func:`kinedyn.fk_frames`), so the same code serves modified and
standard DH: only where the joint axis lies in the body frame differs.

Joint i's motion subspace ``S_i`` (the velocity of body i per unit qd_i, relative to its
parent) is constant in body i's frame: the joint axis is the line through ``o`` along ``u``,
``S = [u; o x u]`` for a revolute joint and ``[0; u]`` for a prismatic one. Then, from the base
(body 0, fixed, accelerating upwards at ``a_0 = [0; -g]`` to stand in for gravity) outwards::

    X_i = iX_{i-1}(q_i)                   motion transform from the parent's frame to body i's
    v_i = X_i v_{i-1} + S_i qd_i
    a_i = X_i a_{i-1} + S_i qdd_i + v_i x (S_i qd_i)
    f_i = I_i a_i + v_i x* (I_i v_i)      net force on body i (I_i: its spatial inertia)

and back inwards::

    tau_i = S_i . f_i  (+ rotor inertia and friction),   f_{i-1} += X_i^T f_i
"""

from __future__ import annotations

import numpy as np

from ..transforms import dh_matrix, invert


def skew(p) -> np.ndarray:
    """The 3x3 matrix ``[p]x`` with ``[p]x v = p x v``."""
    x, y, z = p
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def motion_transform(T) -> np.ndarray:
    """``bX_a`` (6, 6) from the pose T (4, 4) of frame b in frame a: spatial motion vectors in
    a's coordinates to b's, ``bX_a = [[E, 0], [-E [p]x, E]]`` with ``E = R^T``."""
    E, p = T[:3, :3].T, T[:3, 3]
    X = np.zeros((6, 6))
    X[:3, :3] = X[3:, 3:] = E
    X[3:, :3] = -E @ skew(p)
    return X


def cross_motion(v) -> np.ndarray:
    """``v x`` on motion vectors: ``[[wx, 0], [vx, wx]]`` for v = [w; v_O]."""
    X = np.zeros((6, 6))
    X[:3, :3] = X[3:, 3:] = skew(v[:3])
    X[3:, :3] = skew(v[3:])
    return X


def cross_force(v) -> np.ndarray:
    """``v x*`` on force vectors: ``-(v x)^T``."""
    return -cross_motion(v).T


def spatial_inertia(mass, com, inertia) -> np.ndarray:
    """A body's spatial inertia (6, 6) about its frame origin, from its mass (kg), centre of
    mass (3,) (m) and inertia tensor about the centre of mass (3, 3) (kg m^2), all in the
    frame: ``[[I_c + m [c]x [c]x^T, m [c]x], [m [c]x^T, m 1]]``."""
    C = skew(com)
    out = np.zeros((6, 6))
    out[:3, :3] = np.asarray(inertia, dtype=float) + mass * C @ C.T
    out[:3, 3:] = mass * C
    out[3:, :3] = mass * C.T
    out[3:, 3:] = mass * np.eye(3)
    return out


def link_transform(robot, i, qi) -> np.ndarray:
    """Pose (4, 4) of link frame i in link frame i - 1 (0-based i) at joint value qi (the DH
    joint variable is ``offset + direction * qi``)."""
    lk = robot.links[i]
    x = lk.offset + lk.direction * qi
    if lk.is_revolute:
        theta, d = x + lk.theta, lk.d
    else:
        theta, d = lk.theta, x + lk.d
    return dh_matrix(lk.alpha, lk.a, theta, d, convention=robot.convention)


def motion_subspace(robot, i) -> np.ndarray:
    """S_i (6,): joint i's axis in link frame i, signed by the link's ``direction`` (the joint's
    own positive motion). Modified DH: the frame's own z axis through its origin. Standard DH:
    the z axis of frame i - 1, fixed in frame i as well (found from the transform at any q: the
    joint's own motion moves along that line)."""
    if robot.convention == "mdh":
        u, o = np.array([0.0, 0.0, 1.0]), np.zeros(3)
    else:
        T_back = invert(link_transform(robot, i, 0.0))  # frame i - 1 in frame i
        u, o = T_back[:3, 2], T_back[:3, 3]
    u = robot.links[i].direction * u
    if robot.links[i].is_revolute:
        return np.concatenate([u, np.cross(o, u)])
    return np.concatenate([np.zeros(3), u])


def body_inertias(robot) -> list[np.ndarray]:
    """Spatial inertia of every body in its link frame; the payload is part of the last one."""
    out = [spatial_inertia(lk.inertial.mass, lk.inertial.com, lk.inertial.inertia) for lk in robot.links]
    if robot.payload is not None:
        pl = robot.payload
        X = motion_transform(robot.T_tool)  # last link frame -> tool frame
        out[-1] = out[-1] + X.T @ spatial_inertia(pl.mass, pl.com, pl.inertia) @ X
    return out


def rnea(robot, q, qd, qdd, gravity=None, f_tip=None, friction=True) -> np.ndarray:
    """Joint torques (n,) for one state: ``M(q) qdd + C(q, qd) qd + g(q) + friction(qd) +
    J(q)^T f_tip``, as :func:`kinedyn.dynamics.rnea` defines them (rotor inertia
    ``motor_inertia * gear_ratio**2`` on the diagonal of M, friction ``viscous qd`` plus
    ``coulomb`` for qd > 0, ``-coulomb_negative`` for qd < 0; ``f_tip`` (6,) the wrench [force;
    moment about the tool point] the tool exerts on its environment, world coordinates).
    ``friction=False`` leaves the friction out.
    """
    q, qd, qdd = (np.asarray(x, dtype=float).reshape(robot.dof) for x in (q, qd, qdd))
    g = np.asarray(robot.gravity if gravity is None else gravity, dtype=float)
    n = robot.dof
    inertias = body_inertias(robot)
    X = [motion_transform(link_transform(robot, i, q[i])) for i in range(n)]
    S = [motion_subspace(robot, i) for i in range(n)]
    v_parent = np.zeros(6)
    a_parent = np.concatenate([np.zeros(3), -robot.T_world_base[:3, :3].T @ g])
    f = []
    for i in range(n):  # outwards
        v = X[i] @ v_parent + S[i] * qd[i]
        a = X[i] @ a_parent + S[i] * qdd[i] + cross_motion(v) @ S[i] * qd[i]
        f.append(inertias[i] @ a + cross_force(v) @ inertias[i] @ v)
        v_parent, a_parent = v, a
    if f_tip is not None:  # the tool pushes on the world: the world pushes back on the last body
        w = np.asarray(f_tip, dtype=float).reshape(6)
        R = _world_pose_of_tool(robot, q)[:3, :3]
        f_tool = np.concatenate([R.T @ w[3:], R.T @ w[:3]])  # [moment; force] in tool coordinates
        f[-1] = f[-1] + motion_transform(robot.T_tool).T @ f_tool
    tau = np.zeros(n)
    for i in range(n - 1, -1, -1):  # inwards
        tau[i] = S[i] @ f[i]
        if i > 0:
            f[i - 1] = f[i - 1] + X[i].T @ f[i]
    for i, lk in enumerate(robot.links):
        tau[i] += lk.motor_inertia * lk.gear_ratio**2 * qdd[i]
        if friction:  # Coulomb friction may differ by direction: (negative, positive)
            neg, pos = lk.coulomb_pair
            tau[i] += lk.viscous * qd[i] + (pos if qd[i] > 0 else -neg if qd[i] < 0 else 0.0)
    return tau


def _world_pose_of_tool(robot, q) -> np.ndarray:
    T = robot.T_world_base
    for i in range(robot.dof):
        T = T @ link_transform(robot, i, q[i])
    return T @ robot.T_tool


def mass_matrix(robot, q) -> np.ndarray:
    """M(q) (n, n), column j the torques that give ``qdd = e_j`` at rest without gravity."""
    n = robot.dof
    zero = np.zeros(n)
    return np.column_stack([rnea(robot, q, zero, np.eye(n)[j], gravity=np.zeros(3), friction=False)
                            for j in range(n)])


def gravity_torque(robot, q, gravity=None) -> np.ndarray:
    """g(q) (n,): the torques that hold the arm still."""
    zero = np.zeros(robot.dof)
    return rnea(robot, q, zero, zero, gravity=gravity, friction=False)


def coriolis_matrix(robot, q, qd) -> np.ndarray:
    """C(q, qd) (n, n) in the Christoffel form. The velocity torques ``h(v) = C(q, v) v`` are the
    quadratic form ``h_i = sum_jk Gamma_ijk v_j v_k``, so ``C e_j = [h(qd + e_j) - h(qd - e_j)] / 4``."""
    n = robot.dof
    zero, g0 = np.zeros(n), np.zeros(3)
    qd = np.asarray(qd, dtype=float)

    def h(v):
        return rnea(robot, q, v, zero, gravity=g0, friction=False)

    return np.column_stack([(h(qd + e) - h(qd - e)) / 4.0 for e in np.eye(n)])


def forward_dynamics(robot, q, qd, tau, gravity=None) -> np.ndarray:
    """qdd (n,) from ``M(q) qdd = tau - C(q, qd) qd - g(q) - friction(qd)``."""
    zero = np.zeros(robot.dof)
    bias = rnea(robot, q, qd, zero, gravity=gravity)
    return np.linalg.solve(mass_matrix(robot, q), np.asarray(tau, dtype=float) - bias)
