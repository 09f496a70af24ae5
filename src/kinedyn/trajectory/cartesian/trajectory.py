"""The hand path followed through the IK on one branch: :class:`CartesianTrajectory` samples it
(joint positions unwrapped along the path, exact joint rates)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..._checks import positive_number
from ...kinematics.differential import joint_rates
from .._base import Trajectory, as_times
from .errors import PathError, _fmt
from .timing import _hand_peaks


@dataclass(frozen=True, eq=False)
class CartesianTrajectory(Trajectory):
    """A hand path followed through the IK on one branch.

    Attributes
    ----------
    duration : float
        s.
    robot : Robot
    path : LinePath or ArcPath
        The hand position as a function of the path parameter s in [0, 1].
    profile : PolynomialTrajectory or TrapezoidalTrajectory
        The one-joint time scaling s(t), rest to rest from 0 to 1.
    branch : str
        IK branch label kept along the whole path.
    kind : str
        "line" or "arc".
    warnings : tuple of PathWarning
        Near-singular passages (smallest singular value of J_v below ``WARN_SIGMA`` of the
        reach, or a joint speed above ``WARN_SPEED_RATIO`` times the mean joint speed), in time
        order; empty when there are none. ``str(w)`` is a one-line message.
    """

    robot: object = None
    path: object = None
    profile: object = None
    branch: str = None
    kind: str = "line"
    reference_t: np.ndarray = None
    reference_q: np.ndarray = None
    warnings: tuple = ()

    @property
    def n(self) -> int:
        return self.robot.dof

    def sample_path(self, t):
        """Hand position, velocity and acceleration in the world frame, each (N, 3) (m, m/s,
        m/s^2) (or (3,) for a scalar t)."""
        t, scalar = as_times(t)
        p, pd, pdd = self._path(t)
        if scalar:
            return p[0], pd[0], pdd[0]
        return p, pd, pdd

    def _path(self, t):
        s, sd, sdd = self.profile.sample(t)
        s, sd, sdd = s[:, 0], sd[:, 0:1], sdd[:, 0:1]
        p, dp, ddp = self.path(s)
        return p, dp * sd, ddp * sd**2 + dp * sdd

    def sample(self, t):
        t, scalar = as_times(t)
        p, pd, pdd = self._path(t)
        q, ok = _ik_branch(self.robot, p, self.branch)
        if not np.all(ok):
            j = int(np.flatnonzero(~ok)[0])
            raise PathError(f"branch {self.branch} has no IK solution at t = {t[j]:.6g} s, "
                            f"p = {_fmt(p[j])}", t[j], p[j], "branch lost")
        q = self._unwrap(t, q)
        qd, qdd = joint_rates(self.robot, q, pd, pdd)
        if scalar:
            return q[0], qd[0], qdd[0]
        return q, qd, qdd

    def _unwrap(self, t, q):
        rev = self.robot.revolute
        if not rev.any():
            return q
        tc = np.clip(t, 0.0, self.duration)
        for i in np.flatnonzero(rev):
            ref = np.interp(tc, self.reference_t, self.reference_q[:, i])
            q[:, i] += 2 * np.pi * np.round((ref - q[:, i]) / (2 * np.pi))
        return q

    def scaled(self, factor: float) -> CartesianTrajectory:
        k = positive_number(factor, "factor")
        return dataclasses.replace(self, duration=self.duration * k, profile=self.profile.scaled(k),
                                   reference_t=self.reference_t * k,
                                   warnings=tuple(w.scaled(k) for w in self.warnings))

    def peaks(self, order: int = 1, samples: int = 4001) -> tuple[np.ndarray, np.ndarray]:
        """Peak |d^order q / dt^order| per joint (n,) and when (n,), s: the largest of
        ``samples`` uniform samples, refined by a bounded scalar search around it."""
        from scipy.optimize import minimize_scalar

        t = np.linspace(0.0, self.duration, samples)
        vals = np.abs(self.sample(t)[order])
        best = vals.max(axis=0)
        when = t[vals.argmax(axis=0)]
        dt = t[1] - t[0]
        for i in range(self.n):
            lo, hi = max(0.0, when[i] - dt), min(self.duration, when[i] + dt)
            res = minimize_scalar(lambda x, i=i: -abs(self.sample(x)[order][i]), bounds=(lo, hi),
                                  method="bounded", options={"xatol": 1e-12})
            if -res.fun > best[i]:
                best[i], when[i] = -res.fun, res.x
        return best, when

    def peak_velocity(self) -> np.ndarray:
        return self.peaks(1)[0]

    def peak_acceleration(self) -> np.ndarray:
        return self.peaks(2)[0]

    def hand_peaks(self) -> tuple[float, float]:
        """Peak hand speed (m/s) and peak hand acceleration magnitude (m/s^2) along the path.

        The speed is ``length * s'``, its peak exact from the time scaling's polynomial pieces.
        So is the acceleration of a line (``length * |s''|``); on an arc it also has the normal
        part ``(length s')^2 / radius``, and its peak is found on 4001 samples, refined by a
        bounded scalar search.
        """
        return _hand_peaks(self.profile, self.path.length, None if self.kind == "line" else self.path.radius)


def _ik_branch(robot, p, branch):
    from ...kinematics import ik

    sol = ik(robot, p)
    q, ok = sol.branch(branch)
    return np.array(q, dtype=float), np.asarray(ok, dtype=bool) & np.all(np.isfinite(q), axis=-1)
