"""The study model: a robot, its motions and what the report should contain, as frozen values.

:mod:`kinedyn.io.study` reads study files (TOML) into these; :func:`check_study_branches` is the
planner's check of a study's branch labels, run when a file is read; :func:`plan_motion` and
:func:`plan_study` plan its motions with the one planner (:mod:`kinedyn.planning.joint_space`,
:mod:`kinedyn.planning.cartesian`).

The original report's case is defined here once: its hand points :data:`REPORT_START` and
:data:`REPORT_END`, its arm's lengths, the joint angles and cubic coefficients it printed, and its
study :func:`default_study`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from ..errors import InfeasibleError, InputError
from ..model import Robot, rrr

#: The report's motion: the hand from REPORT_START to REPORT_END (m), on the arm L = (1, 3, 3) m.
REPORT_START = (1.3, 1.3, 1.3)
REPORT_END = (2.0, 2.5, 2.5)
REPORT_LENGTHS = (1.0, 3.0, 3.0)

#: The joint angles (rad) the report printed for start and end: its cubic coefficients
#: a10 = 0.7854, a20 = 3.1416, a30 = 2.5102 and, for t_f = 1 rest to rest, a_i2 = 3 (q_f - q_0):
#: a12 = 0.3320, a22 = -14.1372, a32 = -1.8867. Joints 1 and 3 are right, joint 2 is not.
REPORT_Q = {"start": (0.7854, 3.1416, 2.5102), "end": (0.8961, -1.5708, 1.8813)}

#: The report's printed cubic (section "Joint-Space Trajectory Planning"), rows a_i0..a_i3.
REPORT_COEFFS = ((0.7854, 0.0, 0.3320, -0.2213), (3.1416, 0.0, -14.1372, 9.4248),
                 (2.5102, 0.0, -1.8867, 1.2578))

SECTIONS = ("arm", "fk", "ik", "trajectory", "dynamics", "equations", "requirements", "readout", "sizing",
            "errata", "references")
FORMATS = ("html", "md", "png", "svg", "gif", "mp4", "csv", "json")
MOTION_KINDS = ("joint", "via", "line", "circle")
JOINT_PROFILES = ("cubic", "quintic", "trapezoidal")
PATH_PROFILES = ("cubic", "quintic", "trapezoidal")


class StudyError(InfeasibleError, ValueError):
    """A study that cannot be carried out as written (e.g. a motion's end point is out of reach).

    Raised before any file is written; the CLI prints it and exits 1.
    """


class StudyInputError(InputError):
    """A study motion whose values cannot make a motion at all (limits that would time it outside
    the durations a motion can take): bad input, exit 2, named as :class:`StudyError` names it."""


@dataclass(frozen=True)
class Motion:
    """One motion of a study. Which fields apply depends on ``kind``; see :mod:`kinedyn.io.study`."""

    name: str
    kind: str = "joint"
    start: tuple | None = None      # hand position (m)
    end: tuple | None = None
    start_q: tuple | None = None    # joint values
    end_q: tuple | None = None
    profile: str = "cubic"
    duration: float | None = 1.0
    branch: str | None = None       # None: the default policy, kinedyn.planning.branch
    vmax: tuple | None = None
    amax: tuple | None = None
    points: tuple | None = None     # via points, hand positions
    points_q: tuple | None = None   # via points, joint values
    durations: tuple | None = None
    method: str = "spline"          # via: "spline" or "quintic-blend"
    center: tuple | None = None
    radius: float | None = None
    normal: tuple | None = None
    start_angle: float = 0.0
    sweep: float = 2 * math.pi
    hand_speed: float | None = None  # line, circle: hand limits (m/s, m/s^2) that time the motion
    hand_acc: float | None = None
    rpy: tuple | None = None         # line, circle on a 6-joint arm: tool orientation at the start (rad); joint:
    to_rpy: tuple | None = None      # ... and at the end (None: held); joint: tool poses at the hand ends
    pitch: float | tuple | None = None  # joint, via: the tool's pitch at the hand points, rad (one, or one per
    # point); line, circle on a 4-axis pitch arm: (held,) or (start, end), rad
    near: bool | tuple | None = None  # joint, via: each hand point's solution by nearness (kinedyn.plan's near)


@dataclass(frozen=True)
class Circle:
    """The hand on a circle in the IK section, one run per branch."""

    center: tuple = (1.5, 1.5, 2.0)
    radius: float = 1.0
    normal: tuple = (0.0, 0.0, 1.0)
    duration: float = 4.0
    branches: tuple = ("front-up", "front-down")


@dataclass(frozen=True)
class Study:
    """Everything ``kinedyn analyze`` needs. Frozen; build one with :func:`kinedyn.io.load_study` or
    :func:`default_study`."""

    robot: Robot
    title: str | None = None  # None: "<robot name>: kinematics, trajectory and dynamics"
    dt: float = 0.01
    sweep_to: tuple = (math.pi / 3, math.pi / 3, math.pi / 3)
    sweep_duration: float = 1.0
    ik_points: tuple | None = None  # hand positions (m); None: chosen for the arm (default_ik_points)
    #: The tool's orientation at each of ``ik_points``, (roll, pitch, yaw) rad in the world frame (one
    #: per point): the points are then tool poses, solved for every solution of the pose. None: positions.
    ik_rpy: tuple | None = None
    circle: Circle | None = field(default_factory=lambda: DEFAULT_CIRCLE)
    motions: tuple = ()
    sections: tuple = SECTIONS
    formats: tuple = ("html", "md", "png", "svg", "gif", "csv", "json")
    dpi: int = 150
    fps: int = 20
    animation: bool = True
    source: str = "built-in study (the report's)"
    sizing: object = None  # a kinedyn.io.catalog.SizingSpec from the [sizing] table, or None
    #: The unit the report shows angles in, "rad" or "deg": the study file's ``angle_unit``, else its
    #: robot file's. Every angle of the study itself is held in rad whatever this says.
    angle_unit: str = "rad"
    #: How the report's points and circle were fitted to this arm when the study gave none: the
    #: factor ``robot.reach / 7 m`` (the report's arm reaches 7 m), or None (given, or the report's arm).
    points_scale: float | None = field(default=None, init=False)
    #: True when the study gave no points and these are two tool poses chosen for the arm (an arm of
    #: 6 joints or more: :func:`default_ik_points`).
    points_posed: bool = field(default=False, init=False)

    def __post_init__(self):
        """Fill the defaults that depend on the arm: the title names it, and the IK points (and the
        circle, when it is the default one) are chosen for this arm (:func:`default_ik_points`): on an
        arm of 6 joints or more two tool poses in front of it, gripper down; else the report's points,
        scaled to this arm's reach and carried by its base, so that an arm of any size gets points it
        can reach."""
        report_arm = self.robot == rrr()
        if self.title is None:
            name = "RRR arm" if report_arm else self.robot.name
            object.__setattr__(self, "title", f"{name}: kinematics, trajectory and dynamics")
        fit = None if report_arm else arm_scale(self.robot)
        if self.ik_points is None:
            if self.ik_rpy is not None:
                raise InputError("ik_rpy: the tool orientations need their points, ik_points")
            points, rpy = default_ik_points(self.robot)
            object.__setattr__(self, "ik_points", points)
            object.__setattr__(self, "ik_rpy", rpy)
            object.__setattr__(self, "points_scale", None if rpy is not None else fit)
            object.__setattr__(self, "points_posed", rpy is not None)
        elif self.ik_rpy is not None and len(self.ik_rpy) != len(self.ik_points):
            raise InputError(f"ik_rpy: one orientation per point, got {len(self.ik_rpy)} for "
                             f"{len(self.ik_points)} points")
        if self.circle is DEFAULT_CIRCLE and fit is not None:
            c = self.circle
            object.__setattr__(self, "circle", dataclasses.replace(
                c, center=_fitted((c.center,), self.robot, fit)[0], radius=c.radius * fit))

    @property
    def ik_targets(self) -> tuple:
        """The IK section's targets, one per point: a hand position (3,) m, or, with ``ik_rpy``, the tool
        pose ``T_world_tool`` (4, 4) that the position and its roll, pitch and yaw make."""
        import numpy as np

        if self.ik_rpy is None:
            return tuple(np.array(p, dtype=float) for p in self.ik_points)
        from ..transforms import homogeneous, rpy_to_matrix

        return tuple(homogeneous(rpy_to_matrix(r), p) for p, r in zip(self.ik_points, self.ik_rpy, strict=True))

    @property
    def is_report_study(self) -> bool:
        """True for the original report's own study, which the sentences about that report (its subtitle and
        reference, "q2 drawn again", "its figures 3 and 4") and the errata section are about: its arm, its
        IK points, its circle and its one motion (REPORT_MOTION, whatever its name; no branch is the arm's
        default, front-down). The sampling step, the sweep, the title, the sections and the output do not
        change what the report computed, so they do not count."""
        if (self.robot != rrr() or self.ik_points != (REPORT_START, REPORT_END) or self.ik_rpy is not None
                or self.circle != DEFAULT_CIRCLE):
            return False
        if len(self.motions) != 1:
            return False
        m = self.motions[0]
        return dataclasses.replace(m, name=REPORT_MOTION.name, branch=m.branch or REPORT_MOTION.branch) \
            == REPORT_MOTION


#: The report's circle, the study's default (scaled like the IK points on another arm).
DEFAULT_CIRCLE = Circle()


def arm_scale(robot: Robot) -> float:
    """The factor that fits the report's points to ``robot``: its reach over the report arm's 7 m."""
    return robot.reach / sum(REPORT_LENGTHS)


#: The candidate tool points of :func:`default_ik_points` in the arm's base frame, in the order they are
#: preferred: (distance out from the base's z axis, height above the base, both per reach of the arm;
#: turn about the base's z axis from the arm's front, degrees).
POSE_CANDIDATES = ((0.45, 0.15, 0), (0.35, 0.3, 30), (0.55, 0.1, 0), (0.4, 0.3, -30), (0.3, 0.1, 0),
                   (0.5, 0.35, 0), (0.6, 0.2, 0), (0.3, 0.45, 0))


def default_ik_points(robot: Robot) -> tuple[tuple, tuple | None]:
    """The IK points of a study that gives none, as ``(points, rpy)``: hand positions (m, world frame)
    and, for the tool poses of an arm of 6 joints or more, their (roll, pitch, yaw) (rad, world
    frame), else None.

    * An arm of 6 joints or more: two tool poses in front of the arm with the gripper pointing down, so
      that the IK table shows every solution of a pose (the 8 labelled closed-form ones of a 6-axis arm,
      the nearest of a redundant arm) rather than the one nearest solution of a position. "In front" is
      the side the arm reaches to at q = 0 (the base's x axis when it stands straight up there);
      "down" is the base's -z axis, the tool's x axis pointing away from the base. The poses are the
      two of :data:`POSE_CANDIDATES` (scaled by the arm's reach) with the most valid IK solutions,
      the earlier on a tie; positions to the millimetre, roll, pitch and yaw to the degree. When none of them
      has a valid solution, the arm gets the positions below.
    * Any other arm (or the fallback): the report's two points scaled by :func:`arm_scale` and carried by
      the base (the report's arm: its own points); where either is out of the arm's reach inside its
      joint limits (above a SCARA's short vertical travel), the hand at two joint vectors inside the
      limits instead (:func:`reachable_points`; :func:`default_ik_choice` says which).

    "The base" is ``robot.T_world_upright``: the base frame, turned over when its z axis points down.
    """
    points, rpy, _ = default_ik_choice(robot)
    return points, rpy


def default_ik_choice(robot: Robot) -> tuple[tuple, tuple | None, tuple | None]:
    """:func:`default_ik_points` and how they were chosen, ``(points, rpy, fractions)``: ``fractions``
    None for the poses or the report's points scaled to the arm; where those points are out of the
    arm's reach inside its joint limits (above a SCARA's short vertical travel, off a planar arm's
    plane), the first pair of :func:`reachable_points` instead, and ``fractions`` its (fa, fb)."""
    if robot.dof >= 6:
        posed = _default_poses(robot)
        if posed is not None:
            return (*posed, None)
    fit = None if robot == rrr() else arm_scale(robot)
    points = _fitted((REPORT_START, REPORT_END), robot, fit)
    if fit is None or _reached(robot, points):
        return points, None, None
    pairs = reachable_points(robot)
    if not pairs:
        return points, None, None
    fractions, pair = pairs[0]
    return pair, None, fractions


def _reached(robot: Robot, points) -> bool:
    """Every hand position of points has an IK solution within the joint limits."""
    import numpy as np

    from ..kinematics import ik

    sol = ik(robot, np.asarray(points, dtype=float))
    return bool(np.asarray(sol.valid, dtype=bool).reshape(len(points), -1).any(axis=1).all())


#: The fractions of each joint's range (lowest, highest) at which :func:`reachable_points` puts the two
#: joint vectors, tried in this order.
REACH_FRACTIONS = ((0.35, 0.65), (0.4, 0.6), (0.3, 0.7), (0.45, 0.55))


def reachable_points(robot: Robot) -> list:
    """Pairs of hand positions (m, world frame, to the millimetre) that the arm reaches inside its joint
    limits, as ``((fa, fb), (p_a, p_b))``: the hand at the joint vectors q_a, q_b with each joint at the
    fractions (fa, fb) of ``REACH_FRACTIONS`` of its range (a revolute joint without limits over
    [-pi/2, pi/2], a prismatic one over 0.2 of the reach either way), kept where the point IK solves both
    rounded points within the limits. On a SCARA: two points in front of it, mirrored left and right, the
    quill part way down."""
    import numpy as np

    from ..kinematics import fk

    lim = np.asarray(robot.joint_limits, dtype=float)
    rev = np.asarray(robot.revolute, dtype=bool)
    free = np.where(rev, math.pi / 2, 0.2 * robot.reach)
    lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], -free)
    hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], free)
    out = []
    for fa, fb in REACH_FRACTIONS:
        q = np.stack([lo + fa * (hi - lo), lo + fb * (hi - lo)])
        pts = np.round(fk(robot, q)[:, :3, 3], 3) + 0.0
        if np.linalg.norm(pts[0] - pts[1]) < 0.05 * robot.reach:  # the hand hardly moves
            continue
        if _reached(robot, pts):
            out.append(((fa, fb), tuple(tuple(float(x) for x in p) for p in pts)))
    return out


def _default_poses(robot: Robot):
    """The two poses of :func:`default_ik_points`, or None when no candidate has a valid solution."""
    import numpy as np

    from ..kinematics import fk, ik
    from ..transforms import homogeneous, matrix_to_rpy, rpy_to_matrix

    T = robot.T_world_upright
    hand = T[:3, :3].T @ (fk(robot, np.zeros(robot.dof))[:3, 3] - T[:3, 3])  # base frame, at q = 0
    reach = robot.reach
    front = math.degrees(math.atan2(hand[1], hand[0])) if math.hypot(hand[0], hand[1]) > 0.1 * reach else 0.0
    poses = []
    for out, up, turn in POSE_CANDIDATES:
        a = math.radians(round(front + turn))
        pose = T @ homogeneous(rpy_to_matrix((math.pi, 0.0, a)), reach * np.array(  # tool z down, x outwards
            [out * math.cos(a), out * math.sin(a), up]))
        pose[:3, 3] = np.round(pose[:3, 3], 3) + 0.0
        # to the degree, -180 as 180: a base written with pi as 3.1416 would leave (-3.1415853, -3.7e-06, 0)
        rpy = [math.radians((round(math.degrees(x)) + 179) % 360 - 179) for x in matrix_to_rpy(pose[:3, :3])]
        pose[:3, :3] = rpy_to_matrix(rpy)
        poses.append(pose)
    poses = np.array(poses)
    sol = ik(robot, poses)
    valid = np.asarray(sol.valid, dtype=bool).sum(axis=-1)
    if not valid.any():
        return None
    best = sorted(range(len(poses)), key=lambda k: -valid[k])[:2]
    points = tuple(tuple(float(x) for x in poses[k][:3, 3]) for k in best)
    rpy = tuple(tuple(float(x) + 0.0 for x in matrix_to_rpy(poses[k][:3, :3])) for k in best)
    return points, rpy


def _fitted(points, robot, scale):
    """``points`` (m, in the report arm's base frame) scaled by ``scale`` and carried by the robot's
    base transform into the world, rounded to the millimetre; unchanged when ``scale`` is None."""
    if scale is None:
        return tuple(tuple(float(x) for x in p) for p in points)
    import numpy as np

    T = robot.T_world_upright
    return tuple(tuple(round(float(x), 3) + 0.0 for x in T[:3, :3] @ (scale * np.asarray(p)) + T[:3, 3])
                 for p in points)


REPORT_MOTION = Motion(name="report motion", kind="joint", start=REPORT_START, end=REPORT_END,
                       profile="cubic", duration=1.0, branch="front-down")


def default_study() -> Study:
    """The report's study: its arm, its sweep, its IK points, a circle, and its cubic motion."""
    return Study(robot=rrr(), motions=(REPORT_MOTION,))


# ------------------------------------------------------------------------------- checks
def motion_branch_labels(robot, m: Motion) -> tuple | None:
    """The IK branch labels a study motion ``m`` can take on ``robot`` (None: its points are solved
    numerically, with no labels): a 6-joint arm's lines and circles hold the pose (the pose closed
    form's labels), a 4-axis pitch arm's the point and pitch, as does a joint or via motion on it with a
    pitch at every hand point (the position closed form's labels); else the labels of a hand position."""
    from ..kinematics.inverse_analytic import BRANCHES
    from ..kinematics.inverse_pose import POSE_BRANCHES
    from .branch import branch_labels, pitch_arm
    from .cartesian import numeric_path_arm, pose_arm
    from .joint_space import pose_branch_labels

    pitched = pitch_arm(robot)
    if m.kind in ("line", "circle"):
        if numeric_path_arm(robot):  # followed by numeric continuation: no labels
            return None
        return POSE_BRANCHES if pose_arm(robot) else BRANCHES if pitched else branch_labels(robot)
    if m.kind == "joint" and (m.rpy is not None or m.to_rpy is not None):   # between tool poses
        return pose_branch_labels(robot)
    every = m.pitch is not None and (not isinstance(m.pitch, tuple) or all(v is not None for v in m.pitch))
    # a pitch arm solves a point as kinedyn ik does (at the default pitch without one), labelled, unless near
    # searches it over its family
    return BRANCHES if pitched and (every or not m.near) else branch_labels(robot)


def check_study_branches(robot, motions, circle_branches=()) -> tuple[str, str] | None:
    """The first branch label of a study that ``robot`` does not have, as ``(where, message)``
    (``where`` is ``"motion 3"`` or ``"ik.circle"``), or None when every label is one of its
    branches. Run when a study is read, so that a typo is reported before any work."""
    import difflib

    from ..kinematics.inverse_analytic import canonical_branch
    from .branch import branch_labels, pitch_arm
    from .cartesian import numeric_path_arm
    from .points import numbered_label

    position = branch_labels(robot)
    pitched = pitch_arm(robot)
    if numeric_path_arm(robot):
        for i, m in enumerate(motions, 1):
            if m.kind in ("line", "circle") and m.branch is not None:
                return f"motion {i}", (f'branch "{m.branch}": this arm\'s lines and circles are followed by numeric '
                                       "continuation from the start's solution nearest the rest pose, without "
                                       "branch labels; leave the key out")
    wanted = [(f"motion {i}", "branch", m.branch, motion_branch_labels(robot, m)) for i, m in enumerate(motions, 1)
              if m.branch is not None]
    wanted += [("ik.circle", "branches", b, position) for b in circle_branches]
    for i, m in enumerate(motions, 1):
        if m.branch is not None and m.near:
            return f"motion {i}", (f'branch "{m.branch}": give branch (a labelled solution at every hand point) or '
                                   "near (each point's solution by nearness), not both")
    for where, key, label, labels in wanted:
        if labels is None and pitched:
            return where, (f'{key} "{label}": near searches a hand position alone over its family, which has no '
                           "labelled branches: give pitch at every point, or leave near or the key out")
        if labels is None and key == "branch" and numbered_label(label) is not None:
            continue  # the first hand point's numeric solution k, as kinedyn ik numbers them
        if labels is None:
            return where, (f'{key} "{label}": this arm has no closed-form IK, so its solutions have no branch '
                           "labels; leave the key out (or name the first point's numeric solution, \"solution k\", "
                           "as kinedyn ik numbers them)")
        if canonical_branch(label) not in labels:
            close = difflib.get_close_matches(label, labels, n=1)
            hint = f' (did you mean "{close[0]}"?)' if close else ""
            return where, (f'{key}: unknown branch "{label}"{hint}; the branches are '
                           + ", ".join(f'"{b}"' for b in labels))
    return None


# ------------------------------------------------------------------------------ planning
def plan_motion(robot, m: Motion, angle_unit: str = "rad"):
    """The :class:`~kinedyn.planning.Plan` of one study motion; a motion that cannot be carried out
    (or whose fields do not go together) is a :class:`StudyError` naming it, one whose values cannot
    make a motion (a joint value past its limits, limits that cannot time it) a :class:`StudyInputError`.
    The messages, and the plan's warnings, give angles in ``angle_unit`` (the study's: ``"rad"`` or
    ``"deg"``) and name the study's keys (``from_q``, ``to_q``, ``points_q``, ``from``)."""
    from ..trajectory import PathError, TimingError
    from ..trajectory.trapezoidal import TooShortError
    from .motion import JointLimitError, PlanError

    deg = angle_unit == "deg"
    try:
        plan = _planned(robot, m)
    except TimingError as exc:  # the file's own keys (vmax, hand_speed, ...), their values in the study's unit
        raise StudyInputError(f"{m.name}: {exc.renamed({}, _study_limits(robot, m, deg))}") from None
    except JointLimitError as exc:  # a joint value of the file past its joint's limits: bad input, as the CLI's
        raise StudyInputError(f"{m.name}: {exc.text(deg, _study_key(exc, m))}") from None
    except TooShortError as exc:  # a duration too short for vmax/amax: in the study's unit
        revolute = bool(robot.revolute[exc.args_[0]])
        raise StudyInputError(f"{m.name}: " + str(exc.shown(
            {}, math.degrees(1.0) if deg and revolute else 1.0, ("deg" if deg else "rad") if revolute else "m"))
        ) from None
    except (PathError, PlanError) as exc:
        raise StudyError(f"{m.name}: {_study_words(str(exc.shown(deg)), m, deg)}") from None
    except ValueError as exc:
        if m.hand_speed is not None or m.hand_acc is not None:  # no time within the hand's limits
            raise StudyError(f"{m.name}: {' '.join(str(exc).split())}") from None
        raise
    own = {" ".join(str(w).split()): " ".join(w.shown(deg).split())
           for w in getattr(plan.trajectory, "warnings", ()) if hasattr(w, "shown")}
    if deg and own:  # a path's near-singular passages: their joint speeds in deg/s
        plan = dataclasses.replace(plan, warnings=tuple(own.get(w, w) for w in plan.warnings))
    return plan


def _planned(robot, m: Motion):
    """One study motion planned by the library's planner (its errors as the library says them)."""
    from ..transforms import homogeneous, rpy_to_matrix
    from .cartesian import plan_circle, plan_line
    from .joint_space import plan

    if m.kind == "joint":
        start, end = m.start, m.end
        if m.rpy is not None and start is not None:   # tool poses: the end keeps the start's orientation
            start = homogeneous(rpy_to_matrix(m.rpy), start)
        if (m.rpy is not None or m.to_rpy is not None) and end is not None:
            end = homogeneous(rpy_to_matrix(m.rpy if m.to_rpy is None else m.to_rpy), end)
        return plan(robot, start, end, start_q=m.start_q, end_q=m.end_q, profile=m.profile,
                    duration=m.duration, vmax=m.vmax, amax=m.amax, branch=m.branch, pitch=m.pitch,
                    near=_near(m.near), name=m.name)
    if m.kind == "via":
        profile = "cubic" if m.method == "spline" else "quintic"
        if m.points_q is not None:
            q = m.points_q
            return plan(robot, start_q=q[0], end_q=q[-1], via_q=q[1:-1], profile=profile,
                        durations=m.durations, branch=m.branch, name=m.name)
        p = m.points
        return plan(robot, p[0], p[-1], via=p[1:-1], profile=profile, durations=m.durations, branch=m.branch,
                    pitch=m.pitch, near=_near(m.near), name=m.name)
    timing = {"duration": m.duration, "profile": m.profile, "branch": m.branch, "hand_speed": m.hand_speed,
              "hand_acc": m.hand_acc, "name": m.name}
    R0, R1 = (None if r is None else rpy_to_matrix(r) for r in (m.rpy, m.to_rpy))
    if m.kind == "line":
        if (m.start is None and m.start_q is None) or m.end is None:
            raise StudyError(f"{m.name}: a line needs hand positions from (or joint values from_q) and to")
        start, end = m.start, m.end
        if R0 is not None:  # a 6-joint arm: the tool pose at the start (and the end)
            start = homogeneous(R0, m.start)
        if R1 is not None:
            end = homogeneous(R1, m.end)
        return plan_line(robot, start, end, start_q=m.start_q, pitch=m.pitch, **timing)
    if m.kind == "circle":
        return plan_circle(robot, m.center, m.radius, m.normal, start_angle=m.start_angle, sweep=m.sweep,
                           orientation=R0, end_orientation=R1, pitch=m.pitch, **timing)
    raise StudyError(f"{m.name}: unknown kind {m.kind!r} (known: {', '.join(MOTION_KINDS)})")


def _study_words(text: str, m: Motion, deg: bool) -> str:
    """A planner's message (its joint values already in the study's unit) as the study file says it: one
    line; a tool pose's rpy in the study's unit (the planner says it in rad); the library's start_q as a
    line's from_q."""
    from ..transforms import homogeneous, rpy_to_matrix
    from .points import point_text

    text = " ".join(text.split())
    if deg and m.rpy is not None:  # the tool poses at the hand points, as the file gives them
        for p, r in ((m.start, m.rpy), (m.end, m.rpy if m.to_rpy is None else m.to_rpy)):
            if p is not None:
                shown = f"{point_text(p)} rpy ({', '.join(f'{math.degrees(x):.6g}' for x in r)}) deg"
                text = text.replace(point_text(homogeneous(rpy_to_matrix(r), p)), shown)
    if m.kind == "line" and m.start_q is not None:
        text = text.replace("start_q", "from_q")
    return text


def _study_limits(robot, m: Motion, deg: bool) -> dict:
    """A motion's joint limits as its study file gives them: ``vmax`` and ``amax`` (one per joint), in deg/s and
    deg/s^2 for the revolute joints of a degree study (the motion holds them in SI)."""
    import numpy as np

    out = {}
    for key in ("vmax", "amax"):
        if getattr(m, key) is not None:
            v = np.asarray(getattr(m, key), dtype=float).reshape(-1)
            rev = np.asarray(robot.revolute, dtype=bool)[:v.size] if v.size > 1 else np.array([all(robot.revolute)])
            shown = np.where(rev & deg, np.degrees(v), v)
            out[key] = f"{shown[0]:g}" if v.size == 1 else "[" + ", ".join(f"{x:g}" for x in shown[:12]) + "]"
    return out


def _study_key(exc, m: Motion) -> str:
    """The study key a JointLimitError's argument came from: ``from_q``, ``to_q``, or a point of ``points_q``."""
    if m.kind == "via" and m.points_q is not None:
        index = {"start_q": 1, "end_q": len(m.points_q)}.get(exc.key, (exc.index or 0) + 1)
        return f"points_q point {index} of {len(m.points_q)}"
    return {"start_q": "from_q", "end_q": "to_q"}.get(exc.key, exc.name)


def _near(near):
    """A study motion's ``near`` as :func:`~kinedyn.planning.plan` takes it: None, True or joint values."""
    return None if near is None or near is False else True if near is True else near


def plan_study(study: Study) -> tuple:
    """Every motion of ``study`` planned, in the study's order: a tuple of
    :class:`~kinedyn.planning.Plan` (one per ``[[motion]]``, ``plan.name`` its name).

    Raises :class:`StudyError` naming the motion as the file counts them (``motion 2: ...``) for one
    that cannot be carried out.
    """
    plans = []
    for j, m in enumerate(study.motions, 1):
        try:
            plans.append(plan_motion(study.robot, m, study.angle_unit))
        except (StudyError, StudyInputError) as exc:
            text = str(exc)
            raise type(exc)(text if text.startswith(f"motion {j}:") else f"motion {j}: {text}") from None
    return tuple(plans)
