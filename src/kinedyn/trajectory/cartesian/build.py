"""The public constructors: a line, an arc, an arc through three points, each followed on the
requested (or the first feasible) IK branch and checked."""

from __future__ import annotations

import math

import numpy as np

from ...errors import InputError
from ...kinematics._input import joint_array, point_array
from .checks import _CHECK_SAMPLES, _check, _wrapdiff
from .errors import PathError
from .paths import ArcPath, LinePath, circle_through, plane_basis
from .timing import _path_of, _profile
from .trajectory import CartesianTrajectory


def _labels(robot, p0):
    from ...kinematics import ik

    return list(ik(robot, p0).branches)


def _follow(robot, path, duration, profile, branch, kind, samples=_CHECK_SAMPLES):
    """Build and check a Cartesian trajectory (see module docstring)."""
    if robot.dof != 3:
        raise InputError(f"Cartesian hand paths need a 3-joint position arm, got {robot.dof} joints")
    prof = _profile(profile, duration)
    T = prof.duration
    t = np.linspace(0.0, T, int(samples))
    p, pd, pdd = _path_of(path, prof, t)
    labels = _labels(robot, p[0])
    if branch is None:
        candidates = labels
    elif isinstance(branch, str):
        from ...kinematics.inverse_analytic import canonical_branch

        branch = canonical_branch(branch)  # a textbook alias (elbow-up) becomes its label
        if branch not in labels:
            raise InputError(f"branch must be one of {labels}, got {branch!r}")
        candidates = [branch]
    else:
        from ...kinematics import ik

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
        raise InputError(f"start and end must be single points (3,), got {a.shape} and {b.shape}")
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
        raise InputError(f"radius must be a finite length > 0 m, got {radius}")
    for name, v in (("start_angle", start_angle), ("sweep", sweep)):
        if not math.isfinite(float(v)) or abs(float(v)) > 1e6:
            raise InputError(f"{name} must be finite and within +-1e6 rad, got {v}")
    if float(sweep) == 0:
        raise InputError("sweep must be non-zero, got 0")
    _, e1, e2 = plane_basis(normal)
    path = ArcPath(c, r, e1, e2, float(start_angle), float(sweep))
    return _follow(robot, path, duration, profile, branch, "arc")


def cartesian_arc_through(robot, start, via, end, duration, profile="quintic",
                          branch=None) -> CartesianTrajectory:
    """The hand on the circular arc from ``start`` through ``via`` to ``end`` (each (3,), m).

    See :func:`cartesian_arc` for the other arguments and the errors.
    """
    return _follow(robot, circle_through(start, via, end), duration, profile, branch, "arc")
