"""The numbers of a study, computed before anything is drawn or written.

:func:`compute_study` returns a :class:`~kinedyn.report.data.StudyResults` (small frozen records of
numpy arrays and floats, :mod:`kinedyn.report.data`); the report's sections turn it into figures and
tables, and ``results.json`` is these records as JSON.
"""

from __future__ import annotations

import math

import numpy as np

from ..planning.study import REPORT_LENGTHS, Motion, Study, StudyError, plan_motion, plan_study
from .data import (
    Assumptions,
    CircleRun,
    Errata,
    MassMatrixErratum,
    MatlabShoulder,
    MotionData,
    ReportCoefficients,
    Requirements,
    StudyResults,
    SweepData,
    TorqueLengths,
    XOverC1,
)

__all__ = ["StudyError", "assumptions", "compute_study", "motion_data", "requirements"]


def _inertia_model(lk) -> str:
    if lk.inertial is None:
        return "none"
    if lk.inertial.mass == 0:  # a rotor-like link: it can still have rotational inertia
        return "inertia only" if np.any(lk.inertial.inertia) else "massless"
    if lk.inertial.model == "tensor" and not np.any(lk.inertial.inertia):
        return "point mass"
    return lk.inertial.model


def assumptions(robot) -> Assumptions:
    """What a study's numbers rest on, read from the robot model: gravity, each link's inertia model,
    the tool, the payload, the drives (gear ratio, rotor inertia) and friction."""
    links = robot.links
    arr = lambda f: np.array([float(f(lk)) for lk in links])  # noqa: E731
    xyz, rpy = robot.tool.as_xyz_rpy()
    p = robot.payload
    viscous, coulomb = arr(lambda lk: lk.viscous), arr(lambda lk: lk.coulomb)
    coulomb_neg = arr(lambda lk: lk.coulomb if lk.coulomb_negative is None else lk.coulomb_negative)
    motor, ratio = arr(lambda lk: lk.motor_inertia), arr(lambda lk: lk.gear_ratio)
    reflected = motor * ratio**2
    parts = ("inertial", "coriolis", "gravity") + (("friction",) if np.any(viscous) or np.any(coulomb)
                                                   or np.any(coulomb_neg) else ()) + (
        ("rotor",) if np.any(reflected) else ())
    return Assumptions(
        gravity=np.asarray(robot.gravity, dtype=float),
        inertia_model=tuple(_inertia_model(lk) for lk in links),
        link_mass=tuple(None if lk.inertial is None else float(lk.inertial.mass) for lk in links),
        cylinder_radius=tuple(float(lk.inertial.radius) if lk.inertial is not None
                              and lk.inertial.model == "cylinder" else None for lk in links),
        tool_xyz=np.asarray(xyz, dtype=float), tool_rpy=np.asarray(rpy, dtype=float),
        payload_mass=None if p is None else float(p.mass),
        payload_com=None if p is None else np.asarray(p.com, dtype=float),
        payload_inertia=None if p is None else ("point mass" if not np.any(p.inertia) else "tensor"),
        revolute=tuple(bool(r) for r in robot.revolute), gear_ratio=ratio, motor_inertia=motor,
        reflected_inertia=reflected, viscous=viscous, coulomb=coulomb, coulomb_negative=coulomb_neg,
        torque_parts=parts)


def _motion_info(m: Motion, plan) -> dict:
    """What the report says about how one motion was planned (its branch, its end points)."""
    info: dict = {"name": m.name, "kind": m.kind, "profile": m.method if m.kind == "via" else m.profile}
    if m.kind == "joint":
        start, end = plan.waypoints[0], plan.waypoints[-1]
        info.update(q0=plan.q0, qf=plan.qf, branch_start=start.branch, branch_end=end.branch, start=m.start,
                    end=m.end)
    elif m.kind == "via":
        info.update(points_q=plan.points_q, points=m.points)
        if m.points is not None:
            info["branch"] = plan.branch
    elif m.kind == "line":
        info.update(branch=plan.branch, start=m.start, end=m.end)
    else:
        info.update(branch=plan.branch, center=m.center, radius=m.radius, normal=m.normal)
    info.update(hand_speed=m.hand_speed, hand_acc=m.hand_acc, warnings=tuple(plan.warnings))
    return info


def _rms(t, x):
    """Time-weighted RMS over the samples (trapezoid rule), per column."""
    T = t[-1] - t[0]
    if T <= 0:
        return np.sqrt(np.mean(x**2, axis=0))
    return np.sqrt(np.trapezoid(x**2, t, axis=0) / T)


def _peaks(t, x):
    k = np.argmax(np.abs(x), axis=0)
    return np.abs(x[k, np.arange(x.shape[1])]), t[k]


def motion_data(robot, m: Motion, dt: float, plan=None) -> MotionData:
    """Sample one motion (planned by :func:`~kinedyn.planning.plan_motion` unless its ``plan`` is
    given): t, q, qd, qdd, the hand path, peaks, and (with masses) the torque split."""
    from ..dynamics import torque_components
    from ..kinematics import fk
    from ..trajectory import time_grid

    plan = plan_motion(robot, m) if plan is None else plan
    traj, info = plan.trajectory, _motion_info(m, plan)
    t = time_grid(traj.duration, dt)
    q, qd, qdd = traj.sample(t)
    out = dict(info, traj=traj, t=t, q=q, qd=qd, qdd=qdd, duration=float(traj.duration),
               hand=fk(robot, q)[:, :3, 3])
    coef = None
    if m.kind == "joint" and getattr(traj, "coefficients", None) is not None:
        coef = np.asarray(traj.coefficients, dtype=float)
        if coef.shape[:1] != (robot.dof,) or coef.ndim != 2:  # piecewise profiles: no single table
            coef = None
    out["coefficients"] = coef
    if callable(getattr(traj, "peaks", None)):  # exact, from the polynomial pieces, not the samples
        out["peak_qd"], out["peak_qd_t"] = (np.asarray(v, dtype=float) for v in traj.peaks(1))
        out["peak_qdd"], out["peak_qdd_t"] = (np.asarray(v, dtype=float) for v in traj.peaks(2))
    else:
        out["peak_qd"], out["peak_qd_t"] = _peaks(t, qd)
        out["peak_qdd"], out["peak_qdd_t"] = _peaks(t, qdd)
    if robot.has_inertia:
        parts = torque_components(robot, q, qd, qdd)
        out["torque"] = parts
        tau = parts["total"]
        power = tau * qd
        out["power"] = power
        out["peak_tau"], out["peak_tau_t"] = _peaks(t, tau)
        out["rms_tau"] = _rms(t, tau)
        out["peak_power"], out["peak_power_t"] = _peaks(t, power)
        out["part_peaks"] = {k: np.max(np.abs(v), axis=0) for k, v in parts.items()}
        k = np.argmax(np.abs(tau), axis=0)  # the sample of each joint's peak, as _peaks takes it
        cols = np.arange(robot.dof)
        out["parts_at_peak"] = {key: v[k, cols] for key, v in parts.items()}
    return MotionData(**out)


def requirements(robot, motions) -> Requirements | None:
    """What each joint's motor must deliver over all motions: peak torque, speed and power (the
    largest over the motions) and the RMS torque of the motions done one after another (the time
    average of tau^2 over the whole sequence, which sets a motor's continuous rating)."""
    if not motions or motions[0].torque is None:
        return None
    stack = lambda key: np.max(np.stack([getattr(m, key) for m in motions]), axis=0)  # noqa: E731
    total_time = sum(float(m.t[-1] - m.t[0]) for m in motions)
    if total_time > 0:
        squares = sum(np.trapezoid(m.torque["total"] ** 2, m.t, axis=0) for m in motions)
        rms = np.sqrt(squares / total_time)
    else:
        rms = stack("rms_tau")
    return Requirements(peak_torque=stack("peak_tau"), rms_torque=rms, peak_speed=stack("peak_qd"),
                        peak_power=stack("peak_power"),
                        unit_torque=tuple("N m" if r else "N" for r in robot.revolute),
                        unit_speed=tuple("rad/s" if r else "m/s" for r in robot.revolute))


def compute_study(study: Study) -> StudyResults:
    """Every number of the report, as data. Raises StudyError for a study that cannot be done."""
    from ..kinematics import fk, manipulability
    from .kinematics import ik_table

    robot = study.robot
    n = robot.dof
    hand_at_q0 = fk(robot, np.zeros(n))[:3, 3]
    # FK sweep
    t = np.linspace(0.0, study.sweep_duration, max(2, round(study.sweep_duration / study.dt) + 1))
    q = np.outer(t / study.sweep_duration, np.asarray(study.sweep_to))
    sweep = SweepData(t=t, q=q, hand=fk(robot, q)[:, :3, 3])
    # IK of the study's points
    ik = tuple(ik_table(robot, p) for p in study.ik_targets)  # positions (3,) or tool poses (4, 4)
    # The hand on a circle, one run per branch
    circle = None
    if study.circle is not None and n == 3:
        from ..trajectory.cartesian import PathError, cartesian_arc

        runs = []
        c = study.circle
        for b in c.branches:
            try:
                traj = cartesian_arc(robot, c.center, c.radius, c.normal, c.duration, profile="quintic",
                                     branch=b)
            except (PathError, ValueError) as exc:
                runs.append(CircleRun(branch=b, error=str(exc)))
                continue
            tt = np.linspace(0, c.duration, max(2, round(c.duration / study.dt) + 1))
            qq, _, _ = traj.sample(tt)
            hand = fk(robot, qq)[:, :3, 3]
            runs.append(CircleRun(branch=b, t=tt, q=qq, hand=hand,
                                  path_error=float(np.max(np.abs(np.linalg.norm(hand - np.array(c.center), axis=1)
                                                                 - c.radius))),
                                  min_manipulability=float(np.min(manipulability(robot, qq)))))
        circle = tuple(runs)
    plans = plan_study(study)  # a motion that cannot be done: a StudyError naming it as the file counts them
    motions = tuple(motion_data(robot, m, study.dt, p) for m, p in zip(study.motions, plans, strict=True))
    readout = None  # the engineering read-out: each motion beside its branches, profiles, holding torque
    if robot.has_inertia and "readout" in study.sections:
        from ..planning.compare import compare_motion

        readout = tuple(compare_motion(robot, m, study.dt, p, study.angle_unit)
                        for m, p in zip(study.motions, plans, strict=True))
    return StudyResults(study=study, robot=robot, hand_at_q0=hand_at_q0, assumptions=assumptions(robot),
                        sweep=sweep, ik=ik, circle=circle,
                        motions=motions, requirements=requirements(robot, motions), readout=readout,
                        errata=errata(study, motions, ik) if study.is_report_study else None)


# --- where the original report differs --------------------------------------------------------------


def _report_mass_matrix(q, m=(0.05, 0.05, 0.05), L=REPORT_LENGTHS):
    """Rows 2 and 3 of the report's M(q), as printed in its torque script (Appendix B)."""
    M1, M2, M3 = m
    L1, L2, L3 = L
    c3 = math.cos(q[2])
    return np.array([
        [0.0, M2 * L2**2 / 4 + M3 * L2 * L3 * c3 + M3 * L3**2 / 12, M3 * L2 * L3 * c3 / 2 + M3 * L3**2 / 12],
        [0.0, M3 * L3**2 / 3, M3 * L3**2 / 3]])


def errata(study: Study, motions, ik) -> Errata:
    """The original report's mistakes (DESIGN.md errata), each computed beside the right value, from the
    study's motions (:class:`~kinedyn.report.data.MotionData`) and IK tables."""
    from .. import Frame, Link, Robot, rrr
    from ..dynamics import mass_matrix, torque_components
    from ..kinematics import fk
    from .kinematics import kinematic_study

    # 1. The MATLAB code puts d = L1 on joint 2 (alpha = pi/2): the shoulder shifts sideways.
    L = (1.0, 1.5, 1.5)
    matlab = Robot([Link(), Link(alpha=math.pi / 2, d=L[0], offset=math.pi / 2), Link(a=L[1])],
                   tool=Frame.from_dh(0.0, L[2], 0.0, 0.0), name="report MATLAB code")
    matlab_d = MatlabShoulder(lengths=L, matlab_hand=fk(matlab, np.zeros(3))[:3, 3],
                              hand=fk(rrr(*L), np.zeros(3))[:3, 3])
    # 5. theta2 from a singular Cramer's rule.
    ks = kinematic_study(study.robot)
    # The joint-2 cubic.
    mot = next((m for m in motions if m.name == "report motion"), None)
    coefficients = None
    if mot is not None and mot.coefficients is not None:
        from ..planning.study import REPORT_COEFFS

        coefficients = ReportCoefficients(report=np.array(REPORT_COEFFS), ours=mot.coefficients)
    # 6. The report's mass matrix is not symmetric.
    qm = np.array([0.3, -0.7, 1.1])
    rep = _report_mass_matrix(qm)
    ours = mass_matrix(study.robot, qm)
    mm = MassMatrixErratum(q=qm, report_rows_23=rep, report_M23=rep[0, 2], report_M32=rep[1, 1], ours=ours,
                           asymmetry=float(np.max(np.abs(ours - ours.T))),
                           min_eig=float(np.min(np.linalg.eigvalsh(ours))))
    # 7. The torque script uses L = (1, 1, 1) on a motion planned for L = (1, 3, 3).
    lengths = None
    if mot is not None:
        wrong = rrr(1.0, 1.0, 1.0)
        parts = torque_components(wrong, mot.q, mot.qd, mot.qdd)
        lengths = TorqueLengths(peak_wrong=np.max(np.abs(parts["total"]), axis=0), peak_right=mot.peak_tau)
    # 4. x / c1 fails when x = 0.
    from .kinematics import ik_table

    p = (0.0, 2.0, 3.0)
    q1 = math.atan2(p[1], p[0])
    x_c1 = XOverC1(target=p, c1=math.cos(q1), x_over_c1=p[0] / math.cos(q1), r=math.hypot(p[0], p[1]),
                   ik=ik_table(study.robot, p))
    return Errata(matlab_d_on_joint2=matlab_d, theta2=ks.report_differs, coefficients=coefficients,
                  # 3. Four solutions, not two.
                  solution_count=tuple(sum(r.valid for r in t.solutions) for t in ik),
                  mass_matrix=mm, torque_lengths=lengths, x_over_c1=x_c1)
