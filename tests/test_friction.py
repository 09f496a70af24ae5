"""Coulomb friction that differs by direction (coulomb = [negative, positive] in robot files)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinedyn import Link, forward_dynamics, rnea, rrr
from kinedyn.io import load_robot, save_robot
from kinedyn.io.config import ConfigError, robot_from_toml
from kinedyn.model import ModelError


def asymmetric():
    arm = rrr()
    links = list(arm.links)
    links[1] = links[1].replace(coulomb=0.3, coulomb_negative=0.2, viscous=0.05)
    return arm.replace(links=tuple(links))


def test_friction_takes_the_value_of_the_direction():
    arm, plain = asymmetric(), rrr()
    q = np.array([[0.3, -0.7, 1.1]] * 3)
    qd = np.array([[0.0, 0.5, 0.0], [0.0, -0.5, 0.0], [0.0, 0.0, 0.0]])
    qdd = np.array([[0.1, 0.2, 0.3]] * 3)
    extra = rnea(arm, q, qd, qdd) - rnea(plain, q, qd, qdd)
    assert extra[:, 1] == pytest.approx([0.3 + 0.05 * 0.5, -0.2 - 0.05 * 0.5, 0.0], abs=1e-12)
    assert np.abs(extra[:, [0, 2]]).max() == 0.0
    assert arm.links[1].coulomb_pair == (0.2, 0.3)


def test_forward_dynamics_undoes_the_inverse_with_asymmetric_friction(rng):
    from kinedyn.dynamics.forward import _Scalar

    arm = asymmetric()
    q = rng.uniform(-2, 2, (50, 3))
    qd = rng.uniform(-1, 1, (50, 3))
    qdd = rng.uniform(-1, 1, (50, 3))
    tau = rnea(arm, q, qd, qdd)
    assert np.allclose(forward_dynamics(arm, q, qd, tau), qdd, atol=1e-9)
    one = _Scalar(arm)  # the simulator's one-state path
    for k in range(5):
        assert np.allclose(one.rnea(q[k], qd[k], qdd[k]), tau[k], atol=1e-12)
        assert np.allclose(one.forward(q[k], qd[k], tau[k]), qdd[k], atol=1e-9)


def test_robot_file_round_trip_and_errors(tmp_path):
    arm = asymmetric()
    p = tmp_path / "arm.toml"
    save_robot(arm, p)
    assert "coulomb = [0.2, 0.3]" in p.read_text()
    assert load_robot(p) == arm
    text = p.read_text().replace("coulomb = [0.2, 0.3]", "coulomb = [0.3, 0.3]")
    same = robot_from_toml(text)
    assert same.links[1].coulomb_negative is None and same.links[1].coulomb == 0.3
    with pytest.raises(ConfigError, match="link 2: coulomb must be a number or"):
        robot_from_toml(p.read_text().replace("coulomb = [0.2, 0.3]", 'coulomb = "high"'))
    with pytest.raises(ConfigError, match="coulomb must be a list of 2 numbers"):
        robot_from_toml(p.read_text().replace("coulomb = [0.2, 0.3]", "coulomb = [0.2]"))
    with pytest.raises((ConfigError, ModelError), match="negative direction must be >= 0"):
        robot_from_toml(p.read_text().replace("coulomb = [0.2, 0.3]", "coulomb = [-0.2, 0.3]"))
    with pytest.raises(ModelError):
        Link(coulomb_negative=math.nan)


def test_urdf_export_writes_the_larger_value():
    from kinedyn.io.urdf import to_urdf

    text = to_urdf(asymmetric())
    assert 'friction="0.3"' in text and "0.2 (negative)" in text


def test_sizing_sees_the_direction():
    from kinedyn import cubic
    from kinedyn import sizing as sz

    t = np.linspace(0, 1, 101)
    up = cubic([0.0, -1.0, 1.0], [0.0, -0.5, 1.0], 1.0).sample(t)
    down = cubic([0.0, -0.5, 1.0], [0.0, -1.0, 1.0], 1.0).sample(t)
    c = sz.duty_cycle(asymmetric(), [(t, *up), (t, *down)])
    base = sz.duty_cycle(rrr(), [(t, *up), (t, *down)])
    d = c.tau[:, 1] - base.tau[:, 1]
    a, b = c.parts[0][2:], c.parts[1][2:]
    assert d[a[0] + 1:a[1] - 1] - 0.05 * c.qd[a[0] + 1:a[1] - 1, 1] == pytest.approx(0.3)
    assert d[b[0] + 1:b[1] - 1] - 0.05 * c.qd[b[0] + 1:b[1] - 1, 1] == pytest.approx(-0.2)

