"""Section "Dynamics: joint torques"."""

from __future__ import annotations

from ..document import Table, Text
from ._page import Page, inertia_note, num

TITLE = "Dynamics: joint torques"


def build(page: Page) -> None:
    from ...viz import plot_power, plot_torques

    robot = page.robot
    if not robot.has_inertia:
        page.add(Text("The robot has no mass properties, so no torques are computed. Add mass, com and "
                      "inertia to every link to get this section.", kind="note"))
        return
    page.add(Text("tau = M(q) q'' + C(q, q') q' + g(q): inertial, Coriolis/centrifugal and gravity parts "
                  "(g is the torque that holds the arm still). Computed by recursive Newton-Euler. "
                  + inertia_note(robot)))
    for j, m in enumerate(page.data["motions"], 1):
        pk = m["part_peaks"]
        unit = ["N m" if r else "N" for r in robot.revolute]
        rows = [[str(i + 1), num(pk["inertial"][i]), num(pk["coriolis"][i]), num(pk["gravity"][i]),
                 num(m["peak_tau"][i]), f"{m['peak_tau_t'][i]:.2f}", num(m["rms_tau"][i]),
                 num(m["peak_power"][i]), unit[i]] for i in range(robot.dof)]
        page.add(Text(f"**Motion {j}: {m['name']}**"),
                 Table(["joint", "peak |M q''|", "peak |C q'|", "peak |g|", "peak |tau|", "at t (s)", "RMS tau",
                        "peak |power| (W)", "unit"], rows, caption="Torque per joint and its parts"))
        fig = plot_torques(m["t"], m["torque"], title=f"Motion {j}: joint torques and their parts")
        page.add(page.figure(fig, f"motion{j}_torques", "Joint torques against time, each split into its "
                             "inertial, Coriolis/centrifugal and gravity parts."))
        fig = plot_power(m["t"], m["power"], title=f"Motion {j}: power per joint")
        page.add(page.figure(fig, f"motion{j}_power", "Mechanical power per joint, tau q' (negative: the joint "
                             "brakes, the motor absorbs power)."))
