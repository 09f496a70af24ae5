"""The printed shapes of the closed forms (kinedyn.symbolic.readable and .collect): textbook forms for
the report's arm, squares that do not combine with a constant, bounded length; and the readable,
collected entries equal to the expanded ones, to the sympy reference route and to the numeric dynamics."""

import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from robots import random_robot

import kinedyn as kd
from kinedyn.symbolic import lagrange
from kinedyn.symbolic.collect import collected
from kinedyn.symbolic.lagrangian import parallel_groups
from kinedyn.symbolic.printing import expr_str, parameter_kinds, shorthand
from kinedyn.symbolic.simplify import canonical, readable

ARM4 = Path(__file__).parent / "data" / "engineer_arm.toml"


@pytest.fixture(scope="module")
def rrr():
    return lagrange(kd.rrr(), "default")


@pytest.fixture(scope="module")
def arm4():
    return lagrange(kd.load_robot(ARM4), "default")


def _entries(sd):
    """(label, expression) of every entry the CLI and the report print."""
    n = sd.n
    out = [(f"M[{i + 1},{j + 1}]", sd.M[i, j]) for i in range(n) for j in range(i, n)]
    out += [(f"V[{i + 1}]", sd.V[i]) for i in range(n)] + [(f"G[{i + 1}]", sd.G[i]) for i in range(n)]
    for b in sd.bodies:
        out += [(f"K {b.name}", b.kinetic), (f"U {b.name}", b.potential)]
    return out


def test_report_arm_entries_read_as_the_textbook_writes_them(rrr):
    """Hand-derived for the report's arm (uniform bars, the m L^2/12 inertia about every axis; q2 from the
    vertical): M11 sums each bar's m L^2/12 and m r^2 of its centre at r = L2 s2/2, L2 s2 + L3 s23/2; the
    rest by the usual planar 2R forms in q2, q3."""
    m1, m2, m3, L1, L2, L3, g = (rrr.parameters.symbols[k] for k in ("m1", "m2", "m3", "L1", "L2", "L3", "g"))
    q1, q2, q3 = rrr.q
    qd1, qd2, qd3 = rrr.qd
    s2, s23, c3 = sp.sin(q2), sp.sin(q2 + q3), sp.cos(q3)
    hand = {
        (0, 0): (m1 * L1**2 / 12 + m2 * (L2**2 / 12 + (L2 * s2 / 2) ** 2)
                 + m3 * (L3**2 / 12 + (L2 * s2 + L3 * s23 / 2) ** 2)),
        (1, 1): m2 * L2**2 / 3 + m3 * (L2**2 + L2 * L3 * c3 + L3**2 / 3),
        (1, 2): m3 * (L3**2 / 3 + L2 * L3 * c3 / 2),
        (2, 2): m3 * L3**2 / 3,
    }
    for (i, j), e in hand.items():
        assert canonical(rrr.M[i, j] - e) == 0, (i, j)
    assert rrr.M[0, 1] == 0 and rrr.M[0, 2] == 0
    assert canonical(rrr.G[1] + g * (m2 * L2 * s2 / 2 + m3 * (L2 * s2 + L3 * s23 / 2))) == 0
    # V3 = -Gamma_311 qd1^2 - Gamma_322 qd2^2 with Gamma_311 = -dM11/dq3 / 2, Gamma_322 = dM23/dq2 - dM22/dq3 / 2
    V3 = sp.diff(hand[(0, 0)], q3) / -2 * qd1**2 + (-sp.diff(hand[(1, 1)], q3) / 2) * qd2**2
    assert canonical(rrr.V[2] - V3) == 0
    kinds = parameter_kinds(rrr)
    printed = {label: expr_str(e, kinds, collect=True) for label, e in _entries(rrr)}
    assert printed["M[1,1]"] == ("m1*L1**2/12 + m2*L2**2*(1/12 + s2**2/4) + m3*(L2*L3*s2*s23 + L2**2*s2**2 + L3**2/12 "
                                 "+ L3**2*s23**2/4)")
    assert printed["M[2,2]"] == "m2*L2**2/3 + m3*(L2**2 + L2*L3*c3 + L3**2/3)"
    assert printed["M[2,3]"] == "m3*L3*(L2*c3/2 + L3/3)"
    assert printed["G[2]"] == "-g*(m2*L2*s2/2 + m3*(L2*s2 + L3*s23/2))"
    assert printed["G[3]"] == "-m3*L3*g*s23/2"
    assert printed["V[3]"] == "m3*L3*(-c23*qd1**2*(L2*s2/2 + L3*s23/4) + L2*s3*qd2**2/2)"
    assert printed["U link 3"] == "m3*g*(L1 + L2*c2 + L3*c23/2)"


def _combining_pairs(e):
    """Pairs of terms ``k X f(a)^2`` and ``-k X`` (which would read ``k X (f^2 - 1)``, a square of the other
    function): the ``-a s2^2 + a`` that a textbook writes ``a c2^2``."""
    terms = {}
    for t in sp.Add.make_args(sp.expand(e)):
        c, rest = t.as_coeff_Mul()
        terms[rest] = terms.get(rest, 0) + c
    bad = []
    for rest, c in terms.items():
        for f, ex in rest.as_powers_dict().items():
            if isinstance(f, sp.sin | sp.cos) and ex >= 2 and terms.get(rest / f**2) == -c:
                bad.append((rest, c))
    return bad


@pytest.mark.parametrize("which", ["rrr", "arm4"])
def test_printed_forms_are_short_and_every_angle_has_its_shorthand(which, request):
    sd = request.getfixturevalue(which)
    kinds = parameter_kinds(sd)
    total_collected = total_expanded = 0
    for label, e in _entries(sd):
        assert not _combining_pairs(e), label
        short, _ = shorthand(e)
        assert not short.has(sp.sin, sp.cos), f"{label}: an angle that is not a plain sum of joint angles"
        c = collected(e, {k for k, v in kinds.items() if v == "mass"})
        assert canonical(c - e) == 0 if which == "rrr" else True
        total_collected += sp.count_ops(c)
        total_expanded += sp.count_ops(sp.expand(e))
        assert sp.count_ops(c) <= sp.count_ops(sp.expand(e)), label
    # the printed forms' length: measured 302 (report's arm) and 1,891 (the 4-axis arm) operations, against
    # 388 and 2,575 expanded
    bound = {"rrr": 310, "arm4": 1950}[which]
    assert total_collected <= bound, total_collected
    assert total_collected < 0.8 * total_expanded


def test_the_4_axis_arms_squares_are_cosines(arm4):
    """Stretched out horizontally at q = 0, its centres' distances from the waist axis go as c2, c23,
    c234: M11 holds their squares (c2^2), never 1 - s2^2."""
    text = expr_str(arm4.M[0, 0], parameter_kinds(arm4), collect=True)
    assert "c2**2" in text and "c23**2" in text and "c234**2" in text and "s2**2" not in text
    assert "mp*(2*L2*L3*c2*c23 + 2*L2*L4*c2*c234 + L2**2*c2**2" in text


def _check_against_dynamics(robot, sd, rng, states=5):
    sub = sd.parameters.substitutions()
    n = robot.dof
    masses = {k for k, v in parameter_kinds(sd).items() if v == "mass"}
    M = sp.lambdify(sd.q, sd.M.applyfunc(lambda e: collected(e, masses)).xreplace(sub), "numpy")
    V = sp.lambdify((*sd.q, *sd.qd), sd.V.applyfunc(lambda e: collected(e, masses)).xreplace(sub), "numpy")
    G = sp.lambdify(sd.q, sd.G.applyfunc(lambda e: collected(e, masses)).xreplace(sub), "numpy")
    for _ in range(states):
        q, qd = rng.uniform(-3, 3, (2, n))
        np.testing.assert_allclose(np.array(M(*q), float), kd.mass_matrix(robot, q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.array(V(*q, *qd), float).ravel(), kd.coriolis_matrix(robot, q, qd) @ qd,
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.array(G(*q), float).ravel(), kd.gravity_torque(robot, q), rtol=0, atol=1e-12)


def test_printed_4_axis_forms_equal_the_numeric_dynamics(arm4, rng):
    """The collected forms as printed, the robot's values put in: M, V = C qd and G from kinedyn.dynamics."""
    _check_against_dynamics(arm4.robot, arm4, rng)


def test_readable_forms_equal_the_expanded_ones_and_the_reference_route(rrr, rng):
    """The ring's readable forms (lagrange's default) against the plain sympy route (simplify.readable of
    the expanded normal form, simplify=False): exactly for the report's arm, and at random states on random
    3-joint arms (decimals), where both equal the numeric dynamics."""
    plain = lagrange(kd.rrr(), "default", simplify=False)
    q, groups = list(rrr.q), parallel_groups(rrr.robot)
    for e, p in [*zip(rrr.M, plain.M, strict=True), *zip(rrr.V, plain.V, strict=True),
                 *zip(rrr.G, plain.G, strict=True)]:
        assert canonical(e - p) == 0
        assert sp.expand(e - readable(p, q, groups)) == 0  # the same form
    for convention in ("mdh", "dh"):
        robot = random_robot(rng, 3, convention, prismatic=True, base=True)
        fast, plain = lagrange(robot), lagrange(robot, simplify=False)
        q, groups = list(fast.q), parallel_groups(robot)
        ref = [readable(e, q, groups) for e in [*plain.M, *plain.V, *plain.G]]
        f = sp.lambdify((*fast.q, *fast.qd), [*fast.M, *fast.V, *fast.G], "numpy")
        g = sp.lambdify((*plain.q, *plain.qd), [*plain.M, *plain.V, *plain.G], "numpy")
        h = sp.lambdify((*plain.q, *plain.qd), ref, "numpy")
        for _ in range(4):
            x = rng.uniform(-3, 3, 6)
            np.testing.assert_allclose(np.array(f(*x), float), np.array(g(*x), float), rtol=0, atol=1e-12)
            np.testing.assert_allclose(np.array(h(*x), float), np.array(g(*x), float), rtol=0, atol=1e-12)
        _check_against_dynamics(robot, fast, rng, states=3)


def _rebuild(toks):
    """The expression the pieces of kinedyn.symbolic.lines.tokens stand for."""
    stack = [(1, sp.Integer(1), [])]
    for tok in toks:
        if tok[0] == "term":
            stack[-1][2].append(tok[1] * tok[2])
        elif tok[0] == "open":
            stack.append((tok[1], tok[2], []))
        else:
            sign, prefix, inner = stack.pop()
            stack[-1][2].append(sign * prefix * sp.Add(*inner))
    assert len(stack) == 1
    return sp.Add(*stack[0][2])


def test_long_equations_are_broken_into_lines_that_fit_and_lose_nothing(arm4):
    """The report's and --latex's line breaking: every line within the width (a line of one piece may be
    wider), the pieces add up to the entry, parentheses balanced per LaTeX row; short ones stay one line."""
    from xml.etree import ElementTree

    from kinedyn.symbolic.lines import WIDTH, _token_width, break_lines, tokens
    from kinedyn.symbolic.printing import equation_latex, to_mathml

    masses = {k for k, v in parameter_kinds(arm4).items() if v == "mass"}
    broken = 0
    for label, e in _entries(arm4):
        c = collected(e, masses)
        assert sp.expand(_rebuild(tokens(c)) - sp.expand(e)) == 0, label
        c, _ = shorthand(c)  # as printed: s2, c23
        lines = break_lines(c)
        for line in lines:
            pieces = [t for t in line if t[0] != "close"]  # closing parentheses never start a line
            assert len(pieces) == 1 or sum(_token_width(t) for t in pieces) <= WIDTH, label
        tex = equation_latex("X", e, masses)
        rows = tex.split(r"\\")
        assert all(r.count(r"\left") == r.count(r"\right") for r in rows), label
        mml = to_mathml("X", e, masses, limit=WIDTH)
        ElementTree.fromstring(mml.replace("<math", '<math xmlns="http://www.w3.org/1998/Math/MathML"', 1))
        assert tex.startswith("X = ")
        assert ("<mtable>" in mml) == (len(lines) > 1) == (r"\begin{aligned}" in tex), label
        broken += len(lines) > 1
    assert broken >= 10  # the 4-axis arm's M11, V and K entries
    assert equation_latex("K_{1}", arm4.bodies[0].kinetic, masses) == r"K_{1} = \frac{m_{1} \dot{q}_{1}^{2}}{2500}"


#: A symbol as the LaTeX and the MathML of an entry print it, and its name in the plain text.
_TEX_SYMBOL = r"(?:\\dot\{q\}|\\ddot\{q\}|[A-Za-z]+)_\{[0-9p]+\}|g"
_TEX_RUN = re.compile(rf"(?<![\w}}])(?:{_TEX_SYMBOL})(?:\^\{{\d+\}})?(?: (?:{_TEX_SYMBOL})(?:\^\{{\d+\}})?)+")
_MML_SYMBOL = (r"<msub>(?:<mi>(\w+)</mi>|<mover><mi>q</mi><mo>(&#x02D9;|&#x00A8;)</mo></mover>)<mi>(\w+)</mi></msub>"
               r"|<mi>(g)</mi>")
_MML_BETWEEN = r"(?:</?msup>|<mn>\d+</mn>)*<mo>&#x2062;</mo>(?:<msup>)?"


def _plain(tex_symbol: str) -> str:
    """``m_{3}`` -> ``m3``, ``\\dot{q}_{1}`` -> ``qd1``, ``\\ddot{q}_{2}`` -> ``qdd2``, ``s_{23}`` -> ``s23``."""
    base, _, sub = tex_symbol.partition("_{")
    base = {r"\dot{q}": "qd", r"\ddot{q}": "qdd"}.get(base, base)
    return base + sub.rstrip("}") if sub else base


def _mml_runs(mml: str) -> list[list[str]]:
    """The products of a MathML entry: runs of symbols joined by invisible times, as plain-text names."""
    one = re.compile(_MML_SYMBOL)
    runs = []
    for m in re.finditer(rf"(?:{_MML_SYMBOL})(?:{_MML_BETWEEN}(?:{_MML_SYMBOL}))+", mml):
        names = []
        for s in one.finditer(m.group(0)):
            base, dots, sub, g = s.groups()
            names.append("g" if g else (base or ("qd" if dots == "&#x02D9;" else "qdd")) + sub)
        runs.append(names)
    return runs


@pytest.mark.parametrize("which", ["rrr", "arm4"])
def test_latex_and_mathml_write_each_product_in_the_plain_texts_order(which, request):
    """Mass first, then lengths, g, sines and cosines, velocities (``m_2 L_2^2 c_2``, as the plain text's
    ``m2*L2**2*c2``), in every product of every entry in LaTeX (--latex, the Markdown report) and MathML (the
    HTML report), never sympy's own order by name (``L_{2}^{2} m_{2}``)."""
    from kinedyn.symbolic.printing import _kinds, _rank, equation_latex, to_mathml

    sd = request.getfixturevalue(which)
    kinds = parameter_kinds(sd)
    masses = {k for k, v in kinds.items() if v == "mass"}
    assert _kinds(["m2", "L2", "g", "s2"], masses) == {"m2": "mass", "L2": "length", "g": "g"}
    runs = seen_mass_first = 0
    for label, e in _entries(sd):
        tex = equation_latex("X", e, masses)
        products = [[_plain(s) for s in re.findall(_TEX_SYMBOL, r.group(0))] for r in _TEX_RUN.finditer(tex)]
        mml = _mml_runs(to_mathml("X", e, masses))
        for names in products + mml:
            ranks = [_rank(x, kinds) for x in names]
            assert ranks == sorted(ranks), (label, names)
            runs += 1
            seen_mass_first += names[0] in masses and len(names) > 2
        assert len(mml) >= len(products) > 0 or e == 0 or len(e.free_symbols) < 2, label
        text = expr_str(e, kinds, collect=True)  # the plain text's products are in the same order
        for names in products:
            assert "*".join(names) in re.sub(r"\*\*\d+", "", text).replace("/", "*"), (label, names, text)
    assert runs > 40 and seen_mass_first > 5


def test_a_wrong_hand_entry_is_explained_in_the_printed_forms_squares(tmp_path, arm4):
    """For the 4-axis arm (c2^2 in its M11 as printed), a hand M22 and M11 with a term left out: the
    check names the missing term as `kinedyn equations` prints it (c2**2, c23**2), even where the hand
    entry writes 1 - s2**2."""
    from kinedyn.symbolic.check import check_derivation

    m11 = ("0.0008*m1 + m2*(0.0002 + L2**2*(1 - s2**2)/3 - 0.0001*c2**2) + m3*(0.0001125 + L2*L3*c2*c23 "
           "+ L2**2*c2**2 + L3**2*c23**2/3 - 5.625e-05*c23**2) + m4*(5e-05 + 2*L2*L3*c2*c23 + L2*L4*c2*c234 "
           "+ L2**2*c2**2 + L3*L4*c23*c234 + L3**2*c23**2 + L4**2*c234**2/3 - 2.5e-05*c234**2) + mp*(2*L2*L3*c2*c23 "
           "+ 2*L2*L4*c2*c234 + L2**2*c2**2 + 2*L3*L4*c23*c234 + L4**2*c234**2)")  # mp*L3**2*c23**2 left out
    path = tmp_path / "d.toml"
    path.write_text(f'robot = "{ARM4}"\nsymbols = "default"\n[M]\n"1,1" = "{m11}"\n'.replace('"default"', str(
        list(arm4.parameters.symbols)).replace("'", '"')))
    (entry,) = check_derivation(path).entries
    assert not entry.correct and entry.notes == ["missing mp*L3**2*c23**2"], entry.notes


def test_the_readable_cap_reads_large_entries_in_their_own_angles_and_says_so(rrr, monkeypatch):
    """An entry of more than readable.MAX_TERMS terms is not tried in the cumulative angles of parallel joints
    (the substitution that grows with the entry), only in each joint's own: the derivation says how many and
    the largest, in the text and the LaTeX, and every entry still equals the uncapped one. Shown on the report's
    arm (joints 2 and 3 parallel) with the cap lowered to 3 terms."""
    from kinedyn.symbolic import readable as rd

    assert rrr.notes == () and "note:" not in rrr.text()  # the report's arm: nothing near the cap
    tried = []
    terms = rd.Reader.terms

    def spy(self, p, choice=()):
        tried.append((len(p), choice))
        return terms(self, p, choice)

    monkeypatch.setattr(rd, "MAX_TERMS", 3)
    monkeypatch.setattr(rd.Reader, "terms", spy)
    capped = lagrange(kd.rrr(), "default")
    big = [n for n, c in tried if c == ()]
    assert big and all(n <= 3 for n, c in tried if c != ())  # the cumulative angles only on small entries
    over = [n for n in big if n > 3]
    (note,) = capped.notes
    assert note.startswith(f"{len(over)} entries of more than 3 terms (the largest {max(over)}) are read in each "
                           "joint's own angles only")
    assert f"note: {note}" in capped.text().splitlines()[:4] and f"% note: {note}" in capped.latex()
    for (label, e), (_, e0) in zip(_entries(capped), _entries(rrr), strict=True):
        assert canonical(e - e0) == 0, label
    m = {k: v for k, v in parameter_kinds(capped).items()}
    assert expr_str(capped.M[1, 1], m, collect=True) == expr_str(rrr.M[1, 1], m, collect=True)  # M22: own angles
