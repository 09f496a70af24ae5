"""Every command takes numbers in the same forms and says a wrong count of them in the same words."""

from __future__ import annotations

import re

import pytest

from kinedyn.cli import main

ARM = "'RRR arm of the report (waist, shoulder, elbow)'"
JOINTS = f"values (one per joint of {ARM})"
XYZ = "values (X Y Z)"

# (argv, the option named, the count it needs, what the values are, the count given)
WRONG_COUNTS = [
    (["fk", "0.3", "-0.7"], "Q", "3", JOINTS, 2),
    (["fk", "0.3", "-0.7", "1", "2"], "Q", "3", JOINTS, 4),
    (["ik", "1.3", "1.3", "1.3", "--q0", "0", "0"], "--q0", "3", JOINTS, 2),
    (["ik", "1.3", "1.3", "1.3", "--rpy", "0", "0"], "--rpy", "3", "values (ROLL PITCH YAW)", 2),
    (["dynamics", "--q", "0", "0"], "--q", "3", JOINTS, 2),
    (["dynamics", "--q", "0", "0", "0", "--qd", "1"], "--qd", "3", JOINTS, 1),
    (["dynamics", "--q", "0", "0", "0", "--f-tip", "1", "2", "3"], "--f-tip", "6", "values (FX FY FZ MX MY MZ)", 3),
    (["simulate", "--q0", "0", "0", "--duration", "0.1"], "--q0", "3", JOINTS, 2),
    (["simulate", "--q0", "0", "0", "0", "--controller", "pd", "--target", "0", "0", "0", "--kp", "1", "2",
      "--duration", "0.1"], "--kp", "1 or 3", "values (one for every joint, or one per joint)", 2),
    (["size", "--dwell", "1", "2"], "--dwell", "1", "value (one for every motion, or one per motion)", 2),
]
for cmd in ("traj", "torques"):  # the motion options are the same for both
    WRONG_COUNTS += [
        ([cmd, "--from", "-1e-1", "1.3", "--to", "2", "2.5", "2.5"], "--from", "3", XYZ, 2),
        ([cmd, "--from", "1.3", "1.3", "1.3", "--to", "2", "2.5"], "--to", "3", XYZ, 2),
        ([cmd, "--from-q", "0", "0", "--to-q", "1", "1", "1"], "--from-q", "3", JOINTS, 2),
        ([cmd, "--from-q", "0", "0", "0", "--to-q", "1", "1", "1", "--via-q", "0.5", "0.5"],
         "--via-q of via point 1", "3", JOINTS, 2),
        ([cmd, "--via", "1.6", "1.9", "--from", "1.3", "1.3", "1.3", "--to", "2", "2.5", "2.5"], "--via", "3", XYZ, 2),
        ([cmd, "--via", "1.6", "1.9", "2.2", "--durations", "0.5"], "--durations", "2", "values (one per segment)", 1),
        ([cmd, "--line", "1", "2", "3"], "--line", "6", "values (X0 Y0 Z0 X1 Y1 Z1; or none, with --from and --to)", 3),
        ([cmd, "--circle", "--center", "1.5", "1.5", "--radius", "0.5"], "--center", "3", XYZ, 2),
        ([cmd, "--circle", "--center", "1.5", "1.5", "2", "--radius", "0.5", "--normal", "0", "1"], "--normal", "3",
         XYZ, 2),
        ([cmd, "--vmax", "1", "2"], "--vmax", "1 or 3", "values (one for every joint, or one per joint)", 2),
    ]


@pytest.mark.parametrize("argv, name, need, what, got", WRONG_COUNTS, ids=lambda v: " ".join(v) if isinstance(v, list)
                         else None)
def test_a_wrong_count_is_one_line_in_one_form(capsys, argv, name, need, what, got):
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err == f"kinedyn: error: {name} needs {need} {what}, got {got}\n"
    assert re.fullmatch(r"kinedyn: error: \S.* needs [0-9]+( or [0-9]+)? values? \(.*\), got [0-9]+\n", err)


NEGATIVE = ["-1e-1", "-.1", "-0.1", "-1E-1", "-1.0e-1"]


@pytest.mark.parametrize("form", NEGATIVE)
@pytest.mark.parametrize("argv", [
    ["fk", "{x}", "0.2", "0.3"],
    ["ik", "{x}", "1.3", "1.3"],
    ["ik", "1.3", "1.3", "1.3", "--q0", "{x}", "0", "0"],
    ["dynamics", "--q", "{x}", "0", "0", "--qd", "{x}", "0", "0"],
    ["traj", "--from", "1.3", "{x}", "1.3", "--to", "2", "2.5", "2.5"],
    ["torques", "--from", "1.3", "{x}", "1.3", "--to", "2", "2.5", "2.5"],
    ["traj", "--from-q", "{x}", "0", "0", "--to-q", "1", "1", "1"],
    ["torques", "--from-q", "{x}", "0", "0", "--to-q", "1", "1", "1"],
    ["traj", "--line", "1.3", "{x}", "1.3", "2", "2.5", "2.5"],
    ["simulate", "--q0", "{x}", "0", "0", "--duration", "0.05"],
], ids=lambda v: " ".join(v[:2]))
def test_negative_numbers_in_every_form_are_numbers_everywhere(capsys, argv, form):
    """``-1e-1`` is a number wherever a number goes (argparse alone would take it for an option)."""
    code = main([a.replace("{x}", form) for a in argv])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert out and "error" not in err
