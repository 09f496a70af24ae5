"""The generated C of 6-axis arms (the recursive Newton-Euler program of kinedyn.symbolic.newton_euler),
compiled with ``cc -std=c99 -O2 -Wall -Werror`` and called through ctypes: every function (M, C, V, G,
F, tau) against the numeric dynamics (mass_matrix, coriolis_matrix, gravity_torque, rnea) at random
states, to 1e-10 of each result's size. The PUMA 560, the UR5e (standard DH), the KR 6 R900 (modified
DH, link masses invented here: KUKA publishes none), a random 6R modified-DH arm and a 6-joint arm with
every feature at once (audit_arms.mixed_arm: sliders, joints turning the other way, base, tool,
gravity in any direction, friction, rotors, a payload). Also: the numpy module from the same program,
the header's comment, and ``kinedyn equations --c`` on a 6-axis arm.

The C of a 6-axis arm is generated in a few seconds of CPU (benchmarks/bench_equations.py times it);
each case here stays well under 20 s on a loaded machine."""

from __future__ import annotations

import numpy as np
import pytest
from audit_arms import mixed_arm
from cli_run import cli
from robots import random_robot
from test_audit3_codegen import CC, assert_c_equals_numeric, compiled

import kinedyn as kd

pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler (cc) on this machine")


def kr6_with_masses():
    """The KR 6 R900's kinematics with plausible bar-shaped links (KUKA publishes no masses)."""
    masses = (6.0, 8.0, 4.0, 2.5, 1.5, 0.3)
    coms = ([0, 0, -0.2], [0.2, 0, 0], [0.02, 0, 0.05], [0, -0.1, 0], [0, 0, 0.02], [0, 0, 0.01])
    links = [lk.replace(inertial=kd.Inertial.from_spec(m, c, "rod")) for lk, m, c in
             zip(kd.kr6_r900().links, masses, coms, strict=True)]
    return kd.kr6_r900().replace(links=links)


def arm(name):
    if name == "puma560":
        return kd.puma560()
    if name == "ur5e":
        return kd.ur5e()
    if name == "kr6_r900 with masses":
        return kr6_with_masses()
    if name == "random 6R mdh":
        return random_robot(np.random.default_rng(6), 6, "mdh", prismatic=False)
    rng = np.random.default_rng(8600)
    while True:  # at least one slider and one joint turning the other way
        robot = mixed_arm(rng, 6, "dh", prismatic=0.3)
        if 0 < sum(robot.revolute) < 6 and -1 in robot.direction:
            return robot


ARMS = ["puma560", "ur5e", "kr6_r900 with masses", "random 6R mdh", "mixed 6-joint dh"]


def relative_check(funcs, robot, rng, count, par=None):
    """Every function against the numeric dynamics, to 1e-10 of the largest entry (at least 1)."""
    assert_c_equals_numeric(funcs, robot, rng, count=count, par=par, rtol=1e-10)


@pytest.mark.parametrize("name", ARMS)
def test_generated_c_of_a_6_axis_arm_compiles_at_O2_and_equals_the_numeric_dynamics(name, tmp_path):
    from kinedyn.symbolic.codegen import c_source, generated

    robot = arm(name)
    header = c_source(generated(robot))
    funcs = compiled(header, tmp_path, 6, opt="-O2")
    relative_check(funcs, robot, np.random.default_rng(8700 + ARMS.index(name)), count=8)


def test_a_6_axis_arm_with_parameters_as_symbols_reads_them_from_par(tmp_path):
    """The KR 6 R900 with two masses, a length (com and inertia of link 2's bar) and g as symbols: par[]
    with other values gives the arm with those values."""
    from kinedyn.symbolic.codegen import c_source, generated

    robot = kr6_with_masses()
    g = generated(robot, ["m2", "m5", "L2", "g"])
    header = c_source(g)
    assert " *   par[0] = m2 " in header and " *   par[3] = g " in header
    funcs = compiled(header, tmp_path, 6, n_par=4)
    rng = np.random.default_rng(8800)
    values = [g.parameters.values[s] for s in g.parameters.symbols.values()]
    relative_check(funcs, robot, rng, count=4, par=values)
    links = list(robot.links)
    links[1] = links[1].replace(inertial=kd.Inertial.from_spec(9.5, [0.25, 0, 0], "rod"))
    links[4] = links[4].replace(inertial=kd.Inertial.from_spec(0.9, [0, 0, 0.02], "rod"))
    other = robot.replace(links=links, gravity=(0.0, 0.0, -1.62))
    relative_check(funcs, other, rng, count=4, par=[9.5, 0.9, 0.5, 1.62])


def test_the_numpy_module_of_a_6_axis_arm_is_batched_and_equals_rnea():
    from kinedyn.symbolic.codegen import generated, to_numpy

    robot = kd.ur5e()
    f = to_numpy(generated(robot))
    rng = np.random.default_rng(8900)
    q, qd, qdd = rng.uniform(-3, 3, (3, 4, 5, 6))
    np.testing.assert_allclose(f["tau"](q, qd, qdd), kd.rnea(robot, q, qd, qdd), rtol=0, atol=1e-10 * 100)
    np.testing.assert_allclose(f["M"](q), kd.mass_matrix(robot, q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(f["C"](q, qd), kd.coriolis_matrix(robot, q, qd), rtol=0, atol=1e-11)
    np.testing.assert_allclose(f["G"](q), kd.gravity_torque(robot, q), rtol=0, atol=1e-11)
    assert f["tau"](q[0, 0], qd[0, 0], qdd[0, 0]).shape == (6,) and f["M"](q).shape == (4, 5, 6, 6)


def test_kinedyn_equations_c_of_a_6_axis_arm_is_read_compiled_and_checked(capsys, tmp_path):
    """The command line's header of the PUMA 560: its comment says what each function computes, the
    argument order, the units and the frames; compiled at -O2 it equals the numeric dynamics."""
    out = tmp_path / "puma.h"
    code, _, err = cli(capsys, "equations", "--robot", "puma560", "--c", "-o", out, "--quiet")
    assert code == 0, err
    header = out.read_text()
    comment = header[:header.index("*/")]
    for words in ("tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)", "q rad, qd rad/s, qdd rad/s^2", "N m",
                  "out[i*n + j] = row i + 1, column j + 1", "standard DH", "Gravity (0, 0, -9.81) m/s^2",
                  "Christoffel", "puma_tau", "Joints 1..6 from the base"):
        assert words in comment, words
    assert "static inline void puma_tau(const double q[6], const double qd[6], const double qdd[6], " \
           "double out[6])" in header
    funcs = compiled(header, tmp_path, 6, prefix="puma", opt="-O2")
    relative_check(funcs, kd.puma560(), np.random.default_rng(9000), count=6)
