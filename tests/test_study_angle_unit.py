"""Study files with ``angle_unit = "deg"``: every angle of the study read in degrees, the same study as
its radian twin."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from kinedyn.cli import main
from kinedyn.io.study import study_from_toml

# The same study twice: every angle in radians, and in degrees with angle_unit = "deg" (the inline robot's
# limits, offset, alpha, velocity limit and tool rpy, the fk sweep, joint end points, via points, vmax and
# amax, a circle's start angle and sweep).
RADIANS = '''title = "twin"
dt = 0.02
[robot]
name = "arm"
[[robot.link]]
alpha = 0.0
a = 0.0
d = 1.0
limits = [-2.9670597283903604, 2.9670597283903604]
velocity_limit = 3.141592653589793
mass = 0.5
com = [0.0, 0.0, -0.5]
inertia = "isotropic"
[[robot.link]]
alpha = 1.5707963267948966
a = 0.0
d = 0.0
offset = 1.5707963267948966
limits = [-3.141592653589793, 0.5235987755982988]
mass = 0.5
com = [0.4, 0.0, 0.0]
inertia = "isotropic"
[[robot.link]]
alpha = 0.0
a = 0.8
d = 0.0
mass = 0.3
com = [0.3, 0.0, 0.0]
inertia = "rod"
[robot.tool]
xyz = [0.6, 0.0, 0.0]
rpy = [0.0, 0.17453292519943295, 0.0]
[fk]
sweep_to = [0.7853981633974483, -0.5235987755982988, 1.0471975511965976]
duration = 1.0
[ik]
points = [[0.8, 0.3, 1.2]]
[ik.circle]
center = [0.7, 0.0, 1.2]
radius = 0.2
duration = 2.0
[[motion]]
name = "joint"
from_q = [0.0, -1.0471975511965976, 1.5707963267948966]
to_q = [0.7853981633974483, -0.7853981633974483, 1.0471975511965976]
profile = "trapezoidal"
vmax = [1.0471975511965976, 1.0471975511965976, 1.0471975511965976]
amax = [3.490658503988659, 3.490658503988659, 3.490658503988659]
[[motion]]
name = "via"
kind = "via"
points_q = [[0.0, -1.0471975511965976, 1.5707963267948966],
            [0.2617993877991494, -0.8726646259971648, 1.3962634015954636],
            [0.5235987755982988, -0.6981317007977318, 1.2217304763960306]]
durations = [0.6, 0.6]
[[motion]]
name = "arc"
kind = "circle"
center = [0.7, 0.0, 1.2]
radius = 0.15
normal = [0.0, 0.0, 1.0]
start_angle = 0.5235987755982988
sweep = 1.5707963267948966
duration = 1.5
[output]
formats = ["json"]
'''

DEGREES = '''title = "twin"
angle_unit = "deg"
dt = 0.02
[robot]
name = "arm"
[[robot.link]]
alpha = 0.0
a = 0.0
d = 1.0
limits = [-170, 170]
velocity_limit = 180
mass = 0.5
com = [0.0, 0.0, -0.5]
inertia = "isotropic"
[[robot.link]]
alpha = 90
a = 0.0
d = 0.0
offset = 90
limits = [-180, 30]
mass = 0.5
com = [0.4, 0.0, 0.0]
inertia = "isotropic"
[[robot.link]]
alpha = 0.0
a = 0.8
d = 0.0
mass = 0.3
com = [0.3, 0.0, 0.0]
inertia = "rod"
[robot.tool]
xyz = [0.6, 0.0, 0.0]
rpy = [0.0, 10, 0.0]
[fk]
sweep_to = [45, -30, 60]
duration = 1.0
[ik]
points = [[0.8, 0.3, 1.2]]
[ik.circle]
center = [0.7, 0.0, 1.2]
radius = 0.2
duration = 2.0
[[motion]]
name = "joint"
from_q = [0.0, -60, 90]
to_q = [45, -45, 60]
profile = "trapezoidal"
vmax = [60, 60, 60]
amax = [200, 200, 200]
[[motion]]
name = "via"
kind = "via"
points_q = [[0.0, -60, 90], [15, -50, 80], [30, -40, 70]]
durations = [0.6, 0.6]
[[motion]]
name = "arc"
kind = "circle"
center = [0.7, 0.0, 1.2]
radius = 0.15
normal = [0.0, 0.0, 1.0]
start_angle = 30
sweep = 90
duration = 1.5
[output]
formats = ["json"]
'''


def _close(a, b, path=""):
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            if k != "source":
                _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{path}[{k}]")
    elif isinstance(a, float):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-12), path
    elif isinstance(a, str) and ".unreached" in path and a != b:
        # why a branch is not reached is said in the study's unit: the degree twin's angles in degrees
        assert _NUMBER.sub("#", a).replace(" rad", " deg") == _NUMBER.sub("#", b), path
        for x, y in zip(map(float, _NUMBER.findall(a)), map(float, _NUMBER.findall(b)), strict=True):
            assert y == pytest.approx(x, rel=1e-5) or y == pytest.approx(math.degrees(x), rel=1e-5), path
    else:
        assert a == b, path


_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def test_the_twins_read_to_the_same_study():
    rad, deg = study_from_toml(RADIANS), study_from_toml(DEGREES)
    assert rad.robot == deg.robot
    assert deg.sweep_to == pytest.approx(rad.sweep_to, abs=1e-15)
    for a, b in zip(rad.motions, deg.motions, strict=True):
        for key in ("start_q", "end_q", "vmax", "amax", "points_q", "start_angle", "sweep"):
            x, y = getattr(a, key, None), getattr(b, key, None)
            assert (x is None) == (y is None), key
            if x is not None:
                np.testing.assert_allclose(np.array(y, dtype=float), np.array(x, dtype=float), rtol=0, atol=1e-15)
    assert deg.motions[2].sweep == pytest.approx(math.pi / 2, abs=1e-15)


def test_a_degree_study_gives_the_results_of_its_radian_twin(capsys, tmp_path):
    from test_cli_units import _compare_text

    from kinedyn.cli.cmd_analyze import render_summary
    from kinedyn.io.study import load_study
    from kinedyn.report.compute import compute_study

    results, summaries = [], []
    for name, text in (("rad", RADIANS), ("deg", DEGREES)):
        folder = tmp_path / name
        folder.mkdir()
        (folder / "study.toml").write_text(text)
        assert main(["analyze", str(folder / "study.toml"), "-o", str(folder / "out")]) == 0, capsys.readouterr().err
        results.append(json.loads((folder / "out" / "data" / "results.json").read_text()))
        summaries.append(capsys.readouterr().out.replace(str(tmp_path / name), "FOLDER"))
    assert results[0]["motions"] and results[0]["ik"]
    _close(*results)
    # the summary prints each study in its own unit: the same numbers, the angles and rates converted
    assert "points (deg)" in summaries[1] and "(deg/s, deg/s^2, N m)" in summaries[1]
    assert _compare_text(*summaries) >= 10
    # --rad prints the degree study as its radian twin (the file is still read in degrees)
    folder = tmp_path / "deg"
    study = load_study(folder / "study.toml")
    text = render_summary(study, compute_study(study), folder / "out", deg=False) + "\n"
    assert text.replace(str(folder), "FOLDER") == summaries[0]


def test_prismatic_joints_stay_in_metres_and_a_robot_keeps_its_own_unit():
    robot = '''[robot]
[[robot.link]]
alpha = 0.0
a = 0.0
d = 1.0
[[robot.link]]
alpha = -90
a = 0.0
d = 0.0
joint = "prismatic"
[[robot.link]]
alpha = 90
a = 0.2
d = 0.0
'''
    motion = ('[[motion]]\nname = "m"\nfrom_q = [30, 0.2, 45]\nto_q = [60, 0.4, 90]\nvmax = [90, 0.5, 90]\n'
              '[fk]\nsweep_to = [90, 0.1, 0]\n')
    s = study_from_toml('angle_unit = "deg"\n' + motion + robot)
    m = s.motions[0]
    assert m.start_q == pytest.approx((math.radians(30), 0.2, math.radians(45)), abs=1e-15)
    assert m.vmax == pytest.approx((math.pi / 2, 0.5, math.pi / 2), abs=1e-15)
    assert s.sweep_to == pytest.approx((math.pi / 2, 0.1, 0.0), abs=1e-15)
    assert s.robot.links[1].alpha == pytest.approx(-math.pi / 2, abs=1e-15)
    # the inline robot may say its own unit: here radians inside a degree study
    s = study_from_toml('angle_unit = "deg"\n' + motion + robot.replace("[robot]\n", '[robot]\nangle_unit = "rad"\n')
                        .replace("-90", "-1.5707963267948966").replace("= 90", "= 1.5707963267948966"))
    assert s.robot.links[1].alpha == pytest.approx(-math.pi / 2, abs=1e-15)
    assert s.motions[0].start_q[0] == pytest.approx(math.radians(30), abs=1e-15)


def test_a_study_without_angle_unit_reads_its_angles_in_its_robot_files_unit(tmp_path):
    """A study that names a robot file in degrees and says no unit of its own is read in degrees (its
    from_q = [0, 30, -60, 0] are the degrees the user sees everywhere else); an explicit angle_unit wins,
    and a study of a radian arm (a URDF, a built-in arm, a radian file) stays in radians."""
    from pathlib import Path

    arm = Path(__file__).parent / "data" / "engineer_arm.toml"  # angle_unit = "deg"
    motion = '[[motion]]\nname = "m"\nfrom_q = [0, 30, -60, 0]\nto_q = [10, 45, -30, 5]\nduration = 1.0\n'
    rad = [0.0, math.radians(30), math.radians(-60), 0.0]
    s = study_from_toml(f'robot = "{arm}"\n' + motion, folder=tmp_path)
    assert s.angle_unit == "deg" and s.motions[0].start_q == pytest.approx(rad, abs=1e-15)
    s = study_from_toml(f'angle_unit = "deg"\nrobot = "{arm}"\n' + motion, folder=tmp_path)
    assert s.motions[0].start_q == pytest.approx(rad, abs=1e-15)
    s = study_from_toml(f'angle_unit = "rad"\nrobot = "{arm}"\n' + motion.replace("30", "0.5"), folder=tmp_path)
    assert s.angle_unit == "rad" and s.motions[0].start_q[1] == 0.5
    s = study_from_toml('robot = "puma560"\n' + motion.replace("[0, 30, -60, 0]", "[0, 0.5, -1, 0, 0, 0]")
                        .replace("[10, 45, -30, 5]", "[0, 0.6, -1, 0, 0, 0]"), folder=tmp_path)
    assert s.angle_unit == "rad" and s.motions[0].start_q[1] == 0.5


@pytest.mark.parametrize("value, words", [('"degrees"', ['angle_unit must be one of "rad", "deg"', '"degrees"',
                                                         'did you mean "deg"']),
                                          ("1", ["angle_unit must be one of", "got 1"])])
def test_a_bad_angle_unit_is_one_line_naming_the_key(value, words):
    from kinedyn.io.config import ConfigError

    with pytest.raises(ConfigError) as info:
        study_from_toml(f"angle_unit = {value}\n", source="s.toml")
    for w in words:
        assert w in str(info.value)
    assert str(info.value).startswith("s.toml: ")
