"""kinedyn size: the report's study, catalogues good and bad, the [sizing] table, exit codes."""

from __future__ import annotations

import json

import pytest
from cli_run import cli

from kinedyn.io.catalog import CatalogError, example_path, read_gearboxes, read_motors

HEADER = "name,rated_torque,peak_torque,rated_speed,no_load_speed,rotor_inertia,mass"


def test_requirements_of_the_report_study(capsys):
    code, out, err = cli(capsys, "size")
    assert code == 0, err
    # joint 2 holds 2.07 N m at the end pose, more than its 1.76 N m RMS over the move (issue 11)
    row = next(line for line in out.splitlines() if line.strip().startswith("2 ") and "N m" in line)
    assert row.split()[1:5] == ["2.617", "1.757", "2.075", "2.075"]
    assert "Feasible gear ratios for the example catalogue" in out
    assert "EX-42M" in out and "illustrative" in out


def test_json_carries_the_same_numbers(capsys):
    code, out, err = cli(capsys, "size", "--json")
    assert code == 0, err
    data = json.loads(out)
    req = data["requirements"]
    assert req["holding_torque"][1] == pytest.approx(2.0747710, rel=1e-6)
    assert req["rms_torque"][1] == pytest.approx(1.7565265, rel=1e-6)
    assert set(data["example_intervals"][1]) == {m.name for m in read_motors(example_path("motors_example.csv"))}


def test_example_catalogue_finds_a_drive_for_every_joint(capsys):
    code, out, err = cli(capsys, "size", "--catalog", "example", "--gearboxes", "example", "--safety", "1.5",
                         "--dwell", "0.5", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["feasible"]
    for j in data["joints"]:
        best = j["best"]
        assert best["feasible"] and best["margin"] >= 1
        assert best["gearbox"] is not None
        # (null in JSON: an unlimited margin, e.g. holding a joint that gravity does not load)
        assert min(best["margins"][k] or float("inf") for k in ("rms", "peak", "holding")) >= 1.5
        lo_hi = j["feasible_ratios"]
        assert any(a <= best["ratio"] * (1 + 1e-9) and best["ratio"] <= b * (1 + 1e-9) for a, b in lo_hi)


def test_text_with_a_catalogue(capsys):
    code, out, err = cli(capsys, "size", "--catalog", "example", "--ratios", "10", "20", "50", "--fastest",
                         "--payload", "0:1:0.25")
    assert code == 0, err
    assert "Joint 2: " in out and "feasible ratios for" in out and "runners-up:" in out
    assert "Fastest with these drives: durations x" in out
    assert "Largest payload" in out
    assert out.rstrip().endswith("Every joint has a drive.")


def test_no_drive_exits_1_and_names_the_limit(tmp_path, capsys):
    cat = tmp_path / "small.csv"
    cat.write_text(HEADER + "\nwee,0.001,0.003,300,400,1e-6,0.05\n")
    code, out, err = cli(capsys, "size", "--catalog", cat, "--ratios", "5", "40")
    assert code == 1, err
    assert "Joint 2: no feasible drive among 1 motors" in out
    line = next(x for x in out.splitlines() if x.strip().startswith("wee:") and "N m" in x)
    assert "at every listed ratio in [5, 40]" in line
    assert out.rstrip().endswith("No drive for joint 1, 2, 3.")


@pytest.mark.parametrize(("text", "fragments"), [
    ("", ["empty file"]),
    ("name,rated_torque,peak_torque,rated_speed,no_load_speed,mass\n", ["missing column 'rotor_inertia'"]),
    (HEADER + "\na,0.1,-0.3,300,400,1e-5,0.3\n", ["row 1 (line 2)", "column peak_torque", "must be > 0"]),
    (HEADER + "\na,0.1,0.3,300,400,1e-5,0.3\nb,0.1,lots,300,400,1e-5,0.3\n",
     ["row 2 (line 3)", "column peak_torque", "not a number: 'lots'"]),
    (HEADER + "\na,0.1,0.3,300,400,1e-5,0.3\na,0.2,0.5,300,400,1e-5,0.3\n",
     ["row 2 (line 3)", "column name", "duplicate name 'a' (first in row 1 (line 2))"]),
    (HEADER + "\na,0.4,0.3,300,400,1e-5,0.3\n", ["row 1 (line 2)", "column peak_torque", "below rated_torque"]),
    (HEADER + "\na,0.1,0.3,300\n", ["row 1 (line 2)", "4 cells"]),
    (HEADER + "\n", ["no rows"]),
])
def test_bad_catalogue_is_one_line_exit_2_and_no_output(tmp_path, capsys, text, fragments):
    cat = tmp_path / "bad.csv"
    cat.write_text(text)
    out_json = tmp_path / "out.json"
    code, out, err = cli(capsys, "size", "--catalog", cat, "--json", out_json)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("kinedyn: error: ") and str(cat) in err
    for f in fragments:
        assert f in err, err
    assert not out_json.exists()
    with pytest.raises(CatalogError):
        read_motors(cat)


def test_bad_gearbox_catalogue(tmp_path, capsys):
    gb = tmp_path / "g.csv"
    gb.write_text("name,ratio,efficiency,max_torque,inertia,mass\ng,10,1.2,5,0,0.1\n")
    code, out, err = cli(capsys, "size", "--catalog", "example", "--gearboxes", gb)
    assert code == 2 and "row 1 (line 2), column efficiency: must be in (0, 1]" in err


def test_unknown_columns_are_kept_and_shown(tmp_path, capsys):
    cat = tmp_path / "c.csv"
    cat.write_text("# a comment line\n" + HEADER + ",price,colour\nbig,5,15,300,400,1e-3,4,99,red\n")
    (m,) = read_motors(cat)
    assert m.extra == (("colour", "red"),) and m.price == 99
    code, out, err = cli(capsys, "size", "--catalog", cat, "--ratios", "10")
    assert code == 0, err
    assert "colour red" in out


def test_examples_ship_and_read():
    assert len(read_motors(example_path("motors_example.csv"))) >= 5
    assert len(read_gearboxes(example_path("gearboxes_example.csv"))) >= 5
    assert "ILLUSTRATIVE" in example_path("motors_example.csv").read_text()


def test_bad_options(capsys):
    for argv, frag in ((["--safety", "0"], "--safety must be from 0.001 to 1000, got 0"),
                       (["--efficiency", "1.5"], "--efficiency"),
                       (["--payload", "2:1:0.5"], "--payload"),
                       (["--dwell", "1", "2"], "--dwell needs 1 value (one for every motion"),
                       (["--ratios", "5", "--gearboxes", "example"], "not both"),
                       (["--inertia-limit", "0"], "--inertia-limit must be from 1e-06")):
        code, out, err = cli(capsys, "size", *argv)
        assert code == 2 and frag in err, (argv, err)


def test_sizing_table_in_a_study(tmp_path, capsys):
    from kinedyn.io.study_template import study_template

    cat = tmp_path / "m.csv"
    cat.write_text(example_path("motors_example.csv").read_text())
    study = tmp_path / "s.toml"
    study.write_text(study_template() + '\n[sizing]\ncatalog = "m.csv"\nratios = [10, 30]\nsafety = 1.2\n'
                     'dwell = 0.5\nobjective = "price"\n')
    code, out, err = cli(capsys, "size", study, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["options"]["safety"] == 1.2 and data["options"]["objective"] == "price"
    assert data["cycle"]["duration"] == pytest.approx(1.5)
    assert all(j["best"]["ratio"] in (10, 30) for j in data["joints"])
    study.write_text(study_template() + '\n[sizing]\ncatalogue = "m.csv"\n')
    code, out, err = cli(capsys, "size", study)
    assert code == 2 and "sizing: unknown key 'catalogue' (did you mean 'catalog'?)" in err
    study.write_text(study_template() + '\n[sizing]\ndwell = [1, 2]\n')
    code, out, err = cli(capsys, "size", study)
    assert code == 2 and "dwell must be a number >= 0 s or a list of 1" in err


def test_report_section_with_a_catalogue(tmp_path):
    from kinedyn.io.study import load_study
    from kinedyn.io.study_template import study_template
    from kinedyn.report.build import build_report

    study = tmp_path / "s.toml"
    text = study_template().replace(
        'include = ["arm", "fk", "ik", "trajectory", "dynamics", "requirements", "sizing", "errata"]',
        'include = ["sizing"]').replace('formats = ["html", "md", "png", "svg", "gif", "csv", "json"]',
                                        'formats = ["md", "png"]')
    catalog = example_path("motors_example.csv").as_posix()
    study.write_text(text + f'\n[sizing]\ncatalog = "{catalog}"\nratios = [20, 50]\ndwell = 0.5\nsafety = 1.2\n')
    out = build_report(load_study(study), tmp_path / "r", animation=False, parallel=False)
    md = (out / "report.md").read_text()
    section = md[md.index("## Motor selection"):]
    assert "hold after report motion (0.5 s)" in section and "safety factor 1.2" in section
    assert "Here joint 2 holds a rest pose with 2.0748 N m, more than the 1.7565 N m RMS" in section
    assert "*Chosen drives and their margins*" in section and "illustrative example catalogues" not in section
    rows = [line for line in section.splitlines() if line.startswith("| ") and " + N = " in line]
    assert len(rows) == 3 and all(" + N = 20 " in r or " + N = 50 " in r for r in rows)
    assert (out / "figures" / "sizing_drives.png").stat().st_size > 30_000  # one panel per joint


def test_report_section_without_a_catalogue_shows_the_example_intervals(tmp_path):
    from dataclasses import replace

    from kinedyn.io.study import default_study
    from kinedyn.report.build import build_report

    study = replace(default_study(), sections=("sizing",), formats=("md", "png"))
    out = build_report(study, tmp_path / "r", animation=False, parallel=False)
    md = (out / "report.md").read_text()
    assert "*Feasible gear ratios per motor and joint*" in md and "| EX-42M |" in md
    assert "[15.37, 526.3]" in md  # EX-42M on joint 2 (docs/sizing.md quotes the same set)
    assert "illustrative example catalogues" in md


# ---------------------------------------------------------------------------- the study's angle unit
DEG_ARM = """name = "deg arm"
angle_unit = "deg"
[[link]]
alpha = 0
a = 0
d = 0.2
mass = 0.4
com = [0, 0, -0.1]
inertia = "rod"
velocity_limit = 180        # deg/s, in this file's unit
effort_limit = 5
[[link]]
alpha = 90
a = 0
d = 0
mass = 0.3
com = [0.125, 0, 0]
inertia = "rod"
[[link]]
alpha = 0
a = 0.25
d = 0
mass = 0.2
com = [0.1, 0, 0]
inertia = "rod"
[tool]
alpha = 0
a = 0.2
d = 0
"""
DEG_STUDY = """title = "deg study"
angle_unit = "deg"
robot = "arm.toml"
[[motion]]
name = "m"
kind = "joint"
from_q = [0, 30, -60]
to_q = [60, 60, -30]
duration = 1.2
"""


@pytest.fixture
def deg_study(tmp_path):
    (tmp_path / "arm.toml").write_text(DEG_ARM)
    (tmp_path / "s.toml").write_text(DEG_STUDY)
    return tmp_path / "s.toml"


def _needs_rows(out):
    head = out.split("What each joint needs", 1)[1].splitlines()[2:5]
    return [line.split() for line in head]


def test_a_degree_study_prints_deg_per_s_and_its_json_stays_si(deg_study, capsys):
    import math

    code, out, err = cli(capsys, "size", deg_study, "--catalog", "example")
    assert code == 0, err
    assert "rad/s" not in out and "deg/s" in out
    code, js, err = cli(capsys, "size", deg_study, "--catalog", "example", "--json")
    data = json.loads(js)
    assert data["angle_unit"] == "rad"
    req = data["requirements"]
    for i, row in enumerate(_needs_rows(out)):
        w, a = req["peak_speed"][i], req["peak_acceleration"][i]
        assert row[0] == str(i + 1)
        # peak speed deg/s, rpm, peak acc deg/s^2, then the units
        assert row[5:8] == [f"{math.degrees(w):.4g}", f"{w * 30 / math.pi:.4g}", f"{math.degrees(a):.4g}"]
        assert row[8:] == ["N", "m,", "deg/s,", "deg/s^2"]
    # joint 1's rated 180 deg/s (the file's unit) and the motor side, each with its rpm
    rated = next(line for line in out.splitlines() if line.strip().startswith("1 ") and "%" in line)
    assert "180 deg/s (30 rpm)" in rated
    assert f"{math.degrees(req['peak_speed'][0]):.4g} deg/s ({req['peak_speed'][0] * 30 / math.pi:.4g} rpm)" in rated
    best = data["joints"][0]["best"]
    speed = next(line for line in out.split("Joint 1:")[1].splitlines() if line.strip().startswith("speed"))
    assert f"{math.degrees(best['peak_speed']):.4g} deg/s ({best['peak_speed'] * 30 / math.pi:.4g} rpm)" in speed
    assert "limit 45837 deg/s (7639 rpm)" in speed  # the example EX-20S: 800 rad/s


def test_rad_and_deg_override_the_study(deg_study, capsys):
    import math

    code, deg_out, err = cli(capsys, "size", deg_study)
    code, rad_out, err = cli(capsys, "size", deg_study, "--rad")
    assert code == 0, err
    assert "deg/s" not in rad_out
    for d, r in zip(_needs_rows(deg_out), _needs_rows(rad_out), strict=True):
        assert float(d[5]) == pytest.approx(math.degrees(float(r[5])), rel=1e-3)
        assert d[6] == r[6]  # rpm either way
        assert r[8:] == ["N", "m,", "rad/s,", "rad/s^2"]
    code, out, err = cli(capsys, "size", "--deg")  # the report's study is in radians
    assert code == 0 and "deg/s" in out and "rad/s" not in out
    code, out, err = cli(capsys, "size", "--deg", "--rad")
    assert code == 2 and "not allowed with" in err


def test_a_prismatic_joints_motor_turns(tmp_path, capsys):
    """A slider's drive on its screw: the ratio is the gearbox's, and the motor's speed in rad/s (rpm) is N times
    2 pi / lead times the joint's peak m/s (a quintic over 0.16 m in 1 s peaks at 15/8 x 0.16 m/s), not m/s;
    without the screw the slider is refused (tests/test_sizing_transmission.py has the rest)."""
    import math
    import re
    from pathlib import Path

    scara = Path(__file__).parent / "data" / "scara_cobra_like.urdf"
    study = tmp_path / "s.toml"
    study.write_text(f'robot = "{scara}"\ndt = 0.01\n\n[[motion]]\nkind = "joint"\nfrom_q = [0.0, 0.5, 0.02, 0.0]\n'
                     'to_q = [1.0, -0.5, 0.18, 1.0]\nduration = 1.0\nprofile = "quintic"\n')
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example")
    assert code == 2 and "joint 3 is prismatic" in err
    code, out, err = cli(capsys, "size", str(study), "--catalog", "example", "--screw", "3:0.02")
    assert code == 0, err
    block = out[out.index("Joint 3:"):out.index("Joint 4:")]
    ratio = float(re.search(r"ratio ([\d.]+) on a screw, lead 20 mm \(314.2 rad/m\)", block).group(1))
    speed = re.search(r"speed +([\d.]+) rad/s \(([\d.]+) rpm\) +limit ([\d.]+) rad/s", block)
    assert speed, block
    assert float(speed.group(1)) == pytest.approx(ratio * 2 * math.pi / 0.02 * 15 / 8 * 0.16, rel=1e-3)
    assert float(speed.group(2)) == pytest.approx(float(speed.group(1)) * 30 / math.pi, rel=1e-3)
    assert " m/s" not in block and block.count("rad/m") == 1  # only the screw's 2 pi / lead; the ratio has none
