"""The terms of the equation of motion, tau = M(q) qdd + C(q, qd) qd + g(q) (+ friction), and
the energies. Batched over leading axes; every function takes the robot first.

Finite inputs so large that a result overflows raise InputError (a ValueError) naming the function and the
state index (see :func:`kinedyn.dynamics.rnea.check_finite`); no function returns NaN or inf."""

from __future__ import annotations

import numpy as np

from .._batch import chunks
from ..kinematics._input import joint_array
from . import _ops as o
from ._ops import ZERO
from .rnea import (
    _broadcast,
    _core,
    _full,
    _kin,
    _Model,
    _rows,
    _tip_array,
    _velocities,
    check_finite,
    gravity_vector,
    joint_friction,
    rnea,
)


def _mass_chunk(model, kin, B):
    """Lower triangle M[i][j] (i >= j) as (B,) arrays, rotor inertia included."""
    n = model.n
    zeros = [0.0] * n
    M = [[None] * n for _ in range(n)]
    for j in range(n):
        qdd = [0.0] * n
        qdd[j] = 1.0
        col = _core(model, kin, zeros, qdd, ZERO, start=j, stop=j)
        for i in range(j, n):
            M[i][j] = col[i]
        if model.links[j].rotor:
            M[j][j] = o.add(M[j][j], model.links[j].rotor)
    for i in range(n):
        for j in range(i + 1):
            M[i][j] = _full(M[i][j], B)
            M[j][i] = M[i][j]
    return M


def mass_matrix(robot, q):
    """Joint-space inertia matrix M(q).

    Parameters
    ----------
    q : array_like, shape (..., n)
        Joint positions (rad, m).

    Returns
    -------
    M : ndarray, shape (..., n, n)
        Symmetric positive (semi-)definite, kg m^2 (revolute rows/columns) and kg (prismatic);
        includes each joint's reflected rotor inertia ``motor_inertia * gear_ratio**2`` on the
        diagonal.
    """
    model = _Model(robot)
    q = joint_array(robot, q, "q")
    n = robot.dof
    batch = q.shape[:-1]
    q2 = q.reshape(-1, n)
    N = q2.shape[0]
    out = np.empty((N, n, n))
    with np.errstate(over="ignore", invalid="ignore"):
        for s in chunks(N, width=n):
            M = _mass_chunk(model, _kin(model, _rows(q2[s])), s.stop - s.start)
            for i in range(n):
                for j in range(n):
                    out[s, i, j] = M[i][j]
    check_finite("mass_matrix", out, batch, [("q", q2)])
    return out.reshape(batch + (n, n))


def _bias_chunk(model, kin, qd, a0):
    """C(q, qd) qd + g(q) on one chunk (no rotor, no friction)."""
    return _core(model, kin, qd, [0.0] * model.n, a0)


def gravity_torque(robot, q, gravity=None):
    """The joint torques that hold the arm still at q against gravity.

    Parameters
    ----------
    q : array_like, shape (..., n)
    gravity : array_like (3,), optional
        World-frame gravity, m/s^2 (default ``robot.gravity``).

    Returns
    -------
    g : ndarray, shape (..., n)
        N m (revolute), N (prismatic); ``g = dV/dq`` with V the potential energy.
    """
    model = _Model(robot)
    q = joint_array(robot, q, "q")
    n = robot.dof
    batch = q.shape[:-1]
    q2 = q.reshape(-1, n)
    g = gravity_vector(robot, gravity)
    a0 = model.a0(g)
    out = np.zeros((q2.shape[0], n))
    with np.errstate(over="ignore", invalid="ignore"):
        for s in chunks(q2.shape[0], width=n):
            tau = _core(model, _kin(model, _rows(q2[s])), [0.0] * n, [0.0] * n, a0)
            for i in range(n):
                out[s, i] = tau[i]
    check_finite("gravity_torque", out, batch, [("q", q2)], [("gravity", g)])
    return out.reshape(batch + (n,))


def coriolis_matrix(robot, q, qd):
    """Coriolis and centrifugal matrix C(q, qd) in the Christoffel form.

    ``C_ij = sum_k Gamma_ijk qd_k`` with ``Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2``,
    so that ``dM/dt - 2 C`` is skew-symmetric. Computed exactly (no finite differences) from the
    velocity terms h(v) = C(q, v) v of the Newton-Euler recursion, which are a quadratic form in
    v: ``C(q, qd) e_j = [h(qd + s e_j) - h(qd - s e_j)] / (4 s)``.

    Parameters
    ----------
    q, qd : array_like, shape (..., n)
        Joint positions and velocities; batch shapes broadcast.

    Returns
    -------
    C : ndarray, shape (..., n, n)
        N m s (revolute rows); ``C @ qd`` is the Coriolis/centrifugal torque.
    """
    model = _Model(robot)
    batch, (q2, qd2) = _broadcast(robot, (("q", q), ("qd", qd)))
    n = robot.dof
    N = q2.shape[0]
    out = np.empty((N, n, n))
    with np.errstate(over="ignore", invalid="ignore"):
        for s in chunks(N, width=n):
            kin = _kin(model, _rows(q2[s]))
            v = qd2[s]
            scale = np.max(np.abs(v), axis=1)
            scale = np.where(scale > 0, scale, 1.0)
            rows_v = _rows(v)
            for j in range(n):
                plus = list(rows_v)
                minus = list(rows_v)
                plus[j] = rows_v[j] + scale
                minus[j] = rows_v[j] - scale
                hp = _bias_chunk(model, kin, plus, ZERO)
                hm = _bias_chunk(model, kin, minus, ZERO)
                for i in range(n):
                    out[s, i, j] = (hp[i] - hm[i]) / (4.0 * scale)
    check_finite("coriolis_matrix", out, batch, [("q", q2), ("qd", qd2)])
    return out.reshape(batch + (n, n))


def kinetic_energy(robot, q, qd):
    """Kinetic energy of the links, the payload and the rotors, J, shape (...,).

    Computed from each link's velocity (``sum m v_c^2 / 2 + w^T I_c w / 2``) plus the rotors'
    ``motor_inertia * gear_ratio**2 * qd^2 / 2``; equals ``qd^T M(q) qd / 2``. ``q``, ``qd``: shape
    (..., n), rad and rad/s (m, m/s for a prismatic joint); batch shapes broadcast.
    """
    model = _Model(robot)
    batch, (q2, qd2) = _broadcast(robot, (("q", q), ("qd", qd)))
    N = q2.shape[0]
    out = np.empty(N)
    with np.errstate(over="ignore", invalid="ignore"):
        for s in chunks(N, width=robot.dof):
            kin = _kin(model, _rows(q2[s]))
            vel = _velocities(model, kin, _rows(qd2[s]))
            total = 0.0
            for L, (w, v) in zip(model.links, vel, strict=True):
                if not L.has_mass:
                    continue
                # twice the body's kinetic energy, about its frame origin: m v.v + 2 v.(w x h) + w.I w
                for term in (o.mul(L.m, v.dot(v)), o.mul(2.0, v.dot(w.cross(L.h))), w.dot(L.I @ w)):
                    total = o.add(total, term)
            out[s] = 0.5 * _full(total, s.stop - s.start)
        out += 0.5 * np.sum(model.rotor * qd2**2, axis=1)
    check_finite("kinetic_energy", out, batch, [("q", q2), ("qd", qd2)])
    return out.reshape(batch)


def potential_energy(robot, q, gravity=None):
    """Gravitational potential energy ``-sum_i m_i g . p_ci`` (world frame), J, shape (...,).

    The zero is the world origin; the payload counts. Computed from the frames of
    :func:`kinedyn.fk_frames` (link frames as the DH table defines them). ``q``: shape (..., n) (rad,
    m); ``gravity``: (3,) m/s^2, default ``robot.gravity``.
    """
    from ..kinematics.forward import fk_frames

    _Model(robot)  # validates the inertias
    g = gravity_vector(robot, gravity)
    q = joint_array(robot, q, "q")
    with np.errstate(over="ignore", invalid="ignore"):
        frames = fk_frames(robot, q)
        V = np.zeros(frames.shape[:-3])
        bodies = [(i + 1, lk.inertial) for i, lk in enumerate(robot.links)]
        if robot.payload is not None:
            bodies.append((robot.dof + 1, robot.payload))
        for k, inertial in bodies:
            if inertial.mass == 0:
                continue
            T = frames[..., k, :, :]
            p = T[..., :3, :3] @ inertial.com + T[..., :3, 3]
            V -= inertial.mass * (p @ g)
    check_finite("potential_energy", V.reshape(-1), V.shape, [("q", q.reshape(-1, robot.dof))],
                 [("gravity", g)])
    return V


def torque_components(robot, q, qd, qdd, gravity=None, f_tip=None):
    """The joint torque split into the parts the equation of motion adds up.

    Parameters
    ----------
    robot, q, qd, qdd, gravity, f_tip : as in :func:`rnea` (``f_tip``, shape (..., 6): the wrench
        the tool exerts on its environment, in world coordinates, moment about the tool point).

    Returns
    -------
    parts : dict of ndarray, each shape (..., n)
        ``"inertial"`` the links' (and payload's) M(q) qdd, ``"coriolis"`` C(q, qd) qd,
        ``"gravity"`` g(q), ``"friction"`` viscous qd + coulomb sign(qd) (the drive's friction,
        joint side), ``"rotor"`` the reflected rotor inertia ``motor_inertia * gear_ratio**2 * qdd``
        (the rest of :func:`mass_matrix` times qdd), with ``f_tip`` also ``"external"``
        J(q)^T f_tip, and ``"total"``, their sum (equal to :func:`rnea`). A part the robot does
        not have (no friction, no rotors) is zeros. N m (revolute), N (prismatic).
    """
    model = _Model(robot)
    if f_tip is not None:
        tip = _tip_array(f_tip)
        batch, (q2, qd2, qdd2) = _broadcast(robot, (("q", q), ("qd", qd), ("qdd", qdd)), (tip,))
    else:
        batch, (q2, qd2, qdd2) = _broadcast(robot, (("q", q), ("qd", qd), ("qdd", qdd)))
    n = robot.dof
    N = q2.shape[0]
    g = gravity_vector(robot, gravity)
    a0 = model.a0(g)
    parts = {k: np.empty((N, n)) for k in ("inertial", "coriolis", "gravity")}
    with np.errstate(over="ignore", invalid="ignore"):
        for s in chunks(N, width=n):
            kin = _kin(model, _rows(q2[s]))
            zeros = [0.0] * n
            inert = _core(model, kin, zeros, _rows(qdd2[s]), ZERO)
            cor = _core(model, kin, _rows(qd2[s]), zeros, ZERO)
            grav = _core(model, kin, zeros, zeros, a0)
            for i in range(n):
                parts["inertial"][s, i] = inert[i]
                parts["coriolis"][s, i] = cor[i]
                parts["gravity"][s, i] = grav[i]
        parts["friction"] = joint_friction(model, qd2)
        parts["rotor"] = model.rotor * qdd2
        parts["total"] = (parts["inertial"] + parts["coriolis"] + parts["gravity"]
                          + parts["friction"] + parts["rotor"])
    if f_tip is not None:  # the wrench alone: no motion, no gravity (friction is 0 at rest)
        zero = np.zeros((N, n))
        tip2 = np.broadcast_to(tip, batch + (6,)).reshape(-1, 6)
        parts["external"] = rnea(robot, q2, zero, zero, gravity=(0.0, 0.0, 0.0), f_tip=tip2)
        parts["total"] = parts["total"] + parts["external"]
    # a part that is inf or NaN makes the total inf or NaN: one check covers them all
    check_finite("torque_components", parts["total"], batch,
                 [("q", q2), ("qd", qd2), ("qdd", qdd2)], [("gravity", g)])
    return {k: v.reshape(batch + (n,)) for k, v in parts.items()}
