"""Differential kinematics: the Jacobian's time derivative along a motion, and the joint rates that
give a hand velocity and acceleration (batched)."""

from __future__ import annotations

import numpy as np

from .._batch import chunks
from ._input import joint_array
from .forward import fk_frames


def jacobian_dot(robot, q, qd) -> np.ndarray:
    """Time derivative of the geometric Jacobian along the motion (q, qd), analytic.

    For a revolute joint i with axis z_i through o_i and the tool point p:
    ``d/dt [z_i x (p - o_i); z_i] = [zd_i x (p - o_i) + z_i x (pd - od_i); zd_i]`` with
    ``zd_i = w_i x z_i``, ``w_i`` the angular velocity of the link carrying the axis; for a
    prismatic joint ``d/dt [z_i; 0] = [zd_i; 0]``.

    Parameters
    ----------
    q, qd : array_like, shape (..., n)
        Joint positions and velocities.

    Returns
    -------
    Jdot : ndarray, shape (..., 6, n)
        Rows [v; w] like :func:`kinedyn.kinematics.jacobian`, units of J per second.
    """
    q = joint_array(robot, q)
    qd = joint_array(robot, qd, "qd")
    q, qd = np.broadcast_arrays(q, qd)
    n = robot.dof
    batch = q.shape[:-1]
    q2 = q.reshape(-1, n)
    qd2 = qd.reshape(-1, n)
    out = np.empty((q2.shape[0], 6, n))
    for s in chunks(q2.shape[0], width=n):   # the chain's frames (chunk, n + 2, 4, 4) are the scratch
        out[s] = _jacobian_dot(robot, q2[s], qd2[s])
    return out.reshape(batch + (6, n))


def _jacobian_dot(robot, q2, qd2):
    """Jdot (N, 6, n) for one chunk of states q2, qd2 (N, n)."""
    n = robot.dof
    N = q2.shape[0]
    F = fk_frames(robot, q2)  # (N, n + 2, 4, 4): base, joint frames, tool
    # joint i moves about the z axis of frame i + 1 (modified DH) or frame i (standard DH)
    k = np.arange(n) + (1 if robot.convention == "mdh" else 0)
    Fk = F[:, k]  # (N, n, 4, 4)
    z = np.moveaxis(Fk[..., :3, 2], 0, -1) * robot.direction[:, None, None]  # (n, 3, N) joint axes
    o = np.moveaxis(Fk[..., :3, 3], 0, -1)
    p = F[:, -1, :3, 3].T
    rev = robot.revolute

    def point_velocity(x, upto):
        v = np.zeros((3, N))
        for j in range(upto):
            col = np.cross(z[j], x - o[j], axis=0) if rev[j] else z[j]
            v += col * qd2[:, j]
        return v

    pdot = point_velocity(p, n)
    out = np.zeros((N, 6, n))
    w = np.zeros((3, N))
    for i in range(n):
        zd = np.cross(w, z[i], axis=0)
        if rev[i]:
            od = point_velocity(o[i], i)
            lin = np.cross(zd, p - o[i], axis=0) + np.cross(z[i], pdot - od, axis=0)
            out[:, :3, i] = lin.T
            out[:, 3:, i] = zd.T
            w = w + z[i] * qd2[:, i]
        else:
            out[:, :3, i] = zd.T
    return out


def _cross(a, b):
    """Cross product of (3, N) arrays (much faster than np.cross for this layout)."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _solve3(c, b):
    """Solve [c0 c1 c2] x = b for (3, N) columns c[k] and right-hand sides b (3, N)."""
    r0, r1, r2 = _cross(c[1], c[2]), _cross(c[2], c[0]), _cross(c[0], c[1])
    det = np.einsum("in,in->n", c[0], r0)
    return np.stack([np.einsum("in,in->n", r, b) for r in (r0, r1, r2)]) / det


def joint_rates(robot, q, pd, pdd):
    """Joint velocities and accelerations (N, 3) that give the hand velocity and acceleration
    pd, pdd (N, 3): ``J_v qd = pd`` and ``J_v qdd = pdd - Jdot_v qd`` (3-joint arm), with
    ``Jdot_v qd`` analytic (see :func:`jacobian_dot`). Worked in chunks sized by the joint count
    (:func:`kinedyn._batch.chunks`), so a long path needs no path-sized scratch arrays."""
    N = q.shape[0]
    qd, qdd = np.empty((N, robot.dof)), np.empty((N, robot.dof))
    for s in chunks(N, width=robot.dof):
        qd[s], qdd[s] = _joint_rates(robot, q[s], pd[s], pdd[s])
    return qd, qdd


def _joint_rates(robot, q, pd, pdd):
    n = robot.dof
    F = fk_frames(robot, q)
    k = np.arange(n) + (1 if robot.convention == "mdh" else 0)
    Fk = F[:, k]
    z = np.moveaxis(Fk[..., :3, 2], 0, -1) * robot.direction[:, None, None]  # (n, 3, N) joint axes
    o = np.moveaxis(Fk[..., :3, 3], 0, -1)
    p = F[:, -1, :3, 3].T
    rev = robot.revolute
    cols = [(_cross(z[i], p - o[i]) if rev[i] else z[i]) for i in range(n)]
    qd = _solve3(cols, pd.T)  # (3, N)
    pdot = sum(cols[i] * qd[i] for i in range(n))
    acc = pdd.T.copy()
    w = np.zeros_like(p)
    for i in range(n):
        zd = _cross(w, z[i])
        if rev[i]:
            od = np.zeros_like(p)
            for j in range(i):
                od += (_cross(z[j], o[i] - o[j]) if rev[j] else z[j]) * qd[j]
            acc -= (_cross(zd, p - o[i]) + _cross(z[i], pdot - od)) * qd[i]
            w = w + z[i] * qd[i]
        else:
            acc -= zd * qd[i]
    qdd = _solve3(cols, acc)
    return qd.T, qdd.T


def pose_rates(robot, q, twist, twist_dot):
    """Joint velocities and accelerations (N, n) of a non-redundant 6-joint arm that give the tool
    twist ``[v; w]`` and its time derivative ``[a; alpha]`` (N, 6) (tool point velocity and
    acceleration, m/s and m/s^2; tool angular velocity and acceleration, rad/s and rad/s^2; world
    frame): ``J qd = twist`` and ``J qdd = twist_dot - Jdot qd`` with the geometric Jacobian J
    (N, 6, 6) and its analytic derivative (:func:`jacobian_dot`). Where J is singular the answer
    is not finite (the callers check singularity first)."""
    from .jacobian import jacobian

    q = np.asarray(q, dtype=float)
    twist, twist_dot = np.asarray(twist, dtype=float), np.asarray(twist_dot, dtype=float)
    N = q.shape[0]
    qd, qdd = np.empty((N, robot.dof)), np.empty((N, robot.dof))
    for s in chunks(N, width=robot.dof):
        J = jacobian(robot, q[s])
        qd[s] = solve_square(J, twist[s])
        Jd = jacobian_dot(robot, q[s], qd[s])
        qdd[s] = solve_square(J, twist_dot[s] - np.einsum("nij,nj->ni", Jd, qd[s]))
    return qd, qdd


def solve_square(A, b):
    """``x`` (N, n) with ``A x = b`` for square A (N, n, n), b (N, n); an exactly singular A gives
    its least-squares answer (no LinAlgError)."""
    try:
        return np.linalg.solve(A, b[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return np.stack([np.linalg.lstsq(a, v, rcond=None)[0] for a, v in zip(A, b, strict=True)])
