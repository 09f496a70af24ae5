"""The closed-form equations of motion (kinedyn.lagrange) against the numeric dynamics, as
identities for the report's arm, and the generated numpy and C code against rnea."""

import shutil
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from robots import random_robot

import kinedyn as kd
from kinedyn.symbolic import lagrange
from kinedyn.symbolic.simplify import canonical


def _numeric(sd, values=None):
    """lambdified M(q), C(q, qd), G(q), tau(q, qd, qdd) with the parameters substituted."""
    sub = {s: v for s, v in sd.parameters.substitutions(values).items()}
    M = sp.lambdify(sd.q, sd.M.xreplace(sub), "numpy")
    C = sp.lambdify((*sd.q, *sd.qd), sd.C.xreplace(sub), "numpy")
    G = sp.lambdify(sd.q, sd.G.xreplace(sub), "numpy")
    tau = sp.lambdify((*sd.q, *sd.qd, *sd.qdd), sd.tau.xreplace(sub), "numpy")
    return M, C, G, tau


def _agree(robot, sd, rng, values=None, states=6):
    M, C, G, tau = _numeric(sd, values)
    n = robot.dof
    for _ in range(states):
        q, qd, qdd = rng.uniform(-2, 2, (3, n))
        np.testing.assert_allclose(np.array(M(*q), float), kd.mass_matrix(robot, q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.array(C(*q, *qd), float), kd.coriolis_matrix(robot, q, qd), rtol=0,
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(G(*q), float).ravel(), kd.gravity_torque(robot, q), rtol=0,
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(tau(*q, *qd, *qdd), float).ravel(), kd.rnea(robot, q, qd, qdd),
                                   rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def report():
    return lagrange(kd.rrr(), "default")


def test_report_arm_with_symbols_equals_the_numeric_dynamics_for_any_lengths_and_masses(report, rng):
    for _ in range(3):
        L, m = rng.uniform(0.5, 3, 3), rng.uniform(0.1, 2, 3)
        values = {"L1": L[0], "L2": L[1], "L3": L[2], "m1": m[0], "m2": m[1], "m3": m[2], "g": 9.81}
        _agree(kd.rrr(*L, masses=m), report, rng, values, states=3)


def test_report_arm_numeric_equals_the_numeric_dynamics(rng):
    robot = kd.rrr()
    _agree(robot, lagrange(robot), rng)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
@pytest.mark.parametrize("n", [2, 3])
def test_random_arms_equal_the_numeric_dynamics(rng, convention, n):
    robot = random_robot(rng, n, convention, prismatic=True, base=True)
    _agree(robot, lagrange(robot, simplify=n == 2), rng)


def test_payload_rotor_inertia_and_friction(rng):
    robot = random_robot(rng, 2, "mdh", prismatic=False, base=True)
    links = tuple(lk.replace(viscous=0.4, coulomb=0.3, coulomb_negative=0.2 * i, motor_inertia=2e-4, gear_ratio=30)
                  for i, lk in enumerate(robot.links))
    robot = robot.replace(links=links).with_payload(0.8, (0.05, -0.02, 0.1), np.diag([0.01, 0.02, 0.015]))
    _agree(robot, lagrange(robot), rng)
    sd = lagrange(robot, ["fc1", "fcn2", "fv2"], simplify=False)
    assert sd.F[1].has(sd.symbols["fcn2"], sd.symbols["fv2"]) and sd.F[0].has(sd.symbols["fc1"])
    f = sd.to_numpy()["F"]  # viscous 0.4; Coulomb 0.3 forwards, 0 (joint 1) and 0.5 (joint 2) backwards
    np.testing.assert_allclose(f([[1.0, -2.0], [-1.0, 0.0]], fcn2=0.5), [[0.7, -1.3], [-0.4, 0.0]], atol=1e-15)


def test_report_arm_closed_forms_are_the_hand_checked_identities(report):
    s = report.symbols
    L1, L2, L3, m1, m2, m3, g = (s[k] for k in ("L1", "L2", "L3", "m1", "m2", "m3", "g"))
    q1, q2, q3 = report.q
    qd1, qd2, qd3 = report.qd
    s2, c2, c3, s23 = sp.sin(q2), sp.cos(q2), sp.cos(q3), sp.sin(q2 + q3)
    M = report.M
    expected = {
        # the isotropic rod of the rrr() preset: m L^2/12 about every axis of every link
        (0, 0): m1 * L1**2 / 12 + m2 * L2**2 / 12 + m2 * L2**2 * s2**2 / 4 + m3 * L3**2 / 12
        + m3 * (L2 * s2 + L3 * s23 / 2) ** 2,
        (0, 1): 0, (0, 2): 0,
        (1, 1): m2 * L2**2 / 3 + m3 * (L2**2 + L2 * L3 * c3 + L3**2 / 3),
        (1, 2): m3 * L3**2 / 3 + m3 * L2 * L3 * c3 / 2,
        (2, 2): m3 * L3**2 / 3,
    }
    for (i, j), e in expected.items():
        assert canonical(M[i, j] - e) == 0, (i, j, M[i, j])
        assert M[j, i] == M[i, j]
    assert M[2, 2] == m3 * L3**2 / 3  # literally, not just in value
    assert canonical(report.G[1] - (-m2 * g * L2 * s2 / 2 - m3 * g * (L2 * s2 + L3 * s23 / 2))) == 0
    assert report.G[2] == -m3 * g * L3 * s23 / 2 and report.G[0] == 0
    # the energies the report writes for links 1 and 2 (its K2 is right, its M from K3 is not)
    assert report.kinetic[0] == m1 * L1**2 * qd1**2 / 24
    assert canonical(report.kinetic[1] - (m2 * L2**2 * s2**2 * qd1**2 / 8 + m2 * L2**2 * qd2**2 / 6
                                          + m2 * L2**2 * qd1**2 / 24)) == 0
    assert canonical(report.potential[1] - (m2 * g * L1 + m2 * g * L2 * c2 / 2)) == 0
    # the report's shorthand survives: angle sums, no sin(2 q2 + q3)
    assert report.M[0, 0].has(sp.sin(q2 + q3)) and not any(
        f.args[0].as_coefficients_dict().get(q2, 1) > 1 for f in report.V.atoms(sp.sin, sp.cos))
    del q1, qd3


def test_slender_rod_inertia_changes_only_what_it_should():
    sd = lagrange(kd.rrr(inertia="rod"), "default")
    s = sd.symbols
    q2, q3 = sd.q[1], sd.q[2]
    # nothing about the rods' own axes: link 1 (the pedestal) adds nothing to M11
    assert not sd.M[0, 0].has(s["m1"])
    assert sd.M[2, 2] == s["m3"] * s["L3"] ** 2 / 3
    assert canonical(sd.M[0, 0] - (s["m2"] * s["L2"] ** 2 * sp.sin(q2) ** 2 / 3 + s["m3"] * (
        s["L2"] ** 2 * sp.sin(q2) ** 2 + s["L2"] * s["L3"] * sp.sin(q2) * sp.sin(q2 + q3)
        + s["L3"] ** 2 * sp.sin(q2 + q3) ** 2 / 3))) == 0


def test_structure_symmetric_skew_and_gradient(report):
    n = report.n
    M, C = report.M, report.C
    q, qd = report.q, report.qd
    Mdot = sp.Matrix(n, n, lambda i, j: sum(sp.diff(M[i, j], q[k]) * qd[k] for k in range(n)))
    S = Mdot - 2 * C
    for i in range(n):
        for j in range(n):
            assert M[i, j] == M[j, i]
            assert canonical(S[i, j] + S[j, i]) == 0
    U = sum(report.potential)
    for i in range(n):
        assert canonical(report.G[i] - sp.diff(U, q[i])) == 0
    K = sum(report.kinetic)
    for i in range(n):
        for j in range(n):
            assert canonical(sp.diff(K, qd[i], qd[j]) - M[i, j]) == 0
    assert all(canonical(report.V[i] - sum(C[i, j] * qd[j] for j in range(n))) == 0 for i in range(n))


def test_length_symbols_map_to_the_dh_entries_and_the_bars():
    from kinedyn.symbolic.parameters import Parameters

    p = Parameters(kd.rrr(), ["L1", "L2", "L3"])
    L1, L2, L3 = (p.symbols[k] for k in ("L1", "L2", "L3"))
    assert p.dh(1, "d") == L1 and p.dh(3, "a") == L2 and p.dh("tool", "a") == L3
    assert p.dh(2, "a") == 0
    com, inertia = p.com_and_inertia(2)
    assert list(com) == [L2 / 2, 0, 0] and inertia == sp.Rational(1, 20) * L2**2 / 12 * sp.eye(3)
    planar = Parameters(kd.planar_2r(masses=(1, 1)), "default")
    assert planar.dh(2, "a") == planar.symbols["L1"] and planar.dh("tool", "a") == planar.symbols["L2"]


def test_symbol_requests_are_checked():
    with pytest.raises(ValueError, match="unknown parameter 'L4'.*m1, m2, m3, L1, L2, L3, g"):
        lagrange(kd.rrr(), ["L4"])
    with pytest.raises(ValueError, match="reserved"):
        lagrange(kd.rrr(), {"q1": "L1"})
    with pytest.raises(ValueError, match="name the same parameter"):
        lagrange(kd.rrr(), {"a": "L1", "b": (1, "length")})
    with pytest.raises(ValueError, match="needs mass properties"):
        lagrange(kd.rrr(masses=None))


def test_explicit_places_and_renamed_symbols(rng):
    robot = random_robot(rng, 2, "dh", prismatic=False)
    sd = lagrange(robot, {"a1": (1, "a"), "M2": "m2", "grav": "g"}, simplify=False)
    assert {str(s) for s in sd.M.free_symbols} >= {"a1", "M2"}
    values = {"a1": 0.37, "M2": 1.3, "grav": 9.81}
    links = list(robot.links)
    links[0] = links[0].replace(a=0.37)
    inert = links[1].inertial
    links[1] = links[1].replace(inertial=kd.Inertial(1.3, inert.com, inert.inertia))
    _agree(robot.replace(links=tuple(links)), sd, rng, values, states=3)


def test_generated_numpy_is_batched_and_matches_rnea(rng):
    robot = random_robot(rng, 3, "mdh", prismatic=True)
    robot = robot.replace(links=tuple(lk.replace(viscous=0.2, coulomb=0.1) for lk in robot.links))
    f = lagrange(robot, simplify=False).to_numpy()
    q, qd, qdd = rng.uniform(-2, 2, (3, 4, 5, 3))
    np.testing.assert_allclose(f["tau"](q, qd, qdd), kd.rnea(robot, q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(f["M"](q), kd.mass_matrix(robot, q), atol=1e-12)
    np.testing.assert_allclose(f["C"](q, qd), kd.coriolis_matrix(robot, q, qd), atol=1e-12)
    np.testing.assert_allclose(f["G"](q[0, 0]), kd.gravity_torque(robot, q[0, 0]), atol=1e-12)
    assert f["tau"](q[0, 0], qd[0, 0], qdd[0, 0]).shape == (3,)


def test_generated_numpy_runs_large_batches_in_blocks(report, rng):
    """Past BLOCK states the body runs block by block (the last one short), with broadcast inputs and
    the leading shape kept; parameters given as arrays run in one pass: the same values either way."""
    f = report.to_numpy()
    robot = kd.rrr(1.0, 2.0, 3.0, masses=(0.05, 0.05, 0.5))
    q, qd = rng.uniform(-2, 2, (2, 3, 6001, 3))        # 18003 states: two full blocks and a short one
    qdd = rng.uniform(-2, 2, (6001, 3))                  # broadcast over the first axis
    tau = f["tau"](q, qd, qdd, L2=2.0, m3=0.5)
    assert tau.shape == (3, 6001, 3)
    np.testing.assert_allclose(tau, kd.rnea(robot, q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(f["M"](q, L2=2.0, m3=0.5), kd.mass_matrix(robot, q), atol=1e-12)
    L2 = np.full((3, 1), 2.0)                            # a parameter as an array: one pass, broadcast
    np.testing.assert_allclose(f["tau"](q, qd, qdd, L2=L2, m3=0.5), tau, atol=1e-12)


def test_generated_module_runs_without_kinedyn(report, tmp_path, rng):
    (tmp_path / "eom.py").write_text(report.python_source())
    q, qd, qdd = rng.uniform(-2, 2, (3, 7, 3))
    np.save(tmp_path / "x.npy", np.stack([q, qd, qdd]))
    code = ("import sys; sys.modules['kinedyn'] = None; sys.path.insert(0, sys.argv[1]); import numpy, eom; "
            "q, qd, qdd = numpy.load(sys.argv[1] + '/x.npy'); "
            "numpy.save(sys.argv[1] + '/tau.npy', eom.tau(q, qd, qdd, L2=2.0, m3=0.5))")
    subprocess.run([sys.executable, "-c", code, str(tmp_path)], check=True, capture_output=True)
    tau = np.load(tmp_path / "tau.npy")
    robot = kd.rrr(1.0, 2.0, 3.0, masses=(0.05, 0.05, 0.5))
    np.testing.assert_allclose(tau, kd.rnea(robot, q, qd, qdd), atol=1e-12)


HARNESS = r"""
#include <stdio.h>
#include "eom.h"
int main(void) {
    double q[N], qd[N], qdd[N], tau[N], M[N * N];
    while (1) {
        for (int i = 0; i < N; i++) if (scanf("%lf %lf %lf", &q[i], &qd[i], &qdd[i]) != 3) return 0;
        eom_tau(q, qd, qdd PAR, tau);
        eom_M(q PAR, M);
        for (int i = 0; i < N; i++) printf("%.17g ", tau[i]);
        for (int i = 0; i < N * N; i++) printf("%.17g ", M[i]);
        printf("\n");
    }
}
"""


@pytest.mark.parametrize("which", ["report symbols", "random dh"])
def test_generated_c_compiles_cleanly_and_matches_rnea(which, tmp_path, rng):
    cc = shutil.which("cc")
    if cc is None:
        pytest.skip("no C compiler (cc) on this machine")
    if which == "report symbols":
        robot = kd.rrr()
        sd = lagrange(robot, ["L2", "m3", "g"])
        par = "{" + ", ".join(repr(v) for v in sd.parameters.values.values()) + "}"
    else:
        robot = random_robot(rng, 3, "dh", prismatic=True).with_payload(0.4, (0.0, 0.1, 0.0))
        sd = lagrange(robot, simplify=False)
        par = None
    (tmp_path / "eom.h").write_text(sd.to_c())
    subprocess.run([cc, "-std=c99", "-c", "-Wall", "-Werror", "-x", "c", "eom.h", "-o", "eom.o"], cwd=tmp_path,
                   check=True, capture_output=True, text=True)
    n = robot.dof
    main = HARNESS.replace("PAR", ", par" if par else "")
    decl = f"const double par[] = {par};" if par else ""
    main = main.replace("int main(void) {", "int main(void) {\n    " + decl)
    (tmp_path / "main.c").write_text(f"#define N {n}\n" + main)
    subprocess.run([cc, "-std=c99", "-Wall", "-Werror", "-O2", "main.c", "-o", "main", "-lm"], cwd=tmp_path,
                   check=True, capture_output=True, text=True)
    states = rng.uniform(-2, 2, (20, n, 3))
    text = "\n".join(" ".join(f"{x:.17g}" for x in s.ravel()) for s in states)
    out = subprocess.run([str(tmp_path / "main")], input=text, capture_output=True, text=True, check=True).stdout
    got = np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])
    q, qd, qdd = states[..., 0], states[..., 1], states[..., 2]
    np.testing.assert_allclose(got[:, :n], kd.rnea(robot, q, qd, qdd), atol=1e-12)
    np.testing.assert_allclose(got[:, n:].reshape(-1, n, n), kd.mass_matrix(robot, q), atol=1e-12)


def test_text_and_latex_use_the_reports_shorthand(report):
    text = report.text()
    assert "M[3,3] = m3*L3**2/3" in text
    assert "M[2,3] = m3*L3*(L2*c3/2 + L3/3)" in text
    assert "G[3] = -m3*L3*g*s23/2" in text
    assert "K1 = m1*L1**2*qd1**2/24" in text
    assert "w2   = (c2*qd1, -s2*qd1, qd2)" in text
    tex = report.latex()
    assert r"M_{33} &= \frac{m_{3} L_{3}^{2}}{3}" in tex and r"G_{3} &= - \frac{m_{3} L_{3} g s_{23}}{2}" in tex
    assert r"\dot{q}_{1}" in tex and "s_{23}" in tex


def test_import_kinedyn_lagrange_is_the_function():
    assert kd.lagrange is lagrange
