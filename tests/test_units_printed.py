"""Units are written once as names and printed the same everywhere: a viscous coefficient is N m s/rad on a
revolute joint and N s/m on a prismatic one (the radian is dimensionless in SI, so the (kg, m, s) exponents
the derivation check uses cannot tell it from an angular momentum's N m s)."""

from __future__ import annotations

import dataclasses
import re

import pytest

import kinedyn as kd
from kinedyn._text import JOINT_UNITS, unit_exponents, unit_of, unit_tex
from kinedyn.cli import main


def test_unit_names_read_as_their_si_exponents():
    assert unit_exponents("N m s/rad") == (1, 2, -1) == unit_exponents("kg m^2/s")
    assert unit_exponents("N s/m") == (1, 0, -1)
    assert unit_exponents("m/s^2") == (0, 1, -2)
    assert unit_exponents("N m") == (1, 2, -2) and unit_exponents("N") == (1, 1, -2)
    assert unit_exponents("rad") == unit_exponents("") == (0, 0, 0)
    assert unit_tex("N m s/rad") == r"\mathrm{N\,m\,s/rad}" and unit_tex("") == ""


def test_the_joint_units_fit_the_equations_they_enter():
    """viscous * velocity, Coulomb and reflected inertia * acceleration are efforts, for either kind of joint."""
    def dim(kind, rev):
        return unit_exponents(unit_of(kind, rev))

    def times(a, b):
        return tuple(x + y for x, y in zip(a, b, strict=True))

    for rev in (True, False):
        effort = dim("effort", rev)
        assert times(dim("viscous", rev), dim("velocity", rev)) == effort
        assert dim("coulomb", rev) == effort
        assert times(dim("reflected_inertia", rev), dim("acceleration", rev)) == effort
        assert times(dim("position", rev), (0, 0, -1)) == dim("velocity", rev)
    assert set(JOINT_UNITS) == {"position", "velocity", "acceleration", "effort", "viscous", "coulomb",
                                "reflected_inertia"}
    assert unit_of("viscous", True) == "N m s/rad" and unit_of("viscous", False) == "N s/m"


@pytest.fixture()
def mixed_friction_arm(tmp_path):
    """The report's arm with viscous and Coulomb friction, its last joint made prismatic."""
    arm = kd.rrr()
    links = [lk.replace(viscous=0.2 + 0.1 * i, coulomb=0.1) for i, lk in enumerate(arm.links)]
    links[2] = kd.Link(joint="prismatic", a=3.0, viscous=0.7, coulomb=0.4, coulomb_negative=0.3,
                       inertial=links[2].inertial)
    robot = arm.replace(links=tuple(links), name="mixed")
    path = tmp_path / "arm.toml"
    path.write_text(kd.io.robot_to_toml(robot))
    return robot, path


def test_the_symbolic_parameters_name_viscous_friction_per_radian_or_per_metre(mixed_friction_arm):
    from kinedyn.symbolic.parameters import Parameters

    robot, _ = mixed_friction_arm
    par = Parameters(robot, ["fv1", "fv3", "fc1", "fc3", "m1", "g"])
    names = {k: par.unit_names[s] for k, s in par.symbols.items()}
    assert names == {"fv1": "N m s/rad", "fv3": "N s/m", "fc1": "N m", "fc3": "N", "m1": "kg", "g": "m/s^2"}
    # the exponents the derivation check works with are the names' SI dimensions
    assert par.units[par.symbols["fv1"]] == (1, 2, -1) and par.units[par.symbols["fv3"]] == (1, 0, -1)
    assert all(par.units[s] == unit_exponents(par.unit_names[s]) for s in par.symbols.values())


def test_equations_prints_viscous_friction_in_n_m_s_per_rad(capsys, mixed_friction_arm):
    _, path = mixed_friction_arm
    assert main(["equations", "--robot", str(path), "--symbols", "fv1", "fv3", "fc3", "m1"]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("symbols: "))
    assert "fv1 = 0.2 N m s/rad (viscous friction of joint 1)" in line
    assert "fv3 = 0.7 N s/m (viscous friction of joint 3)" in line
    assert "fc3 = 0.4 N (Coulomb" in line and "m1 = 0.05 kg (mass" in line
    assert "s^-1" not in line


def test_robot_prints_each_joints_friction_with_its_unit(capsys, mixed_friction_arm):
    import json

    _, path = mixed_friction_arm
    assert main(["robot", str(path)]) == 0
    out = capsys.readouterr().out
    table = out[out.index("drives (friction at the joint"):].splitlines()[1:]
    assert re.split(r"\s{2,}", table[0].strip()) == ["joint", "viscous", "Coulomb q' > 0", "Coulomb q' < 0",
                                                      "rotor inertia", "gear ratio"]
    rows = [re.split(r"\s{2,}", line.strip()) for line in table[1:]]
    assert rows == [["1", "0.2 N m s/rad", "0.1 N m", "0.1 N m", "0", "1"],
                    ["2", "0.3 N m s/rad", "0.1 N m", "0.1 N m", "0", "1"],
                    ["3", "0.7 N s/m", "0.4 N", "0.3 N", "0", "1"]]
    assert main(["robot", str(path), "--json"]) == 0
    link3 = json.loads(capsys.readouterr().out)["links"][2]
    assert (link3["viscous"], link3["coulomb"], link3["coulomb_negative"]) == (0.7, 0.4, 0.3)
    assert main(["robot"]) == 0
    assert "drives" not in capsys.readouterr().out  # the report's arm has none


def test_the_reports_equations_give_viscous_friction_in_n_m_s_per_rad(tmp_path, mixed_friction_arm):
    from kinedyn.io.study import default_study
    from kinedyn.report.compute import compute_study
    from kinedyn.report.document import Text, md_rich
    from kinedyn.report.sections import Inputs, build_section

    robot, _ = mixed_friction_arm
    robot = robot.replace(links=robot.links[:2] + (kd.rrr().links[2].replace(viscous=0.5),))

    study = dataclasses.replace(default_study(), robot=robot)
    sec = build_section("equations", Inputs(study, compute_study(study), tmp_path, False))
    text = md_rich(next(b for b in sec.blocks if isinstance(b, Text)).text)
    assert r"fv_{1} = 0.2\,\mathrm{N\,m\,s/rad}" in text and r"fv_{3} = 0.5\,\mathrm{N\,m\,s/rad}" in text
    assert r"fc_{1} = 0.1\,\mathrm{N\,m}" in text
    assert r"\mathrm{N\,m\,s}$" not in text
