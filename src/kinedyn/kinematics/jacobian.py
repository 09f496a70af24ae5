"""Geometric Jacobian, manipulability and distance to singularity, batched."""

from __future__ import annotations

import numpy as np

from .._batch import chunks
from ..errors import InputError
from ._input import joint_array
from .forward import _chain


def jacobian(robot, q) -> np.ndarray:
    """Geometric Jacobian of the tool point in the world frame.

    Parameters
    ----------
    q : array_like, shape (..., n)
        Joint positions (rad for revolute, m for prismatic joints).

    Returns
    -------
    J : ndarray, shape (..., 6, n)
        Rows [v; w]: ``[v; w] = J @ qd`` gives the tool point's linear velocity (m/s) and the tool's
        angular velocity (rad/s) for ``qd`` in rad/s (m/s), both in the world frame (the robot's
        base frame when ``base`` is the identity).
    """
    q = joint_array(robot, q)
    batch = q.shape[:-1]
    _, _, J = _tool_and_jacobian(robot, q.reshape(-1, robot.dof), rotation=False, angular=True)
    return J.reshape(batch + (6, robot.dof))


def _tool_and_jacobian(robot, q2, rotation: bool, angular: bool):
    """One walk of the chain for q2 (N, n): tool position (N, 3), tool rotation (N, 3, 3) or None, and
    the Jacobian (N, 6, n) with ``angular`` rows, else (N, 3, n) (used by the numeric IK too): the
    component-major :func:`_pose_jacobian_columns`, chunk by chunk, transposed."""
    N, n = q2.shape
    pos = np.empty((N, 3))
    rot = np.empty((N, 3, 3)) if rotation else None
    J = np.empty((N, 6 if angular else 3, n))
    for s in chunks(N, width=n):
        C, p, Jc = _pose_jacobian_columns(robot, q2[s], angular=angular)
        pos[s] = p.T
        J[s] = Jc.transpose(2, 0, 1)
        if rotation:
            rot[s] = C.transpose(2, 1, 0)
    return pos, rot, J


def _pose_jacobian_columns(robot, q2, angular: bool = True):
    """The numeric IK's pose + Jacobian pass for q2 (N, n), component-major (no chunking: the
    caller's batch is a bounded round of problems).

    Returns the tool's rotation columns C (3, 3, N) (``C[k]`` is column k of the tool rotation, x y z
    along axis 1), its position p (3, N), and the geometric Jacobian in the layout (rows, n, N),
    rows 6 (``[v; w]`` as :func:`jacobian`) with ``angular``, else 3. One walk of the chain
    (:func:`kinedyn.kinematics.forward._chain` with the joint axes), then each column from the
    axis direction z and point o in whole-array products: ``z x (p - o)`` (revolute) or z
    (prismatic) for the linear rows, z or 0 for the angular ones. ``J.transpose(2, 0, 1)`` is
    :func:`jacobian`'s (N, rows, n) (tests/test_ik_numeric.py checks them against each other).
    """
    N, n = q2.shape
    z = np.empty((3, n, N))                                    # axis directions, component-major
    o = np.empty((3, n, N))
    C = np.empty((3, 3, N))
    C[0], C[1], C[2], p = _chain(robot, q2, axes_out=(z.transpose(1, 0, 2), o.transpose(1, 0, 2)))
    J = np.empty((6 if angular else 3, n, N))
    d = np.subtract(p[:, None], o, out=o)                      # (3, n, N) tool point from each axis
    np.multiply(z[1], d[2], out=J[0])
    J[0] -= z[2] * d[1]
    np.multiply(z[2], d[0], out=J[1])
    J[1] -= z[0] * d[2]
    np.multiply(z[0], d[1], out=J[2])
    J[2] -= z[1] * d[0]
    if angular:
        J[3:] = z
    if not robot.revolute.all():
        prismatic = np.flatnonzero(~robot.revolute)
        J[:3, prismatic] = z[:, prismatic]
        if angular:
            J[3:, prismatic] = 0.0
    return C, p, J


def _rows(J, which: str, n: int):
    if which == "auto":
        which = "translational" if n <= 3 else "full"
    if which == "full":
        return J
    if which == "translational":
        return J[..., :3, :]
    if which == "rotational":
        return J[..., 3:, :]
    raise InputError(f"which must be 'auto', 'full', 'translational' or 'rotational', got {which!r}")


def singular_values(robot, q, which: str = "auto") -> np.ndarray:
    """Singular values of the Jacobian (or its translational/rotational rows), descending.

    Returns shape (..., min(rows, n)). ``which="auto"`` uses the translational rows for arms
    with 3 joints or fewer (a position-only arm) and the full 6 x n Jacobian otherwise.
    """
    J = _rows(jacobian(robot, q), which, robot.dof)
    return np.linalg.svd(J, compute_uv=False)


def manipulability(robot, q, which: str = "auto") -> np.ndarray:
    """Yoshikawa's manipulability, the product of the Jacobian's singular values, shape (...,).

    Equals ``sqrt(det(J J^T))`` for a redundant or square J and ``sqrt(det(J^T J))`` otherwise;
    for a 3-joint arm with ``which="translational"`` it is ``|det Jv|``. Zero at a singularity.
    ``q``: joint positions, shape (..., n) (rad, m).
    """
    return np.prod(singular_values(robot, q, which), axis=-1)


def singularity_measure(robot, q, which: str = "auto", measure: str = "sigma_min") -> np.ndarray:
    """How close a pose is to a singularity, shape (...,).

    ``measure="sigma_min"``: the smallest singular value of J (0 at a singularity, in m/rad for
    the translational rows). ``measure="condition"``: sigma_max / sigma_min (inf at a singularity).
    ``q``: joint positions, shape (..., n) (rad, m).
    """
    sv = singular_values(robot, q, which)
    if measure == "sigma_min":
        return sv[..., -1]
    if measure == "condition":
        with np.errstate(divide="ignore"):
            return np.where(sv[..., -1] > 0, sv[..., 0] / np.where(sv[..., -1] > 0, sv[..., -1], 1.0),
                            np.inf)
    raise InputError(f"measure must be 'sigma_min' or 'condition', got {measure!r}")
