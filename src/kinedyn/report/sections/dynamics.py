"""Section "Dynamics: joint torques"."""

from __future__ import annotations

import numpy as np

from ..document import Equation, Table, Text, tex
from ._page import Page, inertia_note, num

#: The equation of motion the torques come from (with a friction term where the robot has friction).
EQUATION = r"\tau = M(q)\,\ddot{q} + C(q, \dot{q})\,\dot{q} + g(q)"
FRICTION = r" + \tau_f(\dot{q})"
HEADER = (r"peak $\lvert M\ddot{q}\rvert$", r"peak $\lvert C\dot{q}\rvert$", r"peak $\lvert g\rvert$",
          r"peak $\lvert\tau\rvert$", "at $t$ (s)", r"RMS $\tau$", r"peak $\lvert\tau\dot{q}\rvert$ (W)")

TITLE = "Dynamics: joint torques"


def build(page: Page) -> None:
    from ...viz import plot_power, plot_torques

    robot = page.robot
    if not robot.has_inertia:
        page.add(Text("The robot has no mass properties, so no torques are computed. Add mass, com and "
                      "inertia to every link to get this section.", kind="note"))
        return
    friction = any(np.any(m.torque["friction"]) for m in page.data.motions)
    page.add(Text(tex("The joint torques come from the equation of motion, computed by recursive Newton-Euler "
                      "(Featherstone [3]) and split into its parts:")),
             Equation(latex=EQUATION + (FRICTION if friction else "")),
             Text(tex(r"$M(q)\,\ddot{q}$ is the inertial part (the mass matrix times the joint accelerations), "
                      r"$C(q, \dot{q})\,\dot{q}$ the Coriolis and centrifugal part (it grows with the square "
                      r"of the speeds), $g(q)$ the gravity part, the torque that holds the arm still in each pose"
                      + (r", $\tau_f(\dot{q})$ the joint friction (viscous and Coulomb)" if friction else "")
                      + r". In each motion's torque figure the thick line is the total $\tau$, dashed "
                      r"$M(q)\,\ddot{q}$, dotted $C(q, \dot{q})\,\dot{q}$ and grey $g(q)$"
                      + (", dash-dotted the friction" if friction else "")
                      + "; the table gives the peak of each part and of the total. ") + inertia_note(robot)))
    for j, m in enumerate(page.data.motions, 1):
        pk = m.part_peaks
        unit = ["N m" if r else "N" for r in robot.revolute]
        rows = [[str(i + 1), num(pk["inertial"][i]), num(pk["coriolis"][i]), num(pk["gravity"][i]),
                 num(m.peak_tau[i]), f"{m.peak_tau_t[i]:.2f}", num(m.rms_tau[i]),
                 num(m.peak_power[i]), unit[i]] for i in range(robot.dof)]
        page.add(Text(f"**Motion {j}: {m.name}**"),
                 Table(["joint", *map(tex, HEADER), "unit"], rows, caption="Torque per joint and its parts"))
        fig = plot_torques(m.t, m.torque, title=f"Motion {j}: joint torques and their parts")
        page.add(page.figure(fig, f"motion{j}_torques", "Joint torques against time, each split into its "
                             "inertial, Coriolis/centrifugal and gravity parts."))
        fig = plot_power(m.t, m.power, title=f"Motion {j}: power per joint")
        page.add(page.figure(fig, f"motion{j}_power", tex(r"Mechanical power per joint, $\tau\dot{q}$ (negative: "
                             "the joint brakes, the motor absorbs power).")))
