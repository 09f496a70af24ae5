"""Section "Forward kinematics"."""

from __future__ import annotations

import numpy as np

from ..document import Equation, Text, tex
from ._page import Page, num, vec

TITLE = "Forward kinematics"


def build(page: Page) -> None:
    robot = page.robot
    if robot.dof <= 4:
        from ...symbolic import REPORT_NAMES, short_latex, symbolic_fk

        names = REPORT_NAMES if page.study.is_report_study else None
        T, _ = symbolic_fk(robot, names)
        import sympy as sp

        lhs = "{}^{0}T_{\\mathrm{tool}}"
        page.add(Text(tex(r"The tool pose in the world frame, from the DH table, simplified ($c_1 = \cos q_1$, "
                          r"$s_{23} = \sin(q_2 + q_3)$):")),
                 Equation(latex=f"{lhs} = {short_latex(T)}",
                          mathml=_mathml(T, sp)))
        if page.study.is_report_study:
            page.add(Text(tex(r"So the hand is at $x = -c_1 (L_2 s_2 + L_3 s_{23})$, "
                              r"$y = -s_1 (L_2 s_2 + L_3 s_{23})$, $z = L_1 + L_2 c_2 + L_3 c_{23}$.")))
    sw = page.data.sweep
    to = page.study.sweep_to
    units = page.units
    unit = f"\\,\\mathrm{{{units.angle}}}" if bool(np.all(robot.revolute)) else ""
    mixed = "" if unit or not any(robot.revolute) else f" ({units.joints_unit(robot)})"
    shown = "(" + ", ".join(units.given(x) if r else num(x) for x, r in zip(to, robot.revolute, strict=True)) + ")"
    page.add(Text(tex(f"Sweep: $q(t) = {shown}{unit} \\cdot t / ({page.study.sweep_duration:g}\\,\\mathrm{{s}})$"
                      f"{mixed}, from $q = 0$; the "
                      f"hand moves from {vec(sw.hand[0], 3)} to {vec(sw.hand[-1], 3)} m.")))
    if page.animations:
        from ...viz import animate

        anim = animate(robot, sw.q, t=sw.t, fps=page.study.fps, frames=page.nframes(sw.t),
                       title=page.titled("forward kinematics sweep"))
        fig = page.animation(anim, "fk_sweep", "The arm under the sweep, hand path traced.")
        if fig is not None:
            fig.interactive = page.interactive_arm("fk_sweep", sw.q, sw.t, page.titled("forward kinematics sweep"))
            fig.interactive_caption = _LIVE
            page.add(fig)
    else:
        from ...viz import plot_arm

        k = np.linspace(0, len(sw.t) - 1, 6).round().astype(int)
        fig = plot_arm(robot, sw.q[k], path=sw.hand, frames=False, title=page.titled("forward kinematics sweep"))
        view = page.interactive_arm("fk_sweep", sw.q, sw.t, page.titled("forward kinematics sweep"))
        page.add(page.figure(fig, "fk_sweep", "The arm at six instants of the sweep (the last drawn solid), "
                             "hand path traced.", interactive=view, interactive_caption=_LIVE))


_LIVE = "The arm under the sweep, hand path traced; press Play or move the slider."


def _mathml(T, sp) -> str:
    try:
        from ...symbolic.printing import shorthand_mathml

        body = shorthand_mathml(T)  # c1, s23, and the factors in the order of the LaTeX
        return f'<math display="block">{body}</math>'
    except Exception:  # pragma: no cover - printer variations across sympy versions
        return ""
