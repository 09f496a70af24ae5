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

from ._base import as_duration, as_limits


def time_scale(traj, factor):
    """The same path in ``factor`` times the duration (``traj.scaled(factor)``)."""
    return traj.scaled(as_duration(factor, "factor"))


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
        raise ValueError("give vmax and/or amax")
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
    k = limit_factor(traj, vmax, amax)
    if k == 0.0:
        raise ValueError("the trajectory does not move: no time scaling can reach the limits")
    if stretch_only and k <= 1.0:
        return traj
    return traj.scaled(k)


def torque_limit_factor(robot, traj, tau_max, samples: int = 2001) -> float:
    """The smallest uniform stretch factor k for which ``|tau| <= tau_max`` along ``traj``.

    Uses inverse dynamics (``kinedyn.dynamics.rnea``): per sample, ``g = rnea(q, 0, 0)`` and
    ``tau_1 = rnea(q, qd, qdd)``; then ``tau_k = g + x (tau_1 - g)`` with ``x = 1 / k^2`` and
    the admissible x form an interval per sample and joint, solved exactly. Only the samples
    are checked (``samples`` instants, uniformly spread over [0, duration]).

    Raises
    ------
    ValueError
        If gravity alone exceeds a torque limit somewhere (no duration is slow enough), or the
        trajectory does not move.
    """
    from ..dynamics import rnea

    tau_max = as_limits(tau_max, "tau_max", traj.n)
    t = np.linspace(0.0, traj.duration, int(samples))
    q, qd, qdd = traj.sample(t)
    g = rnea(robot, q, np.zeros_like(q), np.zeros_like(q))
    dyn = rnea(robot, q, qd, qdd) - g  # the part that scales with 1 / k^2
    over = np.abs(g) > tau_max
    if np.any(over):
        s, i = np.argwhere(over)[0]
        raise ValueError(f"gravity alone needs {abs(g[s, i]):.6g} N m at joint {i + 1} at "
                         f"t = {t[s]:.6g} s, above tau_max = {tau_max[i]:.6g}: no time scaling helps")
    # need -tau_max <= g + x dyn <= tau_max, x > 0: x <= (sign(dyn) tau_max - g) / dyn
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = np.where(dyn > 0, (tau_max - g) / dyn, np.where(dyn < 0, (-tau_max - g) / dyn, np.inf))
    x = float(np.min(bound))
    if not np.isfinite(x):
        raise ValueError("the trajectory does not move: no time scaling can reach the torque limits")
    return 1.0 / np.sqrt(x)


def scale_to_torque_limits(robot, traj, tau_max, samples: int = 2001, stretch_only=False):
    """The uniformly time-scaled copy of ``traj`` with the shortest duration whose inverse-
    dynamics torques stay inside ``tau_max`` (N m or N per joint) at ``samples`` instants.

    See :func:`torque_limit_factor`. The binding joint reaches its limit at its binding
    sample; returns ``traj.scaled(k)``.
    """
    k = torque_limit_factor(robot, traj, tau_max, samples)
    if stretch_only and k <= 1.0:
        return traj
    return traj.scaled(k)
