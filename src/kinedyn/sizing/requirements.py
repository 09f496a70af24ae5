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


def workspace_gravity(robot, q_cycle=None, budget: int = 20000):
    """The largest static gravity torque |g_i(q)| of each joint over the workspace.

    The workspace is the box of joint limits; a revolute joint without limits spans a full turn and a
    prismatic one without limits the range ``q_cycle`` covers (its reach is otherwise unbounded). A
    grid of about ``budget`` poses finds the basin, and a bounded quasi-Newton search (scipy) refines
    the best grid pose of each joint; the refined value is never below the grid's.

    Returns
    -------
    worst : ndarray (n,)
        N m (N).
    where : ndarray (n, n)
        Row i is the pose at which joint i's gravity torque is largest.
    """
    from scipy.optimize import minimize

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
    per = max(2, int(budget ** (1.0 / n)))
    axes = [np.linspace(a, b, per) if b > a else np.array([a]) for a, b in lim]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, n)
    g = np.abs(gravity_torque(robot, grid))
    worst = np.zeros(n)
    where = np.zeros((n, n))
    for i in range(n):
        k = int(np.argmax(g[:, i]))
        best_q, best = grid[k], float(g[k, i])
        if best > 0:
            res = minimize(lambda x, i=i: -abs(float(gravity_torque(robot, x)[i])), best_q,
                           method="L-BFGS-B", bounds=[tuple(b) for b in lim])
            if -res.fun > best:
                best_q, best = np.asarray(res.x), float(-res.fun)
        worst[i], where[i] = best, best_q
    return worst, where
