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
- A numerically solved arm (no labels that mean the same from point to point): the solution
  nearest the rest pose (:func:`rest_pose`) at the first point, then each point nearest the one
  before.

Redundant targets (the arm has more joints than the target fixes: a position on an arm of 4 or more
joints, a pose on one of 7 or more) have a family of solutions, a continuum, not a list to pick from.
The planner takes one by the same rule, never a random sample of the family:

- the first point: the solution nearest the rest pose, :func:`rest_pose` (q = 0 moved into the
  joint limits);
- every later point: the solution nearest the point before (nearest the given joint values, next
  to an end given in joints);
- always within the joint limits. "Nearest" is the Euclidean distance in joint space (rad; m for
  prismatic joints), each angle taken at its turn inside the limits nearest the reference.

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
REST_REASON = "the solution nearest the rest pose (q = 0 within the joint limits)"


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
