"""The report's "Equations of motion" section and the original report's entries in its errata."""

from __future__ import annotations

import dataclasses

import pytest

import kinedyn as kd
from kinedyn.io.study import default_study
from kinedyn.report.document import Equation, Table, Text, md_rich
from kinedyn.report.sections import Inputs, build_section


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    from kinedyn.report.compute import compute_study

    study = default_study()
    return Inputs(study, compute_study(study), tmp_path_factory.mktemp("rep"), False)


def test_the_section_shows_energies_and_closed_forms_and_checks_them_against_rnea(inputs):
    sec = build_section("equations", inputs)
    eqs = [b for b in sec.blocks if isinstance(b, Equation)]
    latex = [e.latex for e in eqs]
    assert latex[0] == r"K_{1} = \frac{m_{1} L_{1}^{2} \dot{q}_{1}^{2}}{24}"  # the mass first, as the text
    assert r"M_{33} = \frac{m_{3} L_{3}^{2}}{3}" in latex
    assert r"M_{23} = m_{3} L_{3} \left(\frac{L_{2} c_{3}}{2} + \frac{L_{3}}{3}\right)" in latex
    assert any(x.startswith("G_{3} = ") and "s_{23}" in x for x in latex)
    assert len(eqs) == 6 + 6 + 3 + 3  # K_i and U_i, M's upper triangle, V, G
    assert all(e.mathml.startswith('<math display="block">') and "<mo>=</mo>" in e.mathml and "{" not in e.mathml
               for e in eqs)
    (table,) = [b for b in sec.blocks if isinstance(b, Table)]
    name, samples, err, peak = table.rows[0]
    assert name == "report motion" and float(err) < 1e-12 and float(peak) > 1


def test_the_parameters_values_carry_their_units(inputs):
    """Masses in kg, lengths in m, g in m/s^2, from the parameters' unit names (a torque-like one as N m)."""
    from kinedyn.report.sections.equations import _unit_tex

    sec = build_section("equations", inputs)
    text = md_rich(next(b for b in sec.blocks if isinstance(b, Text)).text)
    for part in (r"m_{1} = 0.05\,\mathrm{kg}", r"L_{2} = 3\,\mathrm{m}", r"g = 9.81\,\mathrm{m/s^2}"):
        assert part in text
    assert _unit_tex("N m") == r"\,\mathrm{N\,m}" and _unit_tex("kg m^2") == r"\,\mathrm{kg\,m^2}"
    assert _unit_tex("N m s/rad") == r"\,\mathrm{N\,m\,s/rad}" and _unit_tex("") == ""


@pytest.fixture(scope="module")
def arm4_dynamics():
    from pathlib import Path

    from kinedyn.report.sections.equations import readable_dynamics

    robot = kd.load_robot(Path(__file__).parent / "data" / "engineer_arm.toml")
    return robot, readable_dynamics(robot)


def test_a_four_joint_arms_closed_forms_as_shown_give_the_rnea_torques(arm4_dynamics):
    """The 4-axis desktop arm (payload, cylinders): the readable M, V, G that the section prints, with
    the robot's values for the symbols, equal the recursive Newton-Euler torques (to 1e-9) at random
    states, a batch at once; its energies' and G's entries fold the parallel joints' angles (s234)."""
    import numpy as np

    from kinedyn.dynamics import rnea
    from kinedyn.report.sections.equations import closed_torque
    from kinedyn.symbolic.printing import to_latex

    robot, sd = arm4_dynamics
    rng = np.random.default_rng(4)
    q, qd, qdd = (rng.uniform(-3, 3, (40, 4)) for _ in range(3))
    tau = closed_torque(sd)(q, qd, qdd)
    ref = rnea(robot, q, qd, qdd)
    assert tau.shape == (40, 4) and np.max(np.abs(ref)) > 1
    np.testing.assert_allclose(tau, ref, rtol=0, atol=1e-9)
    one = closed_torque(sd)(q[0], qd[0], qdd[0])  # one state: shape (4,)
    np.testing.assert_allclose(one, ref[0], rtol=0, atol=1e-9)
    assert to_latex(sd.G[0]) == "0" and "c_{234}" in to_latex(sd.G[3])
    assert [b.name for b in sd.bodies] == ["link 1", "link 2", "link 3", "link 4", "payload"]


def test_an_arm_too_big_for_the_budget_is_skipped_with_a_reason(inputs):
    study = dataclasses.replace(inputs.study, robot=kd.puma560())
    sec = build_section("equations", dataclasses.replace(inputs, study=study))
    (note,) = sec.blocks
    assert isinstance(note, Text) and note.kind == "note"
    assert "6-joint" in note.text and "kinedyn equations" in note.text and "up to 4 joints" in note.text


def test_errata_put_the_reports_entries_beside_the_right_ones(inputs):
    sec = build_section("errata", inputs)
    tables = [b for b in sec.blocks if isinstance(b, Table) and b.header[0] == "entry"]
    (table,) = tables
    # the cells as Markdown writes them: the entries, terms and units typeset, the words as words
    rows = {r[0]: r for r in ([md_rich(c) for c in row] for row in table.rows)}
    assert rows["$M_{33}$"][3] == "correct" and rows["$G_{3}$"][3] == "correct"
    assert rows["$M_{32}$"][1:] == ["$m_{3} L_{3}^{2}/3$", "$m_{3} L_{2} L_{3} c_{3}/2$ + $m_{3} L_{3}^{2}/3$",
                                    "missing $m_{3} L_{2} L_{3} c_{3}/2$"]
    assert r"has units $\mathrm{kg\,m" in rows["$M_{11}$"][3] and rows["$M_{22}$"][3] != "correct"
    assert {k for k, r in rows.items() if r[3] != "correct"} == {
        "$M_{11}$", "$M_{22}$", "$M_{23}$", "$M_{32}$", "$V_{1}$", "$V_{2}$", "$V_{3}$", "$G_{2}$"}
    assert rows["$V_{2}$"][1].count(" \u2212 ") >= 3  # a long entry: one maths part per term, signs between
