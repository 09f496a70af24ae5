"""Planning motions: the one layer between the trajectory tools and the command line or report.

``plan(robot, start, end, ...)`` (joint space, optionally through via points), ``plan_line`` and
``plan_circle`` (the hand on a path) each return a frozen :class:`Plan`: the chosen IK branch and
why, the joint values at every waypoint, the trajectory, and warnings. ``plan_study(study)`` plans a
study's motions in order. The default branch, when none is named, is decided in one place:
:mod:`kinedyn.planning.branch` (documented in docs/conventions.md).

    >>> import kinedyn as kd
    >>> p = kd.plan(kd.rrr(), (1.3, 1.3, 1.3), (2.0, 2.5, 2.5))
    >>> p.branch, round(float(p.q0[1]), 4)
    ('front-down', -2.6642)
"""

from .branch import DEFAULT_BRANCH, branch_labels, choose_branch, pitch_arm, pitch_problem, rest_pose
from .cartesian import plan_circle, plan_line
from .checks import MotionWarning, motion_warnings
from .compare import (
    BranchComparison,
    BranchRun,
    Holding,
    MotionComparison,
    ProfileComparison,
    ProfileRun,
    compare_branches,
    compare_holding,
    compare_motion,
    compare_profiles,
    holding_torque,
)
from .joint_space import plan
from .motion import PROFILES, JointLimitError, Plan, PlanError, Waypoint
from .points import check_branch, check_pitch, solve_position
from .study import (
    REPORT_COEFFS,
    REPORT_END,
    REPORT_LENGTHS,
    REPORT_MOTION,
    REPORT_Q,
    REPORT_START,
    Circle,
    Motion,
    Study,
    StudyError,
    check_study_branches,
    default_ik_points,
    default_study,
    plan_motion,
    plan_study,
)

__all__ = [
    "BranchComparison",
    "BranchRun",
    "Holding",
    "JointLimitError",
    "MotionComparison",
    "ProfileComparison",
    "ProfileRun",
    "compare_branches",
    "compare_holding",
    "compare_motion",
    "compare_profiles",
    "holding_torque",
    "DEFAULT_BRANCH",
    "PROFILES",
    "REPORT_COEFFS",
    "REPORT_END",
    "REPORT_LENGTHS",
    "REPORT_MOTION",
    "REPORT_Q",
    "REPORT_START",
    "Circle",
    "Motion",
    "MotionWarning",
    "Plan",
    "PlanError",
    "Study",
    "StudyError",
    "Waypoint",
    "branch_labels",
    "check_branch",
    "check_pitch",
    "check_study_branches",
    "choose_branch",
    "default_ik_points",
    "default_study",
    "motion_warnings",
    "plan",
    "plan_circle",
    "plan_line",
    "plan_motion",
    "plan_study",
    "pitch_arm",
    "pitch_problem",
    "rest_pose",
    "solve_position",
]
