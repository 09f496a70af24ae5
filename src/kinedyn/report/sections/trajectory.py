"""Section "Trajectory"."""

from __future__ import annotations

import numpy as np

from ..document import Table, Text
from ._page import Page, num, vec

TITLE = "Trajectory"


def build(page: Page) -> None:
    from ...viz import plot_arm, plot_joints

    robot = page.robot
    if not page.data["motions"]:
        page.add(Text("The study has no motions."))
        return
    for j, m in enumerate(page.data["motions"], 1):
        page.add(Text(f"**Motion {j}: {m['name']}** ({_describe(m)}), {m['duration']:g} s, sampled every "
                      f"{page.study.dt:g} s."))
        if m["coefficients"] is not None:
            c = m["coefficients"]
            head = ["joint", *(f"a_i{k}" for k in range(c.shape[1]))]
            page.add(Table(head, [[str(i + 1), *(num(x) for x in row)] for i, row in enumerate(c)],
                           caption="q_i(t) = a_i0 + a_i1 t + a_i2 t^2 + ... (t in s, rad)"))
        unit = ["rad/s, rad/s^2" if r else "m/s, m/s^2" for r in robot.revolute]
        rows = [[str(i + 1), num(m["peak_qd"][i]), f"{m['peak_qd_t'][i]:.2f}", num(m["peak_qdd"][i]),
                 f"{m['peak_qdd_t'][i]:.2f}", unit[i]] for i in range(robot.dof)]
        exact = m["kind"] in ("joint", "via")
        page.add(Table(["joint", "peak |q'|", "at t (s)", "peak |q''|", "at t (s)", "units"], rows,
                       caption="Peak joint velocity and acceleration (" + (
                           "exact, from the polynomial pieces)" if exact else "sampled, then refined)")))
        fig = plot_joints(m["t"], m["q"], m["qd"], m["qdd"], title=f"Motion {j}: joint angles, velocities and "
                          "accelerations")
        page.add(page.figure(fig, f"motion{j}_joints", "q, q' and q'' against time (q' is the velocity, "
                             "not q2 drawn again as in the original report)."))
        k = np.linspace(0, len(m["t"]) - 1, 6).round().astype(int)
        fig = plot_arm(robot, m["q"][k], path=m["hand"], frames=False, title=f"Motion {j}: the hand path")
        view = page.interactive_arm(f"motion{j}_path", m["q"], m["t"], f"Motion {j}: {m['name']}")
        page.add(page.figure(fig, f"motion{j}_path", "The arm at six instants of the motion (the last drawn "
                             "solid) and the path of the hand.", interactive=view,
                             interactive_caption="The arm along the motion and the path of the hand; press "
                             "Play or move the slider."))


_PROFILE_NAMES = {"cubic": "cubic", "quintic": "quintic", "trapezoidal": "trapezoidal (LSPB)",
                  "spline": "C2 cubic spline", "quintic-blend": "quintic blend"}


def _describe(m) -> str:
    profile = _PROFILE_NAMES.get(m.get("profile"), m.get("profile"))
    if m["kind"] == "joint":
        parts = []
        for end, b in (("start", "branch_start"), ("end", "branch_end")):
            if m.get(end) is not None:
                parts.append(f"{end} hand {vec(m[end], 3)} m (IK branch {m.get(b)})")
        parts.append(f"{profile} in joint space")
        return "; ".join(parts) + f", q0 = {vec(m['q0'])}, qf = {vec(m['qf'])} rad"
    if m["kind"] == "via":
        pts = m["points_q"]
        how = f", hand points solved on IK branch {m['branch']}" if m.get("branch") else ""
        return (f"{profile} through {len(pts)} points in joint space{how}: "
                + ", ".join(vec(p, 3) for p in pts) + " rad")
    law = f"the distance along it a {profile} in time"
    limits = []
    if m.get("hand_speed"):
        limits.append(f"speed {m['hand_speed']:g} m/s")
    if m.get("hand_acc"):
        limits.append(f"acceleration {m['hand_acc']:g} m/s^2")
    if limits:
        law += ", timed so that the hand's peak " + " and ".join(limits) + " are not exceeded"
    if m["kind"] == "line":
        return (f"hand on a straight line from {vec(m['start'], 3)} to {vec(m['end'], 3)} m, {law}, "
                f"IK branch {m['branch']}")
    return (f"hand on a circle, centre {vec(m['center'], 3)} m, radius {m['radius']:g} m, {law}, "
            f"IK branch {m['branch']}")
