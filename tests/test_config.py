"""Robot descriptions in TOML: exact round trips, angle units, defaults and one-line errors."""

from __future__ import annotations

import math
import tomllib
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from robots import random_robot

import kinedyn as kd
from kinedyn import Frame, Inertial, Link, Robot
from kinedyn.io import (
    ConfigError,
    init_template,
    load_robot,
    robot_from_dict,
    robot_from_toml,
    robot_to_dict,
    robot_to_toml,
    save_robot,
)


def roundtrip(robot, tmp_path, name="arm.toml"):
    path = save_robot(robot, tmp_path / name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # published inertias that break the triangle inequality
        return load_robot(path)


def assert_same_robot(a: Robot, b: Robot):
    """Equal, and (independently of Robot.__eq__) bit-identical in every number that matters."""
    assert a == b
    for la, lb in zip(a.links, b.links, strict=True):
        for key in ("alpha", "a", "d", "offset", "theta", "viscous", "coulomb", "motor_inertia",
                    "gear_ratio", "joint", "limits", "name"):
            assert getattr(la, key) == getattr(lb, key), key
        assert (la.inertial is None) == (lb.inertial is None)
        if la.inertial is not None:
            assert la.inertial.model == lb.inertial.model
            assert np.array_equal(la.inertial.inertia, lb.inertial.inertia)
            assert np.array_equal(la.inertial.com, lb.inertial.com)
    assert np.array_equal(a.T_tool, b.T_tool) and np.array_equal(a.T_world_base, b.T_world_base)
    assert a.tool.kind == b.tool.kind and a.base.kind == b.base.kind
    assert np.array_equal(a.gravity, b.gravity) and a.name == b.name and a.convention == b.convention
    q = np.random.default_rng(3).uniform(-3, 3, (5, a.dof))
    assert np.array_equal(kd.fk(a, q), kd.fk(b, q))


# -- the template ---------------------------------------------------------------------------------
def test_init_template_is_the_report_arm():
    robot = robot_from_toml(init_template(), "init.toml")
    assert_same_robot(robot, kd.rrr())
    # The hand at q = 0 is at (0, 0, L1 + L2 + L3) = (0, 0, 7), as in the report.
    assert np.allclose(kd.fk(robot, [0, 0, 0])[:3, 3], [0, 0, 7], atol=1e-12)


def test_init_template_documents_the_optional_keys():
    text = init_template()
    for key in ("viscous", "coulomb", "motor_inertia", "gear_ratio", "theta", "limits", "name",
                "angle_unit", "[base]", "[payload]", "isotropic", "rod", "cylinder", "rpy"):
        assert key in text, key
    # every documented key is accepted: uncomment-style check of a link using all of them
    extra = text.replace('inertia = "isotropic"\n\n# Link 2', 'inertia = "isotropic"\nviscous = 0.1\n'
                         'coulomb = 0.2\nmotor_inertia = 1e-4\ngear_ratio = 50.0\ntheta = 0.0\n'
                         'limits = [-3.0, 3.0]\nname = "waist"\n\n# Link 2', 1)
    robot = robot_from_toml(extra, "x.toml")
    lk = robot.links[0]
    assert (lk.viscous, lk.coulomb, lk.motor_inertia, lk.gear_ratio, lk.limits, lk.name) == (
        0.1, 0.2, 1e-4, 50.0, (-3.0, 3.0), "waist")


# -- exact round trips ----------------------------------------------------------------------------
@pytest.mark.parametrize("make", [
    kd.rrr,
    lambda: kd.rrr(inertia="rod"),
    lambda: kd.rrr(L1=0.7, L2=1.1, L3=0.9, inertia={"cylinder": 0.02}, masses=(1.5, 2.0, 0.3),
                   limits=[(-3, 3), (-2, 2.5), (-np.pi, np.pi)], name="my arm"),
    lambda: kd.rrr(masses=None),
    kd.puma560,
    lambda: kd.planar_2r(0.4, 0.3, masses=(1.0, 0.5)),
])
def test_presets_round_trip_exactly(make, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = make()
    assert_same_robot(roundtrip(robot, tmp_path), robot)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_random_robots_round_trip_exactly(rng, tmp_path, convention):
    for k in range(12):
        robot = random_robot(rng, n=int(rng.integers(1, 8)), convention=convention,
                             prismatic=None, inertia=bool(k % 3), tool=bool(k % 2), base=k % 4 == 0)
        assert_same_robot(roundtrip(robot, tmp_path, f"r{k}.toml"), robot)


def test_every_tool_and_base_form_round_trips(tmp_path):
    T = kd.fk(kd.rrr(), [0.3, -0.2, 0.9])  # a rigid transform that is no DH row
    frames = [Frame.identity(), Frame.from_dh(0.1, 0.2, 0.3, 0.4), Frame.from_dh(0.1, 0.2, 0.3, 0.4, "dh"),
              Frame.from_xyz_rpy([0.1, -0.2, 0.3]), Frame.from_xyz_rpy([0, 0, 0]),
              Frame.from_xyz_rpy([0.1, -0.2, 0.3], [0.5, -1.2, 3.0]), Frame.from_matrix(T)]
    base = kd.rrr()
    for tool in frames:
        for b in frames:
            robot = base.replace(tool=tool, base=b)
            back = roundtrip(robot, tmp_path)
            assert_same_robot(back, robot)


def test_optional_link_fields_payload_and_gravity_round_trip(tmp_path):
    links = [Link(alpha=0.3, a=-0.2, d=0.5, theta=0.7, offset=-0.1, joint="prismatic", limits=(-0.2, 0.4),
                  viscous=0.5, coulomb=0.25, motor_inertia=2e-4, gear_ratio=-62.5, name="slide",
                  inertial=Inertial.from_spec(2.0, [0.1, 0.2, -0.3], "rod")),
             Link(alpha=-1.2, a=0.4, d=-0.3, inertial=Inertial(1.0, [0.1, 0, 0], np.diag([0.1, 0.2, 0.25])))]
    robot = Robot(links, gravity=(0.5, -0.2, -9.7), name='quote " back\\slash\nnew line, tab\t, ünï 🤖')
    robot = robot.with_payload(0.75, [0.0, 0.01, 0.05], np.diag([1e-3, 2e-3, 2.5e-3]))
    back = roundtrip(robot, tmp_path)
    assert_same_robot(back, robot)
    assert back.payload == robot.payload and back.links[0].name == "slide"


# Any double a robot may hold: within the model's bound of 1e12 (SI units), subnormals and -0.0 included.
_finite = st.one_of(st.floats(-1e12, 1e12, width=64), st.sampled_from([1e12, -1e12, 5e-324, -0.0]))
# Names: any text a terminal prints as it is (control characters other than tab and newline are refused).
_names = st.text(st.characters(blacklist_categories=("Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"))
                 | st.sampled_from("\t\n"), max_size=12)
_small = st.floats(-1e3, 1e3, allow_nan=False)


@st.composite
def _links(draw):
    joint = draw(st.sampled_from(["revolute", "prismatic"]))
    lo, hi = sorted([draw(_finite), draw(_finite)])
    inertial = None
    if draw(st.booleans()):
        spec = draw(st.one_of(st.sampled_from(["isotropic", "rod"]),
                              st.builds(lambda r: {"cylinder": r}, st.floats(0, 10)),
                              st.builds(lambda d: np.diag(d).tolist(), st.lists(st.floats(0, 5), min_size=3,
                                                                                 max_size=3)
                                        .filter(lambda d: sum(d) - max(d) >= max(d)))))
        inertial = Inertial.from_spec(draw(st.floats(0, 1e4)), [draw(_small) for _ in range(3)], spec)
    return Link(alpha=draw(_finite), a=draw(_finite), d=draw(_finite), offset=draw(_finite),
                theta=draw(_finite), joint=joint, limits=(lo, hi) if draw(st.booleans()) else None,
                inertial=inertial, viscous=draw(st.floats(0, 1e6)), gear_ratio=draw(_finite.filter(bool)))


@settings(max_examples=60, deadline=None)
@given(links=st.lists(_links(), min_size=1, max_size=4), name=_names,
       gravity=st.lists(_finite, min_size=3, max_size=3), conv=st.sampled_from(["mdh", "dh"]))
def test_round_trip_is_exact_for_any_finite_float(links, name, gravity, conv):
    # Any double within the model's bound (subnormals, -0.0, 1e12) survives: floats are written with repr.
    robot = Robot(links, convention=conv, gravity=gravity, name=name)
    text = robot_to_toml(robot)
    back = robot_from_toml(text, "h.toml")
    assert back == robot
    assert tomllib.loads(text) == robot_to_dict(robot)


def test_saved_text_matches_the_dict_and_the_schema(tmp_path):
    robot = kd.rrr()
    text = (save_robot(robot, tmp_path / "a.toml")).read_text()
    data = tomllib.loads(text)
    assert data == robot_to_dict(robot)
    assert data["angle_unit"] == "rad" and data["convention"] == "mdh"
    assert data["link"][1]["alpha"] == math.pi / 2 and data["link"][1]["offset"] == math.pi / 2
    assert data["link"][0]["inertia"] == "isotropic" and data["link"][0]["com"] == [0.0, 0.0, -0.5]
    assert data["tool"] == {"alpha": 0.0, "a": 3.0, "theta": 0.0, "d": 0.0}
    assert "base" not in data and "payload" not in data
    # defaults are not written
    assert "viscous" not in data["link"][0] and "name" not in data["link"][0]


def test_save_is_atomic_and_replaces(tmp_path):
    p = tmp_path / "arm.toml"
    p.write_text("old")
    assert save_robot(kd.rrr(), p) == p
    assert load_robot(p) == kd.rrr()
    assert sorted(x.name for x in tmp_path.iterdir()) == ["arm.toml"]  # no temporary left behind
    with pytest.raises(TypeError, match="robot must be a kinedyn Robot"):
        save_robot("not a robot", tmp_path / "b.toml")
    assert not (tmp_path / "b.toml").exists()


def test_shorthand_label_that_does_not_match_its_tensor_is_saved_as_the_tensor(tmp_path):
    # An Inertial labelled "rod" by hand but holding another tensor: the numbers win.
    odd = Inertial(1.0, [0.5, 0, 0], np.diag([0.1, 0.2, 0.3]), model="rod")
    robot = Robot([Link(a=1.0, inertial=odd)])
    back = roundtrip(robot, tmp_path)
    assert np.array_equal(back.links[0].inertial.inertia, odd.inertia)
    assert back.links[0].inertial.model == "tensor"


# -- angle units and defaults -------------------------------------------------------------------------
DEG_FILE = """
name = "deg arm"
angle_unit = "deg"
[[link]]
alpha = 90.0
a = 0.5
d = 0.25
offset = 30
theta = 45
limits = [-170, 170]
[[link]]
alpha = -45.0
a = 0.5
d = 0.1
offset = 0.2
theta = 60.0
joint = "prismatic"
limits = [0.0, 0.5]
[tool]
alpha = 90
a = 0.1
theta = -30
d = 0.2
[base]
xyz = [1, 2, 3]
rpy = [10, 20, 30]
"""


def test_angle_unit_deg_applies_to_angles_only():
    r = math.radians
    robot = robot_from_toml(DEG_FILE, "deg.toml")
    expected = Robot([Link(alpha=r(90), a=0.5, d=0.25, offset=r(30), theta=r(45), limits=(r(-170), r(170))),
                      Link(alpha=r(-45), a=0.5, d=0.1, offset=0.2, theta=r(60), joint="prismatic",
                           limits=(0.0, 0.5))],
                     tool=Frame.from_dh(r(90), 0.1, r(-30), 0.2),
                     base=Frame.from_xyz_rpy([1.0, 2.0, 3.0], [r(10), r(20), r(30)]), name="deg arm")
    assert_same_robot(robot, expected)
    # saving writes radians, and reading that back gives the same robot
    assert robot_to_dict(robot)["angle_unit"] == "rad"
    assert robot_from_toml(robot_to_toml(robot)) == robot


def test_defaults(tmp_path):
    p = tmp_path / "tiny_arm.toml"
    p.write_text("[[link]]\nalpha = 0\na = 0\nd = 1\n")
    robot = load_robot(p)
    assert robot.name == "tiny_arm"  # named after the file
    assert robot.convention == "mdh" and np.array_equal(robot.gravity, [0.0, 0.0, -9.81])
    lk = robot.links[0]
    assert (lk.joint, lk.offset, lk.theta, lk.limits, lk.inertial) == ("revolute", 0.0, 0.0, None, None)
    assert robot.tool == Frame.identity() and robot.base == Frame.identity()
    assert isinstance(lk.d, float)  # TOML integers become floats
    payload = robot_from_toml("[[link]]\nalpha = 0\na = 0\nd = 1\n[payload]\nmass = 2.0\n")
    assert payload.payload == kd.rrr().with_payload(2.0).payload  # a point mass at the tool point


def test_robot_from_dict_takes_plain_data():
    data = robot_to_dict(kd.puma560())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = robot_from_dict(data, source="puma")
    # Published values: link 1 diag(0, 0.35, 0) and link 3 (0.066, 0.086, 0.0125) break the inequality.
    assert [str(w.message).split(": inertia")[0] for w in caught] == ["puma: link 1", "puma: link 3"]
    assert robot == kd.puma560()


def test_triangle_warning_names_the_file(tmp_path):
    p = tmp_path / "published.toml"
    p.write_text("[[link]]\nalpha = 0\na = 0\nd = 0.5\nmass = 0.0\ncom = [0, 0, 0]\n"
                 "inertia = [[0, 0, 0], [0, 0.35, 0], [0, 0, 0]]\n")
    with pytest.warns(UserWarning, match=r"published\.toml: link 1: inertia principal moments .* triangle"):
        robot = load_robot(p)
    assert robot.links[0].inertial.inertia[1, 1] == 0.35


# -- errors: one line naming the file, the table and the key -----------------------------------------
OK_LINK = "[[link]]\nalpha = 0.0\na = 0.0\nd = 1.0\n"
MASSED = OK_LINK + "mass = 0.05\ncom = [0.0, 0.0, -0.5]\n"

BAD = [
    # (file text, expected message after "my_arm.toml: ")
    (OK_LINK + "mas = 0.05\n", "link 1: unknown key 'mas' (did you mean 'mass'?)"),
    (OK_LINK + OK_LINK + "mass = -1\ncom = [0, 0, 0]\ninertia = \"rod\"\n",
     "link 2: mass must be >= 0, got -1"),
    (OK_LINK + "zzz = 1\n", "link 1: unknown key 'zzz' (allowed: alpha, a, d,"),
    ("gravty = [0, 0, -9.81]\n" + OK_LINK, "unknown top-level key 'gravty' (did you mean 'gravity'?)"),
    ("[[link]]\nalpha = 0\nd = 1\n", "link 1: missing required key 'a'"),
    ("[[link]]\nalpha = 0\na = 0\nd = \"abc\"\n", 'link 1: d must be a number, got "abc"'),
    ("[[link]]\nalpha = 0\na = true\nd = 1\n", "link 1: a must be a number, got true"),
    ("[[link]]\nalpha = nan\na = 0\nd = 1\n", "link 1: alpha must be finite, got nan"),
    ("[[link]]\nalpha = 0\na = -inf\nd = 1\n", "link 1: a must be finite, got -inf"),
    (MASSED + "inertia = \"rods\"\n", 'link 1: inertia must be "isotropic", "rod", {cylinder = radius} or a '
                                      '3x3 tensor, got "rods" (did you mean "rod"?)'),
    (MASSED + "inertia = \"cylinder\"\n", 'link 1: inertia "cylinder" needs a radius'),
    (MASSED + "inertia = {cylinder = -0.1}\n", "link 1: inertia.cylinder radius must be >= 0, got -0.1"),
    (MASSED + "inertia = {radius = 0.1}\n", "link 1: inertia table must be {cylinder = radius}"),
    (MASSED + "inertia = {cylinder = \"big\"}\n", 'link 1: inertia.cylinder must be a number, got "big"'),
    (MASSED + "inertia = [[1, 0], [0, 1]]\n", "link 1: inertia must be a 3x3 list of lists of numbers"),
    (MASSED + "inertia = [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]\n", "link 1: inertia must be symmetric"),
    (MASSED + "inertia = [[1, 0, 0], [0, -1, 0], [0, 0, 1]]\n",
     "link 1: inertia must be positive semi-definite"),
    (MASSED + "inertia = 7\n", "link 1: inertia must be"),
    (OK_LINK + "mass = 0.05\ninertia = \"rod\"\n", "link 1: mass is given but com is not"),
    (OK_LINK + "mass = 0.05\ncom = [0, 0, 1]\n", "link 1: mass is given but inertia is not"),
    (OK_LINK + "com = [0, 0, 1]\n", "link 1: com is given but mass is not"),
    (MASSED.replace("[0.0, 0.0, -0.5]", "[0.0, 0.5]") + "inertia = \"rod\"\n",
     "link 1: com must be a list of 3 numbers, got [0.0, 0.5]"),
    (OK_LINK + "joint = \"revolut\"\n", 'link 1: joint must be "revolute" or "prismatic", got "revolut" '
                                        '(did you mean "revolute"?)'),
    (OK_LINK + "limits = [2.0, -2.0]\n", "link 1: limits must be ordered [lower, upper], got [2.0, -2.0]"),
    (OK_LINK + "limits = [1, 2, 3]\n", "link 1: limits must be a list of 2 numbers, got [1, 2, 3]"),
    (OK_LINK + "limits = \"wide\"\n", 'link 1: limits must be a list of 2 numbers, got "wide"'),
    (OK_LINK + "viscous = -1\n", "link 1: viscous must be >= 0, got -1"),
    (OK_LINK + "gear_ratio = 0\n", "link 1: gear_ratio must be non-zero"),
    (OK_LINK + "name = 5\n", "link 1: name must be a string, got 5"),
    ("convention = \"mdhh\"\n" + OK_LINK,
     'convention must be one of "mdh", "dh", got "mdhh" (did you mean "mdh"?)'),
    ("angle_unit = \"degree\"\n" + OK_LINK, 'angle_unit must be one of "rad", "deg", got "degree"'),
    ("gravity = [0, -9.81]\n" + OK_LINK, "gravity must be a list of 3 numbers, got [0, -9.81]"),
    ("name = 3\n" + OK_LINK, "name must be a string, got 3"),
    ("name = \"x\"\n", "no [[link]] tables: describe at least one joint"),
    ("[link]\nalpha = 0\na = 0\nd = 1\n", "link must be an array of tables: write [[link]]"),
    ("link = [1, 2]\n", "link 1: must be a table of keys, got 1"),
    (OK_LINK + "[tool]\n", "tool: empty table"),
    (OK_LINK + "[tool]\na = 1.0\nxyz = [0, 0, 1]\n", "tool: give one form only, got a DH row and xyz/rpy"),
    (OK_LINK + "[tool]\nlength = 1.0\n", "tool: unknown key 'length' (allowed:"),
    (OK_LINK + "[tool]\nxyz = [0, 1]\n", "tool: xyz must be a list of 3 numbers, got [0, 1]"),
    (OK_LINK + "[tool]\nconvention = \"craig\"\n",
     'tool: convention must be one of "mdh", "dh", got "craig"'),
    (OK_LINK + "[tool]\nmatrix = [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n",
     "tool: matrix must be a rigid transform"),
    (OK_LINK + "[base]\nrpy = [0, 0, \"x\"]\n", 'base: rpy must be a list of 3 numbers, got [0, 0, "x"]'),
    ("tool = 3\n" + OK_LINK, "tool must be a table [tool], got 3"),
    (OK_LINK + "tool = 3\n", "link 1: unknown key 'tool'"),  # TOML puts it in the last [[link]]
    (OK_LINK + "[payload]\ncom = [0, 0, 0]\n", "payload: missing required key 'mass'"),
    (OK_LINK + "[payload]\nmass = -2.0\n", "payload: mass must be >= 0, got -2"),
    (OK_LINK + "[tool]\nalpha = 0.0\nd = 0.0\n", "tool: missing required key 'a'"),  # not a silent 0 m tool
]


@pytest.mark.parametrize("text, message", BAD)
def test_bad_files_give_one_clear_line(tmp_path, text, message):
    p = tmp_path / "my_arm.toml"
    p.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_robot(p)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(f"{p}: "), msg
    assert msg[len(f"{p}: "):].startswith(message), msg


def test_toml_syntax_error_names_the_line(tmp_path):
    p = tmp_path / "my_arm.toml"
    lines = ["name = \"x\"", "", "[[link]]", "alpha = 0", "a = 0", "d = 1", "mass 0.05"]
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(ConfigError, match=rf"^{p}: line 7, column \d+: TOML syntax error: .+") as info:
        load_robot(p)
    assert "\n" not in str(info.value)
    with pytest.raises(ConfigError, match=r"^s\.toml: line 2, column \d+: TOML syntax error"):
        robot_from_toml("[[link]]\nalpha = = 0\n", "s.toml")
    with pytest.raises(ConfigError, match=r"^s\.toml: .*TOML syntax error: .*"):
        robot_from_toml("name = \"unterminated", "s.toml")


def test_duplicate_key_is_a_syntax_error():
    with pytest.raises(ConfigError, match=r"^d\.toml: line 5, column \d+: TOML syntax error"):
        robot_from_toml(OK_LINK + "d = 2.0\n", "d.toml")


def test_not_utf8_and_missing_files(tmp_path):
    p = tmp_path / "bin.toml"
    p.write_bytes(b"name = \"\xff\xfe\"\n")
    with pytest.raises(ConfigError, match=r"bin\.toml: not UTF-8 text"):
        load_robot(p)
    with pytest.raises(FileNotFoundError):
        load_robot(tmp_path / "missing.toml")


def test_config_error_is_a_value_error():
    assert issubclass(ConfigError, ValueError)
    with pytest.raises(ValueError):
        robot_from_toml("x = 1")


def test_radians_left_in_a_degree_file_are_flagged(tmp_path):
    text = init_template().replace('angle_unit = "rad"', 'angle_unit = "deg"')
    path = tmp_path / "arm.toml"
    path.write_text(text)
    with pytest.warns(UserWarning) as caught:
        load_robot(path)
    messages = sorted(str(w.message).split(": ", 1)[1] for w in caught)
    assert messages == [f'link 2: {key} = 1.5708 deg with angle_unit = "deg" looks like pi/2 written in radians '
                        "(did you mean 90?)" for key in ("alpha", "offset")]


def test_load_robot_takes_a_builtin_name_as_the_cli_does(tmp_path, monkeypatch):
    """``kd.load_robot("kr6_r900")`` is the built-in arm (``--robot kr6_r900``), unless a file of that
    name exists; a name that is neither is still a missing file."""
    import numpy as np

    import kinedyn as kd

    monkeypatch.chdir(tmp_path)
    arm = kd.load_robot("kr6_r900")
    ref = kd.kr6_r900()
    q = np.linspace(-0.5, 0.5, arm.dof)
    assert arm.name == ref.name and np.allclose(kd.fk(arm, q), kd.fk(ref, q), atol=1e-15)
    with pytest.raises(ConfigError, match="tip is for URDF"):
        kd.load_robot("ur5e", tip="tool0")
    with pytest.raises(FileNotFoundError):
        kd.load_robot("kr6_r9000")
    kd.save_robot(kd.rrr(), tmp_path / "ur5e")  # a file of that name wins over the built-in
    assert kd.load_robot("ur5e").dof == 3
