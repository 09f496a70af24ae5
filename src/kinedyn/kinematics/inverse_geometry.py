"""Which closed-form IK an arm has: its geometry, worked out once and kept with the robot.

``ik_geometry(robot)`` reads the arm's joint axes and returns an :class:`IKGeometry`: the
waist-shoulder-elbow geometry for position targets (3-joint arms, :mod:`.inverse_analytic`) and the
6R pose geometry (spherical wrist or three parallel axes, :mod:`.inverse_pose_geometry`), each None
with the reason when the arm does not have it. ``robot.ik_geometry`` is the same value, computed on
first use and kept on the (frozen) Robot; ``ik(robot, target, geometry=...)`` takes one computed by
the caller.
"""

from __future__ import annotations

from dataclasses import dataclass

from .inverse_analytic import FamilyGeometry, NotInFamilyError, family_geometry
from .inverse_lowdof_geometry import LowDofGeometry, lowdof_geometry
from .inverse_pose_geometry import PoseGeometry, pose_geometry


@dataclass(frozen=True, eq=False)
class IKGeometry:
    """The closed forms an arm has.

    Attributes
    ----------
    position : FamilyGeometry or None
        Closed form for tool-point positions (a waist-shoulder-elbow arm), or None.
    pose : PoseGeometry or None
        Closed form for tool poses of a 6R arm (``pose.family`` says which), or None.
    why_not_position, why_not_pose : str
        Why a closed form is missing ("" where it exists).
    dof : int
        The number of joints of the arm it was worked out for.
    lowdof : LowDofGeometry or None
        Closed form for a tool point with a pitch, or a full pose, of a 4- or 5-joint arm with a waist
        and three parallel pitch axes (and a wrist roll), or None.
    why_not_lowdof : str
        Why that closed form is missing ("" where it exists).
    """

    position: FamilyGeometry | None
    pose: PoseGeometry | None
    why_not_position: str
    why_not_pose: str
    dof: int
    lowdof: LowDofGeometry | None = None
    why_not_lowdof: str = ""

    def __str__(self) -> str:
        pos = "closed form" if self.position is not None else f"numeric ({self.why_not_position})"
        pose = (f"closed form ({self.pose.family})" if self.pose is not None
                else f"numeric ({self.why_not_pose})")
        if self.lowdof is not None:
            pose = f"closed form ({self.lowdof.family})"
        return f"IK geometry: positions {pos}; poses {pose}"


def ik_geometry(robot) -> IKGeometry:
    """The closed-form IK geometry of ``robot``, worked out afresh (``robot.ik_geometry`` keeps
    one with the robot).

    It is the geometry of the arm with every joint's ``direction`` +1 (the same DH table, so the
    same arm shapes and branch labels): :func:`kinedyn.kinematics.inverse.ik` solves for those
    joint values and maps them to the robot's own, ``q = direction * q_plus``; the wrist's labels
    where they read q5 as the joint counts it (``PoseGeometry.d5``) keep joint 5's direction."""
    d5 = float(robot.links[4].direction) if robot.dof == 6 else 1.0
    if robot.has_reversed_joints:
        robot = robot.replace(links=[lk.replace(direction=1) for lk in robot.links])
    try:
        position, why_pos = family_geometry(robot), ""
    except NotInFamilyError as exc:
        position, why_pos = None, str(exc)
    try:
        pose, why_pose = pose_geometry(robot, d5=d5), ""
    except NotInFamilyError as exc:
        pose, why_pose = None, str(exc)
    try:
        lowdof, why_low = lowdof_geometry(robot), ""
    except NotInFamilyError as exc:
        lowdof, why_low = None, str(exc)
    return IKGeometry(position=position, pose=pose, why_not_position=why_pos, why_not_pose=why_pose,
                      dof=robot.dof, lowdof=lowdof, why_not_lowdof=why_low)
