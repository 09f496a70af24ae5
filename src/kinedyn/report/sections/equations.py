"""Section "Equations of motion": the closed forms by the Lagrangian route, checked against the RNEA."""

from __future__ import annotations

import functools
import re

import numpy as np

from ..._text import unit_tex
from ..document import Equation, Table, Text, tex
from ._page import Page
from .references import cite

TITLE = "Equations of motion"

#: Arms with more joints get a note instead (:func:`too_many_joints`). The section's forms take about 0.3 s
#: of CPU for the report's 3 joints and 1 s for the 4-axis desktop arm (tests/data/engineer_arm.toml, with
#: its payload; benchmarks/bench_equations.py). Beyond, the entries run to pages: `kinedyn equations
#: --symbols default` writes 57 kB for the UR5e (its longest entry 13,000 characters; 13 s of CPU) and
#: 1.9 MB for the Panda (464,000 characters; 164 s of CPU), measured as docs/equations.md says.
MAX_JOINTS = 4


def too_many_joints(robot, motions: bool) -> str:
    """The note in place of the section for an arm of more than :data:`MAX_JOINTS` joints: what the closed
    forms would be (pages per entry, as measured for :data:`MAX_JOINTS`), where the report's torques come
    from instead, and the command that derives them."""
    rnea = (" The torques of this report come from the recursive Newton-Euler algorithm, which needs none."
            if motions else "")
    return (f"Not shown: the closed forms of a {robot.dof}-joint arm run to pages per entry (the longest entry "
            "of the 6-joint UR5e fills some 13,000 characters, of the 7-joint Panda 460,000), too long to read in "
            f"a report, which shows them for arms of up to {MAX_JOINTS} joints.{rnea} `kinedyn equations --robot "
            "FILE` (text, --latex, --python or --c) derives them: in about 15 s for the UR5e, 3 minutes for the "
            "Panda.")


@functools.lru_cache(maxsize=8)
def readable_dynamics(robot):
    """The closed forms the section shows: the Lagrange equations of ``robot`` with its masses, lengths
    and g as symbols, every entry in the readable form of :mod:`kinedyn.symbolic.readable` (angle sums
    folded, each angle's squares as c^2 or s^2, whichever is shorter). Kept per arm (the same arm's
    section is built once). Returns a :class:`~kinedyn.symbolic.lagrangian.SymbolicDynamics`."""
    from ...symbolic import lagrange

    return lagrange(robot, "default")


def closed_torque(sd):
    """``tau(q, qd, qdd)`` (..., n) from the closed forms of ``sd`` as they are shown, ``M qdd + V + G + F``
    with the robot's values for the symbols, compiled by sympy's ``lambdify`` (common subexpressions
    eliminated); a second route beside :mod:`kinedyn.symbolic.codegen`, which also writes ``C``."""
    import sympy as sp

    values = {sym: sd.parameters.values[sym] for sym in sd.parameters.symbols.values()}
    tau = (sd.M * sp.Matrix(sd.qdd) + sd.V + sd.G + sd.F).xreplace(values)
    f = sp.lambdify((sd.q, sd.qd, sd.qdd), list(tau), "numpy", cse=True)

    def torque(q, qd, qdd):
        q, qd, qdd = (np.moveaxis(np.asarray(x, dtype=float), -1, 0) for x in (q, qd, qdd))
        shape = np.broadcast_shapes(q.shape[1:], qd.shape[1:], qdd.shape[1:])
        return np.stack([np.broadcast_to(np.asarray(t, dtype=float), shape) for t in f(q, qd, qdd)], axis=-1)

    return torque


def _indexed(name: str) -> str:
    """A symbol's name as LaTeX, its trailing digits a subscript: ``m1`` -> ``m_{1}``."""
    return "m_{p}" if name == "mp" else re.sub(r"^([A-Za-z]+)(\d+)$", r"\1_{\2}", name)


def _unit_tex(name: str) -> str:
    """A parameter's unit (``"N m s/rad"``) as LaTeX with its leading thin space; nothing for none."""
    return f"\\,{unit_tex(name)}" if name else ""


def build(page: Page) -> None:
    robot = page.robot
    if not robot.has_inertia:
        page.add(Text("The robot has no mass properties, so there are no equations of motion to derive. Add "
                      "mass, com and inertia to every link to get this section.", kind="note"))
        return
    if robot.dof > MAX_JOINTS:
        page.add(Text(too_many_joints(robot, bool(page.data.motions)), kind="note"))
        return
    import sympy as sp

    from ...symbolic import printing
    from ...symbolic.lines import WIDTH

    sd = readable_dynamics(robot)
    payload = {s: sp.Symbol("m_p", real=True) for s in sd.parameters.symbols.values() if s.name == "mp"}

    masses = {("m_p" if name == "mp" else name) for name, kind in printing.parameter_kinds(sd).items()
              if kind == "mass"}

    def equation(name, sub, e):
        """``name_sub = e`` as LaTeX and MathML, broken into lines where it is long (``lines.WIDTH``)."""
        e = e.xreplace(payload)
        return Equation(latex=printing.equation_latex(f"{name}_{{{sub}}}", e, masses),
                        mathml=printing.to_mathml(f"{name}_{sub}", e, masses, limit=WIDTH))

    par = sd.parameters
    names = ", ".join(f"${_indexed(name)} = {par.values[sym]:g}{_unit_tex(par.unit_names[sym])}$"
                      for name, sym in par.symbols.items())
    how = ", as the original report takes it by hand" if page.study.is_report_study else ""
    friction, rotor = page.data.assumptions.friction, page.data.assumptions.rotor
    page.add(Text(tex(f"The Lagrangian route (Siciliano et al.{cite('siciliano')}, chapter 7){how}: "
                      "for each link the "
                      r"centre-of-mass velocity and the angular velocity, the kinetic energy $K_i$ and the potential "
                      r"energy $U_i$; then $M(q)$ (the Hessian of $K$ in $\dot{q}$), the Christoffel "
                      r"$C(q, \dot{q})$, $V = C\dot{q}$ and $G = \partial U/\partial q$"
                      + (r", the joint friction $F(\dot{q})$ (viscous and Coulomb)" if friction else "")
                      + r", so that $\tau = M(q)\,\ddot{q} + V(q, \dot{q}) + G(q)"
                      + (r" + F(\dot{q})" if friction else "") + "$"
                      + (r"; $M$ holds the rotors' reflected inertia $Ir_i = J_m G^2$ on its diagonal" if rotor
                         else "")
                      + ". Masses, lengths and $g$ are kept as symbols "
                      f"({names}); $s_2 = \\sin q_2$, $c_{{23}} = \\cos(q_2 + q_3)$."
                      + (r" Here $q$ is in rad and $\dot{q}$ in rad/s, whatever unit the rest of the report shows "
                         "angles in." if page.units.angle != "rad" else ""))))
    for b in sd.bodies:
        k = b.name.split()[-1] if b.name.startswith("link") else "p"
        for sym, e in (("K", b.kinetic), ("U", b.potential)):
            page.add(equation(sym, k, e))
    n = robot.dof
    for i in range(n):
        for j in range(i, n):
            page.add(equation("M", f"{i + 1}{j + 1}", sd.M[i, j]))
    for name, vec in (("V", sd.V), ("G", sd.G)) + ((("F", sd.F),) if friction else ()):
        for i in range(n):
            page.add(equation(name, i + 1, vec[i]))
    from ...dynamics import rnea

    rows = []
    f = closed_torque(sd) if page.data.motions else None
    for m in page.data.motions:
        closed = f(m.q, m.qd, m.qdd)
        ref = rnea(robot, m.q, m.qd, m.qdd)
        err = float(np.max(np.abs(closed - ref)))
        rows.append([m.name, str(len(m.q)), f"{err:.1e}", f"{float(np.max(np.abs(ref))):.4g}"])
    if rows:
        page.add(Text(tex(r"The check: $\tau = M(q)\,\ddot{q} + V + G" + (" + F" if friction else "")
                          + r"$ from the entries above, with the robot's values put in for the symbols and "
                          "evaluated in numpy, against the recursive Newton-Euler torques of the section before "
                          "(`kinedyn equations --python` writes the same closed forms as a numpy module).")))
        page.add(Table(["motion", "samples", tex(r"max $\lvert\tau_{\text{closed form}} - \tau_{\text{RNEA}}\rvert$ "
                                                 "(N m)"), tex(r"peak $\lvert\tau\rvert$ (N m)")], rows,
                       caption="The closed forms evaluated along each motion, against the recursive Newton-Euler "
                       "torques"))
