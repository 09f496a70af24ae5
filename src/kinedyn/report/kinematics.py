"""The kinematic part of the report, as data (DH table, hand at q = 0, IK at start and end).

The functions here compute; ``kinedyn analyze`` only formats what they return. Later issues add the
trajectory, dynamics and sizing parts.
"""

from __future__ import annotations

import math

import numpy as np

from ..planning.study import REPORT_END as END
from ..planning.study import REPORT_LENGTHS, REPORT_Q
from ..planning.study import REPORT_START as START
from .data import CramerRun, IKRow, IKTable, KinematicStudy, ReportDiffers, Theta2Point

_WHY = ("The report solves for (c2, s2) with Cramer's rule on the x and y equations, but those are "
        "c1 and s1 times one and the same equation, so the 2x2 system is singular (its determinant is 0 "
        "in exact arithmetic; the MATLAB code also repeats c1 where s1 belongs in its second row). "
        "Rounding noise divided by rounding noise (start) and 0 divided by a number (end) gave "
        "theta2 = pi and -pi/2.",
        "theta2 follows from r and z instead: theta2 = atan2(u, w) - atan2(L3 s3, L2 + L3 c3), "
        "u = -(x c1 + y s1), w = z - L1.")


def report_cramer_theta2(target, lengths=REPORT_LENGTHS) -> CramerRun:
    """Re-run the report's MATLAB code for theta2 (Appendix B), as printed, on one target.

    Parameters
    ----------
    target : sequence of 3 floats
        Hand position (x, y, z), m.
    lengths : sequence of 3 floats
        L1, L2, L3, m.

    Returns
    -------
    CramerRun
        ``theta1``, ``c3``, ``s3``, ``theta3`` (the report's, which are right), the determinants
        ``det`` (denominator, DMS = DMC), ``det_s2`` (NMS) and ``det_c2`` (NMC), the resulting
        ``s2``, ``c2`` and ``theta2`` (wrapped to (-pi, pi]); ``theta2`` is None when ``det`` is
        exactly 0.
    """
    from ..model import wrap_angle

    x, y, z = (float(v) for v in target)
    L1, L2, L3 = (float(v) for v in lengths)
    q1 = math.atan2(y, x)
    c1, s1 = math.cos(q1), math.sin(q1)
    x11 = x / c1
    z11 = z - L1
    c3 = (x11**2 + z11**2 - L3**2 - L2**2) / (2 * L3 * L2)
    s3 = math.sqrt(1 - c3**2)
    q3 = math.atan2(s3, c3)
    # As printed: the second row's first entry repeats c1 (it should be s1).
    NMS = np.array([[-L3 * c1 * s3, x], [-L3 * c1 * s3, y]])
    DMS = np.array([[-L3 * c1 * s3, -L3 * c1 * c3 - L2 * c1], [-L3 * c1 * s3, -L3 * s1 * c3 - L2 * s1]])
    NMC = np.array([[x, -L3 * c1 * c3 - L2 * c1], [y, -L3 * s1 * c3 - L2 * s1]])
    det_s2, det, det_c2 = (float(np.linalg.det(M)) for M in (NMS, DMS, NMC))
    s2 = c2 = theta2 = None
    if det != 0.0:
        s2, c2 = det_s2 / det, det_c2 / det
        theta2 = float(wrap_angle(math.atan2(s2, c2)))
    return CramerRun(theta1=q1, c3=c3, s3=s3, theta3=q3, det=det, det_s2=det_s2, det_c2=det_c2, s2=s2, c2=c2,
                     theta2=theta2)


def ik_table(robot, target, q0=None, pitch=None) -> IKTable:
    """Every IK solution for one target, with an independent FK check of each.

    ``q0`` (n,) is handed to :func:`kinedyn.ik` (free joints, the first numeric start, the answer
    of a redundant arm), and ``pitch`` (rad, with a position) too. A row is ``valid`` as in
    :class:`~kinedyn.kinematics.IKSolutions`: it reaches the target and lies within the joint limits
    (angles moved by whole turns into the limits where that is possible, the rule of
    docs/conventions.md, "Angles").

    Returns an :class:`~kinedyn.report.data.IKTable` with ``target``, ``reachable``, ``reason``,
    ``method``, ``note``, ``boundary``, ``waist_axis`` and ``solutions``: one
    :class:`~kinedyn.report.data.IKRow` per branch, ``branch``, ``q`` (n,), ``valid``, ``reaches``,
    ``within_limits`` and ``residual`` (m, the distance from FK of ``q`` to the target; None when
    ``q`` is not finite). For a pose target (4, 4) each row also has ``orientation_residual``
    (rad, the angle between the tool frame at ``q`` and the target's).
    """
    from ..kinematics import fk, ik

    target = np.asarray(target, dtype=float)
    sol = ik(robot, target, q0=q0, pitch=pitch)
    reaches = np.asarray(sol.reaches, dtype=bool)
    inside = np.asarray(sol.within_limits, dtype=bool)
    q = np.asarray(sol.q, dtype=float)
    valid = np.asarray(sol.valid, dtype=bool)
    finite = np.all(np.isfinite(q), axis=-1)
    pose = target.shape == (4, 4)
    residual = np.full(len(q), np.nan)
    turn = np.full(len(q), np.nan)
    if finite.any():
        F = fk(robot, q[finite])
        residual[finite] = np.linalg.norm(F[..., :3, 3] - (target[:3, 3] if pose else target), axis=-1)
        if pose:  # the angle of R_target^T R: acos((trace - 1) / 2), by atan2 for accuracy near 0
            E = np.swapaxes(F[..., :3, :3], -1, -2) @ target[:3, :3]
            skew = np.stack([E[..., 2, 1] - E[..., 1, 2], E[..., 0, 2] - E[..., 2, 0], E[..., 1, 0] - E[..., 0, 1]], -1)
            turn[finite] = np.arctan2(0.5 * np.linalg.norm(skew, axis=-1), 0.5 * (np.trace(E, axis1=-2, axis2=-1) - 1))
    rows = tuple(IKRow(branch=str(label), q=q[k], valid=bool(valid[k]), reaches=bool(reaches[k]),
                       within_limits=bool(inside[k]),
                       residual=float(residual[k]) if finite[k] else None,
                       orientation_residual=float(turn[k]) if pose and finite[k] else None)
                 for k, label in enumerate(sol.branches))
    return IKTable(target=target, reachable=bool(np.all(sol.reachable)), reason=str(sol.reason),
                   method=str(getattr(sol, "method", "")), note=str(sol.note),
                   boundary=bool(np.any(getattr(sol, "boundary", False))),
                   waist_axis=bool(np.any(getattr(sol, "waist_axis", False))), solutions=rows,
                   redundant=sol.search is not None and bool(sol.search.redundant))


def _report_branch(table: IKTable, report_q) -> str | None:
    """The valid solution the report chose: nearest to its (right) theta1 and theta3."""
    from ..model import wrap_angle

    best, best_d = None, math.inf
    for row in table.solutions:
        if not row.valid:
            continue
        q = row.q
        d = abs(float(wrap_angle(q[0] - report_q[0]))) + abs(float(wrap_angle(q[2] - report_q[2])))
        if d < best_d:
            best, best_d = row.branch, d
    return best


def kinematic_study(robot=None) -> KinematicStudy:
    """The kinematic part of the report's study, as data.

    Parameters
    ----------
    robot : Robot, optional
        Default: the report's arm ``kinedyn.rrr()`` (L = (1, 3, 3) m). The "where the report
        differs" part is included only for the report's arm.

    Returns
    -------
    KinematicStudy
        ``robot`` (the Robot), ``dh_rows``, ``hand_at_q0`` (3,) m, ``points``: for "start" and
        "end" the :func:`ik_table`, ``report_branch``: per point the branch the report's angles lie
        on, and ``report_differs`` (None for other arms): per point the report's theta2, ours, the
        report's joint angles and where they put the hand, and :func:`report_cramer_theta2`.
    """
    from ..kinematics import fk
    from ..model import rrr

    report_arm = rrr()
    robot = report_arm if robot is None else robot
    is_report_arm = robot == report_arm
    hand0 = fk(robot, np.zeros(robot.dof))[:3, 3]
    points, chosen = {}, {}
    for label, target in (("start", START), ("end", END)):
        points[label] = ik_table(robot, target)
        chosen[label] = _report_branch(points[label], REPORT_Q[label]) if is_report_arm else None
    differs = None
    if is_report_arm:
        rows = []
        for label, target in (("start", START), ("end", END)):
            ours = next((r.q for r in points[label].solutions if r.branch == chosen[label]), None)
            report_q = np.array(REPORT_Q[label])
            report_hand = fk(robot, report_q)[:3, 3]
            rows.append(Theta2Point(
                point=label, target=np.array(target),
                report_theta2=REPORT_Q[label][1],
                theta2=None if ours is None else float(ours[1]),
                report_q=report_q, q=ours, branch=chosen[label],
                report_hand=report_hand,
                report_miss=float(np.linalg.norm(report_hand - np.array(target))),
                cramer=report_cramer_theta2(target),
            ))
        differs = ReportDiffers(points=tuple(rows), why=_WHY)
    return KinematicStudy(robot=robot, dh_rows=robot.dh_rows(), hand_at_q0=hand0, points=points,
                          report_branch=chosen, report_differs=differs)
