"""The numbers of a study, computed before anything is drawn or written.

:func:`compute_study` returns plain data (dicts of numpy arrays and floats); the report builder turns
it into figures, tables and files, and ``results.json`` is this data as JSON.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InfeasibleError
from ..io.study import Motion, Study


class StudyError(InfeasibleError, ValueError):
    """A study that cannot be carried out as written (e.g. a motion's end point is out of reach).

    Raised before any file is written; the CLI prints it and exits 1.
    """


def report_branch(robot, sol, p):
    """The label of the solution the original report chose (q3 > 0 and theta1 = atan2(y, x)) among
    ``sol`` (IK of the position ``p``), and whether one matched; else the first valid label."""
    for i, lab in enumerate(sol.branches):
        q = sol.q[i]
        front = abs(math.remainder(q[0] - math.atan2(p[1], p[0]), 2 * math.pi)) < 1e-9
        if sol.valid[i] and q[2] > 0 and front:
            return lab, True
    valid = np.flatnonzero(sol.valid)
    return (sol.branches[int(valid[0])] if valid.size else sol.branches[0]), False


def default_branch(robot, p):
    """The IK branch a Cartesian path from ``p`` takes when none is named: the report's (see
    :func:`report_branch`), the same on the command line and in a study; None when ``p`` has no
    solution (the path check then says why)."""
    from ..kinematics import ik

    sol = ik(robot, np.asarray(p, dtype=float))
    if not np.asarray(sol.valid).any():
        return None
    return report_branch(robot, sol, p)[0]


def _ik_pick(robot, p, branch, near, what):
    from ..kinematics import ik

    sol = ik(robot, np.asarray(p, dtype=float), q0=near)
    if not np.all(np.isinf(robot.joint_limits)):  # angles moved into the limits, or the solution dropped
        sol = sol.within_limits()
    if not bool(np.all(sol.reachable)):
        raise StudyError(f"{what} ({_fmt(p)}) m: {sol.reason}")
    if sol.method == "numeric" and branch is not None:  # "solution k" labels mean nothing across points
        if near is None:
            raise StudyError(f"{what}: branch {branch!r}: this arm's IK for a hand position is numeric, without "
                             "branches; leave branch out (each point is then solved nearest the one before)")
        branch = None
    if branch is not None:
        if branch not in sol.branches:
            raise StudyError(f"{what}: unknown branch {branch!r}; this arm's IK has {', '.join(sol.branches)}")
        q, ok = sol.branch(branch)
        if not bool(ok):
            raise StudyError(f"{what} ({_fmt(p)}) m: no valid solution on branch {branch!r}")
        return np.asarray(q, dtype=float), branch
    if near is not None:
        q, ok = sol.nearest(near)
        if not bool(ok):
            raise StudyError(f"{what} ({_fmt(p)}) m: no valid solution")
        k = int(np.argmin(np.linalg.norm(np.asarray(sol.q) - q, axis=-1)))
        return np.asarray(q, dtype=float), sol.branches[k]
    k = int(np.flatnonzero(np.asarray(sol.valid))[0])
    return np.asarray(sol.q[k], dtype=float), sol.branches[k]


def _fmt(p) -> str:
    return ", ".join(f"{float(x):g}" for x in p)


def build_motion(robot, m: Motion):
    """The trajectory object for one motion of a study, and how its end points were found."""
    from .. import trajectory as tr
    from ..trajectory.cartesian import PathError, cartesian_arc, cartesian_line

    info: dict = {"name": m.name, "kind": m.kind, "profile": m.method if m.kind == "via" else m.profile}
    try:
        if m.kind == "joint":
            if m.start_q is not None:
                q0, b0 = np.array(m.start_q, dtype=float), None
            else:
                q0, b0 = _ik_pick(robot, m.start, m.branch, None, f"{m.name}: start")
            if m.end_q is not None:
                qf, bf = np.array(m.end_q, dtype=float), None
            else:
                qf, bf = _ik_pick(robot, m.end, m.branch or b0, q0 if m.branch is None else None,
                                  f"{m.name}: end")
            if m.start_q is None or m.end_q is None:  # an end from IK: reach it the short way
                from ..kinematics import nearest_turn

                if m.end_q is None:
                    qf = nearest_turn(robot, qf, q0)
                else:
                    q0 = nearest_turn(robot, q0, qf)
            info.update(q0=q0, qf=qf, branch_start=b0, branch_end=bf, start=m.start, end=m.end)
            if m.profile == "cubic":
                traj = tr.cubic(q0, qf, m.duration)
            elif m.profile == "quintic":
                traj = tr.quintic(q0, qf, m.duration)
            else:
                traj = tr.trapezoidal(q0, qf, duration=m.duration, vmax=m.vmax, amax=m.amax)
        elif m.kind == "via":
            if m.points_q is not None:
                pts = np.array(m.points_q, dtype=float)
            else:
                from ..kinematics import nearest_turn

                rows, near, branch = [], None, m.branch
                for i, p in enumerate(m.points, 1):
                    q, b = _ik_pick(robot, p, branch, near, f"{m.name}: via point {i}")
                    branch = branch or b
                    q = q if near is None else nearest_turn(robot, q, near)  # the short way from the last
                    rows.append(q)
                    near = q
                pts = np.array(rows)
                info["branch"] = branch
            info["points_q"] = pts
            if m.method == "spline":
                traj = tr.spline(pts, durations=m.durations, bc="clamped")
            else:
                traj = tr.quintic_blend(pts, durations=m.durations)
        elif m.kind == "line":
            if m.start is None or m.end is None:
                raise StudyError(f"{m.name}: a line needs hand positions from and to")
            T = _hand_time(m, float(np.linalg.norm(np.subtract(m.end, m.start))), None)
            branch = m.branch if m.branch is not None else default_branch(robot, m.start)
            traj = cartesian_line(robot, m.start, m.end, T, profile=m.profile, branch=branch)
            info.update(branch=traj.branch, start=m.start, end=m.end)
        else:
            T = _hand_time(m, abs(m.radius * m.sweep), m.radius)
            from ..trajectory.cartesian import plane_basis

            _, e1, e2 = plane_basis(m.normal)
            start = np.asarray(m.center) + m.radius * (math.cos(m.start_angle) * e1 + math.sin(m.start_angle) * e2)
            branch = m.branch if m.branch is not None else default_branch(robot, start)
            traj = cartesian_arc(robot, m.center, m.radius, m.normal, T, start_angle=m.start_angle,
                                 sweep=m.sweep, profile=m.profile, branch=branch)
            info.update(branch=traj.branch, center=m.center, radius=m.radius, normal=m.normal)
        info.update(hand_speed=m.hand_speed, hand_acc=m.hand_acc)
    except PathError as exc:
        raise StudyError(f"{m.name}: {exc}") from None
    return traj, info


def _hand_time(m: Motion, length: float, radius) -> float:
    """A line's or circle's duration: as given, or the shortest within its hand limits (known before
    any IK, so the times in every message are the motion's own)."""
    if m.hand_speed is None and m.hand_acc is None:
        return m.duration
    from ..trajectory import hand_limited_duration

    try:
        return hand_limited_duration(length, m.profile, m.hand_speed, m.hand_acc, radius)
    except ValueError as exc:
        raise StudyError(f"{m.name}: {exc}") from None


def _rms(t, x):
    """Time-weighted RMS over the samples (trapezoid rule), per column."""
    T = t[-1] - t[0]
    if T <= 0:
        return np.sqrt(np.mean(x**2, axis=0))
    return np.sqrt(np.trapezoid(x**2, t, axis=0) / T)


def _peaks(t, x):
    k = np.argmax(np.abs(x), axis=0)
    return np.abs(x[k, np.arange(x.shape[1])]), t[k]


def motion_data(robot, m: Motion, dt: float) -> dict:
    """Sample one motion: t, q, qd, qdd, the hand path, peaks, and (with masses) the torque split."""
    from ..dynamics import torque_components
    from ..kinematics import fk
    from ..trajectory import time_grid

    traj, info = build_motion(robot, m)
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
    return out


def requirements(robot, motions: list[dict]) -> dict | None:
    """What each joint's motor must deliver over all motions: peak torque, speed and power (the
    largest over the motions) and the RMS torque of the motions done one after another (the time
    average of tau^2 over the whole sequence, which sets a motor's continuous rating)."""
    if not motions or "torque" not in motions[0]:
        return None
    stack = lambda key: np.max(np.stack([m[key] for m in motions]), axis=0)  # noqa: E731
    total_time = sum(float(m["t"][-1] - m["t"][0]) for m in motions)
    if total_time > 0:
        squares = sum(np.trapezoid(m["torque"]["total"] ** 2, m["t"], axis=0) for m in motions)
        rms = np.sqrt(squares / total_time)
    else:
        rms = stack("rms_tau")
    return {"peak_torque": stack("peak_tau"), "rms_torque": rms, "peak_speed": stack("peak_qd"),
            "peak_power": stack("peak_power"),
            "unit_torque": ["N m" if r else "N" for r in robot.revolute],
            "unit_speed": ["rad/s" if r else "m/s" for r in robot.revolute]}


def compute_study(study: Study) -> dict:
    """Every number of the report, as data. Raises StudyError for a study that cannot be done."""
    from ..kinematics import fk, manipulability
    from .study import ik_table

    robot = study.robot
    n = robot.dof
    data: dict = {"study": study, "robot": robot, "hand_at_q0": fk(robot, np.zeros(n))[:3, 3]}
    # FK sweep
    t = np.linspace(0.0, study.sweep_duration, max(2, round(study.sweep_duration / study.dt) + 1))
    q = np.outer(t / study.sweep_duration, np.asarray(study.sweep_to))
    data["sweep"] = {"t": t, "q": q, "hand": fk(robot, q)[:, :3, 3]}
    # IK of the study's points
    data["ik"] = [ik_table(robot, p) for p in study.ik_points]
    # The hand on a circle, one run per branch
    data["circle"] = None
    if study.circle is not None and n == 3:
        from ..trajectory.cartesian import PathError, cartesian_arc

        runs = []
        c = study.circle
        for b in c.branches:
            try:
                traj = cartesian_arc(robot, c.center, c.radius, c.normal, c.duration, profile="quintic",
                                     branch=b)
            except (PathError, ValueError) as exc:
                runs.append({"branch": b, "error": str(exc)})
                continue
            tt = np.linspace(0, c.duration, max(2, round(c.duration / study.dt) + 1))
            qq, _, _ = traj.sample(tt)
            hand = fk(robot, qq)[:, :3, 3]
            runs.append({"branch": b, "t": tt, "q": qq, "hand": hand,
                         "path_error": float(np.max(np.abs(np.linalg.norm(hand - np.array(c.center), axis=1)
                                                           - c.radius))),
                         "min_manipulability": float(np.min(manipulability(robot, qq)))})
        data["circle"] = runs
    data["motions"] = []
    for j, m in enumerate(study.motions, 1):
        try:
            data["motions"].append(motion_data(robot, m, study.dt))
        except StudyError as exc:  # named as the study file counts its [[motion]] tables
            text = str(exc)
            raise StudyError(text if text.startswith(f"motion {j}:") else f"motion {j}: {text}") from None
    data["requirements"] = requirements(robot, data["motions"])
    data["errata"] = errata(study, data) if study.is_report_study else None
    return data


# --- where the original report differs --------------------------------------------------------------


def _report_mass_matrix(q, m=(0.05, 0.05, 0.05), L=(1.0, 3.0, 3.0)):
    """Rows 2 and 3 of the report's M(q), as printed in its torque script (Appendix B)."""
    M1, M2, M3 = m
    L1, L2, L3 = L
    c3 = math.cos(q[2])
    return np.array([
        [0.0, M2 * L2**2 / 4 + M3 * L2 * L3 * c3 + M3 * L3**2 / 12, M3 * L2 * L3 * c3 / 2 + M3 * L3**2 / 12],
        [0.0, M3 * L3**2 / 3, M3 * L3**2 / 3]])


def errata(study: Study, data: dict) -> dict:
    """The original report's mistakes (DESIGN.md errata), each computed beside the right value."""
    from .. import Frame, Link, Robot, rrr
    from ..dynamics import mass_matrix, torque_components
    from ..kinematics import fk
    from .study import kinematic_study

    out: dict = {}
    # 1. The MATLAB code puts d = L1 on joint 2 (alpha = pi/2): the shoulder shifts sideways.
    L = (1.0, 1.5, 1.5)
    matlab = Robot([Link(), Link(alpha=math.pi / 2, d=L[0], offset=math.pi / 2), Link(a=L[1])],
                   tool=Frame.from_dh(0.0, L[2], 0.0, 0.0), name="report MATLAB code")
    out["matlab_d_on_joint2"] = {"lengths": L, "matlab_hand": fk(matlab, np.zeros(3))[:3, 3],
                                 "hand": fk(rrr(*L), np.zeros(3))[:3, 3]}
    # 5. theta2 from a singular Cramer's rule.
    ks = kinematic_study(study.robot)
    out["theta2"] = ks["report_differs"]
    # The joint-2 cubic.
    mot = next((m for m in data["motions"] if m["name"] == "report motion"), None)
    if mot is not None and mot["coefficients"] is not None:
        report_coef = np.array([[0.7854, 0.0, 0.3320, -0.2213], [3.1416, 0.0, -14.1372, 9.4248],
                                [2.5102, 0.0, -1.8867, 1.2578]])
        out["coefficients"] = {"report": report_coef, "ours": mot["coefficients"]}
    # 3. Four solutions, not two.
    out["solution_count"] = [sum(r["valid"] for r in t["solutions"]) for t in data["ik"]]
    # 6. The report's mass matrix is not symmetric.
    qm = np.array([0.3, -0.7, 1.1])
    rep = _report_mass_matrix(qm)
    ours = mass_matrix(study.robot, qm)
    out["mass_matrix"] = {"q": qm, "report_rows_23": rep, "report_M23": rep[0, 2], "report_M32": rep[1, 1],
                          "ours": ours, "asymmetry": float(np.max(np.abs(ours - ours.T))),
                          "min_eig": float(np.min(np.linalg.eigvalsh(ours)))}
    # 7. The torque script uses L = (1, 1, 1) on a motion planned for L = (1, 3, 3).
    if mot is not None:
        wrong = rrr(1.0, 1.0, 1.0)
        parts = torque_components(wrong, mot["q"], mot["qd"], mot["qdd"])
        out["torque_lengths"] = {"peak_wrong": np.max(np.abs(parts["total"]), axis=0),
                                 "peak_right": mot["peak_tau"]}
    # 4. x / c1 fails when x = 0.
    p = (0.0, 2.0, 3.0)
    q1 = math.atan2(p[1], p[0])
    out["x_over_c1"] = {"target": p, "c1": math.cos(q1), "x_over_c1": p[0] / math.cos(q1),
                        "r": math.hypot(p[0], p[1]), "ik": None}
    from .study import ik_table

    out["x_over_c1"]["ik"] = ik_table(study.robot, p)
    return out
