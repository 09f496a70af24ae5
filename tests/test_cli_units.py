"""Degrees at the command line and the one CSV column scheme.

``--deg`` on every command that takes or prints angles: the same motion or state asked in radians and in
degrees gives the same JSON (always SI) and the same text, every printed number either equal (lengths,
torques, times) or the radian one converted (angles, deg/s, deg/s^2); prismatic joints stay in m.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.io.columns import motion_columns


def run(capsys, argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert code == 0, err
    return out


def rad(*degrees):
    return [repr(math.radians(d)) for d in degrees]


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    """A waist, a vertical slide and an elbow (revolute, prismatic, revolute) with masses."""
    ine = kd.Inertial.from_spec(1.0, [0.1, 0, 0], "isotropic")
    robot = kd.Robot([kd.Link(d=0.5, inertial=ine, limits=(-2.0, 2.0)),
                      kd.Link(alpha=-math.pi / 2, joint="prismatic", theta=0.3, limits=(0.1, 0.6), inertial=ine),
                      kd.Link(alpha=math.pi / 2, a=0.2, inertial=ine)],
                     tool=kd.Frame.from_dh(0.0, 0.3, 0.0, 0.0), name="RPR")
    path = tmp_path_factory.mktemp("units") / "rpr.toml"
    kd.save_robot(robot, path)
    return str(path)


# (name, argv in radians, argv in degrees without --deg); "{mixed}" is the RPR arm's file
CASES = [
    ("fk", ["fk", *rad(10, 20, 30)], ["fk", "10", "20", "30"]),
    ("fk mixed", ["fk", "--robot", "{mixed}", *rad(10), "0.25", *rad(-40)],
     ["fk", "--robot", "{mixed}", "10", "0.25", "-40"]),
    ("ik", ["ik", "1.3", "1.3", "1.3"], ["ik", "1.3", "1.3", "1.3"]),
    ("ik pose", ["ik", "0.5", "0.1", "0.3", "--robot", "puma560", "--rpy", *rad(30, 140, -20)],
     ["ik", "0.5", "0.1", "0.3", "--robot", "puma560", "--rpy", "30", "140", "-20"]),
    ("traj", ["traj", "--from-q", *rad(0, -10, 20), "--to-q", *rad(30, -20, 45), "--profile", "trapezoidal",
              "--vmax", *rad(60), "--amax", *rad(200)],
     ["traj", "--from-q", "0", "-10", "20", "--to-q", "30", "-20", "45", "--profile", "trapezoidal",
      "--vmax", "60", "--amax", "200"]),
    ("traj mixed", ["traj", "--robot", "{mixed}", "--from-q", *rad(0), "0.2", *rad(20), "--to-q", *rad(30), "0.4",
                    *rad(45), "--profile", "quintic", "--duration", "2"],
     ["traj", "--robot", "{mixed}", "--from-q", "0", "0.2", "20", "--to-q", "30", "0.4", "45", "--profile",
      "quintic", "--duration", "2"]),
    ("traj circle", ["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "1", "--start-angle",
                     *rad(30), "--sweep", *rad(90), "--duration", "2"],
     ["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "1", "--start-angle", "30", "--sweep", "90",
      "--duration", "2"]),
    ("traj pose line", ["traj", "--robot", "ur5e", "--line", "0.4", "0.2", "0.4", "0.4", "-0.1", "0.4", "--rpy",
                        *rad(180, 0, 0), "--to-rpy", *rad(180, 0, 45), "--duration", "2", "--dt", "0.05"],
     ["traj", "--robot", "ur5e", "--line", "0.4", "0.2", "0.4", "0.4", "-0.1", "0.4", "--rpy", "180", "0", "0",
      "--to-rpy", "180", "0", "45", "--duration", "2", "--dt", "0.05"]),
    ("traj via", ["traj", "--from-q", *rad(0, -10, 20), "--via-q", *rad(10, -30, 40), "--to-q", *rad(30, -20, 45)],
     ["traj", "--from-q", "0", "-10", "20", "--via-q", "10", "-30", "40", "--to-q", "30", "-20", "45"]),
    ("dynamics", ["dynamics", "--q", *rad(10, -120, 100), "--qd", *rad(30, 20, -10), "--qdd", *rad(100, 0, 50)],
     ["dynamics", "--q", "10", "-120", "100", "--qd", "30", "20", "-10", "--qdd", "100", "0", "50"]),
    ("dynamics mixed", ["dynamics", "--robot", "{mixed}", "--q", *rad(10), "0.3", *rad(100), "--qd", *rad(30),
                        "0.5", *rad(-10)],
     ["dynamics", "--robot", "{mixed}", "--q", "10", "0.3", "100", "--qd", "30", "0.5", "-10"]),
    ("torques", ["torques", "--from-q", *rad(0, -10, 20), "--to-q", *rad(30, -20, 45), "--vmax", *rad(50)],
     ["torques", "--from-q", "0", "-10", "20", "--to-q", "30", "-20", "45", "--vmax", "50"]),
    ("simulate", ["simulate", "--q0", *rad(10, 20, 30), "--qd0", *rad(5, 0, -5), "--duration", "0.3",
                  "--controller", "pd", "--target", *rad(0, 10, 0)],
     ["simulate", "--q0", "10", "20", "30", "--qd0", "5", "0", "-5", "--duration", "0.3", "--controller", "pd",
      "--target", "0", "10", "0"]),
    ("robot", ["robot", "puma560"], ["robot", "puma560"]),
    ("robot mixed", ["robot", "{mixed}"], ["robot", "{mixed}"]),
]
JSON_FLAG = {"fk": "--json", "ik": "--json", "traj": "--json", "dynamics": "--json", "torques": "--json",
             "simulate": "--json", "robot": "--json"}
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _fill(argv, mixed):
    return [a.format(mixed=mixed) for a in argv]


def _step(token: str) -> float:
    """Half the last printed digit of a number token: the rounding it carries."""
    mant, _, exp = token.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 0.5 * 10.0 ** (-decimals + (int(exp) if exp else 0))


def _plain(text: str) -> str:
    """Angles written as multiples of pi (``pi/2``, ``-pi``, ``5 pi/4``, ``-2 pi``) as numbers; table rules as
    one dash."""
    def value(m):
        return repr((-1 if m.group(1) else 1) * int(m.group(2) or 1) * math.pi / int(m.group(3) or 1))

    text = re.sub(r"(?<![\w.])(-?)(?:(\d+) )?pi(?:/(\d+))?(?![\w])", value, text)
    return re.sub(r"(?<=\s)-{2,}(?=\s|$)", "-", text, flags=re.M)


def _compare_text(rad_text: str, deg_text: str) -> int:
    """Every line the same words (rad -> deg), every number equal or the radian one in degrees; returns how
    many numbers were converted."""
    rad_lines, deg_lines = _plain(rad_text).splitlines(), _plain(deg_text).splitlines()
    assert len(rad_lines) == len(deg_lines)
    converted = 0
    for lr, ld in zip(rad_lines, deg_lines, strict=True):
        words_r = _NUMBER.sub("#", re.sub(r"\brad\b", "deg", lr)).split()
        words_d = _NUMBER.sub("#", ld).split()
        assert words_r == words_d, (lr, ld)
        for tr, td in zip(_NUMBER.findall(lr), _NUMBER.findall(ld), strict=True):
            r, d = float(tr), float(td)
            same = abs(d - r) <= _step(tr) + _step(td)
            conv = abs(d - math.degrees(r)) <= math.degrees(_step(tr)) + _step(td)
            assert same or conv, (tr, td, lr, ld)
            converted += conv and not same
    return converted


def _close(a, b, path="") -> None:
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{path}[{k}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-9), path
    else:
        assert a == b, path


@pytest.mark.parametrize("name, rad_argv, deg_argv", CASES, ids=[c[0] for c in CASES])
def test_deg_round_trips_on_every_command(capsys, mixed, name, rad_argv, deg_argv):
    rad_argv, deg_argv = _fill(rad_argv, mixed), _fill(deg_argv, mixed)
    text_rad = run(capsys, rad_argv)
    text_deg = run(capsys, [*deg_argv, "--deg"])
    assert text_deg != text_rad
    converted = _compare_text(text_rad, text_deg)
    assert converted >= 3, text_deg  # the angles are there, in degrees
    flag = JSON_FLAG[rad_argv[0]]
    _close(json.loads(run(capsys, [*rad_argv, flag])), json.loads(run(capsys, [*deg_argv, "--deg", flag])))


def test_the_table_covers_every_command_with_angles():
    from kinedyn.cli import COMMANDS

    angles = {"fk", "ik", "traj", "dynamics", "torques", "simulate", "robot"}
    assert {c[1][0] for c in CASES} == angles
    for command in angles:  # and each says so in its help
        from kinedyn.cli import build_parser

        sub = build_parser()._subparsers._group_actions[0].choices[command]
        helps = {o: a.help for a in sub._actions for o in a.option_strings}
        assert "--deg" in helps and "degrees" in helps["--deg"], command
        assert "--rad" in helps and "radians" in helps["--rad"], command
    assert set(COMMANDS) >= angles


def test_deg_prismatic_joints_stay_in_metres(capsys, mixed):
    out = run(capsys, ["dynamics", "--robot", mixed, "--q", "90", "0.3", "0", "--qd", "0", "0.5", "0", "--deg"])
    assert "q   = (90, 0.3, 0) deg or m" in out and "q'  = (0, 0.5, 0) deg/s or m/s" in out
    out = run(capsys, ["fk", "--robot", mixed, "90", "0.3", "0", "--deg", "--json"])
    assert json.loads(out)["q"] == pytest.approx([math.pi / 2, 0.3, 0.0], abs=1e-15)
    out = run(capsys, ["robot", mixed, "--deg"])
    row = next(line.split() for line in out.splitlines() if line.split()[:1] == ["2"])
    assert "[0.1, 0.6]" in " ".join(row) and "-90" in row  # the slide's limits in m, its alpha in deg


def test_one_vmax_value_is_per_joint_in_its_unit(capsys, mixed):
    """--vmax 30 --deg on an arm with a slide: 30 deg/s for the revolute joints and 30 m/s for the slide."""
    one = json.loads(run(capsys, ["traj", "--robot", mixed, "--from-q", "0", "0.2", "0", "--to-q", "30", "0.4", "45",
                                  "--vmax", "30", "--deg", "--json"]))
    each = json.loads(run(capsys, ["traj", "--robot", mixed, "--from-q", "0", "0.2", "0", "--to-q", *rad(30), "0.4",
                                   *rad(45), "--vmax", *rad(30), "30", *rad(30), "--json"]))
    _close(one, each)


def test_deg_circle_sweep_defaults_to_a_whole_turn(capsys):
    a = json.loads(run(capsys, ["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "1", "--json"]))
    b = json.loads(run(capsys, ["traj", "--circle", "--center", "1.5", "1.5", "2", "--radius", "1", "--deg",
                                "--json"]))
    _close(a, b)
    np.testing.assert_allclose(a["hand"][0], a["hand"][-1], atol=1e-9)  # closed: a whole turn


# ----------------------------------------------------------------------------------- robot's unit
def test_robot_prints_limits_in_the_files_unit(capsys, tmp_path):
    text = ('name = "deg arm"\nangle_unit = "deg"\n'
            '[[link]]\nalpha = 0\na = 0\nd = 1\nlimits = [-170, 170]\nvelocity_limit = 180\n'
            '[[link]]\nalpha = 90\na = 0\nd = 0\noffset = 90\nlimits = [-90, 45.5]\n'
            '[[link]]\nalpha = 0\na = 3\nd = 0\n[tool]\nxyz = [3, 0, 0]\nrpy = [0, 30, 0]\n')
    deg_file = tmp_path / "deg.toml"
    deg_file.write_text(text)
    robot = kd.load_robot(deg_file)
    assert robot.links[0].limits == pytest.approx((math.radians(-170), math.radians(170)))
    out = run(capsys, ["robot", deg_file])
    assert "angles in deg" in out.splitlines()[0]
    assert "[-170, 170]" in out and "[-90, 45.5]" in out and "q2 + 90" in out
    assert "rpy = (0, 30, 0) deg" in out and "1: 180 deg/s" in out
    # the same arm written in radians prints radians, and degrees with --deg, the same as the degree file
    rad_file = tmp_path / "rad.toml"
    kd.save_robot(robot, rad_file)
    out_rad = run(capsys, ["robot", rad_file])
    assert "angles in rad" in out_rad and "[-2.96706, 2.96706]" in out_rad and "q2 + pi/2" in out_rad
    assert run(capsys, ["robot", rad_file, "--deg"]) == out


# ----------------------------------------------------------------------------------- CSV columns
def _scheme(n, header):
    """Every column name in the one scheme: t, x, y, z, energy, <quantity><joint>, tau<joint>_<part>."""
    pattern = re.compile(r"^(t|x|y|z|energy|(q|qd|qdd|tau|power)[1-9][0-9]*(_[a-z]+)?)$")
    for name in header:
        assert pattern.match(name), name
        m = re.match(r"^[a-z]+([0-9]+)", name)
        if m:
            assert 1 <= int(m.group(1)) <= n, name
        if "_" in name:
            assert name.startswith("tau"), name


def test_every_command_writes_csv_columns_of_one_scheme(capsys, tmp_path):
    traj, tau, sim = tmp_path / "traj.csv", tmp_path / "tau.csv", tmp_path / "sim.csv"
    run(capsys, ["traj", "--dt", "0.1", "--csv", traj])
    run(capsys, ["torques", "--dt", "0.1", "--csv", tau])
    run(capsys, ["simulate", "--q0", "0", "0.5", "0", "--duration", "0.2", "--csv", sim])
    study = tmp_path / "s.toml"
    study.write_text('dt = 0.1\n[sections]\ninclude = ["trajectory", "dynamics"]\n[output]\nformats = ["csv"]\n'
                     '[[motion]]\nname = "m"\nfrom = [1.3, 1.3, 1.3]\nto = [2.0, 2.5, 2.5]\nduration = 1.0\n')
    run(capsys, ["analyze", study, "-o", tmp_path / "out"])
    report = tmp_path / "out" / "data" / "motion1.csv"
    heads = {p.name: p.read_text().splitlines()[0].split(",") for p in (traj, tau, sim, report)}
    for head in heads.values():
        _scheme(3, head)
    n3 = [f"{q}{i}" for q in ("q", "qd", "qdd") for i in (1, 2, 3)]
    assert heads["traj.csv"] == ["t", *n3, "x", "y", "z"]
    assert heads["tau.csv"] == heads["motion1.csv"]  # the report's motion CSV, column for column
    assert heads["tau.csv"][:16] == ["t", *n3, "x", "y", "z", "tau1", "tau2", "tau3"]
    parts = {"tau2_inertial", "tau2_coriolis", "tau2_gravity", "tau2_friction", "tau2_rotor", "power3"}
    assert parts <= set(heads["tau.csv"])
    assert heads["sim.csv"] == ["t", *n3, "x", "y", "z", "tau1", "tau2", "tau3", "power1", "power2", "power3",
                                "energy"]
    # the columns hold what they say: torques' parts add up to tau, power is tau q', the hand is fk
    data = np.loadtxt(tau, delimiter=",", skiprows=1)
    col = {name: data[:, k] for k, name in enumerate(heads["tau.csv"])}
    for i in (1, 2, 3):
        parts = sum(col[f"tau{i}_{p}"] for p in ("inertial", "coriolis", "gravity", "friction", "rotor"))
        np.testing.assert_allclose(parts, col[f"tau{i}"], atol=1e-8)
        np.testing.assert_allclose(col[f"power{i}"], col[f"tau{i}"] * col[f"qd{i}"], atol=1e-8)
    q = np.column_stack([col[f"q{i}"] for i in (1, 2, 3)])
    np.testing.assert_allclose(np.column_stack([col["x"], col["y"], col["z"]]), kd.fk(kd.rrr(), q)[:, :3, 3],
                               atol=1e-8)
    # and a CSV from traj or torques drives simulate's tracking
    run(capsys, ["simulate", "--q0", *map(str, q[0]), "--duration", "0.5", "--controller", "computed-torque",
                 "--track", tau])


def test_motion_columns_orders_parts_and_leaves_out_what_is_absent():
    t = np.zeros(2)
    a = np.zeros((2, 2))
    names, arrays = motion_columns(2, t=t, q=a, tau={"total": a, "gravity": a, "inertial": a, "newpart": a})
    assert names == ["t", "q1", "q2", "tau1", "tau2", "tau1_inertial", "tau2_inertial", "tau1_gravity",
                     "tau2_gravity", "tau1_newpart", "tau2_newpart"]
    assert len(arrays) == 6


# ----------------------------------------------------------------------------------- rpm
def test_size_gives_motor_speeds_in_rpm_beside_rad_per_s(capsys):
    out = run(capsys, ["size", "--catalog", "example"])
    data = json.loads(run(capsys, ["size", "--catalog", "example", "--json"]))
    j2 = data["joints"][1]["best"]
    speed = next(line for line in out.split("Joint 2:")[1].splitlines() if line.strip().startswith("speed"))
    w = j2["peak_speed"]  # rad/s in the JSON, motor side
    assert f"{w:.4g} rad/s ({w * 30 / math.pi:.4g} rpm)" in speed
    assert re.search(r"limit 800 rad/s \(7639 rpm\)", speed)  # the example EX-20S: 800 rad/s
    row = next(line.split() for line in out.splitlines() if line.split()[:1] == ["2"] and "rad/s" in line)
    peak = data["requirements"]["peak_speed"][1]
    assert row[5:7] == [f"{peak:.4g}", f"{peak * 30 / math.pi:.4g}"]
