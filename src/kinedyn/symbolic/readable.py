"""Readable forms of the derivation's entries, worked out on the ring's polynomials (no sympy expand).

The same reading as :func:`kinedyn.symbolic.simplify.readable` (its plain reference, on sympy
expressions), done on the sparse polynomials of :mod:`kinedyn.symbolic.trigpoly`: a term is a key
``(rest, trig)`` with ``rest`` the exponents of the other generators (prismatic q, qd, parameters)
and ``trig`` a sorted tuple of ``(f, angle)`` factors, ``f`` "c" or "s" and ``angle`` a tuple of
integer coefficients over q1..qn (``(0, 1, 1)`` is q2 + q3), with its coefficient as the value.

For each entry, and for each choice of angles (each joint's own, or the cumulative angles
q2 + q3, q2 + q3 + q4 of a run of parallel joints):

1. pairs of terms are folded into sines and cosines of plain angle sums (``s2 c3 + c2 s3 -> s23``,
   ``c2 c23 + s2 s23 -> c3``; a plain sum has coefficients 0 and +-1, never ``sin(2 q2 + q3)``);
2. each angle's squares are written the way that gives fewer terms: ``c2^2`` (so that
   ``a - a s2^2`` reads ``a c2^2``) or ``s2^2``, fewer minus signs on a tie, ``s^2`` on a full tie.

The choice with the fewest terms (then the fewest trigonometric factors) is kept. Every step is an
identity, so the form equals the entry it came from.

A cap keeps large entries from taking long: an entry of more than :data:`MAX_TERMS` terms is read in
each joint's own angles only. Steps 1 and 2 take time in proportion to the terms; the cumulative angles
do not (each is a substitution into the whole polynomial, which grows it before it shrinks: 5 of the 8 s
that the UR5e's largest entry, of 2776 terms, took). :attr:`Reader.capped` lists the entries so read, and
the derivation says so (:attr:`~kinedyn.symbolic.lagrangian.SymbolicDynamics.notes`).
"""

from __future__ import annotations

import itertools
import math

import sympy as sp


def _sorted(trig):
    return tuple(sorted(trig))


def _plain(angle) -> tuple | None:
    """``(sign, angle)`` with the first non-zero coefficient made positive, or None when the angle is not a
    plain sum (a coefficient other than 0, +-1, or no joint at all)."""
    if any(abs(k) > 1 for k in angle) or not any(angle):
        return None
    first = next(k for k in angle if k)
    return (1, angle) if first > 0 else (-1, tuple(-k for k in angle))


def _add(terms, key, c):
    v = terms.get(key)
    v = c if v is None else v + c
    if v:
        terms[key] = v
    else:
        terms.pop(key, None)


def fold(terms: dict) -> dict:
    """Fold pairs of terms into sines and cosines of plain angle sums (step 1 of the module docstring).

    ``terms``: {(rest, trig): coefficient}; a new dict is returned. Terms are matched by hashing
    (the partner of each pair of trig factors is looked up), linear in the number of terms."""
    terms = dict(terms)
    changed = True
    while changed:
        changed = False
        for key in list(terms):
            if key not in terms:
                continue
            rest, trig = key
            k = terms[key]
            for i, j in itertools.combinations(range(len(trig)), 2):
                (f1, a), (f2, b) = trig[i], trig[j]
                if a == b or (f1 == "s" and f2 == "s"):
                    continue
                others = trig[:i] + trig[i + 1:j] + trig[j + 1:]
                if f1 != f2:  # s_x c_y with its partner c_x s_y
                    x, y = (a, b) if f1 == "s" else (b, a)
                    partner = (("c", x), ("s", y))
                    same, opposite = ("s", 1), ("s", -1)  # s(x + y), s(x - y)
                else:  # c_a c_b with its partner s_a s_b
                    x, y = a, b
                    partner = (("s", a), ("s", b))
                    same, opposite = ("c", -1), ("c", 1)  # c(a - b), c(a + b)
                pkey = (rest, _sorted(others + partner))
                kp = terms.get(pkey)
                if kp is None or pkey == key:
                    continue
                if kp == k:
                    fn, sgn = same
                elif kp == -k:
                    fn, sgn = opposite
                else:
                    continue
                plain = _plain(tuple(u + sgn * v for u, v in zip(x, y, strict=True)))
                if plain is None:
                    continue
                sign, angle = plain
                del terms[key], terms[pkey]
                c = k * sign if fn == "s" else k
                _add(terms, (rest, _sorted(others + ((fn, angle),))), c)
                changed = True
                break
    return terms


def _rewrite_squares(terms, angle, to):
    """Every ``f(angle)^(2j)`` (f = "s" when ``to`` is "c", and the other way) as ``(1 - g(angle)^2)^j``."""
    src = "s" if to == "c" else "c"
    out: dict = {}
    for (rest, trig), c in terms.items():
        e = sum(1 for t in trig if t == (src, angle))
        if e < 2:
            _add(out, (rest, trig), c)
            continue
        base = tuple(t for t in trig if t != (src, angle)) + ((src, angle),) * (e % 2)
        j = e // 2
        for m in range(j + 1):  # (1 - g^2)^j = sum_m C(j, m) (-g^2)^m
            coeff = c * (math.comb(j, m) * (-1) ** m)
            _add(out, (rest, _sorted(base + ((to, angle),) * (2 * m))), coeff)
    return out


def _score(terms):
    return (len(terms), sum(len(trig) for _, trig in terms))


def choose_squares(terms: dict, chosen: dict | None = None) -> dict:
    """Each angle's squares as c^2 or s^2, whichever gives fewer terms (step 2 of the module docstring).

    ``chosen``: {angle: "c" or "s"} filled in with the choice made for each angle that has squares."""
    angles = sorted({a for _, trig in terms for _, a in trig})
    for a in angles:
        if not any(sum(1 for t in trig if t[1] == a) >= 2 for _, trig in terms):
            continue
        as_s, as_c = _rewrite_squares(terms, a, "s"), _rewrite_squares(terms, a, "c")

        def key(t):
            return (len(t), sum(1 for c in t.values() if c < 0))

        pick = "c" if key(as_c) < key(as_s) else "s"
        terms = as_c if pick == "c" else as_s
        if chosen is not None:
            chosen[a] = pick
    return terms


def squares_as(exprs, like, q):
    """``exprs`` (sympy sums) with each angle's squares written as in ``like``'s readable form (c^2 where
    :func:`choose_squares` chooses c^2 for ``like``; s^2 otherwise): so that a hand derivation, the right
    entry and their difference are explained in the terms ``kinedyn equations`` prints."""
    chosen: dict = {}
    choose_squares(expr_terms(like, q), chosen)
    out = []
    for e in exprs:
        t = expr_terms(e, q)
        for a, pick in chosen.items():
            t = _rewrite_squares(t, a, pick)
        out.append(terms_expr(t, q))
    return out


def expr_terms(e, q) -> dict:
    """{(rest, trig): coefficient} of an expanded sympy sum whose sines and cosines take sums of the joint
    angles ``q`` (rest: the other factors, a sympy expression)."""
    index = {s: i for i, s in enumerate(q)}
    out: dict = {}
    for term in sp.Add.make_args(sp.expand(e)):
        coeff, factors = term.as_coeff_mul()
        trig, rest = [], []
        for f in factors:
            base, ex = f.as_base_exp()
            if isinstance(base, sp.sin | sp.cos) and ex.is_Integer and ex > 0:
                angle = [0] * len(q)
                for sym, k in base.args[0].as_coefficients_dict().items():
                    if sym not in index or not k.is_Integer:
                        break
                    angle[index[sym]] = int(k)
                else:
                    trig += [("s" if isinstance(base, sp.sin) else "c", tuple(angle))] * int(ex)
                    continue
            rest.append(f)
        _add(out, (sp.Mul(*rest), _sorted(trig)), coeff)
    return out


def terms_expr(terms, q):
    """The sympy sum of terms made by :func:`expr_terms`."""
    def fn(f, angle):
        arg = sp.Add(*(k * q[i] for i, k in enumerate(angle) if k))
        return sp.cos(arg) if f == "c" else sp.sin(arg)
    return sp.Add(*(c * rest * sp.Mul(*(fn(*t) for t in trig)) for (rest, trig), c in terms.items()))


#: The most terms (of the expanded polynomial) an entry may have for the cumulative angles of parallel joints
#: to be tried (module docstring). The 6-joint UR5e has 3 entries over it, the PUMA 560 none; every entry of
#: an arm of up to 4 joints is far below (the 4-axis desktop arm's largest has 64). The 7-joint Panda has 51
#: (the largest 16,821 terms) but no parallel joints, so nothing to skip: its reading (folds and squares, about
#: linear in the terms) is half of its derivation's time.
MAX_TERMS = 1000


def _prune(terms, rel=1e-14):
    """Floating-point terms below ``rel`` times the largest dropped (the rounding left of cancelled terms)."""
    if not terms:
        return terms
    big = max(abs(float(c)) for c in terms.values())
    return {k: c for k, c in terms.items() if abs(float(c)) > rel * big}


class Reader:
    """The readable forms of one ring's polynomials (:class:`~kinedyn.symbolic.trigpoly.TrigRing`).

    ``groups``: runs of consecutive parallel revolute joints (0-based indices), whose cumulative
    angles are tried as well (:func:`~kinedyn.symbolic.lagrangian.parallel_groups`), on entries of at most
    ``max_terms`` terms (default :data:`MAX_TERMS`). ``capped``: the term counts of the entries read in
    their own angles only, because they had more."""

    def __init__(self, ring, groups=(), max_terms=None):
        self.ring = ring
        self.max_terms = MAX_TERMS if max_terms is None else int(max_terms)
        self.capped: list[int] = []
        n = ring.n
        self.groups = tuple(tuple(g) for g in groups)
        gens = list(ring.gens)  # sympy symbols, in the ring's order
        self._trig = {}  # generator index -> ("c" | "s", joint index)
        for i in ring._c:
            self._trig[ring.index[ring._c[i]]] = ("c", i)
            self._trig[ring.index[ring._s[i]]] = ("s", i)
        self._rest_idx = [k for k in range(len(gens)) if k not in self._trig]
        self._rest_syms = [gens[k] for k in self._rest_idx]
        self._unit = [tuple(int(i == j) for j in range(n)) for i in range(n)]
        self._choices = [()] + [c for r in range(1, len(self.groups) + 1)
                                for c in itertools.combinations(self.groups, r)]
        self._subs = {}  # choice -> (substitution pairs, angle of each joint's generators)

    # -- the choice of angles ----------------------------------------------------------------------
    def _basis(self, choice):
        """(pairs for ``compose``, {joint: angle}) for the cumulative angles of the groups in ``choice``."""
        if choice in self._subs:
            return self._subs[choice]
        ring, n = self.ring, self.ring.n
        angle = {i: self._unit[i] for i in ring._c}
        pairs = []
        G = ring.gens
        for grp in choice:
            start = grp[0]
            for k in grp[1:]:
                angle[k] = tuple(int(start <= j <= k) for j in range(n))
                cU, sU = G[ring._c[k]], G[ring._s[k]]  # now cos, sin of q_start + ... + q_k
                cP, sP = G[ring._c[k - 1]], G[ring._s[k - 1]]
                pairs += [(G[ring._s[k]], sU * cP - cU * sP), (G[ring._c[k]], cU * cP + sU * sP)]
        self._subs[choice] = (pairs, angle)
        return pairs, angle

    def terms(self, p, choice=()):
        """{(rest, trig): coefficient} of the polynomial ``p`` in the angles of ``choice``."""
        pairs, angle = self._basis(choice)
        if pairs:
            p = self.ring.reduce(p.compose(pairs))
        out = {}
        for mon, c in p.items():
            rest = tuple(mon[k] for k in self._rest_idx)
            trig = []
            for k, (f, i) in self._trig.items():
                if mon[k]:
                    trig += [(f, angle[i])] * mon[k]
            out[(rest, _sorted(trig))] = c
        return out

    def best_terms(self, p):
        """The readable terms of ``p``: the choice of angles whose folded form is shortest."""
        best = None
        exact = self.ring.domain == sp.QQ
        choices = self._choices
        if len(choices) > 1 and len(p) > self.max_terms:  # the cap: each joint's own angles only
            self.capped.append(len(p))
            choices = choices[:1]
        for choice in choices:
            t = choose_squares(fold(self.terms(p, choice)))
            t = t if exact else _prune(t)
            if best is None or _score(t) < _score(best):
                best = t
            if not self.groups or not p:
                break
        return best

    # -- back to sympy -----------------------------------------------------------------------------
    def _trig_expr(self, f, angle):
        arg = sp.Add(*(k * self.ring.q[i] for i, k in enumerate(angle) if k))
        return sp.cos(arg) if f == "c" else sp.sin(arg)

    def expr(self, terms):
        """The sympy sum of ``terms``."""
        to_sympy = self.ring.domain.to_sympy
        cache = {}
        out = []
        for (rest, trig), c in terms.items():
            factors = [to_sympy(c)]
            factors += [s**e for s, e in zip(self._rest_syms, rest, strict=True) if e]
            for t in trig:
                if t not in cache:
                    cache[t] = self._trig_expr(*t)
                factors.append(cache[t])
            out.append(sp.Mul(*factors))
        return sp.Add(*out)

    def readable(self, p):
        """``p`` (a ring element) as a sympy expression in its readable form (module docstring)."""
        return self.expr(self.best_terms(p))
