"""The hand path followed through the IK on one branch: :class:`CartesianTrajectory` samples it
(joint positions unwrapped along the path, exact joint rates from its task, :mod:`.task`)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..._checks import positive_number
from .._base import Trajectory, as_times
from .errors import PathError, _fmt
from .timing import _hand_peaks, _state


@dataclass(frozen=True, eq=False, repr=False)  # the summary of Trajectory.__repr__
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
        Near-singular passages (smallest singular value of the task Jacobian below ``WARN_SIGMA``
        of the reach, or a joint speed above ``WARN_SPEED_RATIO`` times the mean joint speed), in
        time order; empty when there are none. ``str(w)`` is a one-line message.
    task : PositionTask, PoseTask or PitchTask
        What the IK holds besides the hand position (:mod:`.task`): nothing (a 3-joint arm), the
        tool orientation (a 6-joint arm, ``task.orientation`` the :class:`Slerp`), or the tool's
        pitch (a 4-joint pitch arm, ``task.start``, ``task.end``).
    """

    robot: object = None
    path: object = None
    profile: object = None
    branch: str = None
    kind: str = "line"
    reference_t: np.ndarray = None
    reference_q: np.ndarray = None
    warnings: tuple = ()
    task: object = None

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
        st = _state(self.path, self.profile, t)
        return st.p, st.pd, st.pdd

    def sample_orientation(self, t):
        """Tool orientation, angular velocity and angular acceleration in the world frame, (N, 3, 3),
        (N, 3), (N, 3) (rad/s, rad/s^2) (or without N for a scalar t): the slerp from the start's
        orientation to the end's. A 6-joint arm's path only (a ValueError otherwise)."""
        from ...errors import InputError

        if getattr(self.task, "kind", None) != "pose":
            raise InputError("this path holds the tool point only: it has no orientation to sample")
        t, scalar = as_times(t)
        st = _state(self.path, self.profile, t)
        R = self.task.rotations(st)
        w, wd = self.task.angular(st)
        if scalar:
            return R[0], w[0], wd[0]
        return R, w, wd

    def sample_pitch(self, t):
        """The tool's pitch, its rate and acceleration, each (N,) (rad, rad/s, rad/s^2; floats for a
        scalar t): linear in the path parameter s from the start's pitch to the end's. A 4-joint
        pitch arm's path only (a ValueError otherwise)."""
        from ...errors import InputError

        if getattr(self.task, "kind", None) != "pitch":
            raise InputError("this path does not hold a tool pitch (a 4-joint pitch arm's paths do)")
        t, scalar = as_times(t)
        st = _state(self.path, self.profile, t)
        ph = self.task.pitches(st)
        phd, phdd = self.task.pitch_rates(st)
        if scalar:
            return float(ph[0]), float(phd[0]), float(phdd[0])
        return ph, phd, phdd

    def sample(self, t):
        t, scalar = as_times(t)
        st = _state(self.path, self.profile, t)
        q, ok = self.task.ik_branch(st, self.branch)
        if not np.all(ok):
            j = int(np.flatnonzero(~ok)[0])
            raise PathError(f"branch {self.branch} has no IK solution at t = {t[j]:.6g} s, "
                            f"p = {_fmt(st.p[j])}", t[j], st.p[j], "branch lost")
        q = self._unwrap(t, q)
        qd, qdd = self.task.rates(q, st)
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
        ``samples`` uniform samples and of both sides of every piece end of the time law (where a
        trapezoid's acceleration jumps, its peak can be a one-sided limit), refined by a bounded
        scalar search around it."""
        from scipy.optimize import minimize_scalar

        grid = np.linspace(0.0, self.duration, samples)
        b = self.profile.breakpoints
        t = np.union1d(grid, np.clip(np.concatenate([b, np.nextafter(b, -np.inf)]), 0.0, self.duration))
        vals = np.abs(self.sample(t)[order])
        best = vals.max(axis=0)
        when = t[vals.argmax(axis=0)]
        dt = grid[1] - grid[0]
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
        bounded scalar search, and at both sides of every piece end of s(t) (a trapezoid's peak is
        the one-sided limit where its acceleration jumps).
        """
        return _hand_peaks(self.profile, self.path.length, None if self.kind == "line" else self.path.radius)

