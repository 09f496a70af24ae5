"""Section "The arm"."""

from __future__ import annotations

import re

import numpy as np

from ..document import Math, Table, Text, tex
from ._page import Page, inertia_note, num, vec

TITLE = "The arm"

#: The DH table's column names (as :meth:`Robot.dh_table` writes them) typeset.
DH_HEADER = {"i": "$i$", "alpha_{i-1}": r"$\alpha_{i-1}$", "a_{i-1}": "$a_{i-1}$", "d_i": "$d_i$",
             "theta_i": r"$\theta_i$", "a_i": "$a_i$", "alpha_i": r"$\alpha_i$", "mass": "mass (kg)"}


def dh_cell(text: str):
    """A DH table cell as written by :meth:`Robot.dh_table` (``q2 + pi/2``, ``-pi/2``, ``[-pi, pi]``,
    ``0.5``) as maths where it is maths: the joint variable and pi typeset (q_2 + pi/2)."""
    if not re.search(r"\bpi\b|\bq\d+\b", text):
        return text
    latex = re.sub(r"\bq(\d+)\b", r"q_{\1}", text)
    return Math(re.sub(r"\bpi\b", r"\\pi", latex))


def inertia_unit(values) -> tuple[float, str, int]:
    """The unit a table of link inertias (kg m^2) is written in, chosen once for the table: kg m^2 to 5
    decimals, or kg cm^2 to 2 decimals where the largest is below 0.01 kg m^2 (a desktop arm's 5e-6 kg m^2 is
    0.05 kg cm^2, not 0.00001). Returns (shown value per kg m^2, the unit as LaTeX, decimals)."""
    big = max((abs(float(x)) for v in values for x in np.ravel(v)), default=0.0)
    if 0 < big < 0.01:
        return 1e4, r"\mathrm{kg\,cm^2}", 2
    return 1.0, r"\mathrm{kg\,m^2}", 5


def mass_advice(page: Page, here: bool = False) -> str:
    """For an arm without mass properties, said once: which sections they leave empty (``here``: the section
    being built, in a report without "The arm"), and how to add them (a built-in arm is written to a robot
    file to edit first)."""
    from . import NEEDS_MASS, section_module

    robot = page.robot
    missing = [f'"{section_module(k).TITLE}"' for k in page.study.sections if k in NEEDS_MASS]
    src = getattr(robot, "source", None)
    builtin = getattr(src, "name", None) if getattr(src, "kind", None) == "builtin" else None
    text = "This arm has no mass properties (link masses, centres of mass and inertias)"
    if here:
        text += ", so this section is not computed"
    elif missing:
        text += (", so the report computes no torques: " + ", ".join(missing[:-1])
                 + (" and " if len(missing) > 1 else "") + missing[-1] + (" say only that" if len(missing) > 1
                                                                         else " says only that"))
    text += ". To get them, give every link `mass`, `com` and `inertia` in a robot file"
    if builtin:
        text += f" (`kinedyn init --preset {builtin} arm.toml` writes this arm as one to edit)"
    return text + " and name that file as the study's `robot`."


def origin_blocks(robot) -> list:
    """Where the arm came from (``robot.source``), said under its heading: the built-in arm's name and the
    source its numbers are from; a robot file's name; a URDF file's name, its chain from the root link (the
    world frame) to the tip link (the tool frame), how the tip was chosen, and what the import noted or
    warned of (meshes ignored, joints held, angles written short). Nothing for an arm made in code or in
    the study itself."""
    from pathlib import Path

    src = getattr(robot, "source", None)
    if src is None:
        return []
    if src.kind == "builtin":
        words = [f"Where it comes from: the built-in arm `{src.name}`."]
        if src.citation:
            words.append(f" Source: {src.citation}")
        return [Text(tuple(words), kind="note")]
    name = Path(src.file).name if src.file else "the robot file"
    if src.kind == "toml":
        if src.left_out:  # saved from a URDF arm: its links off the chain, as the URDF arm's note says them
            many = len(src.left_out) > 1
            left = (f" It was read from a URDF file, whose link{'s' if many else ''} "
                    + ", ".join(f"`{x}`" for x in src.left_out)
                    + f" behind moving joints off the chain {'are' if many else 'is'} not kept "
                    f"(`left_out_links`; {'their' if many else 'its'} mass is in the chain links).")
            return [Text(("Where it comes from: the robot file `", name, "`.", left), kind="note")]
        return [Text(("Where it comes from: the robot file `", name, "`."), kind="note")]
    how = "chosen by the study's `tip`" if src.tip_given else "found by default, as no `tip` is given"
    words = [f"Where it comes from: the URDF file `{name}`, its chain from the root link `{src.root}` (the world "
             f"frame) to the tip link `{src.tip}` (the tool frame, {how})"]
    if src.joints:
        words.append("; joints " + ", ".join(f"q{i} `{j}`" for i, j in enumerate(src.joints, 1)))
    notes = list(src.notes) + list(src.warnings)
    words.append(". What the import noted: " + "; ".join(notes) + "." if notes else ".")
    return [Text(tuple(words), kind="note")]


def build(page: Page) -> None:
    from ...viz import plot_arm, plot_workspace

    robot = page.robot
    deg = page.units.angle == "deg"
    head, rows = robot.dh_table(deg=deg)
    conv = "modified (Craig) DH" if robot.convention == "mdh" else "standard DH"
    gravity = "(" + ", ".join(f"{x:g}" for x in robot.gravity) + ")"
    page.add(Text((f"**{robot.name}**: {robot.dof} joints, {conv}. Units: m, {page.units.angle}, kg. "
                   f"Gravity {gravity} ", *tex(r"$\mathrm{m/s^2}$ in the world frame."))),
             *origin_blocks(robot),
             Table([tex(DH_HEADER.get(h, h)) for h in head],
                   [[dh_cell(c) for c in r] for r in rows],
                   caption=tex(r"DH table (the joint variables are $q_1, \ldots, q_n$"
                               + ("; angles and revolute limits in deg)" if deg else ")"))))
    if robot.has_inertia:
        scale, unit, digits = inertia_unit([np.diag(lk.inertial.inertia) for lk in robot.links])
        inert = []
        for i, lk in enumerate(robot.links, 1):
            I = lk.inertial.inertia * scale
            model = lk.inertial.model + (f" r = {lk.inertial.radius:g} m" if lk.inertial.model == "cylinder" else "")
            inert.append([str(i), f"{lk.inertial.mass:g}", vec(lk.inertial.com, 3), model,
                          num(I[0, 0], digits), num(I[1, 1], digits), num(I[2, 2], digits)])
        page.add(Table(["link", "mass (kg)", "centre of mass in link frame (m)", "inertia model",
                        *(tex(f"$I_{{{ax}}}$") for ax in ("xx", "yy", "zz"))], inert,
                       caption=tex(f"Mass properties (inertia about the centre of mass, ${unit}$)")),
                 Text(inertia_note(robot, page.study.is_report_study), kind="note"))
    else:
        page.add(Text(mass_advice(page), kind="note"))
    h = page.data.hand_at_q0
    fig = plot_arm(robot, np.zeros(robot.dof), title=page.titled("the arm at q = 0"))
    page.add(page.figure(fig, "arm_q0", f"The arm at q = 0 with every joint frame; the hand is at {vec(h, 3)} m."))
    fig = plot_workspace(robot)
    from ...viz.workspace import wse_shells

    if wse_shells(robot) is not None:  # the analytic shells of a waist-shoulder-elbow arm
        marked = "with the boundary singularities (arm stretched or folded) marked."
    else:  # sampled: such an arm is singular inside its region too, not only on its boundary
        marked = ("with the near-singular sampled poses marked in red (the hand's translational Jacobian within "
                  "2 % of singular, so the hand can hardly move in some direction; sampled, they show wherever "
                  "they lie, inside the region as well as on its boundary).")
    page.add(page.figure(fig, "workspace", "Reachable region of the hand: side section (r, z) and top view, "
                         + marked))
