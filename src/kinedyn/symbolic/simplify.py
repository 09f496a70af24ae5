"""Readable and canonical forms of trigonometric polynomials in the joint angles, on sympy expressions.

:func:`readable` here is the plain reference route, for any expression (a hand derivation being
checked); the derivation's own entries take the fast route of :mod:`kinedyn.symbolic.readable`, on
the ring's polynomials, which the tests hold to this one.

Two forms, both plain sums of terms:

- :func:`readable`, the form a hand derivation is explained in: ``cos(x)^2 -> 1 - sin(x)^2``, then pairs of terms
  folded into sines and cosines of angle sums (``s2 c3 + c2 s3 -> s23``, ``c2 c23 + s2 s23 -> c3``)
  where the new angle is a plain sum or difference of joint angles (the report's ``s23``, never
  ``sin(2 q2 + q3)``). Folding is done by hashing the terms (linear in their number), not by
  fu's pairwise search.
- :func:`canonical`, for comparing two expressions: every angle sum expanded into products of
  ``sin(q_i)`` and ``cos(q_i)``, every cosine at power <= 1. Two trigonometric polynomials are
  equal exactly when their canonical forms are identical, so a difference that is not zero in
  canonical form is a real difference.
"""

from __future__ import annotations

import sympy as sp

_TRIG = (sp.sin, sp.cos)


def cos_squares(e):
    """``cos(x)**k -> (1 - sin(x)**2)**(k // 2) cos(x)**(k % 2)``: each cosine at power <= 1."""
    return e.replace(lambda x: x.is_Pow and isinstance(x.base, sp.cos) and x.exp.is_Integer and x.exp >= 2,
                     lambda x: (1 - sp.sin(x.base.args[0]) ** 2) ** (int(x.exp) // 2) * x.base ** (int(x.exp) % 2))


def _parts(term):
    """(coefficient, rest, sorted tuple of (fn, arg) trig factors, one per power)."""
    coeff, factors = term.as_coeff_mul()
    trig, rest = [], []
    for f in factors:
        base, exp = f.as_base_exp()
        if isinstance(base, _TRIG) and exp.is_Integer and exp > 0:
            trig += [(base.func, base.args[0])] * int(exp)
        else:
            rest.append(f)
    trig.sort(key=lambda t: (t[0].__name__, sp.default_sort_key(t[1])))
    return coeff, sp.Mul(*rest), tuple(trig)


def _plain(arg) -> bool:
    """A plain sum or difference of symbols (each coefficient +-1), plus a constant."""
    for t, c in arg.as_coefficients_dict().items():
        if t.is_Symbol and abs(c) != 1:
            return False
        if not t.is_Symbol and not t.is_number:
            return False
    return any(t.is_Symbol for t in arg.as_coefficients_dict())


def _key(rest, trig):
    return rest, trig


def fold_sums(expr):
    """Fold pairs of terms into sines and cosines of plain angle sums (see the module docstring)."""
    expr = sp.expand(expr)
    if not expr.has(*_TRIG):
        return expr
    terms: dict = {}
    for t in sp.Add.make_args(expr):
        c, rest, trig = _parts(t)
        k = _key(rest, trig)
        terms[k] = terms.get(k, 0) + c
    changed = True
    while changed:
        changed = False
        for key in list(terms):
            if key not in terms:
                continue
            rest, trig = key
            k = terms[key]
            done = False
            for i in range(len(trig)):
                for j in range(i + 1, len(trig)):
                    (f1, a), (f2, b) = trig[i], trig[j]
                    if a == b:
                        continue
                    others = trig[:i] + trig[i + 1:j] + trig[j + 1:]
                    if f1 is sp.sin and f2 is sp.cos or f1 is sp.cos and f2 is sp.sin:
                        if f1 is sp.cos:  # write it as sin(x) cos(y)
                            x, y = b, a
                        else:
                            x, y = a, b
                        partner = [(sp.cos, x), (sp.sin, y)]
                        same = (sp.sin, x + y)  # s_x c_y + c_x s_y
                        opposite = (sp.sin, x - y)  # s_x c_y - c_x s_y
                    elif f1 is sp.cos and f2 is sp.cos:
                        partner = [(sp.sin, a), (sp.sin, b)]
                        same = (sp.cos, a - b)  # c_a c_b + s_a s_b
                        opposite = (sp.cos, a + b)  # c_a c_b - s_a s_b
                    else:
                        continue
                    ptrig = tuple(sorted(others + tuple(partner),
                                         key=lambda t: (t[0].__name__, sp.default_sort_key(t[1]))))
                    pkey = _key(rest, ptrig)
                    kp = terms.get(pkey)
                    if kp is None or pkey == key:
                        continue
                    if kp == k:
                        fn, arg = same
                    elif kp == -k:
                        fn, arg = opposite
                    else:
                        continue
                    if not _plain(arg):
                        continue
                    del terms[key], terms[pkey]
                    new = sp.expand(k * rest * sp.Mul(*(g(x) for g, x in others)) * fn(arg))
                    for t in sp.Add.make_args(new):
                        c2, rest2, trig2 = _parts(t)
                        k2 = _key(rest2, trig2)
                        terms[k2] = terms.get(k2, 0) + c2
                        if terms[k2] == 0:
                            del terms[k2]
                    changed = done = True
                    break
                if done:
                    break
    return sp.Add(*(c * rest * sp.Mul(*(g(x) for g, x in trig)) for (rest, trig), c in terms.items()))


def canonical(expr):
    """The canonical form: products of sin(q_i), cos(q_i), each cosine at power <= 1, expanded."""
    e = sp.expand(sp.expand_trig(sp.expand(expr)))
    return sp.expand(cos_squares(e))


#: Entries with more terms than this are left in normal form (folding would take long and the
#: result would read no better: a 6-joint arm's M11).
READABLE_TERMS = 400


def _in_sums(e, q, group):
    """``e`` with the joints of ``group`` (consecutive parallel revolute joints) written through the
    cumulative angles U_k = q_start + ... + q_k: ``sin(q_k) = sin(U_k - U_{k-1})`` expanded, so that
    ``s23`` and ``c23`` appear as they do in the report."""
    start = group[0]
    reps = {}
    for k in group[1:]:
        U = sp.Add(*q[start:k + 1])
        Up = sp.Add(*q[start:k])
        sU, cU, sP, cP = sp.sin(U), sp.cos(U), sp.sin(Up), sp.cos(Up)
        reps[sp.sin(q[k])] = sU * cP - cU * sP
        reps[sp.cos(q[k])] = cU * cP + sU * sP
    return e.xreplace(reps)


def readable(expr, q=(), groups=()):
    """The shortest of the readable forms of ``expr``: with each joint's own angle, or with the
    cumulative angles of each group of parallel joints (``groups``: tuples of 0-based joint
    indices), each folded by :func:`fold_sums`. Equal to ``expr`` whichever is chosen."""
    return readable_together([expr], q, groups)[0]


def readable_together(exprs, q=(), groups=()):
    """:func:`readable` of several expressions in one common choice of angles (the one shortest in
    total), so that their terms can be compared (yours, the right one, their difference)."""
    import itertools

    bases = [sp.expand(cos_squares(sp.expand(e))) for e in exprs]
    if not any(b.has(*_TRIG) for b in bases) or max(len(sp.Add.make_args(b)) for b in bases) > READABLE_TERMS:
        return bases

    def score(es):
        return (sum(len(sp.Add.make_args(e)) for e in es), sum(sp.count_ops(e) for e in es))

    best = [fold_sums(b) for b in bases]
    best_score = score(best)
    for r in range(1, len(groups) + 1):
        for chosen in itertools.combinations(groups, r):
            out = []
            for e in bases:
                for grp in chosen:
                    e = _in_sums(e, q, grp)
                out.append(fold_sums(sp.expand(cos_squares(sp.expand(e)))))
            s = score(out)
            if s < best_score:
                best, best_score = out, s
    return best
