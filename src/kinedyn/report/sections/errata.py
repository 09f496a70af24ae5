"""Section "Where the original report differs"."""

from __future__ import annotations

from ..document import Table, Text, tex
from ._page import Page, vec

TITLE = "Where the original report differs"


def _poly(c) -> str:
    """a0 + a2 t^2 + a3 t^3 with signs written once: '-2.6642 + 1.7726 t^2 - 1.1817 t^3'."""
    text = f"{c[0]:.4f}"
    for k in range(1, len(c)):
        if round(c[k], 4) != 0:
            text += f" {'-' if c[k] < 0 else '+'} {abs(c[k]):.4f} t" + (f"^{k}" if k > 1 else "")
    return text


def build(page: Page) -> None:
    e = page.data["errata"]
    if e is None:
        page.add(Text("This section compares kinedyn with the original report's own study: its arm, L = (1, 3, "
                      "3) m, its points and its motion. This study differs from it, so there is nothing to "
                      "compare; run `kinedyn analyze` with no study file to see the comparison.", kind="note"))
        return
    page.add(Text("The original report's numbers beside ours, recomputed here from the report's own formulas "
                  "or code."))
    rows = []
    m1 = e["matlab_d_on_joint2"]
    rows.append(["FK at q = 0, L = (1, 1.5, 1.5) (its MATLAB code puts d = L1 on joint 2)",
                 f"hand at {vec(m1['matlab_hand'], 3)} m", f"hand at {vec(m1['hand'], 3)} m"])
    rows.append(["Number of IK solutions per point", "2", ", ".join(str(c) for c in e["solution_count"])])
    x = e["x_over_c1"]
    rows.append([f"IK at {vec(x['target'], 1)} m: dividing by c1 = {x['c1']:.1e}",
                 f"x / c1 = {x['x_over_c1']:.3g} (should be r = {x['r']:g})",
                 f"{sum(s['valid'] for s in x['ik']['solutions'])} solutions, r = +-sqrt(x^2 + y^2)"])
    for p in e["theta2"]["points"]:
        rows.append([f"theta2 at the {p['point']} point {vec(p['target'], 2)} m",
                     f"{p['report_theta2']:.4f} (puts the hand {p['report_miss']:.2f} m from the target)",
                     f"{p['theta2']:.4f} (branch {p['branch']})"])
    if "coefficients" in e:
        r, o = e["coefficients"]["report"][1], e["coefficients"]["ours"][1]
        rows.append(["Joint 2 cubic", _poly(r), _poly(o)])
    mm = e["mass_matrix"]
    rows.append([f"Mass matrix at q = {vec(mm['q'], 1)}: M23 vs M32",
                 f"{mm['report_M23']:.4f} vs {mm['report_M32']:.4f} (not symmetric)",
                 f"{mm['ours'][1, 2]:.4f} vs {mm['ours'][2, 1]:.4f} (symmetric, smallest eigenvalue "
                 f"{mm['min_eig']:.2e} > 0)"])
    page.add(Table(["what", "original report", "kinedyn"], rows, align="lll"))
    if "torque_lengths" in e:
        tl = e["torque_lengths"]
        page.add(Text("What-if: the effect of one of its mistakes, both columns computed by kinedyn along the "
                      "corrected motion. Its torque script uses the lengths L = (1, 1, 1) on a motion planned "
                      "for L = (1, 3, 3)."),
                 Table(["what-if (kinedyn's dynamics)", "L = (1, 1, 1), as its torque script",
                        "L = (1, 3, 3), as the motion was planned"],
                       [[tex(r"peak $\lvert\tau\rvert$ per joint"), vec(tl["peak_wrong"], 3) + " N m",
                         vec(tl["peak_right"], 3) + " N m"]],
                       align="lll"))
    _equations(page)
    for w in e["theta2"]["why"]:
        page.add(Text(w))
    page.add(Text("Also: its printed 0T1 has 0 where the (3,3) entry must be 1; its printed 0T4 has c1 where s1 "
                  "belongs in entry (2,1) and wrong signs in (2,4) and (3,4) (section 2 gives the correct "
                  "matrix); the angular velocity of link 2 is written with q2' + q3' where it is q2'; the "
                  "torque script uses g without defining it; its velocity plot draws q2 instead of q2'; "
                  "\"singularity occurs when c3 > 0\" should read: |c3| > 1 is out of reach, |c3| = 1 is "
                  "the stretched or folded boundary, and r = 0 (hand on the waist axis) leaves theta1 free."))


def _equations(page: Page) -> None:
    """The report's own M, V and G (its printed state-space model) beside the right ones, entry by entry."""
    from ...symbolic.check import check_derivation, report_derivation_path, report_entries

    res = check_derivation(report_derivation_path())
    wrong = sum(not (e.correct and not e.units) for e in res.entries)
    page.add(Text(f"Its equations of motion, entry by entry ({wrong} of {len(res.entries)} wrong; checked as "
                  "`kinedyn check-derivation --report` does, with the same isotropic m L^2/12 inertia it uses). "
                  "The mass matrix it prints is not symmetric (M23 is not M32) and not positive definite."),
             Table(["entry", "original report", "kinedyn (Lagrange, checked against the RNEA)", "verdict"],
                   report_entries(res), align="llll"))
