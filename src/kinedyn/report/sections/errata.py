"""Section "Where the original report differs"."""

from __future__ import annotations

import re

from ..document import Math, Table, Text, tex
from ._page import Page, num, num_tex, poly_tex, vec

TITLE = "Where the original report differs"

#: Why the report's theta2 is wrong: the sentences of ``report.kinematics`` (the terminal summary's plain
#: text), with their maths typeset.
WHY_THETA2 = (
    r"The report solves for $(c_2, s_2)$ with Cramer's rule on the $x$ and $y$ equations, but those are $c_1$ "
    r"and $s_1$ times one and the same equation, so the 2x2 system is singular (its determinant is 0 in exact "
    r"arithmetic; the MATLAB code also repeats $c_1$ where $s_1$ belongs in its second row). Rounding noise "
    r"divided by rounding noise (start) and 0 divided by a number (end) gave $\theta_2 = \pi$ and $-\pi/2$.",
    r"$\theta_2$ follows from $r$ and $z$ instead: $\theta_2 = \operatorname{atan2}(u, w) - "
    r"\operatorname{atan2}(L_3 s_3, L_2 + L_3 c_3)$, $u = -(x c_1 + y s_1)$, $w = z - L_1$.",
)


def build(page: Page) -> None:
    e = page.data.errata
    if e is None:
        page.add(Text("This section compares kinedyn with the original report's own study: its arm, L = (1, 3, "
                      "3) m, its points and its motion. This study differs from it, so there is nothing to "
                      "compare; run `kinedyn analyze` with no study file to see the comparison.", kind="note"))
        return
    page.add(Text("The original report's numbers beside ours, recomputed here from the report's own formulas "
                  "or code."))
    rows = []
    m1 = e.matlab_d_on_joint2
    rows.append([tex("FK at $q = 0$, $L = (1, 1.5, 1.5)$ (its MATLAB code puts $d = L_1$ on joint 2)"),
                 f"hand at {vec(m1.matlab_hand, 3)} m", f"hand at {vec(m1.hand, 3)} m"])
    counts = e.solution_count
    ours = f"{counts[0]} at each" if len(set(counts)) == 1 else ", ".join(str(c) for c in counts)
    if set(counts) == {4}:
        ours += " (waist front and back, each with the elbow up and down)"
    rows.append([f"IK solutions for each of the {len(counts)} points", "2 (one waist angle, elbow up and down)", ours])
    x = e.x_over_c1
    c1 = num_tex(f"{x.c1:.1e}")
    rows.append([tex(f"IK at {vec(x.target, 1)} m: dividing by $c_1 = {c1}$"),
                 tex(f"$x / c_1 = {x.x_over_c1:.3g}$ (should be $r = {x.r:g}$)"),
                 tex(f"{sum(s.valid for s in x.ik.solutions)} solutions, "
                     r"$r = \pm\sqrt{x^2 + y^2}$")])
    for p in e.theta2.points:
        rows.append([tex(f"$\\theta_2$ at the {p.point} point {vec(p.target, 2)} m"),
                     f"{p.report_theta2:.4f} (puts the hand {p.report_miss:.2f} m from the target)",
                     f"{p.theta2:.4f} (branch {p.branch})"])
    if e.coefficients is not None:
        r, o = e.coefficients.report[1], e.coefficients.ours[1]
        rows.append(["Joint 2 cubic", Math(f"q_2(t) = {poly_tex(r)}"), Math(f"q_2(t) = {poly_tex(o)}")])
    mm = e.mass_matrix
    rows.append([tex(f"Mass matrix at $q$ = {vec(mm.q, 1)}: $M_{{23}}$ vs $M_{{32}}$"),
                 f"{mm.report_M23:.4f} vs {mm.report_M32:.4f} (not symmetric)",
                 f"{mm.ours[1, 2]:.4f} vs {mm.ours[2, 1]:.4f} (symmetric, smallest eigenvalue "
                 f"{num(mm.min_eig)} > 0)"])
    page.add(Table(["what", "original report", "kinedyn"], rows, align="lll"))
    if e.torque_lengths is not None:
        tl = e.torque_lengths
        page.add(Text("What-if: the effect of one of its mistakes, both columns computed by kinedyn along the "
                      "corrected motion. Its torque script uses the lengths L = (1, 1, 1) on a motion planned "
                      "for L = (1, 3, 3)."),
                 Table(["what-if (kinedyn's dynamics)", "L = (1, 1, 1), as its torque script",
                        "L = (1, 3, 3), as the motion was planned"],
                       [[tex(r"peak $\lvert\tau\rvert$ per joint"), vec(tl.peak_wrong, 3) + " N m",
                         vec(tl.peak_right, 3) + " N m"]],
                       align="lll"))
    _equations(page)
    page.add(*(Text(tex(w)) for w in WHY_THETA2))
    page.add(Text(tex(r"Also: its printed ${}^0T_1$ has 0 where the (3,3) entry must be 1; its printed ${}^0T_4$ has "
                      r"$c_1$ where $s_1$ belongs in entry (2,1) and wrong signs in (2,4) and (3,4) (section 2 gives "
                      r"the correct matrix); the angular velocity of link 2 is written with $\dot{q}_2 + \dot{q}_3$ "
                      r"where it is $\dot{q}_2$; the torque script uses $g$ without defining it; its velocity plot "
                      r"draws $q_2$ instead of $\dot{q}_2$; “singularity occurs when $c_3 > 0$” should read: "
                      r"$\lvert c_3\rvert > 1$ is out of reach, $\lvert c_3\rvert = 1$ is the stretched or folded "
                      r"boundary, and $r = 0$ (hand on the waist axis) leaves $\theta_1$ free.")))


def _equations(page: Page) -> None:
    """The report's own M, V and G (its printed state-space model) beside the right ones, entry by entry."""
    from ...symbolic.check import check_derivation, report_derivation_path, report_entries

    res = check_derivation(report_derivation_path())
    wrong = sum(not (e.correct and not e.units) for e in res.entries)
    page.add(Text(tex(f"Its equations of motion, entry by entry ({wrong} of {len(res.entries)} wrong; checked as "
                      "`kinedyn check-derivation --report` does, with the same isotropic $m L^2/12$ inertia it "
                      "uses). The mass matrix it prints is not symmetric ($M_{23}$ is not $M_{32}$) and not "
                      "positive definite.")),
             Table(["entry", "original report", "kinedyn (Lagrange, checked against the RNEA)", "verdict"],
                   [[typeset_derivation(c) for c in row] for row in report_entries(res)], align="llll"))


# The derivation check writes its terms and units as text ("m3*L2**2/12", "kg m^2 s^-1"); the table
# typesets them, term by term so that a long entry still wraps between its terms.
_FACTOR = r"(?:\d+(?:\.\d+)?|[A-Za-z]+\d*)(?:\*\*-?\d+)?"
_TERM = rf"{_FACTOR}(?:\*{_FACTOR})*(?:/\d+)?"
_EXPR = re.compile(rf"-?{_TERM}(?: [+-] {_TERM})*")
_UNIT = re.compile(r"\b(?:kg|m|s)(?:\^-?\d+)?(?: (?:kg|m|s)(?:\^-?\d+)?)*\b")
_ENTRY = re.compile(r"([MVG])\[(\d+)(?:,(\d+))?\]")
_SYMBOL = re.compile(r"(qdd|qd|[A-Za-z]+)(\d*)")


def _factor_tex(f: str) -> str:
    base, _, power = f.partition("**")
    m = _SYMBOL.fullmatch(base)
    if m:
        name, index = m.groups()
        name = {"qdd": r"\ddot{q}", "qd": r"\dot{q}"}.get(name, name)
        base = name + (f"_{{{index}}}" if index else "")
    return base + (f"^{{{power}}}" if power else "")


def _term_tex(term: str) -> str:
    """``-2*m3*L2**2*qd1/3`` as ``-2 m_{3} L_{2}^{2} \\dot{q}_{1}/3``."""
    sign = "-" if term.startswith("-") else ""
    body, _, den = term.lstrip("-").partition("/")
    return sign + " ".join(_factor_tex(f) for f in re.split(r"\*(?!\*)(?<!\*\*)", body)) + (
        f"/{den}" if den else "")


def _expr_parts(text: str) -> list:
    """A sum of terms as maths parts, the signs between them as words (where a line may break)."""
    parts: list = []
    for k, piece in enumerate(re.split(r" ([+-]) ", text)):
        if k % 2:
            parts.append(" + " if piece == "+" else " \u2212 ")
        else:
            parts.append(Math(_term_tex(piece)))
    return parts


def typeset_derivation(cell: str) -> tuple:
    """A cell of the derivation table with its entry name, terms and units typeset; words stay words."""
    m = _ENTRY.fullmatch(cell)
    if m:
        return (Math(f"{m.group(1)}_{{{m.group(2)}{m.group(3) or ''}}}"),)
    parts: list = []
    last = 0
    spans = sorted([(u.start(), u.end(), "unit") for u in _UNIT.finditer(cell) if "^" in u.group(0)
                    or cell[max(0, u.start() - 6):u.start()] in ("units ", "ected ")]
                   + [(e.start(), e.end(), "expr") for e in _EXPR.finditer(cell)
                      if re.search(r"[*\d]", e.group(0)) and not _inside_unit(cell, e)])
    for start, end, kind in spans:
        if start < last:
            continue
        parts.append(cell[last:start])
        text = cell[start:end]
        if kind == "unit":
            parts.append(Math(r"\mathrm{" + r"\,".join(_factor_tex(u.replace("^", "**"))
                                                       for u in text.split()) + "}"))
        else:
            parts += _expr_parts(text)
        last = end
    parts.append(cell[last:])
    return tuple(p for p in parts if p != "")


def _inside_unit(cell, match) -> bool:
    return any(u.start() <= match.start() < u.end() and "^" in u.group(0) for u in _UNIT.finditer(cell))
