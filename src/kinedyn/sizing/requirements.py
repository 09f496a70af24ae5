"""What each joint needs over a duty cycle, joint side: the numbers a user takes to a vendor.

Every quantity is a time integral or an extreme over the samples of the :class:`DutyCycle`
(trapezoid rule, the cycle's weights), so it is exact for the sampled history.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .cycle import DutyCycle, without_rotors

__all__ = ["Requirements", "requirements", "workspace_gravity"]


@dataclass(frozen=True, eq=False)
class Requirements:
    """Joint-side requirements, each an ndarray (n,) in N m (N), rad/s (m/s), W, J and s.

    Attributes
    ----------
    peak_torque, peak_torque_t : max |tau| and when (s into the cycle).
    rms_torque : sqrt of the time average of tau^2 over the whole cycle, holds included.
    rms_motion : the same over the motions only (holds left out).
    holding_torque : the largest |g(q)| among the cycle's rest poses (the ends of the motions): a
        drive that may stop there must carry it continuously.
    continuous_torque : max(rms_torque, holding_torque), what the continuous rating must cover.
    peak_speed, peak_acceleration : max |q'| and max |q''|.
    peak_power : max |tau q'|, W.
    mean_power : the time average of the power the joint delivers (tau q' > 0), W.
    energy : the work the joint delivers per cycle (integral of the positive part of tau q'), J.
    regenerated : the work the load gives back (integral of the negative part), J.
    gravity_motion : max |g(q)| along the cycle (None without a robot).
    gravity_workspace, gravity_workspace_q : max |g(q)| over the workspace within the joint
        limits and where (n, n) (None unless asked for, see :func:`workspace_gravity`).
    duration : the cycle's length, s.
    revolute : (n,) bool, for the units.
    """

    peak_torque: np.ndarray
    peak_torque_t: np.ndarray
    rms_torque: np.ndarray
    rms_motion: np.ndarray
    holding_torque: np.ndarray
    continuous_torque: np.ndarray
    peak_speed: np.ndarray
    peak_acceleration: np.ndarray
    peak_power: np.ndarray
    mean_power: np.ndarray
    energy: np.ndarray
    regenerated: np.ndarray
    duration: float
    revolute: tuple
    gravity_motion: np.ndarray | None = None
    gravity_workspace: np.ndarray | None = None
    gravity_workspace_q: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.peak_torque.shape[0]

    def as_dict(self) -> dict:
        """Every field as plain numbers and lists (for JSON)."""
        out = {}
        for k in self.__dataclass_fields__:
            v = getattr(self, k)
            out[k] = v.tolist() if isinstance(v, np.ndarray) else (list(v) if isinstance(v, tuple) else v)
        return out


def requirements(cycle: DutyCycle, robot=None, workspace: bool = False) -> Requirements:
    """The joint-side requirements of ``cycle``.

    Parameters
    ----------
    cycle : DutyCycle
    robot : Robot, optional
        Needed only for ``workspace=True`` (the worst static gravity over the whole workspace).
    workspace : bool
        Also search the workspace within the joint limits for the largest |g(q)| per joint.
    """
    w = cycle.weights
    T = cycle.duration
    tau, qd = cycle.tau, cycle.qd
    k = np.argmax(np.abs(tau), axis=0)
    cols = np.arange(cycle.n)
    power = tau * qd
    rms = np.sqrt(w @ tau**2 / T) if T > 0 else np.max(np.abs(tau), axis=0)
    moving = np.zeros(len(w), dtype=bool)
    for _, kind, a, b in cycle.parts:
        if kind == "motion":
            moving[a:b] = True
    tm = float(np.sum(w[moving]))
    rms_motion = np.sqrt(w[moving] @ tau[moving] ** 2 / tm) if tm > 0 else rms
    hold = np.max(np.abs(cycle.hold_tau), axis=0) if cycle.hold_tau.size else np.zeros(cycle.n)
    energy = w @ np.maximum(power, 0.0)
    regen = w @ np.maximum(-power, 0.0)
    gw = gq = None
    if workspace:
        if robot is None:
            raise InputError("workspace gravity needs the robot")
        gw, gq = workspace_gravity(robot, cycle.q)
    return Requirements(
        peak_torque=np.abs(tau[k, cols]), peak_torque_t=cycle.t[k], rms_torque=rms, rms_motion=rms_motion,
        holding_torque=hold, continuous_torque=np.maximum(rms, hold),
        peak_speed=np.max(np.abs(qd), axis=0), peak_acceleration=np.max(np.abs(cycle.qdd), axis=0),
        peak_power=np.max(np.abs(power), axis=0), mean_power=energy / T if T > 0 else np.zeros(cycle.n),
        energy=energy, regenerated=regen, duration=T, revolute=cycle.revolute,
        gravity_motion=None if cycle.gravity is None else np.max(np.abs(cycle.gravity), axis=0),
        gravity_workspace=gw, gravity_workspace_q=gq)


def workspace_gravity(robot, q_cycle=None, budget: int = 20000, starts: int = 24, sweeps: int = 60):
    """The largest static gravity torque |g_i(q)| of each joint over the workspace.

    The workspace is the box of joint limits; a revolute joint without limits spans a full turn and a
    prismatic one without limits the range ``q_cycle`` covers (its reach is otherwise unbounded).

    Along any one joint q_j, with the others held, g_i is ``a cos q_j + b sin q_j + c`` (revolute q_j:
    every position is first degree in each angle's cosine and sine, so is the potential energy, so is its
    derivative) or ``a q_j + c`` (prismatic), so three values of g_i give the largest |g_i| along q_j
    within its limits exactly. A coordinate ascent with these exact steps, from the best poses of a grid
    of about ``budget`` poses (a revolute joint's range of a turn or more sampled as one turn, each angle
    once) and from ``starts`` seeded random poses per joint, all batched, stops where no step gains (at
    most ``sweeps`` sweeps). The result is a pose where no single joint can raise |g_i| further; the
    largest found over the starts, never below the grid's.

    Returns
    -------
    worst : ndarray (n,)
        N m (N).
    where : ndarray (n, n)
        Row i is the pose at which joint i's gravity torque is largest.
    """
    from ..dynamics import gravity_torque

    robot = without_rotors(robot)
    n = robot.dof
    lim = np.array(robot.joint_limits, dtype=float)
    for i, lk in enumerate(robot.links):
        if not np.isfinite(lim[i]).all():
            if lk.is_revolute:
                lo = lim[i, 0] if np.isfinite(lim[i, 0]) else -math.pi
                lim[i] = (lo, lim[i, 1] if np.isfinite(lim[i, 1]) else lo + 2 * math.pi)
            else:
                if q_cycle is None:
                    raise InputError(f"joint {i + 1} is prismatic without limits: give its range (q_cycle)")
                qc = np.asarray(q_cycle)[:, i]
                lim[i] = (max(lim[i, 0], qc.min()), min(lim[i, 1], qc.max()))
    rev = [bool(lk.is_revolute) for lk in robot.links]
    per = max(2, int(budget ** (1.0 / n)))
    axes = [a + 2 * math.pi * np.arange(per) / per if r and b - a >= 2 * math.pi   # a whole turn: once each
            else (np.linspace(a, b, per) if b > a else np.array([a])) for r, (a, b) in zip(rev, lim, strict=True)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, n)
    g = np.abs(gravity_torque(robot, grid))
    # the starts of joint i's ascent: its best grid poses and seeded random ones, X (n, S, n)
    top = np.argsort(-g, axis=0, kind="stable")[:starts]
    rand = np.random.default_rng(0).uniform(lim[:, 0], lim[:, 1], (n, starts, n))
    X = np.concatenate([grid[top.T], rand], axis=1)
    S = X.shape[1]
    i_, s_ = np.arange(n)[:, None], np.arange(S)[None, :]
    cur = np.abs(gravity_torque(robot, X)[i_, s_, i_])             # |g_i| at joint i's starts, (n, S)
    for _ in range(sweeps):
        before = cur
        for j in range(n):
            P = np.repeat(X[:, :, None, :], 3, axis=2)               # (n, S, 3, n): q_j at three values
            P[..., j] = (0.0, math.pi / 2, math.pi) if rev[j] else (lim[j, 0], lim[j, 1], lim[j, 1])
            h = gravity_torque(robot, P)[i_[..., None], s_[..., None], np.arange(3), i_[..., None]]
            X[..., j] = _largest_along(h[..., 0], h[..., 1], h[..., 2], lim[j], rev[j])
        cur = np.abs(gravity_torque(robot, X)[i_, s_, i_])
        if np.all(cur <= before * (1 + 1e-13)):
            break
    k = np.argmax(cur, axis=1)
    worst, where = cur[np.arange(n), k], X[np.arange(n), k]
    kg = np.argmax(g, axis=0)
    from_grid = g[kg, np.arange(n)] > worst          # (never in practice: the grid's best poses are starts)
    worst = np.where(from_grid, g[kg, np.arange(n)], worst)
    where = np.where(from_grid[:, None], grid[kg], where)
    return worst, where


def _largest_along(h0, h1, h2, bounds, revolute):
    """Where |h| is largest on [lo, hi] = ``bounds``, for h(x) = a cos x + b sin x + c (``revolute``; h0, h1,
    h2 its values at x = 0, pi/2, pi) or h(x) = a x + c (h0 and h1 its values at lo and hi); elementwise."""
    lo, hi = bounds
    if not revolute:
        return np.where(np.abs(h1) > np.abs(h0), hi, lo)
    c = (h0 + h2) / 2
    a, b = (h0 - h2) / 2, h1 - c
    phi = np.arctan2(b, a)                       # a cos x + b sin x = r cos(x - phi): peak phi, trough phi + pi
    cands = [np.full_like(phi, lo), np.full_like(phi, hi)]
    turns = int(math.ceil((hi - lo) / (2 * math.pi))) + 1
    for x in (phi, phi + math.pi):               # every turn of each inside [lo, hi]
        first = x + 2 * math.pi * np.ceil((lo - x) / (2 * math.pi))
        for m in range(turns):
            y = first + 2 * math.pi * m
            cands.append(np.where(y <= hi, y, lo))
    X = np.stack(cands)
    val = np.abs(a * np.cos(X) + b * np.sin(X) + c)
    return np.take_along_axis(X, np.argmax(val, axis=0)[None], axis=0)[0]
