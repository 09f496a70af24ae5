"""kinedyn check-derivation: right equations pass; each injected error is caught and located; the
original report's entries are flagged exactly where they are wrong; malformed files are one line."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_run import cli

from kinedyn.symbolic.check import DerivationFileError, check_derivation

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "derivation.toml"
HEAD = 'symbols = ["L1", "L2", "L3", "m1", "m2", "m3", "g"]\n'


def write(tmp_path, body, head=HEAD, name="d.toml"):
    path = tmp_path / name
    path.write_text(head + body)
    return path


def test_the_shipped_right_derivation_passes(capsys):
    code, out, err = cli(capsys, "check-derivation", EXAMPLE)
    assert code == 0, out + err
    assert out.count("   correct\n") == 13 and "wrong" not in out and "13 of 13 entries correct" in out
    assert "M positive definite: ok" in out and "G the gradient of a potential: ok" in out


def test_the_original_reports_entries_are_flagged_exactly(capsys):
    code, out, err = cli(capsys, "check-derivation", "--report")
    assert code == 1, err
    status = {line.split()[0]: line.split()[1] for line in out.splitlines() if line.startswith("  ") and
              line.split()[0].startswith(("M[", "V[", "G["))}
    wrong = {k for k, v in status.items() if v == "wrong:"}
    assert wrong == {"M[1,1]", "M[2,2]", "M[2,3]", "M[3,2]", "V[1]", "V[2]", "V[3]", "G[2]"}
    assert {k for k, v in status.items() if v == "correct"} == {
        "M[1,2]", "M[1,3]", "M[2,1]", "M[3,1]", "M[3,3]", "G[1]", "G[3]"}
    assert "M[3,2]   wrong: missing m3*L2*L3*c3/2" in out
    assert "units: term m3*L2*s2**2 has units kg m, expected kg m^2" in out  # M11
    assert "units: term -m3*L2*L3*s3*qd3 has units kg m^2 s^-1, expected kg m^2 s^-2" in out  # V2
    assert "G[2]     wrong: m2*L2*g*s2/2 should be -m2*L2*g*s2/2" in out
    assert "M symmetric: FAILS: M[2,3] - M[3,2] = " in out
    assert "M positive definite: FAILS" in out


@pytest.mark.parametrize("entry, text, expect", [
    ("[G]\n", '"3" = "m3*g*L3*s23/2"', "-m3*L3*g*s23/2"),  # wrong sign
    ("[M]\n", '"2,3" = "m3*L3^2/3"', "missing m3*L2*L3*c3/2"),  # missing term
    ("[M]\n", '"3,3" = "m3*L3^2/4"', "m3*L3**2/4 should be m3*L3**2/3"),  # wrong factor
    ("[G]\n", '"2" = "-m3*g*L3*s23/2"', "wrong"),  # swapped index (G3 given as G2)
    ("[V]\n", '"3" = "m3*L2*L3*s3*qd2^2/2 - m3*L3^2*s23*c23*qd1^2/4 - m3*L2*L3*s2*c23*qd1^2/2"', "correct"),
])
def test_injected_errors_are_caught_and_located(tmp_path, entry, text, expect):
    res = check_derivation(write(tmp_path, entry + text + "\n"))
    (e,) = res.entries
    if expect == "correct":
        assert e.correct and res.ok
        return
    assert not e.correct and not res.ok
    assert expect == "wrong" or any(expect in note for note in e.notes), e.notes
    s = e.state
    assert abs(s["yours"] - s["right"] - s["difference"]) < 1e-9 and abs(s["difference"]) > 1e-6


def test_wrong_units_are_found_even_when_the_value_is_right_at_no_state(tmp_path):
    res = check_derivation(write(tmp_path, '[M]\n"3,3" = "m3*L3^2/3 + m3*L3*c3"\n'))
    (e,) = res.entries
    assert not e.correct and e.units == ["term m3*L3*c3 has units kg m, expected kg m^2"]


def test_dh_angles_take_the_offset(tmp_path):
    # joint 2 has offset pi/2: in DH angles, s2 means cos(q2) and the gravity torque reads with c2
    body = '[G]\n"2" = "m2*g*L2*c2/2 + m3*g*(L2*c2 + L3*c23/2)"\n'
    assert check_derivation(write(tmp_path, body, HEAD + 'angles = "dh"\n')).ok
    assert not check_derivation(write(tmp_path, body)).ok


def test_numbers_only_skip_units_with_a_note(tmp_path):
    res = check_derivation(write(tmp_path, '[M]\n"3,3" = "0.15"\n', head='symbols = []\n'))
    assert res.ok and not res.units_checked and "units not checked" in res.units_note


def test_symbols_default_to_the_names_used(tmp_path):
    res = check_derivation(write(tmp_path, '[M]\n"3,3" = "m3*L3^2/3"\n', head=""))
    assert res.ok and res.symbols == ["m3", "L3"]


def test_the_skew_check_with_a_full_c(tmp_path):
    from kinedyn import rrr
    from kinedyn.symbolic import lagrange
    from kinedyn.symbolic.printing import expr_str

    sd = lagrange(rrr(), "default")
    lines = [f'"{i + 1},{j + 1}" = "{expr_str(sd.M[i, j], {"m": 1})}"' for i in range(3) for j in range(3)]
    lines += ["[C]"] + [f'"{i + 1},{j + 1}" = "{expr_str(sd.C[i, j], {"m": 1})}"' for i in range(3) for j in range(3)]
    res = check_derivation(write(tmp_path, "[M]\n" + "\n".join(lines) + "\n"))
    assert res.ok, [(e.label, e.notes) for e in res.entries if not e.correct]
    assert any(s.name == "dM/dt - 2C skew-symmetric" and s.ok for s in res.structure)


@pytest.mark.parametrize("body, fragment", [
    ('[M]\n"2,3" = "m3*L4^2"\n', "[M] '2,3': unknown symbol 'L4'"),
    ('[M]\n"2,3" = "m3*(L3"\n', "[M] '2,3': cannot read"),
    ('[M]\n"4,1" = "0"\n', "[M] '4,1': index out of range 1..3"),
    ('[G]\n"1,1" = "0"\n', "[G] '1,1': the key must be a joint number"),
    ('[Q]\n"1" = "0"\n', "unknown key 'Q'"),
    ('[M]\n"1,1" = "__import__(0)"\n', "[M] '1,1': character"),
    ('[M]\n"1,1" = "s4"\n', "s4: joint 4 out of range"),
    ('M = 3\n', "M must be a table"),
    ('[M\n', "not valid TOML"),
    ('angles = "deg"\n[M]\n"1,1" = "0"\n', "angles must be"),
    ('robot = "nope.toml"\n[M]\n"1,1" = "0"\n', "robot 'nope.toml'"),
])
def test_malformed_files_give_one_line_and_exit_2(capsys, tmp_path, body, fragment):
    path = write(tmp_path, body)
    code, out, err = cli(capsys, "check-derivation", path)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith(f"kinedyn: error: {path}"), err
    assert fragment in err, err
    with pytest.raises(DerivationFileError):
        check_derivation(path)


def test_file_or_report_is_required(capsys):
    code, out, err = cli(capsys, "check-derivation")
    assert code == 2 and "give a derivation FILE or --report" in err


def test_decimals_as_printed_by_equations_are_correct_to_rounding(tmp_path):
    # `kinedyn equations` prints the report's arm with 6 significant digits: M11 = 0.0791667 + ...
    body = '[M]\n"1,1" = "0.0791667 + 0.5625*s2^2 + 0.45*s2*s23 + 0.1125*s23^2"\n"3,3" = "0.15"\n'
    body += '"2,2" = "0.7501 + 0.45*c3"\n'
    res = check_derivation(write(tmp_path, body, head=""))
    ok = {e.label: e.correct for e in res.entries}
    assert ok == {"M[1,1]": True, "M[2,2]": False, "M[3,3]": True}
    assert res.entries[0].rounding > 0 and res.entries[2].rounding == 0


RP_ARM = """name = "RP arm"
[[link]]
alpha = 0.0
a = 0.0
d = 0.5
mass = 2.0
com = [0.0, 0.0, -0.25]
inertia = "rod"
[[link]]
alpha = 1.5707963267948966
a = 0.0
d = 0.0
joint = "prismatic"
mass = 1.0
com = [0.0, 0.0, 0.2]
inertia = "isotropic"
viscous = 0.5
"""


def test_tau_of_a_prismatic_arm_with_friction(tmp_path):
    (tmp_path / "arm.toml").write_text(RP_ARM)
    body = ('[tau]\n"1" = "m2*(L2^2/3 + L2*q2 + q2^2)*qdd1 + m2*(L2 + 2*q2)*qd1*qd2"\n'
            '"2" = "m2*qdd2 + 0.5*qd2 - m2*(q2 + L2/2)*qd1^2"\n')
    res = check_derivation(write(tmp_path, body, head='robot = "arm.toml"\n'))
    assert res.ok and res.symbols == ["m2", "L2"], [(e.label, e.notes, e.units) for e in res.entries]
    body = body.replace("L2^2/3", "L2^2/4").replace("m2*qdd2", "m2*L2*qdd2")
    res = check_derivation(write(tmp_path, body, head='robot = "arm.toml"\n'))
    t1, t2 = res.entries
    assert "m2*L2**2*qdd1/4 should be m2*L2**2*qdd1/3" in t1.notes
    assert not t2.correct and sorted(t2.notes) == ["extra m2*L2*qdd2", "missing m2*qdd2"]


def _signed_terms(text: str) -> set:
    """The terms of a printed sum ("a + b - c") with their signs: {"a", "b", "-c"}."""
    import re

    parts = re.split(r" ([+-]) ", text)
    out = {parts[0]}
    for sign, term in zip(parts[1::2], parts[2::2], strict=True):
        out.add(term if sign == "+" else "-" + term)
    return out


def test_the_verdict_names_terms_as_the_two_columns_print_them():
    """Where the report's entry and the right one are printed in the same form, every "missing" term of
    the verdict is a term of the right column, every "extra" one a term of the report's, and every
    "X should be Y" has X in the report's column and Y in the right one (V1 used to list
    m3*L2*L3*s3*qd1*qd2, a term of the difference that neither column shows)."""
    from kinedyn.symbolic.check import report_derivation_path, report_entries

    rows = [r for r in report_entries(check_derivation(report_derivation_path())) if r[3] != "correct"]
    assert [r[0] for r in rows] == ["M[1,1]", "M[2,2]", "M[2,3]", "M[3,2]", "V[1]", "V[2]", "V[3]", "G[2]"]
    checked = 0
    for entry, yours, right, verdict in rows:
        Y, R = _signed_terms(yours), _signed_terms(right)
        for note in verdict.split("; "):
            if note.startswith("term "):
                continue  # a units note
            if note.startswith("missing "):
                assert note.removeprefix("missing ") in R, (entry, note)
            elif note.startswith("extra "):
                assert note.removeprefix("extra ") in Y, (entry, note)
            else:
                x, y = note.split(" should be ")
                assert x in Y and y in R, (entry, note)
            checked += 1
    assert checked >= 20
