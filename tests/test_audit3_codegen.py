"""Audit 3: the generated C code of the equations of motion, compiled with the machine's ``cc`` into a
shared library and called here through ctypes, every function (M, C, V, G, F, tau) against the numeric
dynamics at random states; arms with every feature at once (tests/audit_arms.py: both DH conventions,
a slider, joints turning the other way, offsets, base and tool, gravity in any direction, asymmetric
Coulomb friction, rotors, a payload), parameters kept as symbols passed through ``par[]``, and
``kinedyn equations --c`` on a robot file. The friction is recomputed here from the link data, and
states with a joint exactly at rest check the C sign()."""

from __future__ import annotations

import ctypes
import shutil
import subprocess

import numpy as np
import pytest
from audit_arms import friction, mixed_arm
from cli_run import cli

import kinedyn as kd

CC = shutil.which("cc")
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler (cc) on this machine")
FUNCTIONS = (("M", "q", "matrix"), ("C", "q qd", "matrix"), ("V", "q qd", "vector"), ("G", "q", "vector"),
             ("F", "qd", "vector"), ("tau", "q qd qdd", "vector"))


def compiled(header: str, tmp_path, n: int, n_par: int = 0, prefix: str = "eom", opt: str = "-O0"):
    """The header's functions in a shared library (``cc -std=c99 -Wall -Werror``, optimisation ``opt``),
    as Python functions of numpy vectors."""
    wrappers = ['#include "eom.h"']
    for name, inputs, _ in FUNCTIONS:
        args = [f"const double *{x}" for x in inputs.split()] + (["const double *par"] if n_par else [])
        call = [x for x in inputs.split()] + (["par"] if n_par else [])
        wrappers.append(f"void call_{name}({', '.join(args)}, double *out) "
                        f"{{ {prefix}_{name}({', '.join(call)}, out); }}")
    (tmp_path / "eom.h").write_text(header)
    (tmp_path / "lib.c").write_text("\n".join(wrappers) + "\n")
    subprocess.run([CC, "-std=c99", "-Wall", "-Werror", opt, "-shared", "-fPIC", "lib.c", "-o", "libeom.so",
                    "-lm"], cwd=tmp_path, check=True, capture_output=True, text=True)
    lib = ctypes.CDLL(str(tmp_path / "libeom.so"))
    vec = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")

    def make(name, inputs, kind):
        f = getattr(lib, f"call_{name}")
        f.restype = None
        f.argtypes = [vec] * (len(inputs.split()) + (1 if n_par else 0) + 1)

        def call(*args, par=None):
            out = np.zeros(n * n if kind == "matrix" else n)
            extra = [np.ascontiguousarray(par, dtype=float)] if n_par else []
            f(*[np.ascontiguousarray(a, dtype=float) for a in args], *extra, out)
            return out.reshape((n, n) if kind == "matrix" else (n,))
        return call

    return {name: make(name, inputs, kind) for name, inputs, kind in FUNCTIONS}


def numeric(robot, q, qd, qdd):
    """The numeric dynamics of one state, friction recomputed here from the link data."""
    M = kd.mass_matrix(robot, q)
    C = kd.coriolis_matrix(robot, q, qd)
    return {"M": M, "C": C, "V": C @ qd, "G": kd.gravity_torque(robot, q), "F": friction(robot, qd),
            "tau": kd.rnea(robot, q, qd, qdd)}


def random_state(rng, robot, at_rest=()):
    span = np.where(robot.revolute, 3.0, 0.4)
    q, qd, qdd = rng.uniform(-1, 1, (3, robot.dof)) * span
    qd[list(at_rest)] = 0.0
    return q, qd, qdd


def assert_c_equals_numeric(funcs, robot, rng, count=12, par=None, rtol=1e-11):
    """Every function at ``count`` random states, to ``rtol`` of each result's largest entry (at least 1)."""
    for k in range(count):
        q, qd, qdd = random_state(rng, robot, at_rest=[k % robot.dof] if k % 3 == 0 else ())
        want = numeric(robot, q, qd, qdd)
        got = {"M": funcs["M"](q, par=par), "C": funcs["C"](q, qd, par=par), "V": funcs["V"](q, qd, par=par),
               "G": funcs["G"](q, par=par), "F": funcs["F"](qd, par=par), "tau": funcs["tau"](q, qd, qdd, par=par)}
        for name, value in want.items():
            scale = max(1.0, float(np.max(np.abs(value))))
            np.testing.assert_allclose(got[name], value, rtol=0, atol=rtol * scale, err_msg=f"{name} at state {k}")


@pytest.mark.parametrize("n, convention, seed", [(3, "dh", 1), (3, "mdh", 2)])
def test_generated_c_of_an_arm_with_every_feature_equals_the_numeric_dynamics(n, convention, seed, tmp_path):
    rng = np.random.default_rng(8000 + seed)
    while True:  # a slider and a joint turning the other way, among joints of both kinds
        robot = mixed_arm(rng, n, convention, prismatic=0.4)
        if 0 < sum(robot.revolute) < n and -1 in robot.direction:
            break
    assert any(lk.coulomb != lk.coulomb_negative for lk in robot.links) and robot.payload is not None
    sd = kd.lagrange(robot, simplify=False)
    funcs = compiled(sd.to_c(), tmp_path, n)
    assert_c_equals_numeric(funcs, robot, rng)


def test_parameters_kept_as_symbols_are_read_from_par_in_the_documented_order(tmp_path):
    """The header's comment lists par[k]; other values there give the arm with those values."""
    rng = np.random.default_rng(8100)
    robot = kd.rrr(1.0, 2.0, 1.5, masses=(1.0, 2.0, 0.7))
    robot = robot.replace(links=tuple(lk.replace(viscous=0.3, coulomb=0.2, direction=-1 if i == 1 else 1)
                                      for i, lk in enumerate(robot.links)))
    sd = kd.lagrange(robot, ["L2", "m3", "g"], simplify=False)
    header = sd.to_c()
    assert " *   par[0] = L2 " in header and " *   par[1] = m3 " in header and " *   par[2] = g " in header
    funcs = compiled(header, tmp_path, 3, n_par=3)
    assert_c_equals_numeric(funcs, robot, rng, count=6, par=[2.0, 0.7, 9.81])
    other = kd.rrr(1.0, 2.6, 1.5, masses=(1.0, 2.0, 1.9))
    other = other.replace(links=tuple(lk.replace(viscous=0.3, coulomb=0.2, direction=-1 if i == 1 else 1)
                                      for i, lk in enumerate(other.links)),
                          gravity=(0.0, 0.0, -3.7))
    assert_c_equals_numeric(funcs, other, rng, count=6, par=[2.6, 1.9, 3.7])


def test_kinedyn_equations_c_of_a_robot_file_equals_the_numeric_dynamics(capsys, tmp_path):
    """The command's header for a 4-axis arm read from a TOML file with a slider turning the other way."""
    rng = np.random.default_rng(8200)
    robot = kd.Robot([kd.Link(d=0.4, inertial=kd.Inertial(3.0, (0, 0, -0.2), np.diag([0.05, 0.05, 0.01]))),
                      kd.Link(alpha=np.pi / 2, offset=0.3,
                              inertial=kd.Inertial(2.0, (0.25, 0, 0), np.diag([0.01, 0.04, 0.04])),
                              viscous=0.4, motor_inertia=2e-5, gear_ratio=100),
                      kd.Link(a=0.5, joint="prismatic", direction=-1, theta=np.pi / 2,
                              inertial=kd.Inertial(1.0, (0, 0.05, 0.1), np.diag([0.02, 0.02, 0.005])),
                              coulomb=1.5, coulomb_negative=0.5),
                      kd.Link(alpha=-np.pi / 2, d=0.1, direction=-1,
                              inertial=kd.Inertial(0.5, (0, 0, 0.05), np.diag([1e-3, 1e-3, 5e-4])))],
                     tool=kd.Frame.from_xyz_rpy((0, 0, 0.12), (0, 0, 0)), name="audit arm")
    robot = robot.with_payload(0.8, (0.0, 0.02, 0.05))
    path = tmp_path / "arm.toml"
    kd.save_robot(robot, path)
    robot = kd.load_robot(path)
    out = tmp_path / "eom.h"
    code, _, err = cli(capsys, "equations", "--robot", path, "--c", "-o", out, "--quiet")
    assert code == 0, err
    funcs = compiled(out.read_text(), tmp_path, 4)
    assert_c_equals_numeric(funcs, robot, rng)
