"""The starter files a pip user gets from the command line: ``kinedyn init --preset desktop4`` (the 4-axis arm
written in degrees that the --help examples use) and ``kinedyn check-derivation --write`` (the report's
derivation, to correct)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from cli_run import cli, ok

import kinedyn as kd

DATA = Path(__file__).resolve().parent / "data"


def test_init_desktop4_writes_the_4_axis_arm_in_degrees(capsys, tmp_path):
    path = tmp_path / "arm_deg.toml"
    out = ok(capsys, "init", "--preset", "desktop4", path)
    assert out.startswith(f"wrote {path}: a 4-axis desktop arm (waist, shoulder, elbow, wrist pitch) written in "
                          "degrees")
    text = path.read_text()
    assert 'angle_unit = "deg"' in text and text.startswith("# Written by `kinedyn init --preset desktop4 FILE`")
    arm, ref = kd.load_robot(path), kd.load_robot(DATA / "engineer_arm.toml")   # the arm the tests know
    q = np.random.default_rng(3).uniform(-3, 3, (20, 4))
    np.testing.assert_allclose(kd.fk(arm, q), kd.fk(ref, q), atol=1e-15)
    np.testing.assert_allclose(kd.rnea(arm, q, q, q), kd.rnea(ref, q, q, q), atol=1e-12)
    # a pitch arm: ik --pitch in its degrees, the tool pointing down
    out = ok(capsys, "ik", 0.35, 0.1, 0.05, "--pitch", -90, "--robot", path)
    assert "4 valid solutions (closed form" in out and "(deg)" in out
    code, _, err = cli(capsys, "init", "--preset", "desktop4", path)   # as any init: not over a file
    assert code == 2 and "exists; use --force" in err


def test_check_derivation_write_gives_the_report_s_derivation_to_correct(capsys, tmp_path):
    path = tmp_path / "mine.toml"
    out = ok(capsys, "check-derivation", "--write", path)
    assert out == (f"wrote {path}: the original report's derivation (with its errors); correct it, then "
                   f"`kinedyn check-derivation {path}`\n")
    code, mine, err = cli(capsys, "check-derivation", path)
    assert code == 1 and err.strip().endswith("has errors: 8 of 15 entries wrong, 3 structure checks failed")
    code, report, _ = cli(capsys, "check-derivation", "--report")
    assert code == 1 and mine.replace(str(path), "the original report's derivation", 1) == report
    # the right entry in place of the report's M11 makes it correct
    text = path.read_text()
    right = "m1*L1^2/12 + m2*L2^2/12 + m2*L2^2*s2^2/4 + m3*L3^2/12 + m3*(L2*s2 + L3*s23/2)^2"
    wrong = next(line for line in text.splitlines() if line.startswith('"1,1" = '))
    path.write_text(text.replace(wrong, f'"1,1" = "{right}"'))
    code, out, err = cli(capsys, "check-derivation", path)
    assert code == 1 and "7 of 15 entries wrong" in err


def test_check_derivation_write_goes_alone(capsys, tmp_path):
    path = tmp_path / "mine.toml"
    for argv in (["--write", path, "--report"], ["--write", path, path], ["--force", "--report"]):
        code, out, err = cli(capsys, "check-derivation", *argv)
        assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, (argv, err)
    assert not path.exists()
    ok(capsys, "check-derivation", "--write", path)
    code, _, err = cli(capsys, "check-derivation", "--write", path)
    assert code == 2 and "exists; use --force" in err
    ok(capsys, "check-derivation", "--write", path, "--force")
