"""kinedyn equations: readable terminal output, LaTeX, numpy and C files (checked against rnea)."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess

import numpy as np
import pytest
from cli_run import cli

import kinedyn as kd


def test_default_prints_the_report_arm_readably(capsys):
    code, out, err = cli(capsys, "equations")
    assert code == 0, err
    assert "M[3,3] = 0.15" in out  # m3 L3^2 / 3 with the report's 0.05 kg and 3 m
    assert "shorthand: " in out and "s23 = sin(q2 + q3)" in out
    assert "tau[3] = M[3,2]*qdd2 + M[3,3]*qdd3 + V[3] + G[3]" in out


def test_symbols_keep_lengths_masses_and_gravity(capsys):
    code, out, err = cli(capsys, "equations", "--symbols", "L1", "L2", "L3", "m1", "m2", "m3", "g")
    assert code == 0, err
    assert "M[3,3] = m3*L3**2/3" in out
    assert "G[2] = -g*(m2*L2*s2/2 + m3*(L2*s2 + L3*s23/2))" in out
    assert "L2 = 3 m (length of link 2)" in out


def test_latex_file_is_written_once_without_force(capsys, tmp_path):
    path = tmp_path / "eom.tex"
    code, out, err = cli(capsys, "equations", "--symbols", "default", "--latex", "-o", path)
    assert code == 0, err
    assert r"M_{33} &= \frac{m_{3} L_{3}^{2}}{3}" in path.read_text()
    code, out, err = cli(capsys, "equations", "--latex", "-o", path)
    assert code == 2 and "exists; use --force" in err and len(err.strip().splitlines()) == 1
    code, out, err = cli(capsys, "equations", "--latex", "-o", path, "--force")
    assert code == 0 and "L_{3}" not in path.read_text()  # numeric now


def test_python_file_imports_and_matches_rnea(capsys, tmp_path, rng):
    path = tmp_path / "eom.py"
    code, out, err = cli(capsys, "equations", "--robot", "planar_2r", "--python", "-o", path, "--quiet")
    assert code == 2 and "needs mass properties" in err  # the built-in planar arm has no masses
    robot_file = tmp_path / "arm.toml"
    kd.save_robot(kd.rrr(1.0, 2.0, 2.5, masses=(1.0, 2.0, 0.5)), robot_file)
    code, out, err = cli(capsys, "equations", "--robot", robot_file, "--symbols", "m3", "--python", "-o", path)
    assert code == 0, err
    spec = importlib.util.spec_from_file_location("eom_generated", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    q, qd, qdd = rng.uniform(-2, 2, (3, 50, 3))
    robot = kd.load_robot(robot_file)
    np.testing.assert_allclose(mod.tau(q, qd, qdd), kd.rnea(robot, q, qd, qdd), atol=1e-12)
    heavier = kd.rrr(1.0, 2.0, 2.5, masses=(1.0, 2.0, 1.5))
    np.testing.assert_allclose(mod.tau(q, qd, qdd, m3=1.5), kd.rnea(heavier, q, qd, qdd), atol=1e-12)


def test_c_header_compiles_with_warnings_as_errors(capsys, tmp_path):
    cc = shutil.which("cc")
    if cc is None:
        pytest.skip("no C compiler (cc) on this machine")
    path = tmp_path / "eom.h"
    code, out, err = cli(capsys, "equations", "--c", "-o", path, "--quiet")
    assert code == 0, err
    text = path.read_text()
    assert "static inline void eom_tau(const double q[3], const double qd[3], const double qdd[3]" in text
    assert "const double c2 = cos(q2);" in text  # each joint's sine and cosine once
    assert "const double w3_x = c3*w2_x + s3*w2_y;" in text  # then one value per link quantity
    subprocess.run([cc, "-c", "-O2", "-Wall", "-Werror", "-x", "c", str(path), "-o", str(tmp_path / "eom.o")],
                   check=True, capture_output=True)


def test_bad_symbols_are_one_line_and_exit_2(capsys):
    code, out, err = cli(capsys, "equations", "--symbols", "L1", "q2")
    assert code == 2 and err.startswith("kinedyn: error: symbols: 'q2' is reserved")
    assert len(err.strip().splitlines()) == 1 and out == ""


def test_output_folder_must_exist(capsys, tmp_path):
    code, out, err = cli(capsys, "equations", "--python", "-o", tmp_path / "nope" / "eom.py")
    assert code == 2 and "does not exist" in err
