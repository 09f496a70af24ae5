"""Audit 2: the equations of motion as ``kinedyn equations`` prints them (the plain text and the LaTeX),
read back here into sympy from the text alone (the shorthand line says what c23 is), equal the
numeric dynamics (mass_matrix, coriolis_matrix, gravity_torque, rnea) at random states: the report's
3-joint arm, the 4-axis pitch arm, a prismatic arm with friction, rotors and a payload, both DH
conventions."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from cli_run import cli
from sympy.parsing.sympy_parser import implicit_multiplication, parse_expr, standard_transformations

import kinedyn as kd
from kinedyn import Frame, Inertial, Link, Robot

ARM4 = Path(__file__).parent / "data" / "engineer_arm.toml"
N_MAX = 4


def _names(n):
    names = {}
    for i in range(1, n + 1):
        for k in ("q", "qd", "qdd"):
            names[f"{k}{i}"] = sp.Symbol(f"{k}{i}", real=True)
    names["sign"] = sp.sign
    return names


def _shorthand(out, names):
    """c23 = cos(q2 + q3), ... from the printed shorthand line."""
    line = next(x for x in out.splitlines() if x.startswith("shorthand: ")).removeprefix("shorthand: ")
    short = {}
    for part in line.split(";")[0].split(", "):
        k, v = part.split(" = ")
        short[k.strip()] = parse_expr(v, local_dict=names)
    return short


def _entries_plain(out, n):
    """{'M': (n, n), 'V': (n,), 'G': (n,), 'tau': (n,)} of sympy expressions, read from the text."""
    names = _names(n)
    local = {**names, **_shorthand(out, names)}
    ent = {}
    for line in out.splitlines():
        m = re.match(r"^\s+(M\[\d,\d\]|V\[\d\]|G\[\d\]|tau\[\d\]) = (.*)$", line)
        if m:
            key, rhs = m.groups()
            rhs = re.sub(r"M\[(\d),(\d)\]", r"M_\1_\2", re.sub(r"([VG])\[(\d)\]", r"\1_\2", rhs))
            ent[key] = rhs
    M = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            M[i, j] = M[j, i] = parse_expr(ent[f"M[{i + 1},{j + 1}]"], local_dict=local)
    V = [parse_expr(ent[f"V[{i + 1}]"], local_dict=local) for i in range(n)]
    G = [parse_expr(ent[f"G[{i + 1}]"], local_dict=local) for i in range(n)]
    sub = {**{f"M_{i + 1}_{j + 1}": M[i, j] for i in range(n) for j in range(n)},
           **{f"V_{i + 1}": V[i] for i in range(n)}, **{f"G_{i + 1}": G[i] for i in range(n)}}
    tau = [parse_expr(ent[f"tau[{i + 1}]"], local_dict={**local, **sub}) for i in range(n)]
    return {"M": M, "V": V, "G": G, "tau": tau}


def _frac(s):
    """\\frac{A}{B} -> ((A)/(B)), braces matched."""
    while (k := s.find(r"\frac{")) >= 0:
        parts, i = [], k + 5
        for _ in range(2):
            depth, j = 0, i
            while True:
                depth += {"{": 1, "}": -1}.get(s[j], 0)
                if depth == 0:
                    break
                j += 1
            parts.append(s[i + 1:j])
            i = j + 1
        s = s[:k] + f" (({parts[0]})/({parts[1]})) " + s[i:]
    return s


def _latex_to_sympy(tex, local):
    s = tex.replace(r"\left.", "").replace(r"\right.", "").replace(r"\left(", "(").replace(r"\right)", ")")
    s = _frac(s)
    s = re.sub(r"\\ddot\{q\}_\{(\d)\}", r" qdd\1 ", s)
    s = re.sub(r"\\dot\{q\}_\{(\d)\}", r" qd\1 ", s)
    s = re.sub(r"\b([qcs])_\{(\d+)\}", r" \1\2 ", s)
    s = re.sub(r"\^\{(\d+)\}", r"**\1 ", s)
    s = s.replace("{}", " ")
    assert "\\" not in s and "{" not in s, s      # everything of the LaTeX was understood
    return parse_expr(s, local_dict=local, transformations=(*standard_transformations, implicit_multiplication))


def _entries_latex(tex, n, plain_out):
    """M, V, G from the LaTeX align blocks (continued lines joined); c_{23} as the plain shorthand says."""
    names = _names(n)
    local = {**names, **_shorthand(plain_out, names)}
    rows, cur = {}, None
    for line in tex.splitlines():
        line = line.rstrip().removesuffix(r"\\").rstrip()
        m = re.match(r"^([MVG])_\{(\d+)\} &= (.*)$", line)
        if m:
            cur = m.group(1) + m.group(2)
            rows[cur] = m.group(3)
        elif line.startswith(r"  &\quad") and cur:
            rows[cur] += " " + line.removeprefix(r"  &\quad")
        else:
            cur = None
    M = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            M[i, j] = M[j, i] = _latex_to_sympy(rows[f"M{i + 1}{j + 1}"], local)
    return {"M": M, "V": [_latex_to_sympy(rows[f"V{i + 1}"], local) for i in range(n)],
            "G": [_latex_to_sympy(rows[f"G{i + 1}"], local) for i in range(n)]}


def _check(robot, ent, rng, atol, states=4, tau=True):
    n = robot.dof
    names = _names(n)
    q_s = [names[f"q{i + 1}"] for i in range(n)]
    qd_s = [names[f"qd{i + 1}"] for i in range(n)]
    qdd_s = [names[f"qdd{i + 1}"] for i in range(n)]
    for _ in range(states):
        q, qd, qdd = rng.uniform(-2, 2, (3, n))
        if not robot.revolute.all():
            q = np.where(robot.revolute, q, rng.uniform(0.05, 0.45, n))
        at = {**dict(zip(q_s, q, strict=True)), **dict(zip(qd_s, qd, strict=True)),
              **dict(zip(qdd_s, qdd, strict=True))}
        M = np.array(ent["M"].xreplace(at).evalf(), dtype=float)
        Mref = kd.mass_matrix(robot, q)
        np.testing.assert_allclose(M, Mref, rtol=0, atol=atol * (1 + np.abs(Mref).max()))
        V = np.array([float(e.xreplace(at)) for e in ent["V"]])
        Vref = kd.coriolis_matrix(robot, q, qd) @ qd
        np.testing.assert_allclose(V, Vref, rtol=0, atol=atol * (1 + np.abs(Vref).max()))
        G = np.array([float(e.xreplace(at)) for e in ent["G"]])
        Gref = kd.gravity_torque(robot, q)
        np.testing.assert_allclose(G, Gref, rtol=0, atol=atol * (1 + np.abs(Gref).max()))
        if tau:
            t = np.array([float(e.xreplace(at)) for e in ent["tau"]])
            tref = kd.rnea(robot, q, qd, qdd)     # with the friction
            np.testing.assert_allclose(t, tref, rtol=0, atol=atol * (1 + np.abs(tref).max()))


def _box(m, com):
    return Inertial(m, com, np.diag([0.011, 0.023, 0.017]) * m)


def prismatic_arm(convention):
    """Revolute, prismatic (with a fixed theta), revolute (with an offset): friction, a rotor and a
    payload, so that every term of the printed tau is exercised."""
    links = [Link(alpha=np.pi / 2, a=0.1, d=0.3, inertial=_box(1.2, (0.05, -0.02, 0.1)), viscous=0.2, coulomb=0.1,
                  motor_inertia=2e-4, gear_ratio=50),
             Link(joint="prismatic", alpha=-np.pi / 2, a=0.05, theta=np.pi / 2, inertial=_box(0.8, (0.0, 0.03, -0.1)),
                  limits=(0.0, 0.5), viscous=0.3),
             Link(alpha=0.4, a=0.25, d=0.02, offset=0.3, inertial=_box(0.5, (0.1, 0.0, 0.02)))]
    return Robot(links, convention=convention, tool=Frame.from_xyz_rpy([0.1, 0, 0.05]),
                 name=f"rpr {convention}").with_payload(0.3, (0.0, 0.0, 0.02))


def pitch_arm_dh():
    """A 4-axis pitch arm in standard DH (the engineer arm is modified DH)."""
    b = lambda m, L: Inertial(m, (-L / 2, 0.0, 0.0), np.diag([1e-4, m * L**2 / 12, m * L**2 / 12]))  # noqa: E731
    links = [Link(alpha=np.pi / 2, d=0.2, inertial=Inertial(0.6, (0, -0.05, 0), np.diag([1e-3, 1e-3, 2e-3]))),
             Link(a=0.3, inertial=b(0.4, 0.3)), Link(a=0.25, inertial=b(0.3, 0.25)), Link(a=0.1, inertial=b(0.1, 0.1))]
    return Robot(links, convention="dh", name="pitch dh")


ROBOTS = {
    "rrr (mdh)": lambda tmp: ("rrr", kd.rrr()),
    "4-axis pitch arm (mdh)": lambda tmp: (str(ARM4), kd.load_robot(ARM4)),
    "4-axis pitch arm (dh)": lambda tmp: _saved(tmp, pitch_arm_dh()),
    "prismatic (dh)": lambda tmp: _saved(tmp, prismatic_arm("dh")),
    "prismatic (mdh)": lambda tmp: _saved(tmp, prismatic_arm("mdh")),
}


def _saved(tmp, robot):
    path = tmp / (robot.name.replace(" ", "_") + ".toml")
    kd.save_robot(robot, path)
    return str(path), kd.load_robot(path)


@pytest.mark.parametrize("which", list(ROBOTS))
def test_printed_equations_read_back_equal_the_numeric_dynamics(which, capsys, tmp_path):
    arg, robot = ROBOTS[which](tmp_path)
    assert robot.dof <= N_MAX
    code, out, err = cli(capsys, "equations", "-q", "--robot", arg)
    assert code == 0, err
    rng = np.random.default_rng(8)
    # the text rounds each number to 6 significant digits
    _check(robot, _entries_plain(out, robot.dof), rng, atol=2e-5)
    code, tex, err = cli(capsys, "equations", "-q", "--latex", "--robot", arg)
    assert code == 0, err
    _check(robot, _entries_latex(tex, robot.dof, out), rng, atol=1e-9, tau=False)


def test_the_printed_friction_terms_are_the_robots(capsys, tmp_path):
    """tau's friction terms: viscous fv qd + Coulomb fc sign(qd) of each joint, with the robot's numbers."""
    arg, _ = _saved(tmp_path, prismatic_arm("dh"))
    code, out, err = cli(capsys, "equations", "-q", "--robot", arg)
    assert code == 0, err
    assert "tau[1] = M[1,1]*qdd1 + M[1,2]*qdd2 + M[1,3]*qdd3 + V[1] + 0.2*qd1 + 0.1*sign(qd1)" in out
    assert re.search(r"tau\[2\] = .* \+ 0\.3\*qd2$", out, re.M)
    assert "sign(qd2)" not in out and "sign(qd3)" not in out


def test_latex_of_an_arm_with_friction_defines_F(capsys, tmp_path):
    arg, _ = _saved(tmp_path, prismatic_arm("dh"))
    code, tex, err = cli(capsys, "equations", "-q", "--latex", "--robot", arg)
    assert code == 0 and r"F(\dot{q})" in tex
    assert re.search(r"^F_\{1\} &=", tex, re.M), "no F_1 entry"
    assert r"F_{2} &= \frac{3 \dot{q}_{2}}{10}" in tex     # the arm's viscous 0.3 on joint 2, no Coulomb there
