"""Geometric Jacobian, manipulability and distance to singularity, batched."""

from __future__ import annotations

import numpy as np

from ._input import joint_array
from .forward import _CHUNK, _chain


def jacobian(robot, q) -> np.ndarray:
    """Geometric Jacobian of the tool point in the world frame.

    Parameters
    ----------
    q : array_like, shape (..., n)

    Returns
    -------
    J : ndarray, shape (..., 6, n)
        Rows [v; w]: ``[v; w] = J @ qd`` gives the tool point's linear velocity and the tool's
        angular velocity, both in the world frame (the robot's base frame when ``base`` is the
        identity).
    """
    q = joint_array(robot, q)
    n = robot.dof
    batch = q.shape[:-1]
    q2 = q.reshape(-1, n)
    N = q2.shape[0]
    out = np.empty((N, 6, n))
    rev = robot.revolute
    for s in range(0, N, _CHUNK):
        qc = q2[s:s + _CHUNK]
        B = qc.shape[0]
        z = np.empty((n, 3, B))
        o = np.empty((n, 3, B))
        p = _chain(robot, qc, axes_out=(z, o))[3]
        r = p[None] - o  # (n, 3, B)
        lin = np.where(rev[:, None, None], np.cross(z, r, axis=1), z)
        ang = np.where(rev[:, None, None], z, 0.0)
        out[s:s + B, :3, :] = np.moveaxis(lin, (0, 1, 2), (2, 1, 0))
        out[s:s + B, 3:, :] = np.moveaxis(ang, (0, 1, 2), (2, 1, 0))
    return out.reshape(batch + (6, n))


def _rows(J, which: str, n: int):
    if which == "auto":
        which = "translational" if n <= 3 else "full"
    if which == "full":
        return J
    if which == "translational":
        return J[..., :3, :]
    if which == "rotational":
        return J[..., 3:, :]
    raise ValueError(f"which must be 'auto', 'full', 'translational' or 'rotational', got {which!r}")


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
    """
    return np.prod(singular_values(robot, q, which), axis=-1)


def singularity_measure(robot, q, which: str = "auto", measure: str = "sigma_min") -> np.ndarray:
    """How close a pose is to a singularity, shape (...,).

    ``measure="sigma_min"``: the smallest singular value of J (0 at a singularity, in m/rad for
    the translational rows). ``measure="condition"``: sigma_max / sigma_min (inf at a singularity).
    """
    sv = singular_values(robot, q, which)
    if measure == "sigma_min":
        return sv[..., -1]
    if measure == "condition":
        with np.errstate(divide="ignore"):
            return np.where(sv[..., -1] > 0, sv[..., 0] / np.where(sv[..., -1] > 0, sv[..., -1], 1.0),
                            np.inf)
    raise ValueError(f"measure must be 'sigma_min' or 'condition', got {measure!r}")
