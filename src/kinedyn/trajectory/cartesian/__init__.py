"""Cartesian paths of the hand (straight lines, circular arcs) through the analytic IK.

The hand point follows ``p(s)``, ``s = s(t)`` a rest-to-rest time scaling from 0 to 1 (cubic,
quintic or trapezoidal). At every instant the joint positions come from the analytic IK on one
branch, unwrapped along the path (no 2 pi jumps); the velocities and accelerations are exact:

    J_v(q) qd = p'(s) s',    J_v(q) qdd = p''(s) s'^2 + p'(s) s'' - Jdot_v(q, qd) qd

with ``Jdot`` the analytic time derivative of the Jacobian (:func:`jacobian_dot`). That is a 3-joint
arm, which holds its tool point; a 6-joint arm with a closed-form pose IK holds the tool pose, its
orientation turned from the start's to the end's by the slerp (held when they are the same), and the
same equations with the whole Jacobian and the twist ``[p'; w]``; a 4-joint arm with a waist and
three parallel pitch axes holds the tool point and the tool's pitch (held, or linear from the
start's to the end's), with the rows ``[J_v; n . J_w]``. Any other arm of 5 joints or more (a
general 6R arm, a 5-axis arm, the 7-joint Panda) holds the tool pose by numeric continuation instead
of a closed-form branch, a redundant arm with the least joint velocity (:mod:`.numeric`, its own
checks). :mod:`.task` says what each kind of arm holds; the checks below ask it, so they are the
same for every arm (the singular value is the task Jacobian's, its angular rows times the reach).

Before a path is returned it is checked on a fine grid: if it leaves the workspace, loses its
IK branch, or crosses a singularity, :class:`PathError` says when (bisected to ~1e-12 s) and
where. A path through, or so close to, the waist axis (joint 1's axis, where q1 is undetermined)
that q1 turns by more than half a radian between grid samples is refused the same way, naming
the axis and the closest approach.

A path that can be followed but passes near a singularity comes back with
``CartesianTrajectory.warnings``, one :class:`PathWarning` per passage, when on the check grid

* the smallest singular value of the task Jacobian (J_v for a 3-joint arm; J with its angular
  rows times the reach for a 6-joint one) drops below ``WARN_SIGMA = 1e-3`` times the arm's
  reach (``robot.reach``), or
* a joint speed exceeds ``WARN_SPEED_RATIO = 20`` times the path's mean joint speed (the mean
  over time of the norm of q', i.e. the length of the joint-space path over the duration).

Either means the joint rates are large compared with the hand's. Away from singularities a
joint's peak speed is a small multiple of the mean (1.5 for the cubic and trapezoidal profiles,
1.875 for the quintic); 20 times means the motion piles up in a short stretch. Near the waist
axis ``|q1'| = v / d`` for a hand speed v passing at a distance d, so a line of length L warns
from about d < L / 40; a 2 m line 1 cm from the axis in 1 s (cubic) has a peak q1' of 300 rad/s,
about 70 times the mean. The thresholds only flag; joint limits are for :func:`scale_to_limits`.

One job per module: ``errors`` (PathError, PathWarning), ``paths`` (line and arc geometry),
``timing`` (the time law s(t), hand peaks, hand-limited durations), ``task`` (what the IK holds:
PositionTask, PoseTask with its Slerp, PitchTask), ``trajectory`` (the CartesianTrajectory that samples
the path through the IK), ``checks`` (the grid checks with bisection and the warnings),
``limits`` (joint limits by whole turns), ``numeric`` (the tool pose of an arm of 5 joints or
more without a closed-form pose IK, by numeric continuation: ContinuedPoseTask and its own grid
checks), ``build`` (the public constructors and the branch choice). The joint rates and the Jacobian's derivative are
differential kinematics: :mod:`kinedyn.kinematics.differential` (re-exported here).
"""

from ...kinematics.differential import jacobian_dot, joint_rates
from .build import cartesian_arc, cartesian_arc_through, cartesian_line
from .checks import WARN_SIGMA, WARN_SPEED_RATIO
from .errors import PathError, PathWarning
from .paths import ArcPath, LinePath, circle_through, plane_basis
from .task import PitchTask, PoseTask, PositionTask, Slerp
from .timing import PROFILES, hand_limited_duration
from .trajectory import CartesianTrajectory

__all__ = ["PROFILES", "WARN_SIGMA", "WARN_SPEED_RATIO", "ArcPath", "CartesianTrajectory", "LinePath",
           "PathError", "PathWarning", "PitchTask", "PoseTask", "PositionTask", "Slerp", "cartesian_arc",
           "cartesian_arc_through", "cartesian_line", "circle_through", "hand_limited_duration", "jacobian_dot",
           "joint_rates", "plane_basis"]
