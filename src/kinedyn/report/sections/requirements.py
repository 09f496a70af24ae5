"""Section "Requirements per joint"."""

from __future__ import annotations

from ..document import Table, Text, tex
from ._page import Page, no_torques, num

TITLE = "Requirements per joint"


def build(page: Page) -> None:
    req = page.data.requirements
    if req is None or no_torques(page):
        page.add(Text(no_torques(page) or "No torques were computed.", kind="note"))
        return
    robot, units = page.robot, page.units
    speed = units.cells(robot, req.peak_speed)
    mixed = not all(robot.revolute)  # one kind of joint: the units in the headers, else a column of them
    rows = [[str(i + 1), num(req.peak_torque[i]), num(req.rms_torque[i]), speed[i],
             num(req.peak_power[i]), *([f"{req.unit_torque[i]}, {units.rate(bool(robot.revolute[i]))}"]
                                       if mixed else [])]
            for i in range(robot.dof)]
    tq, rate = ("", "") if mixed else (" (N m)", f" ({units.rate(True)})")
    page.add(Text("What each joint's motor (through its gearbox) must deliver over all the study's motions. "
                  "Peaks are the largest over the motions; the RMS torque is over all of them done one after "
                  "another; the continuous rating must also hold the arm still at its rest poses, which can need "
                  "more (see Motor selection). Peak torque and speed set the peak ratings."),
             Table(["joint", *map(tex, (r"peak $\lvert\tau\rvert$" + tq, r"RMS $\tau$" + tq,
                                        r"peak $\lvert\dot{q}\rvert$" + rate, r"peak $\lvert\tau\dot{q}\rvert$ (W)")),
                    *(["units"] if mixed else [])], rows,
                   caption="Requirements per joint"))
