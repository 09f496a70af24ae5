"""Motion through via points: a C2 cubic spline, or quintic segments blended at the via points."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ._base import PiecewiseTrajectory, as_limits, as_vector, check_points
from .polynomial import quintic_coefficients
from .trapezoidal import minimum_time

BOUNDARY_CONDITIONS = ("clamped", "natural")


@dataclass(frozen=True, eq=False, repr=False)  # the summary of Trajectory.__repr__
class ViaPointTrajectory(PiecewiseTrajectory):
    """A piecewise polynomial through via points.

    Attributes (besides the piecewise ones)
    ---------------------------------------
    points : ndarray, shape (m + 1, n)
        The via points, passed exactly at ``times``.
    times : ndarray, shape (m + 1,)
        s, from 0 to ``duration`` (equal to ``breakpoints``).
    """

    kind: str = "spline"
    points: np.ndarray = None
    times: np.ndarray = None

    def _scaled_extra(self, k):
        return {"times": self.times * k}


def segment_times(points, times=None, durations=None, vmax=None, amax=None) -> np.ndarray:
    """The instants (m + 1,) at which the via points are passed.

    Exactly one of: ``times`` (m + 1,) strictly increasing from 0; ``durations`` (m,) > 0;
    ``vmax`` and ``amax`` (per joint), giving each segment the rest-to-rest trapezoid time of
    its slowest joint (a first guess; the callers then scale the whole motion to the limits).
    """
    P = check_points(points)
    m, n = P.shape[0] - 1, P.shape[1]
    given = [x is not None for x in (times, durations)]
    limits = vmax is not None or amax is not None
    if sum(given) + limits != 1:
        raise InputError("give exactly one of times, durations, or vmax and amax")
    if times is not None:
        t = as_vector(times, "times", m + 1, per="via point")
        if t[0] != 0:
            raise InputError(f"times must start at 0, got {t[0]}")
        if np.any(np.diff(t) <= 0):
            raise InputError(f"times must increase strictly, got {t.tolist()}")
        return t
    if durations is not None:
        h = as_vector(durations, "durations", m, per="segment")
        if np.any(h <= 0):
            raise InputError(f"durations must be > 0 s, got {h.tolist()}")
        return np.concatenate([[0.0], np.cumsum(h)])
    if vmax is None or amax is None:
        raise InputError("timing a motion from limits needs both vmax and amax")
    vmax = as_limits(vmax, "vmax", n)
    amax = as_limits(amax, "amax", n)
    h = np.max(minimum_time(np.diff(P, axis=0), vmax, amax), axis=1)
    if np.any(h <= 0):
        k = int(np.flatnonzero(h <= 0)[0])
        raise InputError(f"via points {k} and {k + 1} are equal: no time can be derived from limits "
                         f"for a segment with no motion; give durations")
    return np.concatenate([[0.0], np.cumsum(h)])


def _fit_limits(traj, vmax, amax):
    if vmax is None:
        return traj
    from .scaling import scale_to_limits

    return scale_to_limits(traj, vmax=vmax, amax=amax)


def spline(points, times=None, durations=None, bc="clamped", qd0=None, qdf=None, vmax=None,
           amax=None) -> ViaPointTrajectory:
    """C2 cubic spline through via points (position, velocity and acceleration continuous).

    By default the motion starts and ends at rest: ``bc="clamped"`` with ``qd0 = qdf = 0``.
    (The accelerations at the ends are then generally non-zero; use :func:`quintic_blend` for
    rest in velocity and acceleration.) ``bc="natural"`` gives zero end accelerations instead,
    with whatever end velocities the fit produces, usually not zero.

    Parameters
    ----------
    points : array_like, shape (m + 1, n)
        Joint positions to pass, m >= 1 segments.
    times, durations : array_like, shape (m + 1,) / (m,), optional
        When to pass them (``times[0] = 0``), or how long each segment lasts (s).
    bc : {"clamped", "natural"}
        "clamped" (default): end velocities ``qd0`` and ``qdf`` (default 0, rest to rest);
        "natural": zero acceleration at both ends (the end velocities follow from the fit,
        so the arm does not start or stop at rest).
    qd0, qdf : float or array_like, shape (n,)
        End velocities (rad/s, m/s for prismatic joints) for ``bc="clamped"``, default 0
        (at rest); a ValueError with ``bc="natural"``, which leaves them to the fit.
    vmax, amax : float or array_like, shape (n,), optional
        Instead of times: time the segments from these limits, then scale the whole motion
        uniformly to the shortest duration that respects them (with end velocities of 0 only:
        the scaling would change any other qd0, qdf).

    Returns
    -------
    ViaPointTrajectory
        Cubic pieces (m, n, 4) in local time.
    """
    from scipy.linalg import solve_banded

    P = check_points(points)
    m, n = P.shape[0] - 1, P.shape[1]
    if bc not in BOUNDARY_CONDITIONS:
        raise InputError(f"bc must be one of {BOUNDARY_CONDITIONS}, got {bc!r}")
    t = segment_times(P, times, durations, vmax, amax)
    h = np.diff(t)
    slope = np.diff(P, axis=0) / h[:, None]  # (m, n)
    # unknowns: second derivatives M_0..M_m at the knots (tridiagonal system)
    ab = np.zeros((3, m + 1))
    rhs = np.zeros((m + 1, n))
    ab[1, 1:-1] = 2 * (h[:-1] + h[1:])
    ab[0, 2:] = h[1:]
    ab[2, :-2] = h[:-1]
    rhs[1:-1] = 6 * (slope[1:] - slope[:-1])
    if bc == "natural":
        if qd0 is not None or qdf is not None:
            raise InputError("qd0 and qdf set the end velocities of bc='clamped'; bc='natural' "
                             "sets zero end accelerations and leaves the velocities to the fit")
        ab[1, 0] = ab[1, -1] = 1.0
    else:
        v0 = as_vector(0.0 if qd0 is None else qd0, "qd0", n)
        vf = as_vector(0.0 if qdf is None else qdf, "qdf", n)
        if vmax is not None and (np.any(v0) or np.any(vf)):
            raise InputError("timing from vmax/amax keeps end velocities of 0 only (the spline is then played "
                             "slower or faster, which scales qd0 and qdf too); give times or durations with "
                             "other qd0, qdf")
        ab[1, 0], ab[0, 1] = 2 * h[0], h[0]
        rhs[0] = 6 * (slope[0] - v0)
        ab[1, -1], ab[2, -2] = 2 * h[-1], h[-1]
        rhs[-1] = 6 * (vf - slope[-1])
    M = solve_banded((1, 1), ab, rhs)
    hc = h[:, None]
    pieces = np.stack([P[:-1], slope - hc * (2 * M[:-1] + M[1:]) / 6, M[:-1] / 2,
                       (M[1:] - M[:-1]) / (6 * hc)], axis=-1)
    end = None if bc == "natural" else np.stack([P[-1], vf])
    traj = ViaPointTrajectory(duration=float(t[-1]), breakpoints=t, pieces=pieces, kind="spline",
                              points=P, times=t, end=end)
    return _fit_limits(traj, vmax, amax)


def via_velocities(points, times) -> np.ndarray:
    """Velocities (m + 1, n) at the via points by the usual heuristic (Craig, section 7.3).

    At an interior point: the mean of the two neighbouring segment slopes, or 0 where the
    slope changes sign (the joint turns back there). The end values are 0.
    """
    P = np.asarray(points, dtype=float)
    slope = np.diff(P, axis=0) / np.diff(times)[:, None]
    v = np.zeros_like(P)
    inner = 0.5 * (slope[:-1] + slope[1:])
    v[1:-1] = np.where(slope[:-1] * slope[1:] > 0, inner, 0.0)
    return v


def quintic_blend(points, times=None, durations=None, velocities=None, accelerations=None,
                  vmax=None, amax=None) -> ViaPointTrajectory:
    """Quintic segments through via points, blended so that q, q', q'' are continuous.

    Each segment is the quintic that meets the position, velocity and acceleration chosen at
    both of its via points, so the motion is C2 whatever those values are, and the jerk stays
    finite. Unlike the cubic spline, a via velocity is local: moving one point changes only
    its two neighbouring segments.

    Parameters
    ----------
    points : array_like, shape (m + 1, n)
    times, durations : see :func:`spline`
    velocities : array_like, shape (m + 1, n), optional
        Velocities at the via points; default :func:`via_velocities` (0 at the ends and where
        a joint turns back, the mean of the neighbouring slopes elsewhere).
    accelerations : array_like, shape (m + 1, n), optional
        Accelerations at the via points; default 0 at the ends and, inside, the central
        difference of the via velocities ``(v[k+1] - v[k-1]) / (t[k+1] - t[k-1])``.

    With the defaults the motion starts and ends at rest, in velocity and acceleration.
    vmax, amax : float or array_like, shape (n,), optional
        Instead of times: time from the limits, then scale uniformly to the shortest
        duration that respects them (only with the default velocities and accelerations,
        which scale with the timing).

    Returns
    -------
    ViaPointTrajectory
        Quintic pieces (m, n, 6) in local time; ``kind = "quintic-blend"``.
    """
    P = check_points(points)
    m, n = P.shape[0] - 1, P.shape[1]
    t = segment_times(P, times, durations, vmax, amax)
    if vmax is not None and (velocities is not None or accelerations is not None):
        raise InputError("timing from vmax/amax works with the default via velocities and "
                         "accelerations only; give times or durations instead")
    V = via_velocities(P, t) if velocities is None else _via_array(velocities, "velocities", m, n)
    if accelerations is None:
        A = np.zeros_like(P)
        A[1:-1] = (V[2:] - V[:-2]) / (t[2:] - t[:-2])[:, None]
    else:
        A = _via_array(accelerations, "accelerations", m, n)
    h = np.diff(t)[:, None]
    pieces = quintic_coefficients(P[:-1], P[1:], V[:-1], V[1:], A[:-1], A[1:], h)
    traj = ViaPointTrajectory(duration=float(t[-1]), breakpoints=t, pieces=pieces,
                              kind="quintic-blend", points=P, times=t, end=np.stack([P[-1], V[-1]]))
    return _fit_limits(traj, vmax, amax)


def _via_array(x, name, m, n):
    try:
        arr = np.array(x, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be numbers of shape ({m + 1}, {n}), got {x!r}") from None
    if arr.ndim == 1 and n == 1:
        arr = arr[:, None]
    if arr.shape != (m + 1, n):
        raise InputError(f"{name} must have shape ({m + 1}, {n}) (one row per via point), "
                         f"got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite")
    return arr


__all__ = ["ViaPointTrajectory", "quintic_blend", "segment_times", "spline",
           "via_velocities"]
