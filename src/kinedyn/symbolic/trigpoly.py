"""Polynomials in the sines and cosines of the joint angles: the arithmetic of the derivation.

Every quantity of a serial arm's dynamics (poses, velocities, energies, M, C, G) is a polynomial
in ``s_i = sin(q_i)``, ``c_i = cos(q_i)`` (revolute joints), ``q_i`` (prismatic joints), the
velocities ``qd_i`` and the parameters kept as symbols. Working in sympy's sparse polynomial
ring instead of general expressions makes the products and derivatives of a 6-joint arm fast.
Each result is kept in normal form, ``c_i^2 -> 1 - s_i^2`` (each cosine at power <= 1), which is
unique: two entries are equal exactly when their normal forms are.
"""

from __future__ import annotations

import sympy as sp
from sympy.polys.orderings import lex

from ..errors import InputError


class NotExact(Exception):
    """A constant that is not a rational number (the ring must use floats)."""


class TrigRing:
    """The ring of trigonometric polynomials of one arm.

    Parameters
    ----------
    revolute : sequence of bool, one per joint
    params : sequence of sympy Symbol (parameters kept as symbols)
    exact : bool
        Rational coefficients (True) or floats (False, when some parameter is not a simple fraction).
    """

    def __init__(self, revolute, params, exact=True):
        n = len(revolute)
        self.n = n
        self.revolute = tuple(bool(r) for r in revolute)
        self.q = sp.symbols(f"q1:{n + 1}", real=True)
        self.qd = sp.symbols(f"qd1:{n + 1}", real=True)
        self._c = {i: sp.Symbol(f"_c{i + 1}", real=True) for i in range(n) if self.revolute[i]}
        self._s = {i: sp.Symbol(f"_s{i + 1}", real=True) for i in range(n) if self.revolute[i]}
        gens = []
        for i in range(n):
            gens += [self._c[i], self._s[i]] if self.revolute[i] else [self.q[i]]
        gens += list(self.qd) + list(params)
        self.domain = sp.QQ if exact else sp.RR
        self.R, *g = sp.ring(gens, self.domain, lex)
        self.gens = dict(zip(gens, g, strict=True))
        self.index = {s: k for k, s in enumerate(gens)}
        self._pairs = [(self.index[self._c[i]], self.index[self._s[i]]) for i in self._c]
        self._to_expr = {self._c[i]: sp.cos(self.q[i]) for i in self._c}
        self._to_expr.update({self._s[i]: sp.sin(self.q[i]) for i in self._s})

    # -- building ----------------------------------------------------------------------------------
    def const(self, x):
        """A number (sympy or float) as a ring element."""
        if self.domain == sp.QQ:
            x = sp.nsimplify(x) if not isinstance(x, sp.Basic) else x
            if not x.is_Rational:
                raise NotExact(x)
            return self.R(x)
        return self.R(float(x))

    def sym(self, s):
        return self.gens[s]

    def cos_sin(self, i, shift, sign=1):
        """(cos, sin) of ``shift + sign * q_i`` (shift a number, sign +1 or -1: the joint's
        direction)."""
        c, s = self.gens[self._c[i]], self.gens[self._s[i]]
        if sign < 0:
            s = -s
        cs, ss = self.const(sp.cos(shift)), self.const(sp.sin(shift))
        return c * cs - s * ss, s * cs + c * ss

    def from_expr(self, e):
        """A polynomial sympy expression in the ring's symbols (parameters, q of prismatic joints)."""
        return self._conv(sp.sympify(e))

    def _conv(self, e):
        if e.is_number:
            return self.const(e)
        if e.is_Symbol:
            return self.gens[e]
        if e.is_Add:
            out = self.R(0)
            for a in e.args:
                out += self._conv(a)
            return out
        if e.is_Mul:
            out = self.R(1)
            for a in e.args:
                out *= self._conv(a)
            return out
        if e.is_Pow and e.exp.is_Integer and e.exp >= 0:
            return self._conv(e.base) ** int(e.exp)
        raise InputError(f"not a polynomial in the arm's symbols: {e}")

    # -- normal form and calculus --------------------------------------------------------------------
    def reduce(self, p):
        """Normal form: every ``c_i^k`` with k >= 2 written with ``c_i^2 = 1 - s_i^2``."""
        if not self._pairs:
            return p
        terms = dict(p)
        out = {}
        zero = self.domain.zero
        while terms:
            mon, coeff = terms.popitem()
            for ci, si in self._pairs:
                if mon[ci] >= 2:
                    m1 = list(mon)
                    m1[ci] -= 2
                    m2 = list(m1)
                    m2[si] += 2
                    for m, c in ((tuple(m1), coeff), (tuple(m2), -coeff)):
                        terms[m] = terms.get(m, zero) + c
                        if terms[m] == zero:
                            del terms[m]
                    break
            else:
                out[mon] = out.get(mon, zero) + coeff
                if out[mon] == zero:
                    del out[mon]
        return self.R(out) if out else self.R(0)

    def diff_q(self, p, i):
        """d p / d q_i (chain rule through s_i, c_i for a revolute joint), in normal form."""
        if self.revolute[i]:
            c, s = self._c[i], self._s[i]
            out = p.diff(self.gens[s]) * self.gens[c] - p.diff(self.gens[c]) * self.gens[s]
            return self.reduce(out)
        return p.diff(self.gens[self.q[i]])

    def diff(self, p, sym):
        return p.diff(self.gens[sym])

    # -- back to expressions ---------------------------------------------------------------------------
    def to_expr(self, p, prune=1e-14):
        """The sympy expression, with s_i, c_i as sin(q_i), cos(q_i); float coefficients below ``prune``
        times the largest are dropped (rounding left-overs of cancelled terms)."""
        if self.domain == sp.RR and p:
            big = max(abs(float(c)) for c in p.values())
            p = self.R({m: c for m, c in p.items() if abs(float(c)) > prune * big})
        return p.as_expr().xreplace(self._to_expr)


def mat_mul(A, B):
    """Product of two matrices given as lists of rows of ring elements."""
    return [[sum((A[i][k] * B[k][j] for k in range(len(B))), A[0][0].ring(0)) for j in range(len(B[0]))]
            for i in range(len(A))]


def transpose(A):
    return [list(r) for r in zip(*A, strict=True)]
