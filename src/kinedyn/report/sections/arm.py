"""Section "The arm"."""

from __future__ import annotations

import numpy as np

from ..document import Table, Text
from ._page import Page, inertia_note, num, vec

TITLE = "The arm"


def build(page: Page) -> None:
    from ...viz import plot_arm, plot_workspace

    robot = page.robot
    head, rows = robot.dh_table()
    conv = "modified (Craig) DH" if robot.convention == "mdh" else "standard DH"
    page.add(Text(f"**{robot.name}**: {robot.dof} joints, {conv}. Units: m, rad, kg. "
                  f"Gravity {vec(robot.gravity, 3)} m/s^2 in the world frame."),
             Table(list(head), [list(r) for r in rows], caption="DH table (the joint variables are q1..qn)"))
    if robot.has_inertia:
        inert = []
        for i, lk in enumerate(robot.links, 1):
            I = lk.inertial.inertia
            model = lk.inertial.model + (f" r = {lk.inertial.radius:g} m" if lk.inertial.model == "cylinder" else "")
            inert.append([str(i), f"{lk.inertial.mass:g}", vec(lk.inertial.com, 3), model,
                          num(I[0, 0], 5), num(I[1, 1], 5), num(I[2, 2], 5)])
        page.add(Table(["link", "mass (kg)", "com in link frame (m)", "inertia model", "Ixx", "Iyy", "Izz"],
                       inert, caption="Mass properties (inertia about the centre of mass, kg m^2)"),
                 Text(inertia_note(robot), kind="note"))
    h = page.data["hand_at_q0"]
    fig = plot_arm(robot, np.zeros(robot.dof), title="The arm at q = 0")
    page.add(page.figure(fig, "arm_q0", f"The arm at q = 0 with every joint frame; the hand is at {vec(h, 3)} m."))
    fig = plot_workspace(robot)
    page.add(page.figure(fig, "workspace", "Reachable region of the hand: side section (r, z) and top view, "
                         "with the boundary singularities (arm stretched or folded) marked."))
