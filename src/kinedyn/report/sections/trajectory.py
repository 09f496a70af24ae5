"""Section "Trajectory"."""

from __future__ import annotations

import numpy as np

from ..document import Equation, Math, Table, Text, tex
from ._page import Page, at_peak, poly_tex, vec
from .references import cite

TITLE = "Trajectory"

#: The rest-to-rest polynomials of a joint-space motion (Craig, section 7.3; zero end velocities and,
#: for the quintic, zero end accelerations): the polynomial, then its coefficients.
POLYNOMIALS = {
    "cubic": (r"q_i(t) = a_{i0} + a_{i1} t + a_{i2} t^2 + a_{i3} t^3",
              r"a_{i0} = q_{i,0},\qquad a_{i1} = 0,",
              r"a_{i2} = \frac{3(q_{i,f} - q_{i,0})}{t_f^2},\qquad a_{i3} = -\frac{2(q_{i,f} - q_{i,0})}{t_f^3}"),
    "quintic": (r"q_i(t) = a_{i0} + a_{i1} t + a_{i2} t^2 + a_{i3} t^3 + a_{i4} t^4 + a_{i5} t^5",
                r"a_{i0} = q_{i,0},\qquad a_{i1} = a_{i2} = 0,",
                r"a_{i3} = \frac{10(q_{i,f} - q_{i,0})}{t_f^3},\qquad a_{i4} = -\frac{15(q_{i,f} - q_{i,0})}{t_f^4},"
                r"\qquad a_{i5} = \frac{6(q_{i,f} - q_{i,0})}{t_f^5}"),
}


def build(page: Page) -> None:
    from ...viz import plot_arm, plot_joints

    robot = page.robot
    if not page.data.motions:
        page.add(Text("The study has no motions."))
        return
    for j, m in enumerate(page.data.motions, 1):
        units = page.units
        page.add(Text((f"**Motion {j}: ", m.name, "** (", *_describe(m, robot, units),
                       *tex(held(page.study.motions[j - 1], units)),
                       f"), {m.duration:g} s, sampled every {page.study.dt:g} s.")))
        for w in m.warnings:  # the planner's checks (kinedyn.planning.motion_warnings)
            page.add(Text(f"Warning: {w}.", kind="note"))
        if m.coefficients is not None:
            _polynomials(page, m)
        unit = [tex(f"{units.rate_tex(r)}, {units.rate_tex(r, 2)}") for r in robot.revolute]
        pqd, pqdd = units.cells(robot, m.peak_qd), units.cells(robot, m.peak_qdd)
        rows = [[str(i + 1), pqd[i], at_peak(m.peak_qd[i], m.peak_qd_t[i]), pqdd[i],
                 at_peak(m.peak_qdd[i], m.peak_qdd_t[i]), unit[i]] for i in range(robot.dof)]
        exact = m.kind in ("joint", "via")
        page.add(Table(["joint", *map(tex, (r"peak $\lvert\dot{q}\rvert$", "at $t$ (s)",
                                            r"peak $\lvert\ddot{q}\rvert$", "at $t$ (s)")), "units"], rows,
                       caption="Peak joint velocity and acceleration (" + (
                           "exact, from the polynomial pieces)" if exact else "sampled, then refined)")))
        fig = plot_joints(m.t, m.q, m.qd, m.qdd, unit=[units.of(r) for r in robot.revolute],
                          title=page.titled(f"motion {j} ({m.name}), joint angles, velocities and accelerations"))
        page.add(page.figure(fig, f"motion{j}_joints", tex(r"$q$, $\dot{q}$ and $\ddot{q}$ against time"
                             + (r" ($\dot{q}$ is the velocity, not $q_2$ drawn again as in the original report)."
                                if page.study.is_report_study else "."))))
        k = np.linspace(0, len(m.t) - 1, 6).round().astype(int)
        fig = plot_arm(robot, m.q[k], path=m.hand, frames=False,
                       title=page.titled(f"motion {j} ({m.name}), the hand path"))
        view = page.interactive_arm(f"motion{j}_path", m.q, m.t, page.titled(f"motion {j} ({m.name})"))
        page.add(page.figure(fig, f"motion{j}_path", "The arm at six instants of the motion (the last drawn "
                             "solid) and the path of the hand.", interactive=view,
                             interactive_caption="The arm along the motion and the path of the hand; press "
                             "Play or move the slider."))


def rest_to_rest(m) -> bool:
    """Whether a motion's single polynomial starts and ends at rest (the closed forms of
    :data:`POLYNOMIALS` hold): a1 = 0, and a2 = 0 for the quintic."""
    c = m.coefficients
    zero = [1] if m.profile == "cubic" else [1, 2]
    scale = 1.0 + float(np.max(np.abs(c)))
    return bool(np.all(np.abs(c[:, zero]) <= 1e-12 * scale))


def _polynomials(page: Page, m) -> None:
    """The motion's polynomial: the formula and, per joint, the polynomial with its numbers."""
    c = m.coefficients
    robot = page.robot
    if m.profile in POLYNOMIALS and rest_to_rest(m):
        equations = POLYNOMIALS[m.profile]
        craig = cite("craig")
        page.add(Text(tex(f"Each joint follows the rest-to-rest {m.profile} (Craig{craig}) from $q_{{i,0}}$ to "
                          f"$q_{{i,f}}$ in $t_f = {m.duration:g}$ s"
                          + (", zero velocity and acceleration at both ends:" if m.profile == "quintic"
                             else ", zero velocity at both ends:"))),
                 *(Equation(latex=e) for e in equations))
    else:
        page.add(Text(tex(f"Each joint follows one {m.profile} polynomial "
                          r"$q_i(t) = \sum_k a_{ik} t^k$ over the motion:")))
    units = [page.units.of(r) for r in robot.revolute]
    digits = [page.units.decimals(bool(r)) for r in robot.revolute]
    c = page.units.joints(robot, c.T).T  # (n, k): each joint's coefficients in its unit
    q0, qf = page.units.cells(robot, m.q0), page.units.cells(robot, m.qf)
    rows = [[str(i + 1), q0[i], qf[i], Math(f"q_{{{i + 1}}}(t) = {poly_tex(row, digits[i])}"), units[i]]
            for i, row in enumerate(c)]
    page.add(Table(["joint", *map(tex, ("$q_{i,0}$", "$q_{i,f}$", "$q_i(t)$, $t$ in s")), "unit"], rows,
                   caption=tex(f"The polynomial of each joint with its coefficients ($t_f = {m.duration:g}$ s)"),
                   align="lrrll"))


_PROFILE_NAMES = {"cubic": "cubic", "quintic": "quintic", "trapezoidal": "trapezoidal (LSPB)",
                  "spline": "C2 cubic spline", "quintic-blend": "quintic blend"}


def _angles(v, units) -> str:
    """One angle or several (rad) in the report's unit: ``-1.5708`` or ``(3.1416, 0, 0)``; ``-90``."""
    v = tuple(float(x) for x in (v if isinstance(v, (tuple, list, np.ndarray)) else (v,)))
    return units.given(v[0]) if len(v) == 1 else "(" + ", ".join(units.given(x) for x in v) + ")"


def _joint_values(q, robot, units, d=4) -> str:
    """Joint values (SI) in a sentence: ``(0.1419, 1.0176)`` rad, or in deg to the report's 2 decimals with
    trailing zeros dropped, ``(0, 45, -152.65)`` (:meth:`~._page.Units.cells`); prismatic joints in m."""
    if units.angle != "deg":
        return vec(q, d)
    return "(" + ", ".join(units.cells(robot, q, trim=True)) + ")"


def held(sm, units) -> str:
    """What the study motion ``sm`` holds of the tool besides its point, as a clause starting with "; "
    ("" when nothing): a 6-joint arm's orientation (roll, pitch, yaw), a pitch arm's tool pitch; angles in
    ``units`` (:class:`~._page.Units`)."""
    u = units.angle
    if sm.kind == "joint" and (sm.rpy is not None or sm.to_rpy is not None):   # tool poses at the ends only
        ends = [("start", sm.rpy)] if sm.rpy is not None and sm.start is not None else []
        if sm.end is not None:
            ends.append(("end", sm.rpy if sm.to_rpy is None else sm.to_rpy))
        return "; tool poses, roll, pitch, yaw " + " and ".join(f"{_angles(r, units)} {u} at the {k}" for k, r in ends)
    if sm.rpy is not None:
        rpy = _angles(sm.rpy, units)
        if sm.to_rpy is not None:
            return f"; the tool's orientation turning from roll, pitch, yaw {rpy} to {_angles(sm.to_rpy, units)} {u}"
        return f"; the tool's orientation held at roll, pitch, yaw {rpy} {u}"
    if sm.pitch is not None:
        ends = sm.pitch if isinstance(sm.pitch, tuple) else (sm.pitch,)
        path = sm.kind in ("line", "circle")
        if len(ends) == 1 or all(e == ends[0] for e in ends):
            return (f"; the tool's pitch held at {_angles(ends[0], units)} {u}" if path
                    else f"; the tool's pitch {_angles(ends[0], units)} {u} at every hand point")
        where = "from start to end" if path else "at the hand points"
        return (f"; the tool's pitch {where} " + ", ".join("free" if e is None else _angles(e, units) for e in ends)
                + f" {u}")
    return ""


def _describe(m, robot, units) -> tuple:
    """How the motion was planned, as rich text (joint values in ``units``)."""
    return tex(_describe_tex(m, robot, units))


def _describe_tex(m, robot, units) -> str:
    unit = units.joints_unit(robot)
    profile = _PROFILE_NAMES.get(m.profile, m.profile)
    if m.kind == "joint":
        parts = []
        for end, b in (("start", "branch_start"), ("end", "branch_end")):
            if getattr(m, end) is not None:
                parts.append(f"{end} hand {vec(getattr(m, end), 3)} m (IK branch {getattr(m, b)})")
        parts.append(f"{profile} in joint space")
        return "; ".join(parts) + (f", $q_0$ = {_joint_values(m.q0, robot, units)}, "
                                   f"$q_f$ = {_joint_values(m.qf, robot, units)} {unit}")
    if m.kind == "via":
        pts = m.points_q
        how = f", hand points solved on IK branch {m.branch}" if m.branch else ""
        return (f"{profile} through {len(pts)} points in joint space{how}: "
                + ", ".join(_joint_values(p, robot, units, 3) for p in pts) + f" {unit}")
    law = f"the distance along it a {profile} in time"
    limits = []
    if m.hand_speed:
        limits.append(f"speed {m.hand_speed:g} m/s")
    if m.hand_acc:
        limits.append(f"acceleration {m.hand_acc:g} $\\mathrm{{m/s^2}}$")
    if limits:
        law += (", timed so that the hand's peak " + " and ".join(limits)
                + (" are" if len(limits) > 1 else " is") + " not exceeded")
    if m.kind == "line":
        start = (f"{vec(m.start, 3)}" if m.start is not None else   # a line given from its joint values
                 f"{vec(m.hand[0], 3)} (the hand at $q_0$ = {_joint_values(m.q[0], robot, units)} {unit})")
        return f"hand on a straight line from {start} to {vec(m.end, 3)} m, {law}, IK branch {m.branch}"
    return (f"hand on a circle, centre {vec(m.center, 3)} m, radius {m.radius:g} m, {law}, "
            f"IK branch {m.branch}")
