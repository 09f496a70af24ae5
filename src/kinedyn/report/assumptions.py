"""The report's "Assumptions" box: what its numbers rest on, from the study's
:class:`~kinedyn.report.data.Assumptions` (read from the robot model by
:func:`~kinedyn.report.compute.assumptions`), each line linking to the sections where it enters.

The box is the document's preface (:attr:`kinedyn.report.document.Document.preface`): above the
sections, outside their numbering, in every report.
"""

from __future__ import annotations

import numpy as np

from .._text import unit_of, unit_tex
from .document import Link, Section, Table, Text, heading_anchor, tex

TITLE = "Assumptions"

#: Where each assumption enters: (section key, what it feeds there), in report order.
ENTERS = {
    "gravity": (("dynamics", "the gravity part"), ("equations", "G(q)"), ("readout", "holding torque")),
    "inertia": (("arm", "mass properties"), ("dynamics", "every part"), ("equations", "M, V, G")),
    "tool": (("arm", "DH table"), ("fk", "the tool pose"), ("ik", "the target is the tool point")),
    "payload": (("dynamics", "part of the last link"), ("equations", "its K and U")),
    "gears": (("dynamics", "the rotor part"),),
    "rotor": (("dynamics", "the rotor part"), ("equations", "Ir on the diagonal of M")),
    "friction": (("dynamics", "the friction part"), ("equations", "F")),
}

_MODELS = {
    "rod": "uniform slender rod from the link frame's origin to twice its centre of mass ($m L^2/12$ across, "
           "none along it)",
    "isotropic": "uniform bar from the link frame's origin to twice its centre of mass, $m L^2/12$ about every "
                 "axis (isotropic)",
    "cylinder": "uniform cylinder from the link frame's origin to twice its centre of mass",
    "tensor": "the inertia tensor given in the robot file",
    "point mass": "a point mass at its centre of mass",
    "massless": "massless",
    "inertia only": "no mass, but the inertia tensor given in the robot file (it resists turning, weighs nothing)",
    "none": "no mass properties",
}


def _joints(idx, n) -> str:
    if len(idx) == n and n > 1:
        return "every joint" if n > 2 else "both joints"
    names = [str(i + 1) for i in idx]
    return ("joint " if len(names) == 1 else "joints ") + ", ".join(names)


def _g(x) -> str:
    """A number as the model has it, 4 significant digits (``-0`` as 0)."""
    return f"{float(x) + 0.0:.4g}"


def _vec(v) -> str:
    return "(" + ", ".join(_g(x) for x in v) + ")"


def _per_joint(values, unit: str, n: int) -> str:
    """``0.1 N m on every joint`` when they are all the same, else ``(0.1, 0, 0.2) N m`` (per joint)."""
    v = np.asarray(values, dtype=float)
    tail = f" {unit}" if unit else ""
    if np.all(v == v[0]):
        return f"{_g(v[0])}{tail} on {_joints(range(n), n)}"
    return _vec(v) + tail


def _inertia(a) -> tuple:
    """The links' inertia model, each model said once with the links it is for (cylinders of different radii
    are one model: their radii follow, per link)."""
    groups: dict = {}
    for i, model in enumerate(a.inertia_model):
        groups.setdefault(model, []).append(i)
    n = len(a.inertia_model)
    lines = []
    for model, idx in groups.items():
        what = _MODELS.get(model, model)
        if model == "cylinder":
            radii = [a.cylinder_radius[i] for i in idx]
            what += (f" of radius {radii[0]:g} m" if len(set(radii)) == 1
                     else ", radii " + ", ".join(f"{r:g}" for r in radii) + " m")
        who = "every link" if len(idx) == n and n > 1 else (
            ("link " if len(idx) == 1 else "links ") + ", ".join(str(i + 1) for i in idx))
        lines.append(f"{who}: {what}")
    masses = [m for m in a.link_mass if m is not None]
    text = "; ".join(lines) + "."
    if masses:
        text += " Masses " + ", ".join(_g(m) for m in masses) + " kg."
    return tex(text)


def _tool(a, angle_unit="rad") -> str:
    if not np.any(a.tool_xyz) and not np.any(a.tool_rpy):
        return "none: the tool point is the last link frame's origin."
    text = f"tool point at {_vec(a.tool_xyz)} m in the last link's frame"
    if np.any(np.abs(a.tool_rpy) > 1e-12):
        rpy = np.degrees(a.tool_rpy) if angle_unit == "deg" else a.tool_rpy
        text += f", turned roll, pitch, yaw {_vec(rpy)} {angle_unit}"
    return text + "."


def _payload(a) -> str:
    if a.payload_mass is None:
        return "none."
    how = "a point mass" if a.payload_inertia == "point mass" else "with its inertia tensor"
    return f"{_g(a.payload_mass)} kg at {_vec(a.payload_com)} m in the tool frame, {how}."


def _gears(a, n) -> tuple:
    r = a.gear_ratio
    text = "not given (1 on every joint)" if np.all(r == 1.0) else _per_joint(r, "", n)
    if not a.rotor:
        text += "; it enters only through rotor inertia, which this model has none of"
    return tex(text + ".")


def _rotor(a, n) -> tuple:
    if not a.rotor:
        return ("none: no rotor part in the torques.",)
    unit = r"$\mathrm{kg\,m^2}$"
    return tex(f"motor side $J_m$ = {_per_joint(a.motor_inertia, unit, n)}; reflected to the joints, "
               f"$J_m G^2$ = {_per_joint(a.reflected_inertia, unit, n)}.")


def _friction(a, n) -> tuple:
    if not a.friction:
        return ("none: no friction part in the torques.",)
    rev = all(a.revolute)
    prism = not any(a.revolute)
    v_unit, c_unit = (unit_of(kind, True) if rev else unit_of(kind, False) if prism
                      else f"{unit_of(kind, True)} or {unit_of(kind, False)}" for kind in ("viscous", "coulomb"))
    v_unit = f"${unit_tex(v_unit)}$" if rev or prism else v_unit
    out = []
    if np.any(a.viscous):
        out.append("viscous " + _per_joint(a.viscous, v_unit, n))
    if np.any(a.coulomb) or np.any(a.coulomb_negative):
        text = "Coulomb " + _per_joint(a.coulomb, c_unit, n)
        if not np.array_equal(a.coulomb, a.coulomb_negative):
            text += " moving forward, " + _per_joint(a.coulomb_negative, c_unit, n) + " backward"
        out.append(text)
    return tex("; ".join(out) + ", joint side.")


def assumptions_box(a, sections, angle_unit: str = "rad") -> Section:
    """The box for the :class:`~kinedyn.report.data.Assumptions` ``a``; ``sections`` are the study's
    section keys (a line links only to sections the report has); angles in ``angle_unit``."""
    from .sections import section_module

    present = set(sections)
    n = len(a.gear_ratio)

    def where(name):
        parts: list = []
        for key, what in ENTERS[name]:
            if key not in present:
                continue
            title = section_module(key).TITLE
            if parts:
                parts.append("; ")
            parts += [Link(title, key, heading_anchor(title)), f" ({what})"]
        return tuple(parts) if parts else ("not in this report's sections",)

    g = a.gravity
    rows = [
        ["Gravity", tex(_vec(g) + r" $\mathrm{m/s^2}$ in the world frame."), where("gravity")],
        ["Inertia model", _inertia(a), where("inertia")],
        ["Tool", _tool(a, angle_unit), where("tool")],
        ["Payload", _payload(a), where("payload")],
        ["Gear ratios", _gears(a, n), where("gears")],
        ["Rotor inertia", _rotor(a, n), where("rotor")],
        ["Friction", _friction(a, n), where("friction")],
    ]
    return Section("assumptions", TITLE, [
        Text("What this report's numbers rest on, as the robot model gives them (a value in brackets is per "
             "joint, joint 1 first); each line links to the sections where it enters."),
        Table(["", "assumed", "enters in"], rows, align="lll"),
    ])
