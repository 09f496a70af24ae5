"""Long displayed equations broken into lines, for LaTeX and MathML.

A collected entry (:mod:`kinedyn.symbolic.collect`) is a sum of products, some with a sum in
parentheses. :func:`tokens` walks it into pieces, a whole term where it is short and, where a
product is too long, its factors and an opening parenthesis, the inner terms, the closing one;
:func:`break_lines` fills lines with them up to a width, each continuation line starting with its
``+`` or ``-`` as a textbook breaks a long sum. The widths are estimates in em from the printed
glyphs (a fraction as wide as its wider part), enough to keep a line within a page or a screen.
"""

from __future__ import annotations

import re

import sympy as sp

#: The width (em) a displayed line is filled to: about 610 px at the report's 17 px maths, within an 800 px window.
WIDTH = 36.0
_OP = 1.6  # " + " between terms
_PAREN = 0.7


def _name_width(name: str) -> float:
    """A symbol's width, the same however it is spelled: qd1, qdot_1 and \\dot{q}_{1} are a dotted q1."""
    plain = re.sub(r"\\[A-Za-z]+|dot|[^A-Za-z0-9]", "", name)
    plain = re.sub(r"^qd{1,2}(?=\d)", "q", plain)
    letters = sum(ch.isalpha() for ch in plain)
    return 0.65 * letters + 0.42 * (len(plain) - letters)


def width(e) -> float:
    """The printed width of ``e`` in em (an estimate)."""
    if e.is_Symbol:
        return _name_width(e.name)
    if e.is_Integer:
        return 0.5 * len(str(abs(int(e))))
    if e.is_Rational:
        return 0.5 * max(len(str(abs(e.p))), len(str(e.q))) + 0.3
    if e.is_Float:
        return 0.5 * len(f"{float(e):g}") + (1.5 if "e" in f"{float(e):g}" else 0.0)
    if e.is_Pow:
        return width(e.base) + 0.5 + (2 * _PAREN if e.base.is_Add or e.base.is_Mul else 0.0)
    if e.is_Add:
        return sum(width(t) for t in e.args) + _OP * (len(e.args) - 1)
    if e.is_Mul:
        coeff, rest = e.as_coeff_Mul()
        factors = sp.Mul.make_args(rest) if rest != 1 else ()
        w = sum(width(f) + (2 * _PAREN if f.is_Add else 0.0) for f in factors) + 0.2 * max(len(factors) - 1, 0)
        c = abs(coeff)
        if c.is_Rational and not c.is_Integer:
            w = max(w + (0.5 * len(str(c.p)) if c.p != 1 else 0.0), 0.5 * len(str(c.q))) + 0.4
        elif c != 1:
            w += width(c) + 0.2
        return w + (0.8 if coeff < 0 else 0.0)
    return 0.5 * len(str(e))


def _sign(t):
    return (-1, -t) if t.could_extract_minus_sign() else (1, t)


def _split(mag):
    """(prefix, inner sum) of a product with one sum among its factors, else None."""
    if not mag.is_Mul:
        return None
    sums = [f for f in mag.args if f.is_Add]
    if len(sums) != 1:
        return None
    return mag / sums[0], sums[0]


def tokens(e, limit=WIDTH):
    """``e`` as a list of pieces: ("term", sign, expr), ("open", sign, prefix), ("close",)."""
    out = []

    def walk(t, sign):
        parts = _split(t) if width(t) > 0.8 * limit else None
        if parts is None:
            out.append(("term", sign, t))
            return
        prefix, inner = parts
        out.append(("open", sign, prefix))
        for u in inner.as_ordered_terms():
            walk(*reversed(_sign(u)))
        out.append(("close",))

    if e.is_Add:
        for t in e.as_ordered_terms():
            walk(*reversed(_sign(t)))
    else:
        walk(*reversed(_sign(e)))
    return out


def _token_width(tok):
    if tok[0] == "close":
        return _PAREN
    return width(tok[2]) + _OP + (_PAREN if tok[0] == "open" else 0.0)


def break_lines(e, limit=WIDTH):
    """``e``'s tokens in lines no wider than ``limit`` em (one piece wider than that has a line of its
    own). A single line when it fits."""
    lines, cur, used = [], [], 0.0
    toks = tokens(e, limit)
    for k, tok in enumerate(toks):
        w = _token_width(tok)
        # an opening parenthesis stays with what follows it: the width to its first term decides
        ahead, j = w, k
        while toks[j][0] == "open" and j + 1 < len(toks):
            j += 1
            ahead += _token_width(toks[j])
        if cur and used + ahead > limit and tok[0] != "close" and cur[-1][0] != "open":
            lines.append(cur)
            cur, used = [], 0.0
        cur.append(tok)
        used += w
    if cur:
        lines.append(cur)
    return lines


def _ops(lines, render, sep, open_, close, left_dummy="", right_dummy=""):
    """Render the lines: ``render(expr)`` for pieces; a piece's sign written before it except for the
    first piece of the equation or of a parenthesis, when it is positive."""
    out, depth, first = [], 0, True
    for line in lines:
        parts = [left_dummy] * depth
        for tok in line:
            if tok[0] == "close":
                parts.append(close)
                depth -= 1
                first = False
                continue
            kind, sign, ex = tok
            if sign < 0:
                parts.append(sep("-", first))
            elif not first:
                parts.append(sep("+", first))
            if kind == "open":
                parts.append((render(ex) if ex != 1 else "") + open_)
                depth += 1
                first = True
            else:
                parts.append(render(ex))
                first = False
        parts += [right_dummy] * depth
        out.append(parts)
    return out


def latex_lines(e, render, limit=WIDTH):
    """LaTeX of each line of ``e`` (``render``: an expression's LaTeX); parentheses that span lines
    are closed with ``\\right.`` at the end of a line and reopened with ``\\left.``."""
    lines = break_lines(e, limit)
    rows = _ops(lines, render, lambda op, first: f" {op} " if not first else op, r" \left(", r"\right)",
                r"\left.", r"\right.")
    return ["".join(r).strip() for r in rows]


def mathml_lines(e, render, limit=WIDTH):
    """Presentation MathML (an ``<mrow>``) of each line of ``e`` (``render``: an expression's MathML)."""
    lines = break_lines(e, limit)
    rows = _ops(lines, render, lambda op, first: f"<mo form=\"infix\">{op}</mo>",
                "<mo>(</mo>", "<mo>)</mo>")
    indent = '<mspace width="1em"></mspace>'
    return ["<mrow>" + (indent if k else "") + "".join(r) + "</mrow>" for k, r in enumerate(rows)]
