"""Symbolic forward kinematics.

``symbolic_fk(kinedyn.rrr(), names=REPORT_NAMES)`` gives the report's 0T4 in q1, q2, q3 and L1, L2, L3,
simplified; :func:`short_latex` writes it with the c1, s23 shorthand used in textbooks.
"""

from __future__ import annotations

import math
import re

from ..errors import InputError

#: Symbol names for the report's arm: d of row 1 is L1, a of row 3 is L2, the tool's a is L3.
REPORT_NAMES = {(1, "d"): "L1", (3, "a"): "L2", ("tool", "a"): "L3"}


def _number(x: float):
    """A float as an exact sympy number where it is a simple rational multiple of pi or a short decimal."""
    import sympy as sp

    if x == 0:
        return sp.Integer(0)
    for den in (1, 2, 3, 4, 6, 12):
        k = x / math.pi * den
        if abs(k - round(k)) < 1e-12:
            return sp.Rational(round(k), den) * sp.pi
    return sp.nsimplify(x, rational=True, tolerance=1e-12)


def _dh(alpha, a, theta, d, convention):
    """One DH row as a sympy (4, 4); the one definition lives with the symbolic parameters."""
    from .parameters import dh_matrix

    return dh_matrix(alpha, a, theta, d, convention)


def _angle_sums(expr):
    """Write products of sines and cosines as sines and cosines of angle sums, then factor.

    ``expand`` turns the chain's products into a sum of trig monomials, fu's TR10i folds
    ``s2 c3 + c2 s3`` into ``sin(q2 + q3)`` (and ``c2 c3 - s2 s3`` into ``cos(q2 + q3)``), and
    ``factor_terms`` pulls out the common factors (``-(L2 s2 + L3 s23) c1``). A numeric fraction
    common to every term is left inside the sum, where it reads as a link length.
    """
    import sympy as sp
    from sympy.simplify.fu import TR10i

    out = sp.factor_terms(TR10i(sp.expand(expr)))
    c, rest = out.as_coeff_Mul()
    if c.is_Rational and not c.is_Integer and rest.is_Add:
        out = sp.Add(*(c * term for term in rest.args))
    return out


def symbolic_fk(robot, names: dict | None = None, simplify: bool | str = True):
    """The tool pose as a sympy Matrix (4, 4) in joint symbols q1..qn.

    Parameters
    ----------
    robot : Robot
    names : dict, optional
        Parameters to keep as symbols: keys ``(row, field)`` with row 1..n or ``"tool"`` and field one
        of "alpha", "a", "d", "theta"; values the symbol names. Other parameters enter as exact numbers.
        ``REPORT_NAMES`` gives the report's L1, L2, L3.
    simplify : bool or "trigsimp"
        True: fold products of sines and cosines into angle sums (``s2 c3 + c2 s3 -> s23``) and
        factor, entry by entry (20 ms for 3 joints, 0.1 s for 6). ``"trigsimp"``: sympy's general
        ``trigsimp`` instead (about 20 times slower; it can nest the terms more compactly).
        False: the plain product of the DH matrices.

    Returns
    -------
    (T, q) : the sympy Matrix and the tuple of joint symbols.
    """
    import sympy as sp

    names = names or {}
    q = sp.symbols(f"q1:{robot.dof + 1}", real=True)

    def par(row, field, value):
        if (row, field) in names:
            return sp.Symbol(names[(row, field)], positive=True)
        return _number(value)

    T = sp.eye(4)
    if not robot.base.is_identity:
        T = sp.Matrix(robot.T_world_base.tolist()).applyfunc(lambda v: _number(float(v)))
    for i, link in enumerate(robot.links, 1):
        alpha, a = par(i, "alpha", link.alpha), par(i, "a", link.a)
        theta, d = par(i, "theta", link.theta), par(i, "d", link.d)
        x = link.direction * q[i - 1] + _number(link.offset)  # the DH joint variable
        if link.is_revolute:
            theta = theta + x
        else:
            d = d + x
        T = T * _dh(alpha, a, theta, d, robot.convention)
    tool = robot.tool
    if tool.kind == "dh":
        al, a, th, d, conv = tool.values
        T = T * _dh(par("tool", "alpha", al), par("tool", "a", a), par("tool", "theta", th),
                    par("tool", "d", d), conv)
    elif not tool.is_identity:
        T = T * sp.Matrix(robot.T_tool.tolist()).applyfunc(lambda v: _number(float(v)))
    if simplify == "trigsimp":
        T = T.applyfunc(sp.trigsimp)
    elif simplify is True:
        T = T.applyfunc(_angle_sums)
    elif simplify is not False:
        raise InputError(f"simplify must be True, False or 'trigsimp', got {simplify!r}")
    return T, q


def short_latex(expr) -> str:
    r"""LaTeX with the textbook shorthand: ``\sin(q_1) -> s_{1}``, ``\cos(q_2 + q_3) -> c_{23}``, each
    product's factors in the order of the equations of motion (lengths, then sines and cosines by angle:
    ``- c_{1} s_{23}``; :func:`kinedyn.symbolic.printing.shorthand_latex`)."""
    from .printing import shorthand_latex

    return shorthand_latex(expr)


def short_form(expr):
    """``expr`` with the sines and cosines of joint angles (and of their sums) as symbols s1, c23, ...

    The textbook shorthand of :func:`short_latex`, as a sympy expression (for printers other than
    LaTeX, such as MathML): ``sin(q1) -> s_1``, ``cos(q2 + q3) -> c_23``. Other functions are kept.
    """
    import sympy as sp

    def short(fn, arg):
        terms = sp.Add.make_args(arg)
        names = [t.name for t in terms if isinstance(t, sp.Symbol)]
        if len(names) != len(terms) or not all(re.fullmatch(r"q\d+", n) for n in names):
            return None
        return sp.Symbol(f"{fn}_{''.join(n[1:] for n in names)}", real=True)

    subs = {}
    for f in expr.atoms(sp.sin, sp.cos):
        sym = short("s" if isinstance(f, sp.sin) else "c", f.args[0])
        if sym is not None:
            subs[f] = sym
    return expr.xreplace(subs)
