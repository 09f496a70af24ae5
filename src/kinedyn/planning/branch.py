"""The default IK branch: which solution a motion takes at a hand position when none is named.

This is the one place the policy lives; every entry point (``kinedyn.plan``, ``plan_line``,
``plan_circle``, study motions of every kind, ``kinedyn traj`` and ``kinedyn torques``) asks it.
docs/conventions.md ("The default branch") states the same rule:

- A closed-form arm (the waist-shoulder-elbow family, labels ``front-up`` ... ``back-down``) takes
  :data:`DEFAULT_BRANCH`, ``front-down``: the original report's branch (q3 > 0 and
  theta1 = atan2(y, x) on its arm). Where front-down has no solution (out of the joint limits), the
  first valid branch in label order.
- Every later hand point of the motion stays on the branch of the first.
- A hand point next to joint values given as such (``start_q`` to a hand ``end``) takes the
  solution nearest those joint values: the arm keeps the shape it starts (or ends) in.
- Every other arm (numerically solved, whose labels mean nothing from point to point; a redundant
  target; a 4- or 5-axis pitch arm, solved in closed form at the tool pitch given or, for a position
  alone, at the default pitch as ``kinedyn.ik`` solves it; a tool pose): the solution nearest the rest
  pose (:func:`rest_pose`) at the first point, then each point nearest the one before. A named branch
  on a pitch arm takes that label at every point (the IK table's row of it).
- With ``near`` (``kinedyn.plan(..., near=)``) every point goes by nearness, the first nearest the
  reference given (or the rest pose); a position alone on a pitch arm is then its whole family's
  nearest (:func:`nearest_on_pitch_arm`), without a label.

Redundant targets (the arm has more joints than the target fixes: a position on an arm of 4 or more
joints, a pose on one of 7 or more) have a family of solutions, a continuum, not a list to pick from.
The planner takes one by the same rule, never a random sample of the family:

- the first point: the solution nearest the rest pose, :func:`rest_pose` (q = 0 moved into the
  joint limits);
- every later point: the solution nearest the point before (nearest the given joint values, next
  to an end given in joints);
- always within the joint limits. "Nearest" is the Euclidean distance in joint space (rad; m for
  prismatic joints), each angle taken at its turn inside the limits nearest the reference.

On a pitch arm a position alone with ``near`` is searched over the whole family
(:func:`nearest_on_pitch_arm`, the closed form at every pitch); elsewhere the numeric solver's nearest
is taken (a local search).

``Waypoint.family`` and the reason (``Waypoint.how``, ``Plan.branch_reason``) say that the
solutions form a family and which reference the one taken is nearest to.
"""

from __future__ import annotations

import numpy as np

#: The branch a motion takes on a closed-form arm when none is named (the original report's).
DEFAULT_BRANCH = "front-down"

#: Why :data:`DEFAULT_BRANCH` was taken, as the CLI prints it.
DEFAULT_REASON = "the default, the report's: q3 > 0, theta1 = atan2(y, x)"
FALLBACK_REASON = f"the default {DEFAULT_BRANCH} has no solution here: the first valid branch"
GIVEN_REASON = "as given"
INHERITED_REASON = "the branch of the start"
#: Why a redundant target's solution was taken: its solutions form a family, this one is nearest ...
FAMILY = "one of a family of solutions (the arm has more joints than the target fixes): the one"
REST_REASON = "the solution nearest the rest pose, q = 0 within the joint limits"


def branch_labels(robot) -> tuple | None:
    """The IK branch labels of ``robot`` for a hand position (closed form), or None when its IK is
    numeric (labels ``solution k`` that differ from point to point)."""
    from ..kinematics.inverse_analytic import BRANCHES, family_geometry

    try:
        family_geometry(robot)
    except ValueError:
        return None
    return BRANCHES


def choose_branch(sol) -> tuple[str, str]:
    """``(label, reason)``: the default branch among the closed-form solutions ``sol`` of one hand
    position (an :class:`~kinedyn.kinematics.IKSolutions`, joint limits already applied)."""
    valid = np.asarray(sol.valid, dtype=bool).reshape(-1)
    labels = list(sol.branches)
    if DEFAULT_BRANCH in labels and valid[labels.index(DEFAULT_BRANCH)]:
        return DEFAULT_BRANCH, DEFAULT_REASON
    k = np.flatnonzero(valid)
    return (labels[int(k[0])] if k.size else labels[0]), FALLBACK_REASON


def rest_pose(robot) -> np.ndarray:
    """The rest pose, shape (n,): q = 0 with each joint moved into its limits (the nearest limit
    where 0 is outside them). The first point of a motion takes the IK solution nearest it where
    the solution is not given by a closed-form branch (see this module's policy)."""
    lim = np.asarray(robot.joint_limits, dtype=float)
    return np.clip(np.zeros(robot.dof), lim[:, 0], lim[:, 1])


def is_family(sol) -> bool:
    """True when ``sol`` (an IKSolutions) is a redundant target's: its solutions form a family (a
    continuum) and it holds the one nearest its ``q0``."""
    search = sol.search
    return bool(search is not None and search.redundant)


#: The pitches a position alone on a 4- or 5-joint pitch arm is first solved at (evenly over a turn)
#: when the planner looks for its solution nearest a reference; the best is then refined.
PITCH_GRID = 720


def pitch_arm(robot) -> bool:
    """True for an arm whose IK takes a tool pitch in closed form (a waist and three parallel pitch
    axes, 4 joints, or 5 with a wrist roll; ``kinedyn.ik(robot, p, pitch=...)``)."""
    low = getattr(robot.ik_geometry, "lowdof", None)
    return low is not None and low.approach is not None


def pitch_problem(robot) -> str | None:
    """Why ``robot`` cannot take a tool pitch (a sentence for an error message), or None if it can: a
    pitch arm (closed form), or an arm of 6 joints or more (numeric: ``kinedyn.ik(robot, p, pitch=)``)."""
    if pitch_arm(robot):
        return None
    g = robot.ik_geometry
    low = getattr(g, "lowdof", None)
    if robot.dof <= 3:
        return f"this {robot.dof}-joint arm places its tool point only; it cannot also choose the tool's pitch"
    if low is not None:
        return f"the tool's pitch is not defined for this arm: {low.why_no_pitch}"
    if robot.dof >= 6:
        return None  # solved numerically, a family of solutions (the turn about the approach direction is free)
    return ("a tool pitch needs an arm with a waist and three parallel pitch axes (4 joints, 5 with a wrist roll), "
            "or 6 joints or more: " + getattr(g, "why_not_lowdof", "not this arm"))


def _distance(robot, q, ref):
    """Joint distance (...,) of q (..., n) from ref (n,), each angle at its turn within the limits
    nearest ref; prismatic joints in m."""
    from ..kinematics import nearest_turn

    return np.linalg.norm(nearest_turn(robot, q, np.broadcast_to(ref, np.shape(q))) - ref, axis=-1)


def nearest_slot(robot, sol, ref):
    """``(q (n,), k)``: the valid solution of ``sol`` (one target's IKSolutions) nearest ``ref`` (n,)
    and its slot, each angle at its turn within the limits nearest ``ref`` (the planner's distance,
    which respects the limits, unlike a wrapped one)."""
    from ..kinematics import nearest_turn

    q = nearest_turn(robot, np.asarray(sol.q, dtype=float), np.broadcast_to(ref, np.shape(sol.q)))
    d = np.where(np.asarray(sol.valid, dtype=bool), np.linalg.norm(q - ref, axis=-1), np.inf)
    k = int(np.argmin(d))
    return q[k], k


def nearest_on_pitch_arm(robot, p, ref):
    """The solution nearest ``ref`` (n,) of the hand position ``p`` (3,) alone on a pitch arm
    (:func:`pitch_arm`), whose solutions form a family over the tool's pitch (and, with 5 joints, a
    free roll, kept at ``ref``'s): ``(pitch, solutions)``, the pitch (rad) of the nearest one and
    every closed-form solution at that pitch (an IKSolutions, valid within the joint limits; its slot nearest
    ``ref`` is the one), or None when no pitch reaches ``p`` within the limits.

    A global search, not a local one: the closed form at :data:`PITCH_GRID` pitches over a whole
    turn, every branch, then the nearest refined on its branch to 1e-10 rad of pitch (a bounded
    Brent search between the grid's neighbours).
    """
    from scipy.optimize import minimize_scalar

    from ..kinematics import ik

    n = robot.dof
    ref = np.asarray(ref, dtype=float)
    grid = np.linspace(-np.pi, np.pi, PITCH_GRID, endpoint=False)
    P = np.broadcast_to(np.asarray(p, dtype=float), (grid.size, 3))
    sol = ik(robot, P, pitch=grid, q0=np.broadcast_to(ref, (grid.size, n)))
    d = np.where(sol.valid, _distance(robot, sol.q, ref), np.inf)
    if not np.isfinite(d).any():
        return None
    k, j = np.unravel_index(int(np.argmin(d)), d.shape)
    label = sol.branches[j]
    far = 1e3 * (1.0 + float(np.max(d[np.isfinite(d)])))

    def cost(phi):
        s = ik(robot, p, pitch=phi, q0=ref, branch=label)
        return float(_distance(robot, s.q[0], ref)) if bool(s.valid[0]) else far

    step = 2 * np.pi / PITCH_GRID
    best = minimize_scalar(cost, bounds=(grid[k] - step, grid[k] + step), method="bounded",
                           options={"xatol": 1e-10})
    phi = float(best.x) if best.fun < d[k, j] else float(grid[k])
    phi = float(np.pi - np.mod(np.pi - phi, 2 * np.pi))   # in (-pi, pi]
    return phi, ik(robot, np.asarray(p, dtype=float), pitch=phi, q0=ref)
