"""What chosen drives can do beyond the given cycle: the fastest uniform time scaling, the largest payload.

Both re-run the inverse dynamics on the changed cycle and re-check every drive on it; neither assumes
that feasibility is monotone in the duration or the mass (it need not be: faster motions can lower
an RMS dominated by gravity, a payload can balance a link). A grid fine enough to resolve 0.5 % in
duration (or the payload step) finds the first change of verdict, and bisection refines it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from .cycle import duty_cycle
from .drive import check_drive
from .transmission import check_screw

__all__ = ["FastestResult", "PayloadResult", "drives_feasible", "fastest_scaling", "max_payload", "with_added_mass"]


def _screw_ok(side, tr):
    """Whether a slider's screw (if ``tr`` is one) passes its own checks on the joint-side history ``side``."""
    return tr is None or tr.kind != "screw" or check_screw(side, tr).feasible


def drives_feasible(cycle, drives, safety=1.0):
    """Check each joint's drive (a :class:`DriveCheck` as chosen, or None to skip the joint) on ``cycle``,
    and a slider's screw (its critical speed, buckling, load rating: :func:`check_screw`).

    Returns (all feasible, list of the new checks); a joint whose screw fails has its check's ``feasible``
    False and the screw's reasons first among its ``failures``.
    """
    out = []
    for i, d in enumerate(drives):
        if d is None:
            out.append(None)
            continue
        c = check_drive(cycle.joint(i), d.motor, d.ratio, d.efficiency, d.gear_inertia, safety, gearbox=d.gearbox)
        tr = cycle.transmission(i)
        if tr is not None and tr.kind == "screw":
            sc = check_screw(cycle.joint_side(i), tr)
            if not sc.feasible:
                c = replace(c, feasible=False, failures=sc.failures + c.failures, failed=sc.failed + c.failed)
        out.append(c)
    return all(c is None or c.feasible for c in out), out


def _scaled(motions, k):
    return [(np.asarray(t) * k, q, np.asarray(qd) / k, np.asarray(qdd) / k**2) for t, q, qd, qdd in motions]


def _hist(motions):
    out = []
    for m in motions:
        if isinstance(m, tuple | list):
            out.append(tuple(m))
        else:
            out.append((m.t, m.q, m.qd, m.qdd))
    return out


@dataclass(frozen=True)
class FastestResult:
    """``factor`` k (durations times k; None when no scaling works), the motions' ``durations`` and the
    cycle's at k, the checks there, and at 1 % shorter (``shorter_checks``, which fail)."""

    factor: float | None
    durations: tuple
    cycle_duration: float | None
    checks: tuple
    shorter_checks: tuple
    reason: str = ""


class _Retimed:
    """The cycle played k times slower, without re-running the dynamics: with y = 1 / k the load
    torque of every sample is exactly ``c0 + c1 y + c2 y^2`` (gravity and Coulomb friction; viscous
    friction; M q'' + C q' q'), recovered from three inverse-dynamics runs (as in
    :func:`kinedyn.trajectory.torque_limit_factor`); holds keep their torque and length."""

    def __init__(self, robot, motions, dwell, names, transmissions=None):
        base = duty_cycle(robot, motions, dwell, names, transmissions)
        slow = [duty_cycle(robot, _scaled(motions, k), dwell, names) for k in (2.0, 4.0)]
        t1, th, tq = base.tau, slow[0].tau, slow[1].tau
        self.c2 = (8 * t1 - 24 * th + 16 * tq) / 3
        self.c1 = (4 * (t1 - tq) - 3.75 * self.c2) / 3
        self.c0 = t1 - self.c1 - self.c2
        moving = np.zeros(base.t.size, dtype=bool)
        for _, kind, a, b in base.parts:
            moving[a:b] = kind == "motion"
        self.moving = moving
        self.base = base

    def load(self, i, k):
        """Joint ``i``'s history at factor k: on its shaft for a slider with a transmission."""
        side = self.side(i, k)
        tr = self.base.transmission(i)  # a slider's screw or pinion: its shaft's history
        return side if tr is None else tr.shaft(side)

    def side(self, i, k):
        """Joint ``i``'s history at factor k at the joint itself (N for a slider)."""
        from .cycle import JointLoad

        b = self.base
        y = 1.0 / k
        sy = np.where(self.moving, y, 0.0)
        load = JointLoad(tau=self.c0[:, i] + sy * self.c1[:, i] + sy * sy * self.c2[:, i], qd=b.qd[:, i] * y,
                         qdd=b.qdd[:, i] * y * y, weights=np.where(self.moving, b.weights * k, b.weights),
                         hold=np.abs(b.hold_tau[:, i]), revolute=bool(b.revolute[i]),
                         load_inertia=None if b.load_inertia is None else float(b.load_inertia[i]))
        return load

    def checks(self, drives, k, safety):
        out = []
        for i, d in enumerate(drives):
            c = None if d is None else check_drive(self.load(i, k), d.motor, d.ratio, d.efficiency, d.gear_inertia,
                                                   safety, gearbox=d.gearbox)
            tr = self.base.transmission(i)
            if c is not None and tr is not None and tr.kind == "screw":
                sc = check_screw(self.side(i, k), tr)
                if not sc.feasible:
                    c = replace(c, feasible=False, failures=sc.failures + c.failures, failed=sc.failed + c.failed)
            out.append(c)
        return out

    def ok(self, drives, k, safety):
        from .drive import feasible, margins

        for i, d in enumerate(drives):
            if d is None:
                continue
            gmax = d.gearbox.max_torque if d.gearbox is not None else math.inf
            m = margins(self.load(i, k), [d.motor], np.array([[d.ratio]]), d.efficiency, d.gear_inertia, gmax)
            if not bool(feasible(m, safety)[0, 0]) or not _screw_ok(self.side(i, k), self.base.transmission(i)):
                return False
        return True


def fastest_scaling(robot, motions, drives, dwell=None, names=None, safety=1.0, k_min=0.02, k_max=100.0,
                    step=0.005, transmissions=None) -> FastestResult:
    """The shortest uniform time scaling of ``motions`` at which every drive stays feasible.

    Parameters
    ----------
    robot : Robot
    motions : sequence of (t, q, qd, qdd)
        The motions as sampled at their given durations; scaled by k they become
        (k t, q, qd / k, qdd / k^2). Dwell times are not scaled.
    drives : sequence of DriveCheck or None
        The chosen drive per joint (None: joint not checked).
    k_min, k_max : float
        The search range of the factor.
    transmissions : sequence (n,) of Transmission or None, optional
        The sliders' screws or pinions, as in :func:`kinedyn.sizing.duty_cycle`.
    step : float
        Relative grid step (0.005: 0.5 % in duration). The grid is walked up from ``k_min``: the
        first feasible grid factor, bisected against its infeasible neighbour below, is the answer.
    """
    motions = _hist(motions)
    base = [float(np.asarray(t)[-1] - np.asarray(t)[0]) for t, *_ in motions]
    model = _Retimed(robot, motions, dwell, names, transmissions)
    grid = np.exp(np.arange(math.log(k_min), math.log(k_max) + step / 2, step))
    lo = found = None
    for k in grid:
        if model.ok(drives, k, safety):
            found = k
            break
        lo = k
    if found is None:
        checks = model.checks(drives, k_max, safety)
        why = next((f"joint {i + 1}: {c.failures[0]}" for i, c in enumerate(checks) if c and not c.feasible), "")
        return FastestResult(None, (), None, tuple(checks), (), reason=f"no duration up to {k_max:g} x works: {why}")
    hi = found
    if lo is not None:
        for _ in range(60):
            if hi - lo <= 1e-9 * hi:
                break
            mid = 0.5 * (lo + hi)
            if model.ok(drives, mid, safety):
                hi = mid
            else:
                lo = mid
    checks = model.checks(drives, hi, safety)
    shorter = model.checks(drives, 0.99 * hi, safety)
    reason = "" if lo is not None else f"feasible even at the fastest factor searched, {k_min:g}"
    cycle = float(sum(hi * T for T in base) + (sum(dwell) if np.ndim(dwell) else (dwell or 0) * len(base)))
    return FastestResult(float(hi), tuple(hi * T for T in base), cycle, tuple(checks), tuple(shorter), reason=reason)


@dataclass(frozen=True)
class PayloadResult:
    """Per joint the largest payload (kg, a point mass at the tool point, besides the robot's own payload)
    its drive carries on the cycle, ``per_joint`` (inf: never the limit within the range searched; None:
    not even the grid's lightest mass); ``mass`` the smallest of them (None if a joint carries none);
    ``grid`` the masses checked and ``feasible`` (masses, joints) the verdicts."""

    mass: float
    per_joint: tuple
    grid: np.ndarray
    feasible: np.ndarray


def with_added_mass(robot, mass):
    """``robot`` carrying ``mass`` kg more: a point mass at the tool point, added to the payload the robot
    already carries (the two as one rigid body: masses summed, the centre of mass between them, the
    inertia about it by the parallel-axis theorem), or as the payload when it carries none."""
    mass = float(mass)
    if mass == 0:
        return robot
    P = robot.payload
    if P is None:
        return robot.with_payload(mass)
    total = P.mass + mass
    com = P.mass * np.asarray(P.com) / total  # the point mass sits at the tool frame's origin

    def shifted(m, d):  # a mass m at d from the centre of mass, as inertia about it
        return m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))

    inertia = np.asarray(P.inertia) + shifted(P.mass, P.com - com) + shifted(mass, -com)
    return robot.with_payload(total, com, 0.5 * (inertia + inertia.T))


def max_payload(robot, motions, drives, masses, dwell=None, names=None, safety=1.0,
                transmissions=None) -> PayloadResult:
    """The largest payload every drive carries on the cycle, joint by joint: a point mass at the tool
    point on top of the payload the robot already carries (:func:`with_added_mass`).

    ``masses`` (increasing, kg) is the grid checked; for each joint the answer is the last mass before
    its first failure on the grid, refined by bisection up to the failing grid mass (to 1e-6
    relative). ``transmissions``: the sliders' screws or pinions, as in :func:`kinedyn.sizing.duty_cycle`.
    """
    masses = np.asarray(masses, dtype=float)
    if masses.ndim != 1 or masses.size < 1 or np.any(np.diff(masses) <= 0) or masses[0] < 0:
        raise InputError("payload masses must increase from >= 0 kg")
    motions = _hist(motions)
    n = robot.dof

    def verdicts(m):
        r = with_added_mass(robot, m)
        _, checks = drives_feasible(duty_cycle(r, motions, dwell, names, transmissions), drives, safety)
        return np.array([True if c is None else c.feasible for c in checks])

    table = np.stack([verdicts(m) for m in masses])
    per = []
    for j in range(n):
        bad = np.flatnonzero(~table[:, j])
        if bad.size == 0:
            per.append(math.inf)
            continue
        b = int(bad[0])
        if b == 0:  # not even the lightest mass of the grid
            per.append(None)
            continue
        lo, hi = float(masses[b - 1]), float(masses[b])
        for _ in range(50):
            if hi - lo <= 1e-6 * max(hi, 1e-3):
                break
            mid = 0.5 * (lo + hi)
            if verdicts(mid)[j]:
                lo = mid
            else:
                hi = mid
        per.append(lo)
    known = [p for p in per if p is not None]
    mass = None if len(known) < len(per) else float(min(known))
    return PayloadResult(mass=mass, per_joint=tuple(per), grid=masses, feasible=table)
