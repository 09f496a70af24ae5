"""Uniform time scaling: stretch (or shrink) a trajectory so it respects joint limits.

A trajectory q(t) on [0, T] played k times slower, q_k(t) = q(t / k) on [0, k T], has
velocities qd / k and accelerations qdd / k^2 at the corresponding instants. The shortest k
that keeps ``|qd| <= vmax`` and ``|qdd| <= amax`` is therefore
``max(max_i peak_v_i / vmax_i, sqrt(max_i peak_a_i / amax_i))``.

For torques, tau_k = M(q) qdd / k^2 + C(q, qd) qd / k^2 + g(q) = g + (tau_1 - g) / k^2 per
sample, so the admissible k per sample and joint is found exactly in closed form in
``x = 1 / k^2`` (see :func:`scale_to_torque_limits`).
"""

from __future__ import annotations

import numpy as np

from .._checks import positive_number
from ..errors import InputError
from ._base import as_limits, limited_duration


def time_scale(traj, factor):
    """The same path in ``factor`` times the duration (``traj.scaled(factor)``)."""
    return traj.scaled(positive_number(factor, "factor"))


def limit_factor(traj, vmax=None, amax=None) -> float:
    """The smallest uniform stretch factor k for which ``traj`` respects the limits.

    k < 1 means the trajectory could run faster. Peaks are exact for the polynomial
    trajectories (roots of the derivative) and located to ~1e-10 for Cartesian ones.

    Parameters
    ----------
    vmax, amax : float or array_like, shape (n,), optional
        Per-joint limits, > 0 (at least one of them).
    """
    if vmax is None and amax is None:
        raise InputError("give vmax and/or amax")
    n = traj.n
    k = 0.0
    if vmax is not None:
        vmax = as_limits(vmax, "vmax", n)
        k = max(k, float(np.max(traj.peaks(1)[0] / vmax)))
    if amax is not None:
        amax = as_limits(amax, "amax", n)
        k = max(k, float(np.sqrt(np.max(traj.peaks(2)[0] / amax))))
    return k


def scale_to_limits(traj, vmax=None, amax=None, stretch_only=False):
    """The uniformly time-scaled copy of ``traj`` with the shortest duration inside the limits.

    The joint that binds reaches its limit exactly; no joint exceeds it. With
    ``stretch_only=True`` a trajectory already inside the limits is returned unchanged
    instead of being sped up.

    Parameters
    ----------
    traj : Trajectory
        Any trajectory with ``.peaks`` and ``.scaled`` (every kinedyn trajectory).
    vmax, amax : float or array_like, shape (n,), optional
        rad/s (m/s), rad/s^2 (m/s^2), > 0.

    Returns
    -------
    Trajectory
        ``traj.scaled(k)``, duration ``k * traj.duration``.
    """
    return _apply(traj, limit_factor(traj, vmax, amax), stretch_only, "the trajectory does not move",
                  (("vmax", vmax), ("amax", amax)))


def _apply(traj, k, stretch_only, still, limits):
    """``traj`` scaled by the limit factor ``k`` (unchanged when stretch_only and k <= 1); a
    TimingError naming ``limits`` when they would time it outside the durations a motion can take."""
    if k == 0.0:
        raise InputError(f"{still}: no time scaling can reach the limits")
    if stretch_only and k <= 1.0:
        return traj
    with np.errstate(all="ignore"):
        T = k * traj.duration
    limited_duration(T, limits)
    return traj.scaled(k)


def torque_limit_factor(robot, traj, tau_max, samples: int = 2001) -> float:
    """The smallest uniform stretch factor k such that ``|tau| <= tau_max`` along ``traj`` for
    this k and every slower one.

    Played k times slower, the same path has ``qd / k`` and ``qdd / k^2``; with y = 1 / k the
    inverse dynamics (``kinedyn.dynamics.rnea``, rotor inertia and friction included) is exactly
    ``tau(y) = c0 + y c1 + y^2 c2`` per sample and joint: c0 = gravity + Coulomb friction,
    c1 = viscous friction, c2 = M qdd + C qd qd. The three are recovered from three RNEA calls
    (y = 1, 1/2, 1/4) and the first y at which some |tau| reaches its limit is the smallest root
    of two quadratics, solved in closed form. Only the ``samples`` instants (uniform over
    [0, duration]) are checked.

    Parameters
    ----------
    robot : Robot
        With mass properties.
    traj : Trajectory
        A joint trajectory for this robot.
    tau_max : float or array_like, shape (n,)
        Torque (N m) or force (N) limits, > 0.

    Raises
    ------
    ValueError
        Gravity and Coulomb friction alone exceed a limit somewhere (no duration is slow
        enough; the message says where), or the trajectory does not move.
    """
    from ..dynamics import rnea

    if traj.n != robot.dof:
        raise InputError(f"traj has {traj.n} joints but the robot has {robot.dof}")
    tau_max = as_limits(tau_max, "tau_max", robot.dof)
    t = np.linspace(0.0, traj.duration, int(samples))
    q, qd, qdd = traj.sample(t)
    t1, th, tq = (rnea(robot, q, y * qd, y * y * qdd) for y in (1.0, 0.5, 0.25))
    # tau(y) = c0 + c1 y + c2 y^2 through y = 1, 1/2, 1/4
    c2 = (8 * t1 - 24 * th + 16 * tq) / 3
    c1 = (4 * (t1 - tq) - 3.75 * c2) / 3
    c0 = t1 - c1 - c2
    over = np.abs(c0) > tau_max
    if np.any(over):
        s, i = np.argwhere(over)[0]
        raise InputError(f"gravity (and Coulomb friction) alone need {abs(c0[s, i]):.6g} at joint "
                         f"{i + 1} at t = {t[s]:.6g} s, above tau_max = {tau_max[i]:.6g}: "
                         f"no time scaling helps")
    y = np.full(c0.shape, np.inf)
    for bound in (tau_max, -tau_max):
        y = np.minimum(y, _first_positive_root(c2, c1, c0 - bound))
    ymin = float(np.min(y))
    if not np.isfinite(ymin) or ymin <= 0:
        raise InputError("the trajectory does not move: no time scaling can reach the torque limits")
    return 1.0 / ymin


def _first_positive_root(a, b, c):
    """Smallest root y > 0 of a y^2 + b y + c = 0 (elementwise), inf where there is none."""
    a, b, c = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, b, c)))
    out = np.full(a.shape, np.inf)
    scale = np.abs(a) + np.abs(b) + np.abs(c)
    quad = np.abs(a) > 1e-14 * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = b * b - 4 * a * c
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        qq = -0.5 * (b + np.copysign(sq, b))
        r1 = qq / a
        r2 = c / qq
        lin = -c / b
    for r in (r1, r2):
        ok = quad & (disc >= 0) & np.isfinite(r) & (r > 0)
        out = np.where(ok, np.minimum(out, r), out)
    ok = ~quad & np.isfinite(lin) & (lin > 0)
    return np.where(ok, np.minimum(out, lin), out)


def scale_to_torque_limits(robot, traj, tau_max, samples: int = 2001, stretch_only=False):
    """The uniformly time-scaled copy of ``traj`` with the shortest duration whose inverse-
    dynamics torques stay inside ``tau_max`` (N m or N per joint) at ``samples`` instants
    (and stay inside for every slower playback).

    See :func:`torque_limit_factor`; returns ``traj.scaled(k)``. The binding joint reaches its
    limit exactly at its binding sample.
    """
    k = torque_limit_factor(robot, traj, tau_max, samples)
    return _apply(traj, k, stretch_only, "the trajectory does not move", (("tau_max", tau_max),))


def hand_limit_factor(traj, speed=None, acceleration=None) -> float:
    """The smallest uniform stretch factor k for which the hand of a Cartesian path stays within
    ``speed`` (m/s) and ``acceleration`` (m/s^2); k < 1 means it could run faster."""
    from .._checks import positive_number
    from .cartesian import CartesianTrajectory

    if not isinstance(traj, CartesianTrajectory):
        raise InputError(f"hand limits apply to Cartesian paths (cartesian_line, cartesian_arc), got "
                         f"{type(traj).__name__}; for joint limits use scale_to_limits")
    if speed is None and acceleration is None:
        raise InputError("give speed and/or acceleration")
    v, a = traj.hand_peaks()
    k = 0.0
    if speed is not None:
        k = max(k, v / positive_number(speed, "speed", "a hand speed > 0 m/s"))
    if acceleration is not None:
        k = max(k, float(np.sqrt(a / positive_number(acceleration, "acceleration", "a hand acceleration > 0 m/s^2"))))
    return k


def scale_to_hand_limits(traj, speed=None, acceleration=None, stretch_only=False):
    """A Cartesian path (line or arc) uniformly time-scaled to the shortest duration whose hand speed
    stays within ``speed`` (m/s) and whose hand acceleration magnitude within ``acceleration``
    (m/s^2).

    Played k times slower the hand has p'/k and p''/k^2 (tangential and normal parts alike), so
    ``k = max(peak speed / speed, sqrt(peak acceleration / acceleration))``; the binding limit is
    reached exactly (see :meth:`CartesianTrajectory.hand_peaks`). ``stretch_only=True`` returns a
    path already inside the limits unchanged instead of speeding it up.
    """
    return _apply(traj, hand_limit_factor(traj, speed, acceleration), stretch_only, "the hand does not move",
                  (("speed", speed), ("acceleration", acceleration)))
