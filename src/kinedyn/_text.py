"""Plain-text tables, the one formatter for every table kinedyn prints (``str(robot)``, the CLI's tables),
and its HTML twin for the notebook views (``_repr_html_``) of results, trajectories and plans; and the
printed names of units, and the rule for rounding noise (:func:`tidy`).

Units are written once, as names (``"N m s/rad"``), and their SI exponents are read from the name
(:func:`unit_exponents`). The exponents alone cannot name a unit: the radian is dimensionless in SI, so
a viscous coefficient (N m s/rad) and an angular momentum (N m s) have the same (kg, m, s) exponents.
"""

from __future__ import annotations

__all__ = ["JOINT_UNITS", "NOISE", "html_table", "text_table", "tidy", "torque_scale", "unit_exponents", "unit_of",
           "unit_tex"]

#: A printed value whose size is at most this fraction of its quantity's scale prints as 0: it is the
#: rounding noise of an exact zero (a double carries about 16 digits and a chain of products and sines
#: loses a few), e.g. the 1.8e-16 N m of gravity torque on the report's arm standing straight up, where its
#: torques are of the order of 1 N m. A value that is small because the arm is small (1e-9 N m on an arm
#: whose torques are all that small) keeps its digits.
NOISE = 1e-12


def tidy(values, scale: float = 0.0):
    """``values`` with rounding noise set to 0, for printing: those with ``|x| <= NOISE * s`` become 0 (and
    ``-0.0`` becomes 0), where ``s`` is the larger of ``scale`` and the largest finite ``|value|``.

    Parameters
    ----------
    values : float or array_like, shape (...)
        The numbers of one quantity as a table shows them: pass the whole table (every joint, every part
        in the same unit), not one cell, so that a column that is all noise is judged against the others.
    scale : float
        The quantity's own size where it is known apart from these values: :func:`torque_scale` for
        torques, 1 for angles in rad and for the entries of a rotation. A table that is all noise (an arm
        at rest, standing straight up) then prints zeros.

    Returns
    -------
    float or ndarray, shape (...)
        A float for a scalar input.
    """
    import numpy as np

    arr = np.asarray(values, dtype=float)
    finite = np.abs(arr[np.isfinite(arr)])
    size = max(float(scale), float(finite.max()) if finite.size else 0.0)
    out = np.where(np.abs(arr) <= NOISE * size, 0.0, arr) + 0.0
    return float(out) if out.ndim == 0 else out


def torque_scale(robot) -> float:
    """The size of ``robot``'s joint torques, N m (N), for :func:`tidy`: its weight (links and payload) at
    arm's length, ``|gravity| * mass * max(reach, 1 m)`` (0 without gravity or mass: the table decides)."""
    import numpy as np

    mass = sum(lk.inertial.mass for lk in robot.links if lk.inertial is not None)
    mass += robot.payload.mass if robot.payload is not None else 0.0
    return float(np.linalg.norm(robot.gravity)) * mass * max(robot.reach, 1.0)


#: The unit of each joint-side quantity: (revolute joint, prismatic joint).
JOINT_UNITS = {
    "position": ("rad", "m"),
    "velocity": ("rad/s", "m/s"),
    "acceleration": ("rad/s^2", "m/s^2"),
    "effort": ("N m", "N"),
    "viscous": ("N m s/rad", "N s/m"),
    "coulomb": ("N m", "N"),
    "reflected_inertia": ("kg m^2", "kg"),  # motor_inertia * gear_ratio**2 (the rotor itself: kg m^2)
}

# (kg, m, s) exponents of the unit symbols that appear in the names
_BASE = {"kg": (1, 0, 0), "m": (0, 1, 0), "s": (0, 0, 1), "N": (1, 1, -2), "rad": (0, 0, 0)}


def unit_of(kind: str, revolute: bool) -> str:
    """The unit of a joint-side quantity (a key of :data:`JOINT_UNITS`) for a revolute or prismatic joint,
    e.g. ``unit_of("viscous", True)`` -> ``"N m s/rad"``."""
    return JOINT_UNITS[kind][0 if revolute else 1]


def unit_exponents(name: str) -> tuple[int, int, int]:
    """The (kg, m, s) exponents of a unit name: products of ``kg``, ``m``, ``s``, ``N``, ``rad`` with
    optional ``^k``, separated by spaces, and at most one ``/`` before the denominator (``"N m s/rad"`` ->
    ``(1, 2, -1)``, ``"m/s^2"`` -> ``(0, 1, -2)``, ``""`` -> ``(0, 0, 0)``)."""
    out = [0, 0, 0]
    for sign, part in zip((1, -1), name.split("/"), strict=False):
        for tok in part.split():
            sym, _, k = tok.partition("^")
            for i, e in enumerate(_BASE[sym]):
                out[i] += sign * e * (int(k) if k else 1)
    return tuple(out)


def unit_tex(name: str) -> str:
    """A unit name as LaTeX upright text, ``"N m s/rad"`` -> ``\\mathrm{N\\,m\\,s/rad}`` ("" for no unit)."""
    spaced = name.replace(" ", r"\,")
    return f"\\mathrm{{{spaced}}}" if name else ""


def text_table(head, rows, *, left=(0,), rule: bool = False, indent: str = "") -> list[str]:
    """Rows of text cells as aligned lines, columns two spaces apart, trailing spaces removed.

    Parameters
    ----------
    head : sequence of str, or None
        The header cells (None: no header).
    rows : sequence of sequences of str
        The cells, as many per row as ``head`` has.
    left : collection of int
        The columns aligned left (default the first, the labels); the others are aligned right (numbers).
    rule : bool
        A line of dashes under the header, as wide as each column.
    indent : str
        Put before every line.
    """
    lines = ([tuple(head)] if head is not None else []) + [tuple(r) for r in rows]
    if not lines:
        return []
    widths = [max(len(r[k]) for r in lines) for k in range(len(lines[0]))]
    if rule and head is not None:
        lines.insert(1, tuple("-" * w for w in widths))

    def line(cells):
        return indent + "  ".join(c.ljust(w) if k in left else c.rjust(w)
                         for k, (c, w) in enumerate(zip(cells, widths, strict=True))).rstrip()

    return [line(r) for r in lines]


def html_table(head, rows, *, caption: str = "", left=(0,), notes=()) -> str:
    """The cells of :func:`text_table` as a small HTML table (escaped), for ``_repr_html_``.

    Parameters
    ----------
    head : sequence of str, or None
    rows : sequence of sequences of str
    caption : str
        A bold line above the table.
    left : collection of int
        The columns aligned left; the others are aligned right.
    notes : sequence of str
        Lines under the table.
    """
    from html import escape

    def cells(tag, row):
        return "".join(f'<{tag} style="text-align:{"left" if k in left else "right"}">{escape(str(c))}</{tag}>'
                       for k, c in enumerate(row))

    parts = ['<div class="kinedyn">']
    if caption:
        parts.append(f"<b>{escape(caption)}</b>")
    parts.append("<table>")
    if head is not None:
        parts.append(f"<tr>{cells('th', head)}</tr>")
    parts += [f"<tr>{cells('td', r)}</tr>" for r in rows]
    parts.append("</table>")
    parts += [f"<div>{escape(n)}</div>" for n in notes if n]
    parts.append("</div>")
    return "".join(parts)
