"""The printed shape of an entry: its readable terms collected the way a textbook writes them.

:func:`collected` takes a sum of terms (the readable form of :mod:`kinedyn.symbolic.readable`)
and, at each level,

1. pulls out the factors common to every term (``g`` in ``G``, ``c1`` in a centre of mass; with a
   minus sign when every term is negative and something else comes out too);
2. groups the terms by mass (``m2 (...) + m3 (...)``, one group per body as the derivation sums
   them), then by velocity product (``qd1 qd2 (...)``) in V and the energies;

and then does the same inside each group. Numbers stay inside the sums (``m3 (L2 c3/2 + L3/3)``).
The result is a sympy expression equal to the sum (nothing is expanded or cancelled).
"""

from __future__ import annotations

import re

import sympy as sp

_MASS = re.compile(r"m(\d+|p)$")
_VELOCITY = re.compile(r"qd\d+$")


def _factors(term):
    """(coefficient, {base: exponent}) of one product term."""
    coeff, rest = term.as_coeff_Mul()
    out = {}
    for f in sp.Mul.make_args(rest):
        base, exp = f.as_base_exp()
        out[base] = out.get(base, 0) + exp
    return coeff, out


def _product(coeff, factors):
    return sp.Mul(coeff, *(b**e for b, e in factors.items()))


class _Collector:
    def __init__(self, masses):
        self.masses = masses

    def _is_mass(self, s):
        return s.name in self.masses if self.masses is not None else bool(_MASS.fullmatch(s.name))

    def collect(self, terms, level=0):
        """``terms``: list of (coefficient, {base: exponent}); a sympy expression."""
        if len(terms) == 1:
            return _product(*terms[0])
        common = dict(terms[0][1])
        for _, f in terms[1:]:
            common = {b: min(e, f[b]) for b, e in common.items() if b in f}
            if not common:
                break
        common = {b: e for b, e in common.items() if e.is_positive}
        if common:
            inner = [(c, _divide(f, common)) for c, f in terms]
            sign = 1
            if all(c < 0 for c, _ in inner):
                sign, inner = -1, [(-c, f) for c, f in inner]
            return sp.Mul(sign, *(b**e for b, e in common.items()), self.collect(inner, level))
        for pick, at in ((self._mass_of, 1), (_velocity_of, 2)):
            if level >= at:
                continue
            groups: dict = {}
            for c, f in terms:
                groups.setdefault(pick(f), []).append((c, f))
            if len(groups) > 1 and any(len(g) > 1 for k, g in groups.items() if k):
                return sp.Add(*(self.collect(g, at) if key else sp.Add(*(_product(*t) for t in g))
                                for key, g in groups.items()))
        return sp.Add(*(_product(*t) for t in terms))

    def _mass_of(self, f):
        ms = tuple(sorted((b, e) for b, e in f.items() if b.is_Symbol and self._is_mass(b)))
        return ms if len(ms) == 1 and ms[0][1] == 1 else None


def _velocity_of(f):
    v = tuple(sorted((b.name, e) for b, e in f.items() if b.is_Symbol and _VELOCITY.fullmatch(b.name)))
    return v or None


def _divide(f, common):
    out = {}
    for b, e in f.items():
        k = e - common.get(b, 0)
        if k:
            out[b] = k
    return out


def collected(expr, masses=None):
    """``expr`` (a sum of product terms) collected as the module docstring says.

    ``masses``: the names of the symbols that are masses (default: m1, m2, ..., mp)."""
    expr = sp.expand(expr) if not expr.is_Add else expr
    terms = [_factors(t) for t in sp.Add.make_args(expr)]
    if len(terms) < 2:
        return expr
    return _Collector(None if masses is None else set(masses)).collect(terms)
