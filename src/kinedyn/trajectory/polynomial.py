"""Point-to-point polynomials in joint space: cubic (the report's profile) and quintic."""

from __future__ import annotations

import numpy as np

from ._base import PolynomialTrajectory, as_duration, as_vector


def _ends(q0, qf, **boundary):
    q0 = as_vector(q0, "q0")
    n = q0.shape[0]
    qf = as_vector(qf, "qf", n)
    return q0, qf, {k: as_vector(v, k, n) for k, v in boundary.items()}


def cubic(q0, qf, duration, qd0=0.0, qdf=0.0) -> PolynomialTrajectory:
    """Cubic polynomial per joint from q0 to qf in ``duration`` s with given end velocities.

    ``q_i(t) = a_i0 + a_i1 t + a_i2 t^2 + a_i3 t^3`` with
    ``a_i0 = q0``, ``a_i1 = qd0``, ``a_i2 = 3 (qf - q0) / T^2 - (2 qd0 + qdf) / T``,
    ``a_i3 = -2 (qf - q0) / T^3 + (qd0 + qdf) / T^2`` (Craig, eq. 7.6; the report's equations
    are the case T = 1).

    Parameters
    ----------
    q0, qf : array_like, shape (n,)
        Start and end positions (rad or m).
    duration : float
        T > 0, s.
    qd0, qdf : float or array_like, shape (n,)
        Start and end velocities (default 0: rest to rest).

    Returns
    -------
    PolynomialTrajectory
        ``.coefficients`` (n, 4) in ascending powers of t.
    """
    q0, qf, b = _ends(q0, qf, qd0=qd0, qdf=qdf)
    T = as_duration(duration)
    dq = qf - q0
    a2 = 3 * dq / T**2 - (2 * b["qd0"] + b["qdf"]) / T
    a3 = -2 * dq / T**3 + (b["qd0"] + b["qdf"]) / T**2
    c = np.stack([q0, b["qd0"], a2, a3], axis=-1)
    return PolynomialTrajectory(duration=T, breakpoints=[0.0, T], pieces=c[None], kind="cubic",
                                end=np.stack([qf, b["qdf"]]))


def quintic(q0, qf, duration, qd0=0.0, qdf=0.0, qdd0=0.0, qddf=0.0) -> PolynomialTrajectory:
    """Quintic polynomial per joint with given end positions, velocities and accelerations.

    Parameters
    ----------
    q0, qf : array_like, shape (n,)
        Joint positions at t = 0 and t = duration (rad, m).
    duration : float
        T > 0, s.
    qd0, qdf, qdd0, qddf : float or array_like, shape (n,)
        End velocities (rad/s, m/s) and accelerations (rad/s^2, m/s^2), default 0.

    Returns
    -------
    PolynomialTrajectory
        ``.coefficients`` (n, 6) in ascending powers of t.
    """
    q0, qf, b = _ends(q0, qf, qd0=qd0, qdf=qdf, qdd0=qdd0, qddf=qddf)
    T = as_duration(duration)
    c = quintic_coefficients(q0, qf, b["qd0"], b["qdf"], b["qdd0"], b["qddf"], T)
    return PolynomialTrajectory(duration=T, breakpoints=[0.0, T], pieces=c[None], kind="quintic",
                                end=np.stack([qf, b["qdf"]]))


def quintic_coefficients(q0, qf, v0, vf, a0, af, T):
    """Ascending coefficients (..., 6) of the quintic meeting the six end conditions at 0 and T."""
    T = np.asarray(T, dtype=float)
    h = qf - q0
    c3 = (20 * h - (8 * vf + 12 * v0) * T - (3 * a0 - af) * T**2) / (2 * T**3)
    c4 = (-30 * h + (14 * vf + 16 * v0) * T + (3 * a0 - 2 * af) * T**2) / (2 * T**4)
    c5 = (12 * h - 6 * (vf + v0) * T - (a0 - af) * T**2) / (2 * T**5)
    return np.stack(np.broadcast_arrays(q0, v0, a0 / 2, c3, c4, c5), axis=-1)


def cubic_coefficients(q0, qf, v0, vf, T):
    """Ascending coefficients (..., 4) of the cubic meeting q and q' at 0 and T."""
    h = qf - q0
    a2 = 3 * h / T**2 - (2 * v0 + vf) / T
    a3 = -2 * h / T**3 + (v0 + vf) / T**2
    return np.stack(np.broadcast_arrays(q0, v0, a2, a3), axis=-1)
