"""Checks of a planned motion that warn rather than refuse: a hand that wanders far from the way
between its points, and an elbow that swings over the arm's head.

Both are legal motions, and both usually mean the planner (or the user) picked an IK solution at
one end that is far from the other: the engineer's pick-and-place that takes the place point over
the head arcs the hand up to z = 0.8 m and needs a shoulder motor 2.4 times the size. The rules,
as docs/conventions.md ("Motion warnings") states them:

- **The hand leaves its box.** The box is spanned by the hand points of the motion's waypoints
  (its two ends, and its via points). On an arm whose first joint is a revolute waist it is taken
  in the waist's cylindrical coordinates, the height along the waist axis and the distance from
  it, so that the arc of a waist swing (which keeps both) is no detour; on other arms in x, y, z.
  The motion is flagged where the hand leaves the box by more than the margin,
  ``max(BOX_MARGIN * diagonal, BOX_MARGIN_REACH * reach)``: 10 % of the diagonal of the
  waypoints' (x, y, z) box, and at least 5 % of the arm's reach (``Robot.reach``), so that a
  short move is not flagged for a few millimetres.
- **The elbow passes over the head.** On an arm with a revolute waist, shoulder and elbow (the
  shoulder axis not parallel to the waist axis), a motion that turns the arm over: the hand ends
  on the other side of the waist axis than it started, as seen in the arm's own plane (the plane
  of the upper arm's swing, which turns with the waist), and on the way the elbow point (on joint
  3's axis) passes from one side of the waist axis to the other in that plane while above the
  shoulder point (on joint 2's axis), "above" being along the waist axis pointed against gravity. That is the upper arm
  swinging up through the vertical, from reaching forward to reaching back over the arm's head;
  the motion that swings the waist half a turn instead keeps the hand on its side and is not
  flagged, nor is an upper arm that only sways about the vertical.

Joint-space motions (:func:`kinedyn.plan`, study kinds ``joint`` and ``via``) are checked for both
when planned; lines and circles (:func:`kinedyn.plan_line`, :func:`kinedyn.plan_circle`) for the
elbow only (their hand path is the one asked for, so it is no detour): ``Plan.checks`` holds the
:class:`MotionWarning` records and ``Plan.warnings`` their lines.
The check samples the motion at :data:`SAMPLES` instants, evenly in time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The margin of the hand's box: this fraction of the diagonal of the waypoints' (x, y, z) box ...
BOX_MARGIN = 0.10
#: ... and at least this fraction of the arm's reach.
BOX_MARGIN_REACH = 0.05
#: The instants a motion is checked at, evenly spread over its duration (both ends included).
SAMPLES = 401

KINDS = ("hand-detour", "elbow-over-head")


@dataclass(frozen=True)
class MotionWarning:
    """One warning about a planned motion.

    Attributes
    ----------
    kind : str
        ``"hand-detour"`` (the hand leaves the box of its waypoints by more than the margin) or
        ``"elbow-over-head"``.
    t : float
        When, s: where the hand is farthest outside its box; when the elbow crosses over the head.
    distance : float
        How far, m: the hand's distance outside the box; the elbow's height above the shoulder
        point as it crosses.
    margin : float
        The hand's margin, m (0 for the elbow).
    point : tuple of 3 floats
        The hand point farthest out, or the elbow point as it crosses, m (world frame).
    message : str
        One line saying all of it (without the motion's name).
    """

    kind: str
    t: float
    distance: float
    margin: float
    point: tuple
    message: str

    def __str__(self) -> str:
        return self.message


def _fmt(p) -> str:
    return "(" + ", ".join(f"{round(float(x), 4) + 0.0:g}" for x in p) + ")"


def box_margin(robot, points) -> float:
    """The margin (m) by which the hand may leave the box of ``points`` (k, 3), m."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    diagonal = float(np.linalg.norm(pts.max(0) - pts.min(0)))
    return max(BOX_MARGIN * diagonal, BOX_MARGIN_REACH * float(robot.reach))


def _up(robot, axis):
    """The waist axis direction pointed against gravity (as it is where gravity is across it or 0)."""
    g = np.asarray(robot.gravity, dtype=float)
    return -axis if float(axis @ g) > 0 else axis


def motion_warnings(robot, plan, *, samples: int = SAMPLES, kinds=KINDS) -> tuple:
    """The warnings of a planned motion: a hand detour, an elbow over the head.

    Parameters
    ----------
    robot : Robot
    plan : Plan
        A planned motion (its ``trajectory`` and ``waypoints`` are used).
    samples : int
        Instants checked, evenly over the duration.
    kinds : tuple of str
        The checks to make, of :data:`KINDS` (a line or circle: ``("elbow-over-head",)``).

    Returns
    -------
    tuple of MotionWarning
        At most one of each kind (the worst hand point, the first crossing), in the order of
        :data:`KINDS`; empty for a motion that does neither.
    """
    from ..kinematics import joint_axes, tool_position

    t = np.linspace(0.0, float(plan.duration), int(samples))
    q = np.asarray(plan.trajectory.sample(t)[0], dtype=float).reshape(t.size, robot.dof)
    hand = tool_position(robot, q)
    ends = tool_position(robot, np.array([w.q for w in plan.waypoints]))
    axis, point = joint_axes(robot, q)
    out = []
    detour = hand_detour(robot, t, hand, ends, axis[0, 0], point[0, 0]) if "hand-detour" in kinds else None
    if detour is not None:
        out.append(detour)
    elbow = elbow_over_head(robot, t, axis, point, hand) if "elbow-over-head" in kinds else None
    if elbow is not None:
        out.append(elbow)
    return tuple(out)


def hand_detour(robot, t, hand, ends, waist_axis=None, waist_point=None) -> MotionWarning | None:
    """The hand's worst excursion outside the box of its waypoints ``ends`` (k, 3), m, if it is
    more than the margin. ``hand`` (N, 3) at times ``t`` (N,). With a waist (the first joint
    revolute, ``waist_axis`` (3,) and ``waist_point`` (3,) given) the box is in height along the
    waist axis and distance from it; else in x, y, z."""
    margin = box_margin(robot, ends)
    if robot.revolute[0] and waist_axis is not None:
        up = _up(robot, np.asarray(waist_axis, dtype=float))

        def coords(p):
            rel = np.asarray(p) - waist_point
            h = rel @ up
            return np.stack([h, np.linalg.norm(rel - h[..., None] * up, axis=-1)], -1)

        where = "; in height and distance from the waist axis"
        c, e = coords(hand), coords(ends)
    else:
        where = ""
        c, e = np.asarray(hand), np.asarray(ends)
    lo, hi = e.min(0), e.max(0)
    out = np.linalg.norm(np.maximum(lo - c, 0.0) + np.maximum(c - hi, 0.0), axis=-1)
    k = int(np.argmax(out))
    if out[k] <= margin:
        return None
    what = "its end points" if len(ends) == 2 else f"its {len(ends)} waypoints"
    p = tuple(float(x) for x in hand[k])
    return MotionWarning(
        kind="hand-detour", t=float(t[k]), distance=float(out[k]), margin=margin, point=p,
        message=(f"the hand leaves the box of {what} by {out[k]:.3g} m (margin {margin:.3g} m{where}): "
                 f"at t = {t[k]:.3g} s it is at {_fmt(p)} m"))


def elbow_over_head(robot, t, axis, point, hand) -> MotionWarning | None:
    """The first time the elbow crosses over the head in a motion that turns the arm over, or None
    (also for an arm without a revolute waist, shoulder and elbow). ``axis``, ``point`` (N, n, 3):
    the joint axes at times ``t`` (N,), as :func:`kinedyn.kinematics.joint_axes` gives them;
    ``hand`` (N, 3) the hand points."""
    if robot.dof < 3 or not all(robot.revolute[:3]):
        return None
    waist = axis[0, 0]
    if np.linalg.norm(np.cross(waist, axis[0, 1])) < 0.5:  # the shoulder does not lift the arm
        return None
    up = _up(robot, waist)
    across = np.cross(up, axis[:, 1])        # horizontal, perpendicular to the shoulder axis: the arm's plane
    across /= np.linalg.norm(across, axis=-1, keepdims=True)
    elbow = point[:, 2]
    side = np.einsum("ij,ij->i", elbow - point[:, 0], across)   # which side of the waist axis
    height = (elbow - point[:, 1]) @ up                          # above the shoulder point
    reach = np.einsum("ij,ij->i", hand[[0, -1]] - point[[0, -1], 0], across[[0, -1]])
    tiny = 1e-9 * float(robot.reach)
    if not (abs(reach[0]) > tiny and abs(reach[1]) > tiny and reach[0] * reach[1] < 0):
        return None  # the hand ends on the side of the waist axis it started on: the arm did not turn over
    cross = np.flatnonzero((side[:-1] * side[1:] < 0) & (height[:-1] > 0) & (height[1:] > 0))
    if cross.size == 0:
        return None
    k = int(cross[0])
    w = side[k] / (side[k] - side[k + 1])    # the crossing, linearly between the two samples
    tc = float(t[k] + w * (t[k + 1] - t[k]))
    h = float(height[k] + w * (height[k + 1] - height[k]))
    p = tuple(float(x) for x in elbow[k] + w * (elbow[k + 1] - elbow[k]))
    return MotionWarning(
        kind="elbow-over-head", t=tc, distance=h, margin=0.0, point=p,
        message=(f"the elbow passes over the head at t = {tc:.3g} s, {h:.3g} m above the shoulder (at {_fmt(p)} m): "
                 "the arm turns over, from reaching to one side of its waist axis to reaching to the other"))
