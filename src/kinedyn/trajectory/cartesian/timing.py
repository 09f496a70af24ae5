"""The time law along a hand path: the rest-to-rest scaling s(t) and the hand's peak speed and
acceleration it gives (known before any IK)."""

from __future__ import annotations

import math

import numpy as np

from ...errors import InputError
from .._base import as_duration

PROFILES = ("cubic", "quintic", "trapezoidal")


def _profile(kind: str, duration: float):
    from ..polynomial import cubic, quintic
    from ..trapezoidal import trapezoidal

    if kind not in PROFILES:
        raise InputError(f"profile must be one of {PROFILES}, got {kind!r}")
    T = as_duration(duration)
    return {"cubic": cubic, "quintic": quintic, "trapezoidal": trapezoidal}[kind]([0.0], [1.0], T)


def _hand_peaks(profile, length, radius=None) -> tuple[float, float]:
    """Peak hand speed and acceleration of a path of ``length`` m (an arc of ``radius`` m, or a line
    when None) timed by the rest-to-rest ``profile`` s(t) from 0 to 1 (see
    :meth:`CartesianTrajectory.hand_peaks`)."""
    from scipy.optimize import minimize_scalar

    speed = length * float(profile.peaks(1)[0][0])
    if radius is None:
        return speed, length * float(profile.peaks(2)[0][0])

    def acc(t):
        _, sd, sdd = profile.sample(np.atleast_1d(np.asarray(t, dtype=float)))
        return np.hypot(length * sdd[:, 0], (length * sd[:, 0]) ** 2 / radius)

    T = profile.duration
    t = np.linspace(0.0, T, 4001)
    a = acc(t)
    k = int(np.argmax(a))
    dt = t[1] - t[0]
    res = minimize_scalar(lambda x: -float(acc(x)[0]), bounds=(max(0.0, t[k] - dt), min(T, t[k] + dt)),
                          method="bounded", options={"xatol": 1e-12})
    # both sides of every piece end: where s'' jumps (a trapezoid's blend ends) the peak is a one-sided limit
    c = profile.pieces[:, 0, :]  # (m, d + 1): s on each piece, in its local time
    c1 = c[:, 1:] * np.arange(1, c.shape[1])
    c2 = c1[:, 1:] * np.arange(1, c1.shape[1])
    edge = 0.0
    for j, h in enumerate(np.diff(profile.breakpoints)):
        for x in (0.0, h):
            sd = np.polynomial.polynomial.polyval(x, c1[j])
            sdd = np.polynomial.polynomial.polyval(x, c2[j])
            edge = max(edge, float(np.hypot(length * sdd, (length * sd) ** 2 / radius)))
    return speed, max(float(a[k]), -float(res.fun), edge)


def hand_limited_duration(length, profile="cubic", speed=None, acceleration=None, radius=None) -> float:
    """The shortest duration (s) of a hand path of ``length`` m (a line, or an arc of ``radius`` m)
    timed by ``profile`` whose peak hand speed is at most ``speed`` (m/s) and peak acceleration
    magnitude at most ``acceleration`` (m/s^2); the binding limit is met exactly.

    Known before any IK (the hand's motion depends only on the path and its time law), so a path
    can be built at this duration directly: ``cartesian_line(robot, a, b, hand_limited_duration(
    norm(b - a), speed=0.5))``.
    """
    from ..._checks import positive_number

    if speed is None and acceleration is None:
        raise InputError("give speed and/or acceleration")
    length = float(length)
    if not (math.isfinite(length) and length >= 0):
        raise InputError(f"length must be a finite distance >= 0 m, got {length!r}")
    if length == 0:
        raise InputError("the hand does not move (a path of length 0): no duration can meet a hand limit")
    v1, a1 = _hand_peaks(_profile(profile, 1.0), length, radius)
    k = 0.0
    if speed is not None:
        k = max(k, v1 / positive_number(speed, "speed", "a hand speed > 0 m/s"))
    if acceleration is not None:
        k = max(k, math.sqrt(a1 / positive_number(acceleration, "acceleration", "a hand acceleration > 0 m/s^2")))
    return k


def _path_of(path, prof, t):
    s, sd, sdd = prof.sample(t)
    s, sd, sdd = s[:, 0], sd[:, 0:1], sdd[:, 0:1]
    p, dp, ddp = path(s)
    return p, dp * sd, ddp * sd**2 + dp * sdd


def _state(path, prof, t):
    """The path's :class:`~.task.State` at the instants t (N,)."""
    from .task import State

    s, sd, sdd = prof.sample(t)
    s, sd, sdd = s[:, 0], sd[:, 0], sdd[:, 0]
    p, dp, ddp = path(s)
    return State(s=s, sd=sd, sdd=sdd, p=p, pd=dp * sd[:, None], pdd=ddp * sd[:, None] ** 2 + dp * sdd[:, None])
