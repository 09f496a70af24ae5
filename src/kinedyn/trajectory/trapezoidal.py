"""Trapezoidal velocity profile: linear segment with parabolic blends (LSPB)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ._base import PiecewiseTrajectory, as_duration, as_limits, as_vector, limited_duration, readonly, shift_poly


@dataclass(frozen=True, eq=False, repr=False)  # the summary of Trajectory.__repr__
class TrapezoidalTrajectory(PiecewiseTrajectory):
    """An LSPB motion; the breakpoints are the union of every joint's blend ends.

    Attributes (besides the piecewise ones)
    ---------------------------------------
    cruise_velocity : ndarray, shape (n,)
        Signed velocity of the linear segment (rad/s or m/s); 0 for a joint that does not move.
    acceleration : ndarray, shape (n,)
        Magnitude of the blend acceleration (rad/s^2 or m/s^2).
    blend_time : ndarray, shape (n,)
        Length of each blend, s (``duration / 2`` for a triangular profile).
    """

    kind: str = "trapezoidal"
    cruise_velocity: np.ndarray = None
    acceleration: np.ndarray = None
    blend_time: np.ndarray = None

    def _scaled_extra(self, k):
        return {"cruise_velocity": self.cruise_velocity / k, "acceleration": self.acceleration / k**2,
                "blend_time": self.blend_time * k}


def minimum_time(distance, vmax, amax) -> np.ndarray:
    """Shortest time to move ``distance`` (>= 0) from rest to rest with |v| <= vmax, |a| <= amax.

    ``d / vmax + vmax / amax`` when the joint reaches vmax (d >= vmax^2 / amax), else the
    triangular ``2 sqrt(d / amax)``. Shapes broadcast.
    """
    d = np.abs(np.asarray(distance, dtype=float))
    return np.where(d * amax >= vmax**2, d / vmax + vmax / amax, 2 * np.sqrt(d / amax))


def trapezoidal(q0, qf, duration=None, vmax=None, amax=None) -> TrapezoidalTrajectory:
    """Linear segment with parabolic blends from rest at q0 to rest at qf, all joints together.

    Three ways to call it:

    - ``duration`` only: every joint cruises at 1.5 times its average speed, so each blend
      lasts ``duration / 3`` (the Robotics Toolbox's default).
    - ``vmax`` and ``amax`` (no duration): the shortest time of the slowest joint (which then
      reaches its vmax and amax, or only amax when its move is too short to reach vmax);
      the other joints are synchronised to start and stop with it.
    - ``duration`` with ``vmax`` and/or ``amax``: the limits are respected.

    In every case a joint's cruise velocity is the nominal 1.5 x average, moved to the
    nearest value the limits allow: for move ``D`` in time ``T`` the blend acceleration is
    ``a = V^2 / (V T - D)``, so ``|V| <= min(vmax, 2 D / T)`` and ``a <= amax`` give an
    interval of admissible V.

    Parameters
    ----------
    q0, qf : array_like, shape (n,)
    duration : float, optional
        s.
    vmax, amax : float or array_like, shape (n,), optional
        Per-joint velocity (rad/s or m/s) and acceleration (rad/s^2 or m/s^2) limits, > 0.

    Returns
    -------
    TrapezoidalTrajectory
        Degree-2 pieces; ``.cruise_velocity``, ``.acceleration``, ``.blend_time`` per joint.

    Raises
    ------
    ValueError
        Bad input, or limits that cannot be met in the given duration (the message names the
        joint and the shortest time it needs).
    """
    q0 = as_vector(q0, "q0")
    n = q0.shape[0]
    qf = as_vector(qf, "qf", n)
    given = vmax, amax
    vmax = None if vmax is None else as_limits(vmax, "vmax", n)
    amax = None if amax is None else as_limits(amax, "amax", n)
    D = np.abs(qf - q0)
    # A subnormal distance (< 2.2e-308) is no motion: its speed and blend would underflow to 0/0.
    moving = D >= np.finfo(float).tiny
    if duration is None:
        if vmax is None or amax is None:
            raise InputError("trapezoidal needs a duration, or both vmax and amax")
        with np.errstate(all="ignore"):
            T = float(np.max(minimum_time(D, vmax, amax)))
        if T <= 0:
            raise InputError("q0 and qf are equal: with no duration given there is no motion to time")
        T = limited_duration(T, (("vmax", given[0]), ("amax", given[1])))
    else:
        T = as_duration(duration)
    V = np.zeros(n)
    tight = np.zeros(n, dtype=bool)
    if vmax is not None and amax is not None:
        # a joint whose own shortest time is T moves at its limits: set them exactly (the
        # general formula loses half the digits in a square root near the triangular case, so
        # it is neither used nor checked for these joints); one that needs longer than a given
        # duration cannot make it at all
        need = minimum_time(D, vmax, amax)
        late = np.flatnonzero(moving & (need > T * (1 + 1e-12)))
        if late.size:
            i = int(late[0])
            raise TooShortError(i, D[i], T, vmax[i], amax[i], need[i])
        tight = moving & (need >= T * (1 - 1e-12))
        V[tight] = np.minimum(vmax[tight], np.sqrt(D[tight] * amax[tight]))
    for i in np.flatnonzero(moving & ~tight):
        V[i] = _cruise(i, D[i], T, None if vmax is None else vmax[i], None if amax is None else amax[i])
    tb = np.where(moving, T - np.divide(D, V, out=np.zeros(n), where=moving), 0.0)
    tb = np.minimum(tb, T / 2)
    acc = np.divide(V, tb, out=np.zeros(n), where=moving)
    sign = np.sign(qf - q0)
    return _build(q0, qf, T, sign * V, acc, tb)


class TooShortError(InputError):
    """A duration shorter than joint ``joint`` (0-based) needs to move ``distance`` under ``vmax`` and ``amax``
    (SI: rad or m, /s, /s^2; either may be None, the limit not given); ``need`` is its shortest time (s): with
    ``vmax`` alone the duration must exceed it (``distance / vmax``), else reach it. :meth:`shown` says the same
    with the caller's names for the limits and in its unit (the command line's ``--vmax 90`` in deg/s)."""

    def __init__(self, joint, distance, duration, vmax, amax, need, names=None, factor=1.0, unit=""):
        self.args_ = (joint, distance, duration, vmax, amax, need)
        names = names or {}
        u = (" " + unit, f" {unit}/s", f" {unit}/s^2") if unit else ("", "", "")

        def given(key, value, unit):  # "vmax = 1" in the library, "--vmax 90 deg/s" as an option
            label = names.get(key, key)
            return f"{label}{' ' if label.startswith('-') else ' = '}{value * factor:.6g}{unit}"

        limits = [given(key, value, u[k]) for key, value, k in (("vmax", vmax, 1), ("amax", amax, 2))
                  if value is not None]
        needs = (f"at least {need:.6g} s" if amax is not None else
                 f"more than {need:.6g} s, or {names.get('vmax', 'vmax')} > {distance / duration * factor:.6g}{u[1]}")
        super().__init__(f"joint {joint + 1} cannot move {distance * factor:.6g}{u[0]} in {duration:.6g} s with "
                         f"{' and '.join(limits)}: needs {needs}")

    def shown(self, names: dict, factor: float, unit: str) -> TooShortError:
        """The same error naming the limits ``names`` ("vmax" -> "--vmax") in a unit ``factor`` per SI
        unit, called ``unit`` ("deg", "m")."""
        return TooShortError(*self.args_, names=names, factor=factor, unit=unit)

    def __reduce__(self):  # picklable (report workers hand errors back)
        return TooShortError, self.args_


def _cruise(i, D, T, vmax, amax) -> float:
    """Cruise speed for joint i (index for messages): nominal 1.5 D / T clipped to the limits."""
    lo, hi = D / T, 2 * D / T
    if vmax is not None:
        if vmax <= lo * (1 + 1e-12):
            raise TooShortError(i, D, T, vmax, None, D / vmax)
        hi = min(hi, vmax)
    if amax is not None:
        disc = (amax * T) ** 2 - 4 * amax * D
        if disc < -1e-12 * (amax * T) ** 2:
            raise TooShortError(i, D, T, None, amax, 2 * math.sqrt(D / amax))
        root = math.sqrt(max(disc, 0.0))
        v_lo = 2 * amax * D / (amax * T + root)  # the smaller root, computed without cancellation
        v_hi = (amax * T + root) / 2
        if v_lo > hi * (1 + 1e-12):
            raise TooShortError(i, D, T, vmax, amax, D / vmax + vmax / amax)
        lo = max(lo, v_lo)
        hi = min(hi, v_hi)
    return float(min(max(1.5 * D / T, lo), hi))


def _build(q0, qf, T, V, acc, tb) -> TrapezoidalTrajectory:
    n = q0.shape[0]
    a = np.sign(V) * acc
    # each joint: [accelerate, cruise, decelerate] as absolute-time quadratics
    seg = np.zeros((n, 3, 3))
    seg[:, 0] = np.stack([q0, np.zeros(n), a / 2], -1)
    seg[:, 1] = np.stack([q0 - V * tb / 2, V, np.zeros(n)], -1)
    seg[:, 2] = np.stack([qf - a * T**2 / 2, a * T, -a / 2], -1)
    cuts = np.concatenate([[0.0, T], tb[tb > 0], T - tb[tb > 0]])
    cuts = np.unique(np.clip(cuts, 0.0, T))
    keep = np.concatenate([[True], np.diff(cuts) > 1e-12 * T])
    cuts = cuts[keep]
    cuts[-1] = T
    m = cuts.size - 1
    pieces = np.zeros((m, n, 3))
    for k in range(m):
        mid = 0.5 * (cuts[k] + cuts[k + 1])
        which = np.where(mid < tb, 0, np.where(mid > T - tb, 2, 1))
        for i in range(n):
            pieces[k, i] = shift_poly(seg[i, which[i]], cuts[k])
    return TrapezoidalTrajectory(duration=T, breakpoints=cuts, pieces=pieces, end=np.stack([qf, np.zeros(n)]),
                                 cruise_velocity=readonly(V), acceleration=readonly(acc),
                                 blend_time=readonly(tb))
