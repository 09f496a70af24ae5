"""What :func:`~kinedyn.report.compute.compute_study` hands the report's sections: small frozen records.

Every number of a report is computed before anything is drawn, into the records here; a section reads
them by attribute (``page.data.motions[0].peak_tau``) and ``data/results.json`` is them as JSON, key by
key (:func:`to_json`: each record's fields in order, without those that are not data).

Shapes use ``n`` for the robot's joints and ``N`` for the samples of a motion or sweep. Units are SI:
m, rad, s, N m (N and m/s for a prismatic joint).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Assumptions", "CircleRun", "CramerRun", "Errata", "IKRow", "IKTable", "KinematicStudy", "MassMatrixErratum",
           "MatlabShoulder", "MotionData", "ReportCoefficients", "ReportDiffers", "Requirements",
           "StudyResults", "SweepData", "Theta2Point", "TorqueLengths", "XOverC1", "to_json"]

#: A field that is not part of the JSON (an object, not a number: the study, the robot, a trajectory).
_NOT_JSON = {"json": False}
#: A field left out of the JSON when it is None (it does not apply to this record).
_IF_SET = {"omit_none": True}


def to_json(record) -> dict:
    """One record as a dict of its fields, in field order, for ``results.json`` and ``--json``.

    Fields marked as not data are left out, and so are those that do not apply (None where the field
    says so); nested records, numpy arrays and floats are left for the JSON writer to convert.
    """
    custom = getattr(record, "json_items", None)
    if custom is not None:
        return dict(custom())
    return {f.name: getattr(record, f.name) for f in dataclasses.fields(record)
            if f.metadata.get("json", True)
            and not (f.metadata.get("omit_none") and getattr(record, f.name) is None)}


# --- inverse kinematics ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class IKRow:
    """One IK solution, checked by forward kinematics."""

    branch: str  #: the branch label (e.g. "front-down"), or "solution k" for a numeric solver
    q: np.ndarray  #: (n,) joint values, rad or m (NaN where the solver found none)
    valid: bool  #: a solution the robot can take: reaches the target and lies within the joint limits
    reaches: bool  #: puts the tool on the target, whatever the joint limits
    within_limits: bool  #: ``q`` inside the joint limits (angles by the rule of docs/conventions.md, "Angles")
    residual: float | None  #: m, distance from FK of ``q`` to the target; None when ``q`` is not finite
    #: rad, the angle between the tool frame at ``q`` and a pose target's (None: not finite, or a position)
    orientation_residual: float | None = None

    @property
    def verdict(self) -> str:
        """The word every table prints for ``valid``: "yes", "no (limits)" (reaches the target outside
        the joint limits) or "no"."""
        return "yes" if self.valid else ("no (limits)" if self.reaches else "no")


@dataclass(frozen=True, eq=False)
class IKTable:
    """Every IK solution for one target (:func:`kinedyn.report.kinematics.ik_table`)."""

    target: np.ndarray  #: (3,) hand position, m, or (4, 4) tool pose
    reachable: bool
    reason: str  #: why not reachable, or what is special about the target ("" when nothing is)
    method: str  #: the solver ("analytic", "numeric", ...)
    note: str
    boundary: bool  #: on the workspace boundary (arm stretched or folded): two branches coincide
    waist_axis: bool  #: on the waist axis: q1 is free
    solutions: tuple[IKRow, ...]
    #: the arm has more joints than the target fixes, so its solutions form a continuum and the one shown
    #: is the one nearest a reference (q = 0 moved into the joint limits)
    redundant: bool = False

    @property
    def pose(self) -> bool:
        """The target is a tool pose (4, 4), so each row has an orientation residual."""
        return np.shape(self.target) == (4, 4)

    def json_items(self):
        rows = [to_json(r) for r in self.solutions]
        if not self.pose:
            for r in rows:
                del r["orientation_residual"]
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)} | {"solutions": rows}


@dataclass(frozen=True, eq=False)
class CramerRun:
    """The original report's Cramer's rule for theta2, re-run as printed on one target
    (:func:`kinedyn.report.kinematics.report_cramer_theta2`). Angles in rad."""

    theta1: float
    c3: float
    s3: float
    theta3: float  #: the report's theta1 and theta3, which are right
    det: float  #: the denominator (DMS = DMC)
    det_s2: float  #: the numerator of s2 (NMS)
    det_c2: float  #: the numerator of c2 (NMC)
    s2: float | None  #: None when ``det`` is exactly 0
    c2: float | None
    theta2: float | None  #: atan2(s2, c2) wrapped to (-pi, pi]


@dataclass(frozen=True, eq=False)
class Theta2Point:
    """The report's theta2 at one of its points beside ours."""

    point: str  #: "start" or "end"
    target: np.ndarray  #: (3,) m
    report_theta2: float  #: rad, as printed
    theta2: float | None  #: rad, ours on the report's branch
    report_q: np.ndarray  #: (3,) rad, the report's joint angles
    q: np.ndarray | None  #: (3,) rad, ours
    branch: str | None  #: the branch the report's angles lie on
    report_hand: np.ndarray  #: (3,) m, where the report's angles put the hand
    report_miss: float  #: m, how far that is from the target
    cramer: CramerRun


@dataclass(frozen=True, eq=False)
class ReportDiffers:
    """Where the original report's theta2 differs: per point, and why (two paragraphs)."""

    points: tuple[Theta2Point, ...]
    why: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class KinematicStudy:
    """The kinematic part of the report's study (:func:`kinedyn.report.kinematics.kinematic_study`)."""

    robot: object = field(metadata=_NOT_JSON)  #: the Robot
    dh_rows: object  #: ``robot.dh_rows()``
    hand_at_q0: np.ndarray  #: (3,) m
    points: Mapping[str, IKTable]  #: "start" and "end"
    #: per point, the branch the report's angles lie on (None: not the report's arm)
    report_branch: Mapping[str, str | None]
    report_differs: ReportDiffers | None  #: None for any arm but the report's


# --- the study ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Assumptions:
    """What the study's numbers rest on, as the robot model has it
    (:func:`~kinedyn.report.compute.assumptions`): the report's "Assumptions" box."""

    gravity: np.ndarray  #: (3,) m/s^2, world frame
    #: per link: "rod", "isotropic", "cylinder" (uniform bars from the link origin to twice the com),
    #: "tensor" (given), "point mass" (a tensor of zeros), "massless" (mass 0), "inertia only" (mass 0,
    #: a tensor given), "none" (no mass properties)
    inertia_model: tuple[str, ...]
    link_mass: tuple[float | None, ...]  #: per link, kg (None: no mass properties)
    cylinder_radius: tuple[float | None, ...]  #: per link, m ("cylinder" only)
    tool_xyz: np.ndarray  #: (3,) m, the tool point in the last link's frame
    tool_rpy: np.ndarray  #: (3,) rad, the tool frame's roll, pitch, yaw in the last link's frame
    payload_mass: float | None  #: kg (None: no payload)
    payload_com: np.ndarray | None  #: (3,) m, in the tool frame
    payload_inertia: str | None  #: "point mass" or "tensor" (about its com)
    revolute: tuple[bool, ...]  #: per joint: revolute (else prismatic)
    gear_ratio: np.ndarray  #: (n,) motor turns per joint turn
    motor_inertia: np.ndarray  #: (n,) kg m^2, motor side
    reflected_inertia: np.ndarray  #: (n,) kg m^2 (kg), motor_inertia * gear_ratio^2, joint side
    viscous: np.ndarray  #: (n,) N m s/rad (N s/m), joint side
    coulomb: np.ndarray  #: (n,) N m (N), while the joint moves forward
    coulomb_negative: np.ndarray  #: (n,) N m (N), while it moves backward
    #: the parts the joint torques are split into: "inertial", "coriolis", "gravity", then "friction"
    #: and "rotor" where the model has them (the others are zero)
    torque_parts: tuple[str, ...]

    @property
    def friction(self) -> bool:
        """The model has joint friction (viscous or Coulomb on some joint)."""
        return "friction" in self.torque_parts

    @property
    def rotor(self) -> bool:
        """The model has rotor inertia on some joint."""
        return "rotor" in self.torque_parts


@dataclass(frozen=True, eq=False)
class SweepData:
    """The forward-kinematics sweep: q from 0 to the study's ``sweep_to``, linear in time."""

    t: np.ndarray  #: (N,) s
    q: np.ndarray  #: (N, n)
    hand: np.ndarray  #: (N, 3) m, the tool point


@dataclass(frozen=True, eq=False)
class CircleRun:
    """The hand on the study's circle on one branch: samples and checks, or the error that stopped it."""

    branch: str
    t: np.ndarray | None = field(default=None, metadata=_IF_SET)  #: (N,) s
    q: np.ndarray | None = field(default=None, metadata=_IF_SET)  #: (N, n)
    hand: np.ndarray | None = field(default=None, metadata=_IF_SET)  #: (N, 3) m
    path_error: float | None = field(default=None, metadata=_IF_SET)  #: m, max distance from the circle
    min_manipulability: float | None = field(default=None, metadata=_IF_SET)  #: the least over the samples
    error: str | None = field(default=None, metadata=_IF_SET)  #: why this branch could not follow it


#: What the JSON of a motion says about how it was planned, per kind (after name, kind, profile).
_PLAN_KEYS = {"joint": ("q0", "qf", "branch_start", "branch_end", "start", "end"), "via": ("points_q", "branch"),
              "line": ("branch", "start", "end"), "circle": ("branch", "center", "radius", "normal")}
_SAMPLE_KEYS = ("t", "q", "qd", "qdd", "duration", "hand", "coefficients", "peak_qd", "peak_qd_t", "peak_qdd",
                "peak_qdd_t")
_TORQUE_KEYS = ("torque", "power", "peak_tau", "peak_tau_t", "rms_tau", "peak_power", "peak_power_t", "part_peaks",
                "parts_at_peak")


@dataclass(frozen=True, eq=False)
class MotionData:
    """One planned and sampled motion (:func:`kinedyn.report.compute.motion_data`).

    How it was planned (which fields apply depends on ``kind``), its samples, its peaks and, for a
    robot with mass properties, its torques (else those fields are None). Peaks are of the absolute
    value, per joint, with the time at which they occur.
    """

    name: str
    kind: str  #: "joint", "via", "line" or "circle"
    profile: str  #: the time law ("cubic", "quintic", "trapezoidal", "spline", "quintic-blend")
    traj: object = field(metadata=_NOT_JSON)  #: the trajectory object
    t: np.ndarray  #: (N,) s
    q: np.ndarray  #: (N, n)
    qd: np.ndarray  #: (N, n)
    qdd: np.ndarray  #: (N, n)
    duration: float  #: s
    hand: np.ndarray  #: (N, 3) m, the tool point
    coefficients: np.ndarray | None  #: (n, k) polynomial coefficients a_i0..., a joint motion's single piece
    peak_qd: np.ndarray  #: (n,) rad/s
    peak_qd_t: np.ndarray  #: (n,) s
    peak_qdd: np.ndarray  #: (n,) rad/s^2
    peak_qdd_t: np.ndarray  #: (n,) s
    q0: np.ndarray | None = None  #: joint: (n,) the start
    qf: np.ndarray | None = None  #: joint: (n,) the end
    branch_start: str | None = None  #: joint: the IK branch of the start (None: given in joints)
    branch_end: str | None = None
    start: tuple | None = None  #: joint, line: (3,) m, the start hand position (None: given in joints)
    end: tuple | None = None
    points_q: np.ndarray | None = None  #: via: (k, n) the via points in joints
    points: tuple | None = None  #: via: the hand points it was given (None: given in joints)
    branch: str | None = None  #: via with hand points, line, circle: the IK branch
    center: tuple | None = None  #: circle: (3,) m
    radius: float | None = None  #: circle: m
    normal: tuple | None = None  #: circle: (3,)
    hand_speed: float | None = None  #: m/s, the hand's speed limit it was timed to (None: not asked)
    hand_acc: float | None = None  #: m/s^2
    #: (N, n) N m each: "inertial", "coriolis", "gravity", "friction", "rotor" and their "total"
    #: (:func:`kinedyn.dynamics.torque_components`; a part the robot does not have is zeros)
    torque: Mapping[str, np.ndarray] | None = None
    power: np.ndarray | None = None  #: (N, n) W, tau q'
    peak_tau: np.ndarray | None = None  #: (n,) N m
    peak_tau_t: np.ndarray | None = None  #: (n,) s
    rms_tau: np.ndarray | None = None  #: (n,) N m, time-weighted over the motion
    peak_power: np.ndarray | None = None  #: (n,) W
    peak_power_t: np.ndarray | None = None  #: (n,) s
    part_peaks: Mapping[str, np.ndarray] | None = None  #: (n,) each, the peak of each torque part
    #: (n,) each, N m: every part (and the total) at the sample of each joint's peak |tau| (signed: the
    #: parts add up to the total there)
    parts_at_peak: Mapping[str, np.ndarray] | None = None
    #: the planner's warnings, one line each (kinedyn.planning.motion_warnings: hand detour, elbow over the head)
    warnings: tuple = ()

    def json_items(self):
        keys = ["name", "kind", "profile", *_PLAN_KEYS[self.kind], "hand_speed", "hand_acc", "warnings",
                *_SAMPLE_KEYS]
        if self.kind == "via" and self.points is None:
            keys.remove("branch")
        if self.torque is not None:
            keys += _TORQUE_KEYS
        return {k: getattr(self, k) for k in keys}


@dataclass(frozen=True, eq=False)
class Requirements:
    """What each joint's motor must deliver over all the study's motions
    (:func:`~kinedyn.report.compute.requirements`)."""

    peak_torque: np.ndarray  #: (n,) N m (N), the largest over the motions
    rms_torque: np.ndarray  #: (n,) N m, over the motions done one after another
    peak_speed: np.ndarray  #: (n,) rad/s (m/s)
    peak_power: np.ndarray  #: (n,) W
    unit_torque: tuple[str, ...]  #: per joint, "N m" or "N"
    unit_speed: tuple[str, ...]  #: per joint, "rad/s" or "m/s"


# --- where the original report differs ------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class MatlabShoulder:
    """The report's MATLAB code puts d = L1 on joint 2: the hand at q = 0 with it and without."""

    lengths: tuple[float, float, float]  #: m
    matlab_hand: np.ndarray  #: (3,) m
    hand: np.ndarray  #: (3,) m


@dataclass(frozen=True, eq=False)
class ReportCoefficients:
    """The joint cubics: the report's and ours, (3, 4) each (a_i0..a_i3, rad and s)."""

    report: np.ndarray
    ours: np.ndarray


@dataclass(frozen=True, eq=False)
class MassMatrixErratum:
    """The report's mass matrix (rows 2 and 3, as printed) beside ours at one configuration."""

    q: np.ndarray  #: (3,) rad
    report_rows_23: np.ndarray  #: (2, 3) kg m^2
    report_M23: float
    report_M32: float
    ours: np.ndarray  #: (3, 3) kg m^2
    asymmetry: float  #: max |M - M^T| of ours
    min_eig: float  #: smallest eigenvalue of ours


@dataclass(frozen=True, eq=False)
class TorqueLengths:
    """Peak torques along the report's motion with the lengths its torque script uses, and the right ones."""

    peak_wrong: np.ndarray  #: (3,) N m with L = (1, 1, 1)
    peak_right: np.ndarray  #: (3,) N m with L = (1, 3, 3)


@dataclass(frozen=True, eq=False)
class XOverC1:
    """The report's x / c1 at a target with x = 0, and our IK there."""

    target: tuple[float, float, float]  #: m
    c1: float
    x_over_c1: float
    r: float  #: m, the right distance from the waist axis
    ik: IKTable


@dataclass(frozen=True, eq=False)
class Errata:
    """The original report's mistakes, each computed beside the right value (DESIGN.md errata)."""

    matlab_d_on_joint2: MatlabShoulder
    theta2: ReportDiffers
    coefficients: ReportCoefficients | None = field(metadata=_IF_SET)  #: None without the report's motion
    solution_count: tuple[int, ...]  #: valid IK solutions per study point
    mass_matrix: MassMatrixErratum
    torque_lengths: TorqueLengths | None = field(metadata=_IF_SET)  #: None without the report's motion
    x_over_c1: XOverC1


@dataclass(frozen=True, eq=False)
class StudyResults:
    """Every number of a study's report, computed before anything is drawn
    (:func:`~kinedyn.report.compute.compute_study`)."""

    study: object = field(metadata=_NOT_JSON)  #: the Study
    robot: object = field(metadata=_NOT_JSON)  #: its Robot
    hand_at_q0: np.ndarray  #: (3,) m
    assumptions: Assumptions
    sweep: SweepData = field(metadata=_NOT_JSON)  #: drawn, not in results.json
    ik: tuple[IKTable, ...]  #: one per study point
    circle: tuple[CircleRun, ...] | None  #: one per branch; None: no circle (or not a 3-joint arm)
    motions: tuple[MotionData, ...]
    requirements: Requirements | None  #: None: no motions, or no mass properties
    #: the engineering read-out, one :class:`kinedyn.planning.compare.MotionComparison` per motion (None: no
    #: mass properties, or the study's sections leave it out)
    readout: tuple | None
    errata: Errata | None  #: None: not the original report's study
