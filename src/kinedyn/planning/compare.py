"""A motion beside its alternatives: the same motion on every IK branch, with every time profile, and
the torque that holds its end poses. These are the numbers of the report's engineering read-out
(docs/sizing.md, "The engineering read-out"); the words are the report's.

Every alternative is planned by the one planner (:func:`~kinedyn.planning.plan_motion` with another
branch, :func:`~kinedyn.planning.plan` with another profile), sampled on the study's time step and
run through inverse dynamics (:func:`kinedyn.dynamics.rnea`), exactly as the motion itself is:

- :func:`compare_branches`: a motion whose hand points are solved by IK (a joint motion between hand
  positions, via points given as hand positions, a line, a circle), on each closed-form branch that
  reaches all of them: peak and RMS torque per joint, and where the elbow goes;
- :func:`compare_profiles`: a single joint-space segment (``kind = "joint"``) as a cubic, a quintic and
  a trapezoid of the same duration between the same joint values: peak and RMS torque, peak jerk and
  the jumps in acceleration that make a profile's jerk unbounded;
- :func:`holding_torque` and :func:`compare_holding`: the gravity torque g(q) that holds the arm still
  at the motion's start and end, beside the motion's RMS torque.

:func:`compare_motion` does the three for one study motion. The robot needs mass properties
(``Robot.has_inertia``); the functions raise :class:`~kinedyn.planning.PlanError` otherwise.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .joint_space import plan
from .motion import PROFILES, PlanError
from .study import Motion, StudyError, motion_branch_labels, plan_motion

__all__ = ["BranchComparison", "BranchRun", "Holding", "MotionComparison", "ProfileComparison", "ProfileRun",
           "acceleration_jumps", "compare_branches", "compare_holding", "compare_motion", "compare_profiles",
           "elbow_height", "holding_torque", "peak_jerk"]

#: The joint whose axis is the elbow on the waist-shoulder-elbow family (1-based), the one arms with
#: branch labels have.
ELBOW_JOINT = 3


# ----------------------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False)
class BranchRun:
    """One branch of a motion: its torques and where its elbow goes.

    Attributes
    ----------
    branch : str
        The canonical label (``front-down``, ...).
    peak_torque, peak_time : ndarray, shape (n,)
        Largest |tau| per joint over the samples (N m; N for a prismatic joint), and when (s).
    rms_torque : ndarray, shape (n,)
        Time-weighted RMS of tau per joint over the motion.
    elbow_z : ndarray, shape (2,)
        Lowest and highest height (world z, m) of the elbow joint's origin over the motion.
    q0, qf : ndarray, shape (n,)
        The joint values at the start and end on this branch.
    """

    branch: str
    peak_torque: np.ndarray
    peak_time: np.ndarray
    rms_torque: np.ndarray
    elbow_z: np.ndarray
    q0: np.ndarray
    qf: np.ndarray


@dataclass(frozen=True, eq=False)
class BranchComparison:
    """A motion on every branch that reaches all its hand points.

    Attributes
    ----------
    motion : str
        The motion's name.
    branch : str
        The branch the motion itself takes.
    runs : tuple of BranchRun
        The branches that reach every hand point (and follow the whole path of a line or circle), in
        label order.
    unreached : tuple of (str, str)
        ``(branch, why)`` for the others.
    base_z : float
        Height of the base frame's origin (world z, m), to say whether the elbow goes below it.
    elbow_joint : int
        Which joint is the elbow (1-based): :data:`ELBOW_JOINT`.
    """

    motion: str
    branch: str
    runs: tuple
    unreached: tuple
    base_z: float
    elbow_joint: int = ELBOW_JOINT

    def run(self, branch: str) -> BranchRun | None:
        """The run of ``branch``, or None when that branch does not reach the motion's points."""
        return next((r for r in self.runs if r.branch == branch), None)


@dataclass(frozen=True, eq=False)
class ProfileRun:
    """One time profile of a joint-space segment.

    Attributes
    ----------
    profile : str
        ``cubic``, ``quintic`` or ``trapezoidal``.
    peak_torque, peak_time, rms_torque : ndarray, shape (n,)
        As :class:`BranchRun`.
    peak_jerk : ndarray, shape (n,)
        Largest |q'''| per joint (rad/s^3, m/s^3), inf where the acceleration jumps (at rest before
        the start and after the end, and between a trapezoid's pieces): there the jerk is an impulse.
    jump_start, jump_end, jump_inside : ndarray, shape (n,)
        The jump of q'' per joint at t = 0 (from rest), at the end (to rest) and the largest between
        pieces (rad/s^2, m/s^2; 0 where q'' is continuous).
    """

    profile: str
    peak_torque: np.ndarray
    peak_time: np.ndarray
    rms_torque: np.ndarray
    peak_jerk: np.ndarray
    jump_start: np.ndarray
    jump_end: np.ndarray
    jump_inside: np.ndarray


@dataclass(frozen=True, eq=False)
class ProfileComparison:
    """A joint-space segment with each profile, same duration and same end joint values.

    Attributes
    ----------
    motion : str
    profile : str
        The motion's own profile (its run is the motion itself, as planned).
    duration : float
        s, the same for every run.
    q0, qf : ndarray, shape (n,)
    runs : tuple of ProfileRun
        In :data:`~kinedyn.planning.PROFILES` order.
    """

    motion: str
    profile: str
    duration: float
    q0: np.ndarray
    qf: np.ndarray
    runs: tuple

    def run(self, profile: str) -> ProfileRun | None:
        return next((r for r in self.runs if r.profile == profile), None)


@dataclass(frozen=True, eq=False)
class Holding:
    """The torque that holds a motion's end poses, beside what the motion itself needs.

    Attributes
    ----------
    motion : str
    start, end : ndarray, shape (n,)
        g(q) at the start and at the end pose (N m; N for a prismatic joint), signed.
    rms_torque, peak_torque : ndarray, shape (n,)
        The motion's RMS and peak |tau| per joint.
    """

    motion: str
    start: np.ndarray
    end: np.ndarray
    rms_torque: np.ndarray
    peak_torque: np.ndarray


@dataclass(frozen=True, eq=False)
class MotionComparison:
    """The read-out of one motion: ``branches`` (None when no hand point is solved by closed-form
    IK), ``profiles`` (None unless a single joint-space segment), ``holding``; ``notes`` says, in
    whole sentences (one item each), why a comparison is absent."""

    motion: str
    branches: BranchComparison | None
    profiles: ProfileComparison | None
    holding: Holding
    notes: tuple = ()


# ---------------------------------------------------------------------------------- helpers
def _needs_inertia(robot) -> None:
    if not robot.has_inertia:
        raise PlanError(f"{robot.name} has no mass properties: torques cannot be compared (give every link "
                        "mass, com and inertia)")


def _rms(t, x):
    """Time-weighted RMS (trapezoid rule) per column of x (N, n) over the times t (N,)."""
    T = float(t[-1] - t[0])
    if T <= 0:
        return np.sqrt(np.mean(x**2, axis=0))
    return np.sqrt(np.trapezoid(x**2, t, axis=0) / T)


def _torques(robot, p, dt):
    """``(t, q, tau)`` of a plan sampled every ``dt`` s: t (N,), q and tau (N, n)."""
    from ..dynamics import rnea

    t, q, qd, qdd = p.sample(dt)
    return t, q, rnea(robot, q, qd, qdd)


def _peaks(t, tau):
    k = np.argmax(np.abs(tau), axis=0)
    cols = np.arange(tau.shape[1])
    return np.abs(tau[k, cols]), t[k]


def elbow_height(robot, q) -> np.ndarray:
    """World height (m) of the elbow joint's origin (joint :data:`ELBOW_JOINT`'s frame; for standard
    DH the link frame its axis lies on), shape (...,) for q (..., n)."""
    from ..kinematics import fk_frames

    k = ELBOW_JOINT if robot.convention == "mdh" else ELBOW_JOINT - 1
    return fk_frames(robot, q)[..., k, 2, 3]


def _hand_solved(m: Motion) -> bool:
    """Whether IK solves the motion's hand points (so that a branch applies to all of them)."""
    if m.kind == "joint":
        return m.start is not None and m.end is not None
    if m.kind == "via":
        return m.points is not None
    return m.kind in ("line", "circle")


def _unlabelled(robot, m: Motion) -> str:
    """Why the hand points of ``m`` have no branch labels on ``robot`` (a clause, lower case)."""
    from .branch import pitch_arm
    from .cartesian import numeric_path_arm

    if m.kind in ("line", "circle") and numeric_path_arm(robot):
        return ("this arm's lines and circles are followed by numeric continuation from the start's solution, "
                "without branch labels")
    if pitch_arm(robot) and m.near:
        return ("its hand points are chosen by nearness (near), each the nearest of its whole family of solutions "
                "over the tool's pitch, which has no branch labels")
    return "this arm's IK for a hand point is numeric, and numeric solutions have no branch labels"


# --------------------------------------------------------------------------------- branches
def compare_branches(robot, motion: Motion, dt: float, planned=None, angle_unit: str = "rad") -> BranchComparison:
    """The study motion ``motion`` on each closed-form IK branch of ``robot``.

    Parameters
    ----------
    robot : Robot
        With mass properties, and closed-form IK for a hand position (branch labels).
    motion : Motion
        A motion whose hand points are solved by IK: ``joint`` between hand positions, ``via`` with
        hand ``points``, ``line`` or ``circle``.
    dt : float
        Sampling step, s (the study's).
    planned : Plan, optional
        The motion as already planned (its own branch); planned here when not given.
    angle_unit : {"rad", "deg"}
        The unit the reasons of the branches not reached give angles in (the study's).

    Returns
    -------
    BranchComparison
        Each branch re-planned by :func:`~kinedyn.planning.plan_motion` with only its ``branch``
        changed; a branch on which a point cannot be reached is listed in ``unreached`` with why.

    Raises
    ------
    PlanError
        No mass properties, no branch labels (numeric IK), or a motion given in joint values.
    """
    _needs_inertia(robot)
    labels = motion_branch_labels(robot, motion)
    if labels is None:
        raise PlanError(f"{motion.name}: {_unlabelled(robot, motion)}, so there are no branches to compare")
    if not _hand_solved(motion):
        raise PlanError(f"{motion.name}: it is given (at least in part) in joint values, not hand positions: no IK "
                        "branch to compare")
    own = plan_motion(robot, motion, angle_unit) if planned is None else planned
    runs, unreached = [], []
    for b in labels:
        try:
            # the branch named instead of the motion's own choice (a named branch goes without near)
            p = own if b == own.branch else plan_motion(robot, dataclasses.replace(motion, branch=b, near=None),
                                                        angle_unit)
        except StudyError as exc:
            why = str(exc)
            prefix = f"{motion.name}: "
            unreached.append((b, why[len(prefix):] if why.startswith(prefix) else why))
            continue
        t, q, tau = _torques(robot, p, dt)
        peak, when = _peaks(t, tau)
        z = elbow_height(robot, q)
        runs.append(BranchRun(branch=b, peak_torque=peak, peak_time=when, rms_torque=_rms(t, tau),
                              elbow_z=np.array([z.min(), z.max()]), q0=p.q0, qf=p.qf))
    return BranchComparison(motion=motion.name, branch=own.branch, runs=tuple(runs), unreached=tuple(unreached),
                            base_z=float(robot.T_world_base[2, 3]))


# --------------------------------------------------------------------------------- profiles
def acceleration_jumps(traj) -> tuple[np.ndarray, np.ndarray]:
    """Every jump of q'' of a piecewise polynomial motion, the arm at rest before and after it.

    Parameters
    ----------
    traj : PiecewiseTrajectory
        m pieces, n joints.

    Returns
    -------
    jumps : ndarray, shape (m + 1, n)
        |q''(t+) - q''(t-)| at each breakpoint (the first at t = 0, from rest; the last at the end,
        to rest), rad/s^2 or m/s^2.
    times : ndarray, shape (m + 1,)
        The breakpoints, s.
    """
    c = np.asarray(traj.pieces, dtype=float)  # (m, n, d + 1)
    d = c.shape[2] - 1
    m, n = c.shape[:2]
    h = np.diff(np.asarray(traj.breakpoints, dtype=float))
    # q'' of each piece at its local start and end: sum_k k (k - 1) c_k tau^(k - 2)
    k = np.arange(d + 1, dtype=float)
    w = k * (k - 1)
    first = c[:, :, 2] * 2.0 if d >= 2 else np.zeros((m, n))
    powers = np.where(k >= 2, h[:, None] ** np.maximum(k - 2, 0), 0.0)  # (m, d + 1)
    last = np.einsum("mnk,mk->mn", c * w, powers)
    right = np.vstack([first, np.zeros((1, n))])  # q'' just after each breakpoint
    left = np.vstack([np.zeros((1, n)), last])    # just before
    return np.abs(right - left), np.asarray(traj.breakpoints, dtype=float)


def _jumps(traj, rtol):
    """acceleration_jumps with the rounding noise of a continuous q'' (below ``rtol`` times the joint's
    peak |q''|) set to 0: shape (m + 1, n)."""
    jumps, _ = acceleration_jumps(traj)
    scale = np.maximum(np.asarray(traj.peaks(2)[0], dtype=float), np.finfo(float).tiny)
    return np.where(jumps > rtol * scale, jumps, 0.0)


def peak_jerk(traj, rtol: float = 1e-9) -> np.ndarray:
    """Peak |q'''| per joint of a piecewise polynomial motion, shape (n,): inf where q'' jumps.

    A jump of q'' (from rest at the start, to rest at the end, or between pieces; larger than ``rtol``
    times the joint's peak |q''|) makes the jerk an impulse there, so its peak is unbounded.
    """
    jumped = np.max(_jumps(traj, rtol), axis=0) > 0
    return np.where(jumped, np.inf, np.asarray(traj.peaks(3)[0], dtype=float))


def compare_profiles(robot, planned, dt: float, profiles=PROFILES) -> ProfileComparison:
    """A single joint-space segment with each of ``profiles``: same duration, same end joint values.

    Parameters
    ----------
    robot : Robot
        With mass properties.
    planned : Plan
        The motion as planned (``kind == "joint"``); its own profile's run is the plan itself, the
        others are planned by :func:`~kinedyn.planning.plan` from ``planned.q0`` to ``planned.qf`` in
        ``planned.duration``.
    dt : float
        Sampling step, s.

    Returns
    -------
    ProfileComparison
    """
    _needs_inertia(robot)
    if planned.kind != "joint":
        raise PlanError(f"{planned.name or 'the motion'} is a {planned.kind} motion; time profiles are compared "
                        "only on a single joint-space segment (kind = \"joint\")")
    runs = []
    for prof in profiles:
        p = planned if prof == planned.profile else plan(robot, start_q=planned.q0, end_q=planned.qf,
                                                         profile=prof, duration=planned.duration)
        t, _, tau = _torques(robot, p, dt)
        peak, when = _peaks(t, tau)
        jumps = _jumps(p.trajectory, 1e-9)
        inside = jumps[1:-1].max(axis=0) if jumps.shape[0] > 2 else np.zeros(robot.dof)
        runs.append(ProfileRun(profile=prof, peak_torque=peak, peak_time=when, rms_torque=_rms(t, tau),
                               peak_jerk=peak_jerk(p.trajectory), jump_start=jumps[0], jump_end=jumps[-1],
                               jump_inside=inside))
    return ProfileComparison(motion=planned.name, profile=planned.profile, duration=planned.duration,
                             q0=planned.q0, qf=planned.qf, runs=tuple(runs))


# ---------------------------------------------------------------------------------- holding
def holding_torque(robot, q) -> np.ndarray:
    """The joint torques that hold the arm still at ``q`` (gravity's g(q); friction holds nothing at
    rest in this model): shape (..., n) for q (..., n), N m (N for a prismatic joint)."""
    from ..dynamics import gravity_torque

    _needs_inertia(robot)
    return gravity_torque(robot, q)


def compare_holding(robot, planned, dt: float) -> Holding:
    """g(q) at the start and end of ``planned`` beside its RMS and peak torque (sampled every ``dt`` s)."""
    _needs_inertia(robot)
    t, _, tau = _torques(robot, planned, dt)
    g = holding_torque(robot, np.stack([planned.q0, planned.qf]))
    return Holding(motion=planned.name, start=g[0], end=g[1], rms_torque=_rms(t, tau),
                   peak_torque=np.max(np.abs(tau), axis=0))


# ----------------------------------------------------------------------------------- motion
def compare_motion(robot, motion: Motion, dt: float, planned=None, angle_unit: str = "rad") -> MotionComparison:
    """The three comparisons for one study motion (planned here unless ``planned`` is given); the reasons of
    branches not reached give angles in ``angle_unit`` (the study's)."""
    _needs_inertia(robot)
    p = plan_motion(robot, motion, angle_unit) if planned is None else planned
    notes = []
    branches = profiles = None
    if not _hand_solved(motion):
        notes.append("Its points are given (at least in part) as joint values, so it has no IK branches to "
                     "compare.")
    elif motion_branch_labels(robot, motion) is None:
        why = _unlabelled(robot, motion)
        notes.append(f"{why[0].upper()}{why[1:]}, so there are no branches to compare.")
    else:
        branches = compare_branches(robot, motion, dt, p, angle_unit)
    if p.kind == "joint":
        profiles = compare_profiles(robot, p, dt)
    else:
        notes.append("The time profiles are compared only for a single joint-space segment (a motion of kind "
                     f"\"joint\"). This one is a {p.kind} motion, so it has no profile comparison.")
    return MotionComparison(motion=motion.name, branches=branches, profiles=profiles,
                            holding=compare_holding(robot, p, dt), notes=tuple(notes))
