"""Which closed form a 4- or 5-joint arm has for tool orientations, read from its joint axes.

The family: a waist (axis 1), then three parallel pitch axes 2, 3, 4 at right angles to it (desktop
and palletising arms), and for five joints a wrist roll, axis 5, at right angles to the pitch axes.
Joints 2-4 then move every point of the arm in one plane across axis 2 (the arm's plane, which
the waist turns), and the tool's direction within that plane is ``theta = q2 + q3 + q4`` (signed by
the axes' directions): position plus *pitch* (:mod:`.inverse_lowdof`) fixes all four joints.

As for the 6R closed forms (:mod:`.inverse_pose_geometry`), the axes are read at q = 0 (unit
directions h_i through points o_i, in the world), so either DH convention, joint offsets, base and
tool are all folded in, and no flag is needed.

**The approach direction** (what *pitch* measures, see docs/conventions.md): the tool frame's z axis
when it lies across the pitch axes (a tool frame set so that z points out of the gripper, the usual
"approach" vector); when the tool frame's z axis lies along the pitch axes (no tool frame set, or one
set by an offset only: the tool frame is then the last joint's, whose z is axis 4) it is the tool
frame's x axis, which in DH is the last link's direction (from axis 4 towards the tool point when the
tool point is off axis 4). On a 5-axis arm the approach direction must lie along axis 5 (the roll
turns the tool about it), for pitch alone to fix the arm up to that roll.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .inverse_analytic import NotInFamilyError, front_sign, up_sign
from .inverse_pose_geometry import PlanarArm, zero_pose_axes

FAMILIES = ("waist and three pitch axes", "waist, three pitch axes and a wrist roll")

_ANGLE_TOL = 1e-9   # |sin| (or |cos|) below which two axes count as parallel (perpendicular)
_LENGTH_TOL = 1e-9  # fraction of the arm's size within which two axes coincide


@dataclass(frozen=True, eq=False)
class LowDofGeometry(PlanarArm):
    """The closed-form geometry of a 4- or 5-joint pitch arm, in the world frame at q = 0 (m, rad).

    Plane coordinates: a point x of the arm's plane (with the waist turned back to q1 = 0) is the 2-D
    vector ``((x - o2) . r0, (x - o2) . h1)`` (horizontal out, and along the waist axis: "up" for a
    floor-mounted arm); a turn by t about ``h`` is a turn by +t in these coordinates.

    Attributes
    ----------
    family : str
        One of :data:`FAMILIES`.
    dof : int
        4 or 5.
    h1, o1 : ndarray (3,)
        The waist axis: unit direction and a point.
    h : ndarray (3,)
        Unit direction of axis 2; axes 3 and 4 are parallel to it.
    r0 : ndarray (3,)
        ``h1 x h``: the horizontal direction of the arm's plane at q1 = 0 (the plane's normal ``h``).
    s : ndarray (3,)
        +1 or -1: axes 2, 3, 4 pointing the way of ``h`` or against it.
    o : ndarray (n, 3)
        A point on each axis.
    R0, p0 : ndarray (3, 3), (3,)
        Tool orientation and tool point at q = 0.
    o2_plane : ndarray (2,)
        ``((o2 - o1) . r0, (o2 - o1) . h1)``: axis 2 in plane coordinates taken from axis 1.
    upper, fore : ndarray (2,)
        Axis 2 to axis 3, axis 3 to axis 4 (plane coordinates).
    hand : ndarray (2,)
        Axis 4 to the tool point (plane coordinates; 4 joints, or 5 with q5 = 0).
    d : float
        Offset of the tool point along ``h`` from axis 1, ``h . (p0 - o1)`` (5 joints: at q5 = 0).
    up : float
        +1, or -1 where the waist axis ``h1`` points down as the arm stands (against gravity, or the
        world's z without gravity; :func:`~.inverse_analytic.up_sign`): the pitch is measured towards
        world up for a floor- or ceiling-mounted arm (towards +h1 for a waist axis across it), and the
        elbow of an **up** solution lies above the line from axis 2 to axis 4 in that sense.
    front : float
        +1, or -1 where the shoulder offset (axis 2 beside axis 1 along ``r0``) points along -r0, or,
        without one, where the arm reaches to the -r0 side of axis 1 at q = 0 (the tool point; for 5
        joints axis 5's point nearest it) and reaches out there, or, where it stands upright at q = 0,
        where the base frame's x axis points along -r0, or, where that lies along ``h``, where the
        lateral offset along ``h`` (``d``; ``d5`` for 5 joints) is negative
        (:func:`~.inverse_analytic.front_sign`): the q1 root that is called front (the arm facing the
        target), as for the other closed forms, whichever way axis 2 is described.
    approach : ndarray (3,) or None
        The approach direction at q = 0 (unit, across ``h``), or None (``why_no_pitch`` says why).
    approach_axis : str
        ``"z"`` or ``"x"``: which tool axis is the approach direction ("" if none).
    why_no_pitch : str
        Why pitch is not defined for this arm ("" if it is).
    h5, o5 : ndarray (3,) or None
        5 joints: the roll axis, and on it the point nearest the tool point.
    roll_hand : ndarray (2,) or None
        5 joints: axis 4 to ``o5`` (plane coordinates).
    d5 : float
        5 joints: offset of axis 5 along ``h`` from axis 1.
    tool_on_roll : bool
        5 joints: the tool point lies on axis 5 (the roll then does not move it).
    scale : float
        The arm's size (m); length tolerances are relative to it.
    """

    family: str
    dof: int
    h1: np.ndarray
    o1: np.ndarray
    h: np.ndarray
    r0: np.ndarray
    s: np.ndarray
    o: np.ndarray
    R0: np.ndarray
    p0: np.ndarray
    o2_plane: np.ndarray
    upper: np.ndarray
    fore: np.ndarray
    hand: np.ndarray
    d: float
    up: float
    front: float
    approach: np.ndarray | None
    approach_axis: str
    why_no_pitch: str
    h5: np.ndarray | None
    o5: np.ndarray | None
    roll_hand: np.ndarray | None
    d5: float
    tool_on_roll: bool
    scale: float

    def plane(self, v) -> np.ndarray:
        """Plane coordinates (2,) of a world vector v (3,) at q = 0 (no origin shift)."""
        v = np.asarray(v, dtype=float)
        return np.array([float(v @ self.r0), float(v @ self.h1)])


WHY = ("the closed form for tool orientations of 4- and 5-joint arms needs revolute joints: a waist "
       "(axis 1), three parallel pitch axes 2, 3, 4 at right angles to it, and for 5 joints a wrist roll "
       "(axis 5) at right angles to them")


def lowdof_geometry(robot) -> LowDofGeometry:
    """The geometry of ``robot`` (every joint's direction taken as +1, as
    :func:`kinedyn.kinematics.inverse_geometry.ik_geometry` does), worked out afresh.

    Raises
    ------
    NotInFamilyError
        When the arm is not of the family; the message says which condition fails.
    """
    n = robot.dof
    if n not in (4, 5):
        raise NotInFamilyError(f"{WHY}; this arm has {n} joints")
    if not bool(np.all(robot.revolute)):
        raise NotInFamilyError(f"{WHY}; this arm's joints are {', '.join(lk.joint for lk in robot.links)}")
    hs, o, T0 = zero_pose_axes(robot)
    size = max(robot.reach, float(np.max(np.abs(o))), 1e-300)
    ltol = _LENGTH_TOL * size
    h1, h = hs[0], hs[1]
    for i in (2, 3):
        if np.linalg.norm(np.cross(hs[i], h)) > _ANGLE_TOL:
            raise NotInFamilyError(f"{WHY}; here axis {i + 1} is not parallel to axis 2")
    if abs(float(h1 @ h)) > _ANGLE_TOL:
        raise NotInFamilyError(f"{WHY}; here axis 1 is not at right angles to axes 2-4")
    if n == 5 and abs(float(hs[4] @ h)) > _ANGLE_TOL:
        raise NotInFamilyError(f"{WHY}; here axis 5 is not at right angles to axes 2-4")
    r0 = np.cross(h1, h)
    o1 = o[0]
    R0, p0 = T0[:3, :3], T0[:3, 3]

    def plane(v):
        return np.array([float(v @ r0), float(v @ h1)])

    upper, fore = plane(o[2] - o[1]), plane(o[3] - o[2])
    for name, v in (("axes 2 and 3", upper), ("axes 3 and 4", fore)):
        if math.hypot(*v) <= ltol:
            raise NotInFamilyError(f"{WHY}; here {name} coincide")
    s = np.array([1.0 if hs[i] @ h > 0 else -1.0 for i in (1, 2, 3)])
    a1 = float((o[1] - o1) @ r0)
    h5 = o5 = roll_hand = None
    d5, on_roll = 0.0, True
    if n == 5:
        h5 = hs[4]
        o5 = o[4] + h5 * float((p0 - o[4]) @ h5)   # the point of axis 5 nearest the tool point
        roll_hand = plane(o5 - o[3])
        d5 = float(h @ (o5 - o1))
        on_roll = bool(np.linalg.norm(p0 - o5) <= ltol)
    # front as for the 6R closed forms (front_sign): by the shoulder offset a1, else by the side of axis 1
    # the arm reaches to at q = 0 (the tool point, or axis 5's point nearest it) where it reaches out
    # there, else by the side the base's x points to, else by the lateral offset along h (of the tool
    # point, or of axis 5 for 5 joints): each flips
    # with the direction of axis 2 (as r0 and the roots of q1 do), so that front does not follow which
    # way axis 2 was described
    lateral = float(h @ (p0 - o1)) if n == 4 else d5
    hand = (p0 if n == 4 else o5) - o1
    front = front_sign(a1, float(hand @ r0), float((hand - (o[1] - o1)) @ h1), lateral, size,
                       float(r0 @ np.asarray(robot.T_world_base, dtype=float)[:3, 0]))
    z, x = R0[:, 2], R0[:, 0]
    approach, axis, why = None, "", ""
    if abs(float(z @ h)) <= _ANGLE_TOL:
        approach, axis = z, "z"
    elif np.linalg.norm(np.cross(z, h)) <= _ANGLE_TOL:
        approach, axis = x, "x"
    else:
        why = ("the tool frame's z axis is neither across the pitch axes (the approach direction) nor along "
               "them (then its x axis is the approach direction)")
    if approach is not None and n == 5 and np.linalg.norm(np.cross(approach, h5)) > _ANGLE_TOL:
        why = (f"the approach direction (the tool frame's {axis} axis) is not along axis 5, so the wrist roll "
               "would change the pitch; give a full pose instead")
        approach, axis = None, ""
    return LowDofGeometry(
        family=FAMILIES[n - 4], dof=n, h1=h1, o1=o1, h=h, r0=r0, s=s, o=o, R0=R0, p0=p0,
        o2_plane=plane(o[1] - o1), upper=upper, fore=fore, hand=plane(p0 - o[3]), d=float(h @ (p0 - o1)),
        up=up_sign(robot, h1), front=front, approach=approach, approach_axis=axis,
        why_no_pitch=why, h5=h5, o5=o5, roll_hand=roll_hand, d5=d5, tool_on_roll=on_roll, scale=size)
