"""The derivation as text (the syntax ``check-derivation`` reads) and as LaTeX, with the report's
shorthand: ``s2 = sin(q2)``, ``c23 = cos(q2 + q3)``, ``qd1 = dq1/dt``."""

from __future__ import annotations

import re

import sympy as sp

from .collect import collected
from .lines import WIDTH, latex_lines, mathml_lines

PARTS = ("energies", "M", "V", "G", "tau")


def _short_name(fn, arg):
    """"s23" for sin(q2 + q3), None when the argument is not a plain sum of joint angles."""
    terms = sp.Add.make_args(arg)
    names = [t.name for t in terms if isinstance(t, sp.Symbol)]
    if len(names) != len(terms) or not all(re.fullmatch(r"q\d+", n) for n in names):
        return None
    idx = sorted(int(n[1:]) for n in names)
    if any(i > 9 for i in idx):
        return f"{fn}_{'_'.join(map(str, idx))}"
    return fn + "".join(map(str, idx))


def shorthand(expr):
    """``expr`` with sin/cos of plain joint-angle sums as symbols s2, c23 (and a table of them)."""
    subs, table = {}, {}
    for f in expr.atoms(sp.sin, sp.cos):
        fn = "s" if isinstance(f, sp.sin) else "c"
        name = _short_name(fn, f.args[0])
        if name is not None:
            sym = sp.Symbol(name, real=True)
            subs[f] = sym
            table[name] = f
    return expr.xreplace(subs), table


def _rank(sym_name, params):
    """Order of factors in a printed term: masses, lengths, g, other parameters, s/c, q, qd, qdd."""
    if sym_name in params:
        kind = params[sym_name]
        return (0 if kind == "mass" else 1 if kind == "length" else 2 if kind == "g" else 3, sym_name)
    m = re.fullmatch(r"(s|c)(\d+)", sym_name)
    if m:
        return (4, m.group(2), m.group(1))
    for k, pre in enumerate(("q", "qd", "qdd")):
        if re.fullmatch(pre + r"\d+", sym_name):
            return (5 + k, int(sym_name[len(pre):]))
    return (3, sym_name)


def _number_str(c, exact=True) -> str:
    if c.is_Rational and exact:
        if c.q == 1:
            return str(c.p)
        if c.q <= 1000:
            return f"{c.p}/{c.q}"
    return f"{float(c):.6g}"


def term_str(term, params, exact=True) -> str:
    """One term as ``m3*L2*L3*c3/2``: coefficient last as a divisor when it is 1/k (``exact``), else
    a decimal in front (``0.225*s2*s23``). A factor that is a sum (a collected form) is printed in
    parentheses, its terms in the same order: ``m3*(L2*c3/2 + L3/3)``."""
    coeff, rest = term.as_coeff_Mul()
    factors = sp.Mul.make_args(rest) if rest != 1 else ()
    sign = "-" if coeff < 0 else ""
    coeff = abs(coeff)
    syms, others = [], []
    for f in factors:
        base, exp = f.as_base_exp()
        if isinstance(base, sp.Symbol):
            syms.append((_rank(base.name, params), base.name, exp))
        elif f.is_Add:
            others.append(f"({_sum_str(f, params, exact)})")
        else:
            others.append(sp.sstr(f))
    syms.sort()
    parts = [name if exp == 1 else f"{name}**{exp}" for _, name, exp in syms] + others
    body = "*".join(parts)
    if not exact and not coeff.is_Integer:
        num = _number_str(coeff, False)
        return f"{sign}{num}*{body}" if body else sign + num
    if coeff.is_Rational and coeff.p == 1 and coeff.q != 1 and coeff.q <= 1000 and body:
        return f"{sign}{body}/{coeff.q}"
    if coeff.is_Rational and coeff.q <= 1000 and coeff.q != 1 and body:
        return f"{sign}{coeff.p}*{body}/{coeff.q}"
    if coeff == 1 and body:
        return sign + body
    num = _number_str(coeff)
    return f"{sign}{num}*{body}" if body else sign + num


def expr_str(expr, params=None, exact=None, collect=False) -> str:
    """The expression as plain text with the shorthand, terms in the report's order.

    ``params``: {name: kind} of the parameter symbols; ``exact``: fractions such as ``/3`` (default
    when there are parameter symbols) or decimals; ``collect``: the terms collected as a textbook
    prints them (:func:`~kinedyn.symbolic.collect.collected`), else expanded."""
    params = params or {}
    exact = bool(params) if exact is None else exact
    if collect:
        e = collected(sp.expand(expr), masses(params))
    else:
        e = sp.expand(expr)
    e, _ = shorthand(e)
    if e == 0:
        return "0"
    return _sum_str(e, params, exact)


def masses(params):
    """The names of the mass symbols among ``params`` ({name: kind})."""
    return {k for k, v in params.items() if v == "mass"}


def _sum_str(e, params, exact):
    terms = list(sp.Add.make_args(e))

    def key(t):
        names = sorted(_rank(s.name, params) for s in t.free_symbols)
        return names
    terms.sort(key=lambda t: [x for x in key(t)])
    out = ""
    for k, t in enumerate(terms):
        s = term_str(t, params, exact)
        if k == 0:
            out = s
        elif s.startswith("-"):
            out += " - " + s[1:]
        else:
            out += " + " + s
    return out


def unit_str(unit, lead="") -> str:
    """(kg, m, s) exponents as "kg m^2 s^-2" ("" for a pure number): the derivation check's units of a term.
    A parameter's unit as printed is its name, ``Parameters.unit_names`` (``"N m s/rad"``)."""
    parts = []
    for name, k in zip(("kg", "m", "s"), unit, strict=True):
        if k:
            parts.append(name if k == 1 else f"{name}^{k}")
    return lead + " ".join(parts) if parts else ""


def parameter_kinds(sd):
    """{name: kind} of the parameter symbols of ``sd``: "mass", "length", "g" or "other"."""
    kinds = {}
    for name, desc in sd.parameters.where.items():
        kinds[name] = ("mass" if desc.startswith(("mass", "payload mass")) else "length"
                       if desc.startswith("length") else "g" if desc.startswith("magnitude") else "other")
    return kinds


def _vec(v, kinds):
    return "(" + ", ".join(expr_str(x, kinds, collect=True) for x in v) + ")"


def text(sd, parts=PARTS) -> str:
    """The readable derivation (see :meth:`SymbolicDynamics.text`)."""
    n, robot, params = sd.n, sd.robot, sd.parameters
    kinds = parameter_kinds(sd)
    out = [f"Equations of motion of {robot.name} ({n} joints, Lagrange): "
           "tau = M(q) qdd + V(q, qd) + G(q)" + (" + F(qd)" if any(sd.F) else "")]
    if params.symbols:
        out.append("symbols: " + ", ".join(f"{k} = {params.values[s]:g} {params.unit_names[s]} ".replace("  ", " ")
                                          + f"({params.where[k]})" for k, s in params.symbols.items()))
    else:
        out.append("every parameter has the robot's value (SI units)")
    out += [f"note: {x}" for x in getattr(sd, "notes", ())]
    all_exprs = list(sd.M) + list(sd.V) + list(sd.G)
    for b in sd.bodies:
        all_exprs += [b.kinetic, b.potential]
    table = {}
    for e in all_exprs:
        table.update(shorthand(e)[1])
    if table:
        names = sorted(table, key=lambda k: (k[1:], k[0]))
        out.append("shorthand: " + ", ".join(f"{k} = {sp.sstr(table[k])}" for k in names)
                   + "; qd_i = dq_i/dt, qdd_i = d2q_i/dt2")
    if "energies" in parts:
        for b in sd.bodies:
            k = b.name.split()[-1] if b.name.startswith("link") else "p"
            out += ["", f"{b.name.capitalize()}:",
                    f"  p_c{k} = {_vec(b.p_c, kinds)}  (centre of mass, world frame)",
                    f"  v_c{k} = {_vec(b.v_c, kinds)}",
                    f"  w{k}   = {_vec(b.w, kinds)}  (angular velocity, {b.name}'s frame)",
                    f"  K{k} = {expr_str(b.kinetic, kinds, collect=True)}",
                    f"  U{k} = {expr_str(b.potential, kinds, collect=True)}"]
        if sd.rotor_kinetic != 0:
            out.append(f"  rotors: K = {expr_str(sd.rotor_kinetic, kinds, collect=True)}")
    if "M" in parts:
        out += ["", "M(q), symmetric:"]
        out += [f"  M[{i + 1},{j + 1}] = {expr_str(sd.M[i, j], kinds, collect=True)}"
                for i in range(n) for j in range(i, n)]
    if "V" in parts:
        out += ["", "V(q, qd) = C(q, qd) qd (C by the Christoffel symbols):"]
        out += [f"  V[{i + 1}] = {expr_str(sd.V[i], kinds, collect=True)}" for i in range(n)]
    if "G" in parts:
        out += ["", "G(q) = dU/dq:"]
        out += [f"  G[{i + 1}] = {expr_str(sd.G[i], kinds, collect=True)}" for i in range(n)]
    if "tau" in parts:
        out += ["", "tau = M qdd + V + G" + (" + F:" if any(sd.F) else ":")]
        for i in range(n):
            pieces = [f"M[{i + 1},{j + 1}]*qdd{j + 1}" for j in range(n) if sd.M[i, j] != 0]
            pieces += [f"V[{i + 1}]"] if sd.V[i] != 0 else []
            pieces += [f"G[{i + 1}]"] if sd.G[i] != 0 else []
            pieces += [expr_str(sd.F[i], kinds)] if sd.F[i] != 0 else []
            out.append(f"  tau[{i + 1}] = {' + '.join(pieces) or '0'}")
    return "\n".join(out) + "\n"


# -- LaTeX ---------------------------------------------------------------------------------------------
def _kinds(names, masses=None) -> dict:
    """{name: kind} for :func:`_rank` of the symbols a printed entry has: "mass" (``masses``, default m1, m2,
    ..., mp), "length" (L1, L2, ...), "g"; the others are ranked by their names."""
    kinds = {}
    for name in names:
        if (name in masses) if masses is not None else bool(re.fullmatch(r"m(\d+|p|_p)", name)):
            kinds[name] = "mass"
        elif re.fullmatch(r"L\d+", name):
            kinds[name] = "length"
        elif name == "g":
            kinds[name] = "g"
    return kinds


def _sort_name(k: int) -> str:
    """The prefix of the ``k``-th symbol in printing order: ``\\raaa{}``, ``\\raab{}``, ... sort as k does, and
    :func:`~kinedyn.symbolic.lines.width` reads them as nothing (a TeX command and braces)."""
    return "\\r" + "".join(chr(97 + (k // 26**p) % 26) for p in (2, 1, 0)) + "{}"


def _ranked(e, shown, masses=None):
    """``e`` (its symbols named as in the plain text: m3, L2, s23, qd1) with every symbol renamed so that
    sympy's printers, which sort a product's factors by name, put them in the plain text's order
    (:func:`_rank`: masses, lengths, g, other parameters, sines and cosines, then velocities), as a
    textbook writes ``m_2 L_2^2 c_2``, not sympy's ``L_{2}^{2} c_{2} m_{2}``. ``shown(symbol)``: the
    symbol the printer shows in its place. Returns ``(renamed e, {renamed symbol: shown symbol})``."""
    syms = sorted(e.free_symbols, key=lambda x: x.name)
    kinds = _kinds([x.name for x in syms], masses)
    order = sorted(syms, key=lambda x: _rank(x.name, kinds))
    reps, names = {}, {}
    for k, x in enumerate(order):
        show = shown(x)
        new = sp.Symbol(_sort_name(k) + show.name, **x.assumptions0)
        reps[x], names[new] = new, show
    return e.xreplace(reps), names


def _latex_shown(s):
    """The symbol the LaTeX shows for ``s`` (a shorthand name): ``\\dot{q}_{1}``, ``s_{23}``, ``m_{p}``."""
    m = re.fullmatch(r"(qdd|qd|q)(\d+)", s.name)
    if m:
        base = {"q": "q", "qd": r"\dot{q}", "qdd": r"\ddot{q}"}[m.group(1)]
        return sp.Symbol(f"{base}_{{{m.group(2)}}}", real=True)
    m = re.fullmatch(r"(s|c)(\d+)", s.name)
    if m:
        return sp.Symbol(f"{m.group(1)}_{{{m.group(2)}}}", real=True)
    if s.name == "mp":  # the payload mass
        return sp.Symbol("m_{p}", positive=True)
    return s


def _latex_symbols(expr, masses=None):
    """``expr`` in the shorthand, its symbols ranked for printing (:func:`_ranked`), and its LaTeX printer."""
    e, names = _ranked(shorthand(expr)[0], _latex_shown, masses)
    symbol_names = {new: sp.latex(show) for new, show in names.items()}
    return e, lambda x: sp.latex(x, symbol_names=symbol_names)


def shorthand_latex(expr) -> str:
    """Any expression or matrix (the forward kinematics) as LaTeX with the shorthand ``s_{1}``, ``c_{23}``,
    each product's factors in the plain text's order (:func:`_ranked`: ``- c_{1} s_{23}``, ``L_{2} c_{2}``);
    nothing collected or rearranged otherwise."""
    e, render = _latex_symbols(expr)
    return render(e)


def shorthand_mathml(expr) -> str:
    """:func:`shorthand_latex` as presentation MathML (the body, without the ``<math>`` element)."""
    e, names = _ranked(shorthand(expr)[0], _mathml_shown)
    return _dots(_mathml_printer(names)(e))


def to_latex(expr, masses=None) -> str:
    """``expr`` as LaTeX, collected (:func:`~kinedyn.symbolic.collect.collected`; ``masses`` the names of
    the mass symbols, default m1, m2, ..., mp) with the shorthand ``s_{2}``, ``c_{23}``, ``\\dot{q}_{1}``,
    each product's factors in the plain text's order (``m_{2} L_{2}^{2} c_{2}``)."""
    e, render = _latex_symbols(collected(sp.expand(expr), masses), masses)
    return render(e)


def latex_rows(expr, masses=None, limit=WIDTH) -> list[str]:
    """:func:`to_latex` broken into lines of at most ``limit`` em (:mod:`kinedyn.symbolic.lines`); one
    row, the whole of :func:`to_latex`, when it fits."""
    e, render = _latex_symbols(collected(sp.expand(expr), masses), masses)
    rows = latex_lines(e, render, limit)
    return [render(e)] if len(rows) == 1 else rows


def equation_latex(name: str, expr, masses=None, limit=WIDTH) -> str:
    """``name = expr`` in LaTeX (``name`` already LaTeX, e.g. ``M_{11}``); a long one with an ``aligned``
    block on the right, its continuation lines indented under the first."""
    rows = latex_rows(expr, masses, limit)
    if len(rows) == 1:
        return f"{name} = {rows[0]}"
    body = " \\\\\n".join([f"& {rows[0]}"] + [f"& \\quad {{}} {r}" for r in rows[1:]])
    return f"{name} = \\begin{{aligned}}\n" + body + "\n\\end{aligned}"


def _to_latex(e, ms):
    return to_latex(e, ms)


def latex(sd, parts=PARTS) -> str:
    """amsmath LaTeX of the derivation: per link K_i, U_i, then M, V, G, tau."""
    n = sd.n
    ms = masses(parameter_kinds(sd))

    def to_latex(e):
        return _to_latex(e, ms)

    def row(lhs, e):
        """``lhs &= e``, a long ``e`` continued on indented lines (:func:`latex_rows`)."""
        rows = latex_rows(e, ms)
        return f"{lhs} &= {rows[0]}" + "".join(f" \\\\\n  &\\quad {{}} {r}" for r in rows[1:])

    out = [f"% Equations of motion of {sd.robot.name} (kinedyn, Lagrange)",
           r"% s_{i} = \sin q_i, c_{ij} = \cos(q_i + q_j)"] + [f"% note: {x}" for x in getattr(sd, "notes", ())]
    if "energies" in parts:
        out.append(r"\begin{align*}")
        rows = []
        for b in sd.bodies:
            k = b.name.split()[-1] if b.name.startswith("link") else "p"
            rows.append(rf"\omega_{{{k}}} &= \begin{{pmatrix}} {' & '.join(to_latex(x) for x in b.w)} "
                        r"\end{pmatrix}^T")
            rows.append(row(f"K_{{{k}}}", b.kinetic))
            rows.append(row(f"U_{{{k}}}", b.potential))
        out.append(" \\\\\n".join(rows))
        out.append(r"\end{align*}")
    if "M" in parts:
        out.append(r"\begin{align*}")
        out.append(" \\\\\n".join(row(f"M_{{{i + 1}{j + 1}}}", sd.M[i, j]) for i in range(n) for j in range(i, n)))
        out.append(r"\end{align*}")
    for key, name in (("V", "V"), ("G", "G")):
        if key in parts:
            vec = getattr(sd, key)
            out.append(r"\begin{align*}")
            out.append(" \\\\\n".join(row(f"{name}_{{{i + 1}}}", vec[i]) for i in range(n)))
            out.append(r"\end{align*}")
    if "tau" in parts and any(sd.F):
        # the friction the equation adds, F_i = fv_i qd_i + fc_i sign(qd_i), as the text's tau rows give it
        out.append(r"\begin{align*}")
        out.append(" \\\\\n".join(row(f"F_{{{i + 1}}}", sd.F[i]) for i in range(n)))
        out.append(r"\end{align*}")
    if "tau" in parts:
        out.append(r"\[ \tau = M(q)\,\ddot{q} + V(q, \dot{q}) + G(q)"
                   + (r" + F(\dot{q})" if any(sd.F) else "") + r" \]")
    return "\n".join(out) + "\n"


def _dots(body: str) -> str:
    """Dotted q, the minus sign (U+2212) for sympy's hyphen, and character references that XML knows."""
    body = body.replace("<mi>qddot</mi>", "<mover><mi>q</mi><mo>&#x00A8;</mo></mover>")
    body = body.replace("<mi>qdot</mi>", "<mover><mi>q</mi><mo>&#x02D9;</mo></mover>")
    body = body.replace("&InvisibleTimes;", "&#x2062;")
    return body.replace("<mo>-</mo>", "<mo>&#x2212;</mo>").replace('<mo form="infix">-</mo>',
                                                                  '<mo form="infix">&#x2212;</mo>')


def _mathml_shown(s):
    """The symbol the MathML shows for ``s`` (a shorthand name): ``qdot_1`` (dotted by :func:`_dots`), ``s_23``."""
    m = re.fullmatch(r"(qdd|qd|q|s|c)(\d+)", s.name)
    if m:
        base = {"q": "q", "qd": "qdot", "qdd": "qddot", "s": "s", "c": "c"}[m.group(1)]
        return sp.Symbol(f"{base}_{m.group(2)}", real=True)
    if s.name == "mp":
        return sp.Symbol("m_p", positive=True)
    return s


def _mathml_printer(names):
    """``render(expr)``: presentation MathML of ``expr``, each ranked symbol (:func:`_ranked`) shown as its
    symbol in ``names``."""
    from sympy.printing.mathml import MathMLPresentationPrinter

    class Shown(MathMLPresentationPrinter):
        def _print_Symbol(self, sym, style="plain"):
            return super()._print_Symbol(names.get(sym, sym), style)

    return lambda x: Shown().doprint(x)


def to_mathml(name: str, expr, masses=None, limit=None) -> str:
    """``name = expr`` as presentation MathML (a ``<math display="block">`` element), collected as
    :func:`to_latex` does, with the shorthand s_2, c_23, dotted q and the factors in the same order. ``name``
    is a symbol name such as "K_3" or "M_23". With ``limit`` (em, e.g. :data:`~kinedyn.symbolic.lines.WIDTH`),
    a longer one is broken into lines (a two-column ``mtable``: ``name =`` and the lines, left-aligned)."""
    e, names = _ranked(shorthand(collected(sp.expand(expr), masses))[0], _mathml_shown, masses)
    render = _mathml_printer(names)
    rows = [] if limit is None else mathml_lines(e, render, limit)
    if len(rows) < 2:
        body = render(sp.Eq(sp.Symbol(name), e, evaluate=False))
        return f'<math display="block">{_dots(body)}</math>'

    left = f"{render(sp.Symbol(name))}<mo>=</mo>"
    cells = [(left, rows[0])] + [("", r) for r in rows[1:]]
    table = "".join(f'<mtr><mtd style="text-align: right"><mstyle displaystyle="true">{a}</mstyle></mtd>'
                    f'<mtd style="text-align: left"><mstyle displaystyle="true">{b}</mstyle></mtd></mtr>'
                    for a, b in cells)
    return f'<math display="block"><mtable>{_dots(table)}</mtable></math>'
