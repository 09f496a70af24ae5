"""Symbolic FK agrees with the numeric FK, and shows where the report's printed 0T4 is wrong."""

import numpy as np
import pytest
import sympy as sp
from robots import random_robot

import kinedyn as kd
from kinedyn.symbolic import REPORT_NAMES, short_latex, symbolic_fk


def test_report_arm_symbolic_matches_numeric(rng):
    T, q = symbolic_fk(kd.rrr(), REPORT_NAMES)
    L1, L2, L3 = sp.symbols("L1 L2 L3", positive=True)
    f = sp.lambdify((*q, L1, L2, L3), T, "numpy")
    for qq in rng.uniform(-np.pi, np.pi, (20, 3)):
        lengths = rng.uniform(0.5, 3, 3)
        np.testing.assert_allclose(np.array(f(*qq, *lengths), dtype=float),
                                   kd.fk(kd.rrr(*lengths), qq), atol=1e-12)


def test_report_arm_entries_and_the_reports_errors():
    T, (q1, q2, q3) = symbolic_fk(kd.rrr(), REPORT_NAMES)
    L1, L2, L3 = sp.symbols("L1 L2 L3", positive=True)
    s1, c1 = sp.sin(q1), sp.cos(q1)
    # The report's printed (2,1) entry is -s1 c3 s2 - c1 c2 s3: c1 appears where s1 belongs (errata 2).
    reported_21 = -s1 * sp.cos(q3) * sp.sin(q2) - c1 * sp.cos(q2) * sp.sin(q3)
    assert sp.simplify(T[1, 0] - (-s1 * sp.sin(q2 + q3))) == 0
    assert sp.simplify(T[1, 0] - reported_21) != 0
    # The report's (3,4) entry has -c2 L2; the correct one is +L2 c2.
    assert sp.simplify(T[2, 3] - (L1 + L2 * sp.cos(q2) + L3 * sp.cos(q2 + q3))) == 0
    assert short_latex(T[2, 3]) == "L_{1} + L_{2} c_{2} + L_{3} c_{23}"
    # products in the order of the equations of motion, as the report's sentence writes x: -c1 (L2 s2 + L3 s23)
    assert short_latex(T[0, 3]) == r"- c_{1} \left(L_{2} s_{2} + L_{3} s_{23}\right)"
    assert short_latex(T[0, 0]) == "- c_{1} s_{23}" and short_latex(T[1, 1]) == "- s_{1} c_{23}"


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_random_arm_symbolic_matches_numeric(rng, convention):
    robot = random_robot(rng, 3, convention, inertia=False, base=True)
    T, q = symbolic_fk(robot, simplify=False)
    f = sp.lambdify(q, T, "numpy")
    for qq in rng.uniform(-np.pi, np.pi, (5, 3)):
        np.testing.assert_allclose(np.array(f(*qq), dtype=float), kd.fk(robot, qq), atol=1e-9)


@pytest.mark.parametrize("make", [kd.rrr, kd.planar_2r, kd.puma560])
def test_simplified_entries_equal_the_plain_product_and_fk(rng, make):
    robot = make()
    T, q = symbolic_fk(robot)
    raw, _ = symbolic_fk(robot, simplify=False)
    f, g = sp.lambdify(q, T, "numpy"), sp.lambdify(q, raw, "numpy")
    for qq in rng.uniform(-np.pi, np.pi, (10, robot.dof)):
        np.testing.assert_allclose(np.array(f(*qq), dtype=float), kd.fk(robot, qq), atol=1e-12)
        np.testing.assert_allclose(np.array(f(*qq), dtype=float), np.array(g(*qq), dtype=float), atol=1e-12)
    # simplified: no longer than the plain product, angle sums folded
    assert sp.count_ops(T) < sp.count_ops(raw)
    if robot.dof >= 3:
        assert T.has(sp.sin(q[1] + q[2])) and not T.has(sp.sin(q[1]) * sp.cos(q[2]))


def test_simplified_matches_trigsimp_on_the_report_arm():
    T, _ = symbolic_fk(kd.rrr(), REPORT_NAMES)
    slow, _ = symbolic_fk(kd.rrr(), REPORT_NAMES, simplify="trigsimp")
    assert T == slow  # the same expressions, entry by entry, not just equal in value


def test_a_common_fraction_stays_inside_the_sum():
    T, q = symbolic_fk(kd.puma560())
    coeff, rest = T[0, 3].as_coeff_Mul()
    assert T[0, 3].is_Add and coeff == 1  # 0.4318 c1 c2 + ..., not (8636 c1 c2 + ...) / 20000


def test_simplify_option_is_checked():
    with pytest.raises(ValueError, match="simplify must be"):
        symbolic_fk(kd.rrr(), simplify="fast")


def test_short_form_names_sines_and_cosines_of_joint_sums():
    from kinedyn.symbolic import short_form

    T, (q1, q2, q3) = symbolic_fk(kd.rrr(), REPORT_NAMES)
    S = short_form(T)
    s1, c1, s2, c2, s23, c23 = (sp.Symbol(n, real=True) for n in ("s_1", "c_1", "s_2", "c_2", "s_23", "c_23"))
    L1, L2, L3 = sp.symbols("L1 L2 L3", positive=True)
    assert sp.expand(S[2, 3] - (L1 + L2 * c2 + L3 * c23)) == 0
    assert sp.expand(S[0, 3] + c1 * (L2 * s2 + L3 * s23)) == 0
    assert not S.has(sp.sin) and not S.has(sp.cos)
    back = S.subs({s1: sp.sin(q1), c1: sp.cos(q1), s2: sp.sin(q2), c2: sp.cos(q2), s23: sp.sin(q2 + q3),
                   c23: sp.cos(q2 + q3)})
    assert sp.simplify(back - T) == sp.zeros(4, 4)
    # other arguments are kept: sin(2 q1) and cos(q1 + pi/6) are not joint sums
    e = sp.sin(2 * q1) + sp.cos(q1 + sp.pi / 6)
    assert short_form(e) == e
