"""Cartesian paths of the hand (straight lines, circular arcs) through the analytic IK.

The hand point follows ``p(s)``, ``s = s(t)`` a rest-to-rest time scaling from 0 to 1 (cubic,
quintic or trapezoidal). At every instant the joint positions come from the analytic IK on one
branch, unwrapped along the path (no 2 pi jumps); the velocities and accelerations are exact:

    J_v(q) qd = p'(s) s',    J_v(q) qdd = p''(s) s'^2 + p'(s) s'' - Jdot_v(q, qd) qd

with ``Jdot`` the analytic time derivative of the Jacobian (:func:`jacobian_dot`).

Before a path is returned it is checked on a fine grid: if it leaves the workspace, loses its
IK branch, or crosses a singularity, :class:`PathError` says when (bisected to ~1e-12 s) and
where. A path through, or so close to, the waist axis (joint 1's axis, where q1 is undetermined)
that q1 turns by more than half a radian between grid samples is refused the same way, naming
the axis and the closest approach.

A path that can be followed but passes near a singularity comes back with
``CartesianTrajectory.warnings``, one :class:`PathWarning` per passage, when on the check grid

* the smallest singular value of the translational Jacobian J_v drops below
  ``WARN_SIGMA = 1e-3`` times the arm's reach (``robot.reach``), or
* a joint speed exceeds ``WARN_SPEED_RATIO = 20`` times the path's mean joint speed (the mean
  over time of the norm of q', i.e. the length of the joint-space path over the duration).

Either means the joint rates are large compared with the hand's. Away from singularities a
joint's peak speed is a small multiple of the mean (1.5 for the cubic and trapezoidal profiles,
1.875 for the quintic); 20 times means the motion piles up in a short stretch. Near the waist
axis ``|q1'| = v / d`` for a hand speed v passing at a distance d, so a line of length L warns
from about d < L / 40; a 2 m line 1 cm from the axis in 1 s (cubic) has a peak q1' of 300 rad/s,
about 70 times the mean. The thresholds only flag; joint limits are for :func:`scale_to_limits`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InfeasibleError
from ..kinematics._input import joint_array, point_array
from ._base import Trajectory, as_duration, as_times

PROFILES = ("cubic", "quintic", "trapezoidal")
_CHECK_SAMPLES = 2001
WARN_SIGMA = 1e-3  # warn below this smallest singular value of J_v, as a fraction of the reach
WARN_SPEED_RATIO = 20.0  # warn when a joint speed exceeds this multiple of the mean joint speed


class PathError(InfeasibleError, ValueError):
    """A Cartesian path that cannot be followed: it leaves the workspace, the chosen IK branch
    or crosses a singularity. ``time`` (s), ``position`` (3,) and ``reason`` say where and why.

    ``reason`` is a short phrase: "leaves the workspace", "loses IK branch <label>", "crosses a
    singularity", "passes through the waist axis", "passes near the waist axis" (q1 would turn
    by more than 0.5 rad between check samples), "branch jump" or "leaves the joint limits" (no
    whole-turn shift of a joint's path fits inside its limits).
    """

    def __init__(self, message, time=None, position=None, reason=None):
        super().__init__(message)
        self.time = time
        self.position = None if position is None else np.asarray(position, dtype=float)
        self.reason = reason


@dataclass(frozen=True, eq=False)
class PathWarning:
    """A near-singular passage of a followable Cartesian path (see the module docstring).

    ``str(w)`` is the one-line message.

    Attributes
    ----------
    kind : str
        "line" or "arc".
    time : float
        s, where the smallest singular value of J_v is least within the passage.
    interval : tuple of float
        (first, last) check-grid instants of the passage, s: where either threshold is crossed.
    position : ndarray, shape (3,)
        Hand position then, m (world frame).
    sigma : float
        Smallest singular value of the translational Jacobian there, m (per rad).
    reach : float
        The arm's reach, m (``sigma / reach`` is compared with ``WARN_SIGMA``).
    joint : int
        The fastest joint in the passage, 1-based.
    speed : float
        Its peak |q'| in the passage, rad/s (m/s for a prismatic joint).
    ratio : float
        ``speed`` over the path's mean joint speed (0 if the arm does not move).
    axis_distance : float or None
        Distance of the hand from the waist axis (joint 1's axis) then, m; None if joint 1
        is prismatic.
    waist : bool
        The waist axis is the cause: the hand's distance from it is within twice ``sigma``
        (it can never be less than ``sigma``).
    revolute : bool
        Whether ``joint`` is revolute (for the unit).
    """

    kind: str
    time: float
    interval: tuple
    position: np.ndarray
    sigma: float
    reach: float
    joint: int
    speed: float
    ratio: float
    axis_distance: float | None
    waist: bool
    revolute: bool = True

    @property
    def message(self) -> str:
        unit = "rad/s" if self.revolute else "m/s"
        rate = (f"|q{self.joint}'| reaches {self.speed:.4g} {unit}, {self.ratio:.3g} x the path's "
                f"mean joint speed" if self.speed > 0 else "the arm is at rest there")
        span = f"near-singular for t in [{self.interval[0]:.6g}, {self.interval[1]:.6g}] s"
        if self.waist:
            return (f"the {self.kind} passes {self.axis_distance:.3g} m from the waist axis (joint "
                    f"1's axis, where q1 is undetermined) at t = {self.time:.6g} s, p = "
                    f"{_fmt(self.position)} ({span}): {rate}")
        return (f"the {self.kind} passes near a singularity at t = {self.time:.6g} s, p = "
                f"{_fmt(self.position)} ({span}): smallest singular value of the translational "
                f"Jacobian {self.sigma:.3g} m ({self.sigma / self.reach:.3g} of the reach); {rate}")

    def __str__(self) -> str:
        return self.message

    def scaled(self, k: float) -> PathWarning:
        """The same passage on the path played ``k`` times slower."""
        return dataclasses.replace(self, time=self.time * k, speed=self.speed / k,
                                   interval=(self.interval[0] * k, self.interval[1] * k))


# ------------------------------------------------------------------------------ Jacobian rate
def jacobian_dot(robot, q, qd) -> np.ndarray:
    """Time derivative of the geometric Jacobian along the motion (q, qd), analytic.

    For a revolute joint i with axis z_i through o_i and the tool point p:
    ``d/dt [z_i x (p - o_i); z_i] = [zd_i x (p - o_i) + z_i x (pd - od_i); zd_i]`` with
    ``zd_i = w_i x z_i``, ``w_i`` the angular velocity of the link carrying the axis; for a
    prismatic joint ``d/dt [z_i; 0] = [zd_i; 0]``.

    Parameters
    ----------
    q, qd : array_like, shape (..., n)
        Joint positions and velocities.

    Returns
    -------
    Jdot : ndarray, shape (..., 6, n)
        Rows [v; w] like :func:`kinedyn.kinematics.jacobian`, units of J per second.
    """
    from ..kinematics import fk_frames

    q = joint_array(robot, q)
    qd = joint_array(robot, qd, "qd")
    q, qd = np.broadcast_arrays(q, qd)
    n = robot.dof
    batch = q.shape[:-1]
    q2 = q.reshape(-1, n)
    qd2 = qd.reshape(-1, n)
    N = q2.shape[0]
    F = fk_frames(robot, q2)  # (N, n + 2, 4, 4): base, joint frames, tool
    # joint i moves about the z axis of frame i + 1 (modified DH) or frame i (standard DH)
    k = np.arange(n) + (1 if robot.convention == "mdh" else 0)
    Fk = F[:, k]  # (N, n, 4, 4)
    z = np.moveaxis(Fk[..., :3, 2], 0, -1)  # (n, 3, N)
    o = np.moveaxis(Fk[..., :3, 3], 0, -1)
    p = F[:, -1, :3, 3].T
    rev = robot.revolute

    def point_velocity(x, upto):
        v = np.zeros((3, N))
        for j in range(upto):
            col = np.cross(z[j], x - o[j], axis=0) if rev[j] else z[j]
            v += col * qd2[:, j]
        return v

    pdot = point_velocity(p, n)
    out = np.zeros((N, 6, n))
    w = np.zeros((3, N))
    for i in range(n):
        zd = np.cross(w, z[i], axis=0)
        if rev[i]:
            od = point_velocity(o[i], i)
            lin = np.cross(zd, p - o[i], axis=0) + np.cross(z[i], pdot - od, axis=0)
            out[:, :3, i] = lin.T
            out[:, 3:, i] = zd.T
            w = w + z[i] * qd2[:, i]
        else:
            out[:, :3, i] = zd.T
    return out.reshape(batch + (6, n))


# ------------------------------------------------------------------------------------- paths
@dataclass(frozen=True, eq=False)
class LinePath:
    """``p(s) = start + s (end - start)``, 0 <= s <= 1."""

    start: np.ndarray
    end: np.ndarray

    def __call__(self, s):
        d = self.end - self.start
        s = s[:, None]
        return self.start + s * d, np.broadcast_to(d, s.shape[:1] + (3,)), np.zeros(s.shape[:1] + (3,))

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))


@dataclass(frozen=True, eq=False)
class ArcPath:
    """``p(s) = center + radius (cos phi e1 + sin phi e2)``, ``phi = start_angle + sweep s``.

    ``e1, e2`` span the plane normal to ``normal`` with ``e1 x e2 = normal`` (so positive sweep
    turns counterclockwise seen from the tip of ``normal``).
    """

    center: np.ndarray
    radius: float
    e1: np.ndarray
    e2: np.ndarray
    start_angle: float
    sweep: float

    @property
    def normal(self) -> np.ndarray:
        return np.cross(self.e1, self.e2)

    def __call__(self, s):
        phi = (self.start_angle + self.sweep * s)[:, None]
        c, sn = np.cos(phi), np.sin(phi)
        r, S = self.radius, self.sweep
        p = self.center + r * (c * self.e1 + sn * self.e2)
        dp = r * S * (-sn * self.e1 + c * self.e2)
        ddp = -r * S**2 * (c * self.e1 + sn * self.e2)
        return p, dp, ddp

    @property
    def length(self) -> float:
        return abs(self.radius * self.sweep)


def plane_basis(normal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit normal and an in-plane basis (e1, e2): e1 is the world x axis projected onto the
    plane (the world y axis when the normal is along x), e2 = normal x e1."""
    nrm = point_array(normal, "normal").reshape(3)
    size = np.linalg.norm(nrm)
    if size == 0:
        raise ValueError("normal must be a non-zero vector, got (0, 0, 0)")
    nrm = nrm / size
    ref = np.array([1.0, 0.0, 0.0]) if abs(nrm[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = ref - ref.dot(nrm) * nrm
    e1 /= np.linalg.norm(e1)
    return nrm, e1, np.cross(nrm, e1)


# ------------------------------------------------------------------------------- trajectory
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
        k = as_duration(factor, "factor")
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


def _cross(a, b):
    """Cross product of (3, N) arrays (much faster than np.cross for this layout)."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _solve3(c, b):
    """Solve [c0 c1 c2] x = b for (3, N) columns c[k] and right-hand sides b (3, N)."""
    r0, r1, r2 = _cross(c[1], c[2]), _cross(c[2], c[0]), _cross(c[0], c[1])
    det = np.einsum("in,in->n", c[0], r0)
    return np.stack([np.einsum("in,in->n", r, b) for r in (r0, r1, r2)]) / det


_RATE_CHUNK = 8192  # samples per pass: the (3, chunk) temporaries stay in cache (twice as fast as one pass)


def joint_rates(robot, q, pd, pdd):
    """Joint velocities and accelerations (N, 3) that give the hand velocity and acceleration
    pd, pdd (N, 3): ``J_v qd = pd`` and ``J_v qdd = pdd - Jdot_v qd`` (3-joint arm), with
    ``Jdot_v qd`` analytic (see :func:`jacobian_dot`)."""
    N = q.shape[0]
    if N <= _RATE_CHUNK:
        return _joint_rates(robot, q, pd, pdd)
    qd, qdd = np.empty((N, robot.dof)), np.empty((N, robot.dof))
    for s in range(0, N, _RATE_CHUNK):
        e = s + _RATE_CHUNK
        qd[s:e], qdd[s:e] = _joint_rates(robot, q[s:e], pd[s:e], pdd[s:e])
    return qd, qdd


def _joint_rates(robot, q, pd, pdd):
    from ..kinematics import fk_frames

    n = robot.dof
    F = fk_frames(robot, q)
    k = np.arange(n) + (1 if robot.convention == "mdh" else 0)
    Fk = F[:, k]
    z = np.moveaxis(Fk[..., :3, 2], 0, -1)  # (n, 3, N)
    o = np.moveaxis(Fk[..., :3, 3], 0, -1)
    p = F[:, -1, :3, 3].T
    rev = robot.revolute
    cols = [(_cross(z[i], p - o[i]) if rev[i] else z[i]) for i in range(n)]
    qd = _solve3(cols, pd.T)  # (3, N)
    pdot = sum(cols[i] * qd[i] for i in range(n))
    acc = pdd.T.copy()
    w = np.zeros_like(p)
    for i in range(n):
        zd = _cross(w, z[i])
        if rev[i]:
            od = np.zeros_like(p)
            for j in range(i):
                od += (_cross(z[j], o[i] - o[j]) if rev[j] else z[j]) * qd[j]
            acc -= (_cross(zd, p - o[i]) + _cross(z[i], pdot - od)) * qd[i]
            w = w + z[i] * qd[i]
        else:
            acc -= zd * qd[i]
    qdd = _solve3(cols, acc)
    return qd.T, qdd.T


def _fmt(p) -> str:
    return "(" + ", ".join(f"{x:.6g}" for x in p) + ")"


def _ik_branch(robot, p, branch):
    from ..kinematics import ik

    sol = ik(robot, p)
    q, ok = sol.branch(branch)
    return np.array(q, dtype=float), np.asarray(ok, dtype=bool) & np.all(np.isfinite(q), axis=-1)


def _labels(robot, p0):
    from ..kinematics import ik

    return list(ik(robot, p0).branches)


def _profile(kind: str, duration: float):
    from .polynomial import cubic, quintic
    from .trapezoidal import trapezoidal

    if kind not in PROFILES:
        raise ValueError(f"profile must be one of {PROFILES}, got {kind!r}")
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
    return speed, max(float(a[k]), -float(res.fun))


def hand_limited_duration(length, profile="cubic", speed=None, acceleration=None, radius=None) -> float:
    """The shortest duration (s) of a hand path of ``length`` m (a line, or an arc of ``radius`` m)
    timed by ``profile`` whose peak hand speed is at most ``speed`` (m/s) and peak acceleration
    magnitude at most ``acceleration`` (m/s^2); the binding limit is met exactly.

    Known before any IK (the hand's motion depends only on the path and its time law), so a path
    can be built at this duration directly: ``cartesian_line(robot, a, b, hand_limited_duration(
    norm(b - a), speed=0.5))``.
    """
    from .._checks import positive_number

    if speed is None and acceleration is None:
        raise ValueError("give speed and/or acceleration")
    length = float(length)
    if not (math.isfinite(length) and length >= 0):
        raise ValueError(f"length must be a finite distance >= 0 m, got {length!r}")
    if length == 0:
        raise ValueError("the hand does not move (a path of length 0): no duration can meet a hand limit")
    v1, a1 = _hand_peaks(_profile(profile, 1.0), length, radius)
    k = 0.0
    if speed is not None:
        k = max(k, v1 / positive_number(speed, "speed", "a hand speed > 0 m/s"))
    if acceleration is not None:
        k = max(k, math.sqrt(a1 / positive_number(acceleration, "acceleration", "a hand acceleration > 0 m/s^2")))
    return k


def _follow(robot, path, duration, profile, branch, kind, samples=_CHECK_SAMPLES):
    """Build and check a Cartesian trajectory (see module docstring)."""
    if robot.dof != 3:
        raise ValueError(f"Cartesian hand paths need a 3-joint position arm, got {robot.dof} joints")
    prof = _profile(profile, duration)
    T = prof.duration
    t = np.linspace(0.0, T, int(samples))
    p, pd, pdd = _path_of(path, prof, t)
    labels = _labels(robot, p[0])
    if branch is None:
        candidates = labels
    elif isinstance(branch, str):
        if branch not in labels:
            raise ValueError(f"branch must be one of {labels}, got {branch!r}")
        candidates = [branch]
    else:
        from ..kinematics import ik

        q_ref = joint_array(robot, branch, "branch")
        sol = ik(robot, p[0])
        qs, valid = np.asarray(sol.q), np.asarray(sol.valid)
        if not valid.any():
            candidates = labels[:1]
        else:
            dist = np.linalg.norm(_wrapdiff(robot, qs - q_ref), axis=-1)
            dist[~valid] = np.inf
            candidates = [labels[int(np.argmin(dist))]]
    errors = []
    for lab in candidates:
        try:
            return _check(robot, path, prof, lab, kind, t, p)
        except PathError as exc:
            errors.append(exc)
    if len(errors) == 1:
        raise errors[0]
    e0 = errors[0]
    if all(e.reason == e0.reason and e.time is not None and e0.time is not None
           and abs(e.time - e0.time) <= 1e-9 * max(1.0, T) for e in errors):
        raise PathError(f"{e0} (on every IK branch)", e0.time, e0.position, e0.reason)
    last = max(errors, key=lambda e: e.time if e.time is not None else -1.0)
    raise PathError("no IK branch can follow the whole path: "
                    + "; ".join(f"{lab}: {e}" for lab, e in zip(candidates, errors, strict=True)),
                    last.time, last.position, last.reason)


def _path_of(path, prof, t):
    s, sd, sdd = prof.sample(t)
    s, sd, sdd = s[:, 0], sd[:, 0:1], sdd[:, 0:1]
    p, dp, ddp = path(s)
    return p, dp * sd, ddp * sd**2 + dp * sdd


def _wrapdiff(robot, dq):
    dq = np.array(dq, dtype=float)
    rev = robot.revolute
    dq[..., rev] = np.remainder(dq[..., rev] + np.pi, 2 * np.pi) - np.pi
    return dq


def _check(robot, path, prof, label, kind, t, p):
    """Follow ``label`` on the grid t; PathError at the first time the path cannot be followed."""
    from ..kinematics import jacobian

    T = prof.duration
    q, ok = _ik_branch(robot, p, label)
    reach = max(robot.reach, 1e-12) if hasattr(robot, "reach") else 1.0
    axis = _waist_axis(robot)

    def fail_at(pred_bad, j, what, waist=False):
        # bisect the first bad time between t[j-1] (good) and t[j] (bad)
        if j == 0:
            tb = 0.0
        else:
            lo, hi = t[j - 1], t[j]
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if mid in (lo, hi):
                    break
                if pred_bad(mid):
                    hi = mid
                else:
                    lo = mid
            tb = hi
        pb = _path_of(path, prof, np.array([tb]))[0][0]
        if waist and axis is not None:
            d = float(_axis_distance(pb[None], axis)[0])
            if d <= 1e-6 * reach:  # the singular point is on the waist axis
                raise _waist_error(kind, d, tb, T, pb, reach)
        raise PathError(f"the {kind} {what} at t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(pb)}",
                        tb, pb, what)

    if not ok.all():
        j = int(np.flatnonzero(~ok)[0])
        reach = _reachable(robot, p[j:j + 1])[0]
        what = "leaves the workspace" if not reach else f"loses IK branch {label}"

        def bad(x):
            pp = _path_of(path, prof, np.array([x]))[0]
            return not _ik_branch(robot, pp, label)[1][0]

        fail_at(bad, j, what)
    # unwrap along the path: the reference for sampling at any t
    rev = robot.revolute
    qu = q.copy()
    qu[:, rev] = np.unwrap(q[:, rev], axis=0)
    # singularities: det J_v changes sign, or sigma_min tiny
    Jv = jacobian(robot, qu)[:, :3, :]
    det = np.linalg.det(Jv)
    scale = reach
    sigma = np.linalg.svd(Jv, compute_uv=False)[:, -1]
    tiny = sigma < 1e-7 * scale
    flips = np.flatnonzero(np.sign(det[1:]) * np.sign(det[:-1]) < 0) + 1
    first_tiny = int(np.flatnonzero(tiny)[0]) if tiny.any() else len(t)
    first_flip = int(flips[0]) if flips.size else len(t)
    if min(first_tiny, first_flip) < len(t):
        # a sign change of det J_v is bisected to the crossing itself; a touch without one
        # to where sigma_min becomes tiny
        flip = first_flip <= first_tiny + 1
        j = first_flip if flip else first_tiny
        d0 = det[j - 1] if j > 0 else det[0]

        after = np.flatnonzero(~tiny[j:])
        k = j + int(after[0]) if (not flip and after.size and j > 0) else None

        def crossed(x):
            pp = _path_of(path, prof, np.array([x]))[0]
            qq, okk = _ik_branch(robot, pp, label)
            if not okk[0]:
                return True
            if k is not None:  # through the singular region: which side's solution is it on?
                d_before = np.linalg.norm(_wrapdiff(robot, qq[0] - q[j - 1]))
                d_after = np.linalg.norm(_wrapdiff(robot, qq[0] - q[k]))
                return bool(d_after < d_before)
            J = jacobian(robot, qq)[:, :3, :]
            if flip:
                return bool(np.sign(np.linalg.det(J)[0]) != np.sign(d0))
            return bool(np.linalg.svd(J, compute_uv=False)[0, -1] < 1e-7 * scale)

        if k is not None:
            t = np.concatenate([t[:j], t[k:]])  # fail_at bisects over [t[j-1], t[k]]
        fail_at(crossed, j, "crosses a singularity", waist=True)
    # a jump between neighbouring samples is a branch switch the labels did not show
    steps = np.abs(np.diff(qu, axis=0))
    if steps.size:
        typical = np.median(steps, axis=0) + 1e-12
        jump = np.flatnonzero(np.any(steps > np.maximum(0.5, 50 * typical), axis=1))
        if jump.size:
            j = int(jump[0]) + 1
            if axis is not None and steps[j - 1, 0] > 0.5:
                # q1 turning fast: the hand passing close by the waist axis?
                tb, pb, d = _closest_to_axis(path, prof, axis, t[j - 1], t[j])
                if d <= max(1e-2 * reach, float(np.linalg.norm(p[j] - p[j - 1]))):
                    raise _waist_error(kind, d, tb, T, pb, reach, float(steps[j - 1, 0]))
            pb = p[j]
            raise PathError(f"the {kind} jumps between IK solutions near t = {t[j]:.6g} s, at "
                            f"p = {_fmt(pb)}", float(t[j]), pb, "branch jump")
    qu = _within_limits(robot, kind, label, t, p, qu)
    warns = _passages(robot, path, prof, kind, label, t, qu, Jv, sigma, axis, reach)
    return CartesianTrajectory(duration=T, robot=robot, path=path, profile=prof, branch=label,
                               kind=kind, reference_t=t, reference_q=qu, warnings=warns)


def _within_limits(robot, kind, label, t, p, qu):
    """The unwrapped joint path moved by whole turns (per joint) into the joint limits, or a
    PathError at the first sample that no such turn can bring inside."""
    lim = np.asarray(robot.joint_limits, dtype=float)
    if np.all(np.isinf(lim)):
        return qu
    slack = 1e-12 * np.maximum(1.0, np.where(np.isfinite(lim), np.abs(lim), 0.0))
    lo, hi = lim[:, 0] - slack[:, 0], lim[:, 1] + slack[:, 1]
    out = qu.copy()
    for j in range(robot.dof):
        if np.isinf(lim[j]).all():
            continue
        shifts = [0.0]
        if robot.revolute[j]:  # the whole turns that could bring the path's range inside
            k0 = math.floor((lo[j] - qu[:, j].max()) / (2 * math.pi))
            k1 = math.ceil((hi[j] - qu[:, j].min()) / (2 * math.pi))
            shifts = sorted((2 * math.pi * k for k in range(k0, k1 + 1)), key=abs)
        for sh in shifts:
            if np.all((qu[:, j] + sh >= lo[j]) & (qu[:, j] + sh <= hi[j])):
                out[:, j] = qu[:, j] + sh
                break
        else:
            x = qu[:, j] + (shifts[0] if shifts else 0.0)
            bad = int(np.flatnonzero((x < lo[j]) | (x > hi[j]))[0])
            raise PathError(f"the {kind} leaves joint {j + 1}'s limits [{lim[j, 0]:.6g}, {lim[j, 1]:.6g}] on "
                            f"branch {label} at t = {t[bad]:.6g} s, at p = {_fmt(p[bad])} (q{j + 1} = "
                            f"{x[bad]:.6g})", float(t[bad]), p[bad], "leaves the joint limits")
    return out


def _waist_axis(robot):
    """Joint 1's axis as (point, unit direction), each (3,), in the world frame; None if
    joint 1 is prismatic. It does not move with q."""
    if not robot.revolute[0]:
        return None
    from ..kinematics import fk_frames

    F = fk_frames(robot, np.zeros(robot.dof))
    Fk = F[1 if robot.convention == "mdh" else 0]
    return Fk[:3, 3].copy(), Fk[:3, 2].copy()


def _axis_distance(p, axis):
    """Distances (N,) of the points p (N, 3) from the line ``axis = (point, unit direction)``."""
    o, z = axis
    r = p - o
    return np.linalg.norm(r - np.outer(r @ z, z), axis=1)


def _closest_to_axis(path, prof, axis, lo, hi):
    """Time, hand position and distance of the hand's closest approach to the axis in [lo, hi]."""
    from scipy.optimize import minimize_scalar

    def dist(x):
        return float(_axis_distance(_path_of(path, prof, np.array([x]))[0], axis)[0])

    res = minimize_scalar(dist, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    cands = [(dist(x), x) for x in (lo, hi)] + [(float(res.fun), float(res.x))]
    d, tb = min(cands)
    return tb, _path_of(path, prof, np.array([tb]))[0][0], d


def _waist_error(kind, d, tb, T, pb, reach, turn=None):
    through = d <= 1e-9 * reach
    where = "passes through the waist axis" if through else f"passes {d:.3g} m from the waist axis"
    how = "" if turn is None else f", so q1 turns by {turn:.3g} rad between check samples"
    return PathError(f"the {kind} {where} (joint 1's axis), a singularity where q1 is undetermined"
                     f"{how}: closest at t = {tb:.10g} s of {T:.6g} s, at p = {_fmt(pb)}; plan "
                     f"the path further from the axis", tb, pb,
                     "passes through the waist axis" if through else "passes near the waist axis")


def _passages(robot, path, prof, kind, label, t, q, Jv, sigma, axis, reach):
    """The near-singular passages of a followable path on the check grid, as PathWarnings."""
    _, pd, pdd = _path_of(path, prof, t)
    qd, _ = joint_rates(robot, q, pd, pdd)
    speed = np.abs(qd)
    mean = float(np.mean(np.linalg.norm(qd, axis=1)))
    low = sigma < WARN_SIGMA * reach
    fast = speed.max(axis=1) > WARN_SPEED_RATIO * mean if mean > 0 else np.zeros(len(t), bool)
    flag = low | fast
    if not flag.any():
        return ()
    from scipy.optimize import minimize_scalar

    from ..kinematics import jacobian

    edges = np.diff(np.concatenate([[0], flag.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)  # runs [a, b)
    out = []
    for a, b in zip(starts, stops, strict=True):
        i0 = a + int(np.argmin(sigma[a:b]))
        lo, hi = t[max(i0 - 1, 0)], t[min(i0 + 1, len(t) - 1)]

        def sig(x):
            qq, okk = _ik_branch(robot, _path_of(path, prof, np.array([x]))[0], label)
            if not okk[0]:
                return np.inf
            return float(np.linalg.svd(jacobian(robot, qq)[:, :3, :], compute_uv=False)[0, -1])

        res = minimize_scalar(sig, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        tb, sb = (float(res.x), float(res.fun)) if res.fun < sigma[i0] else (float(t[i0]), float(sigma[i0]))
        pp, pdx, pddx = _path_of(path, prof, np.array([tb]))
        qq, _ = _ik_branch(robot, pp, label)
        qdb = np.abs(joint_rates(robot, qq, pdx, pddx)[0][0])
        peak = np.maximum(speed[a:b].max(axis=0), qdb)
        jj = int(np.argmax(peak))
        dax = None if axis is None else float(_axis_distance(pp, axis)[0])
        out.append(PathWarning(kind=kind, time=tb, interval=(float(t[a]), float(t[b - 1])),
                               position=pp[0], sigma=sb, reach=reach,
                               joint=jj + 1, speed=float(peak[jj]),
                               ratio=float(peak[jj] / mean) if mean > 0 else 0.0,
                               axis_distance=dax, waist=dax is not None and dax <= 2 * sb,
                               revolute=bool(robot.revolute[jj])))
    return tuple(out)


def _reachable(robot, p):
    from ..kinematics import ik

    return np.asarray(ik(robot, p).reachable, dtype=bool).reshape(-1)


def cartesian_line(robot, start, end, duration, profile="quintic", branch=None) -> CartesianTrajectory:
    """The hand on a straight line from ``start`` to ``end``.

    Parameters
    ----------
    robot : Robot
        A 3-joint arm the analytic IK solves (position only).
    start, end : array_like, shape (3,)
        Hand positions in the world frame, m.
    duration : float
        s, > 0.
    profile : {"cubic", "quintic", "trapezoidal"}
        Rest-to-rest time scaling s(t) along the line.
    branch : str or array_like (n,), optional
        IK branch label to keep (see ``ik(...).branches``), or joint values whose nearest IK
        solution at ``start`` picks the branch. None: the first branch, in the IK's order,
        that can follow the whole line.

    Returns
    -------
    CartesianTrajectory

    Raises
    ------
    PathError (a ValueError)
        The line leaves the workspace, loses the branch or crosses a singularity; ``.time``,
        ``.position`` say where. An unreachable end point fails at t = 0 or t = duration.
    """
    a = point_array(start, "start").reshape(-1)
    b = point_array(end, "end").reshape(-1)
    if a.shape != (3,) or b.shape != (3,):
        raise ValueError(f"start and end must be single points (3,), got {a.shape} and {b.shape}")
    return _follow(robot, LinePath(a, b), duration, profile, branch, "line")


def cartesian_arc(robot, center, radius, normal, duration, start_angle=0.0, sweep=2 * math.pi,
                  profile="quintic", branch=None) -> CartesianTrajectory:
    """The hand on a circular arc (a full circle by default).

    ``p = center + radius (cos phi e1 + sin phi e2)``, ``phi = start_angle + sweep s(t)``, with
    e1 the world x axis projected onto the plane (world y if ``normal`` is along x) and
    ``e2 = normal x e1`` (see :func:`plane_basis`).

    Parameters
    ----------
    center : array_like, shape (3,)
        m.
    radius : float
        m, > 0.
    normal : array_like, shape (3,)
        Plane normal (any length); positive sweep turns counterclockwise about it.
    duration : float
        s.
    start_angle, sweep : float
        rad. ``sweep`` must be non-zero.
    profile, branch : see :func:`cartesian_line`.
    """
    c = point_array(center, "center").reshape(-1)
    r = float(radius)
    if not math.isfinite(r) or r <= 0:
        raise ValueError(f"radius must be a finite length > 0 m, got {radius}")
    for name, v in (("start_angle", start_angle), ("sweep", sweep)):
        if not math.isfinite(float(v)):
            raise ValueError(f"{name} must be finite, got {v}")
    if float(sweep) == 0:
        raise ValueError("sweep must be non-zero, got 0")
    _, e1, e2 = plane_basis(normal)
    path = ArcPath(c, r, e1, e2, float(start_angle), float(sweep))
    return _follow(robot, path, duration, profile, branch, "arc")


def circle_through(p0, p1, p2) -> ArcPath:
    """The arc from p0 through p1 to p2 (each (3,)), m; ValueError if they are collinear."""
    a, b, c = (point_array(x, name).reshape(3) for x, name in ((p0, "p0"), (p1, "p1"), (p2, "p2")))
    u, v = b - a, c - a
    w = np.cross(u, v)
    ww = w.dot(w)
    if ww <= 1e-24 * max(u.dot(u) * v.dot(v), 1e-300):
        raise ValueError("the three points are collinear (or coincide): no circle passes through them")
    center = a + (np.cross(w, u) * v.dot(v) + np.cross(v, w) * u.dot(u)) / (2 * ww)
    nrm = w / np.sqrt(ww)
    e1 = a - center
    r = float(np.linalg.norm(e1))
    e1 /= r
    e2 = np.cross(nrm, e1)
    d = c - center
    sweep = math.atan2(d.dot(e2), d.dot(e1)) % (2 * math.pi)
    return ArcPath(center, r, e1, e2, 0.0, sweep)


def cartesian_arc_through(robot, start, via, end, duration, profile="quintic",
                          branch=None) -> CartesianTrajectory:
    """The hand on the circular arc from ``start`` through ``via`` to ``end`` (each (3,), m).

    See :func:`cartesian_arc` for the other arguments and the errors.
    """
    return _follow(robot, circle_through(start, via, end), duration, profile, branch, "arc")
