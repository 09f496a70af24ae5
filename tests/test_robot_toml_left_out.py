"""A URDF arm's left-out links (behind moving joints off the chain) survive URDF -> Robot -> TOML -> Robot: the TOML
key ``left_out_links`` (docs/conventions.md, "Robot description files"), so ``kinedyn robot saved.toml`` and the
URDF export say what they say for the URDF file itself; and ``kinedyn urdf`` prints the import's notes."""

from __future__ import annotations

import json
import re
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from cli_run import cli, ok

import kinedyn as kd
from kinedyn.io import ConfigError, robot_from_toml, robot_to_dict, robot_to_toml, save_robot
from kinedyn.io.urdf import to_urdf

DATA = Path(__file__).parent / "data"
ABB = DATA / "abb_irb6700_like.urdf"          # a parallelogram's cylinder and piston on <mimic> joints off the chain
FANUC = DATA / "fanuc_m900ib_like.urdf"


def _children_of_mimic_joints(path):
    """The links behind the file's <mimic> joints (read from the XML here, not by kinedyn)."""
    root = ET.parse(path).getroot()
    return {j.find("child").get("link") for j in root.iter("joint") if j.find("mimic") is not None}


def _export(robot):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        text = to_urdf(robot)
    return text, [str(w.message) for w in caught]


@pytest.mark.parametrize("urdf", [ABB, FANUC])
def test_the_left_out_links_survive_a_round_trip_through_toml(tmp_path, urdf):
    robot = kd.load_robot(urdf)
    left = robot.source.left_out
    assert left and set(left) <= {el.get("name") for el in ET.parse(urdf).getroot().iter("link")}
    assert not set(left) & set(robot.source.chain)
    if urdf == ABB:
        assert left == ("cylinder", "piston") and set(left) == _children_of_mimic_joints(ABB)
    path = save_robot(robot, tmp_path / "saved.toml")
    text = path.read_text()
    assert f"left_out_links = {json.dumps(list(left))}" in text
    back = kd.load_robot(path)
    assert back == robot and back.source.kind == "toml" and back.source.left_out == left
    # TOML -> Robot -> TOML keeps it, and the description is the same data
    again = kd.load_robot(save_robot(back, tmp_path / "again.toml"))
    assert again.source.left_out == left and robot_to_dict(again) == robot_to_dict(robot)
    assert robot_to_dict(robot)["left_out_links"] == list(left)
    # the URDF export of the TOML robot: the same text, and the same warning naming the links
    mine, said = _export(robot)
    theirs, said_back = _export(back)
    assert mine == theirs
    assert len(said) == len(said_back) == 1
    assert f"not exported: the links {', '.join(left)} of " in said[0] and said[0].startswith("not exported")
    assert f"not exported: the links {', '.join(left)} of the URDF file the arm was read from (" in said_back[0]


def test_kinedyn_robot_says_the_same_for_the_saved_toml(tmp_path, capsys):
    path = tmp_path / "saved.toml"
    save_robot(kd.load_robot(ABB), path)
    of_urdf = ok(capsys, "robot", ABB)
    of_toml = ok(capsys, "robot", path)
    table_urdf, _, src_urdf = of_urdf.partition("\nread from ")
    table_toml, _, src_toml = of_toml.partition("\nread from ")
    assert table_urdf == table_toml                   # the arm printed alike
    flat_urdf, flat_toml = " ".join(src_urdf.split()), " ".join(src_toml.split())
    for flat in (flat_urdf, flat_toml):               # and the links left out, in a note each
        assert "note: not kept: the links cylinder, piston " in flat
        assert "are not among the arm's own links and fixed links (their mass is in the chain links" in flat
        assert flat.rstrip().endswith("so the URDF export leaves them out")
    assert src_toml.startswith(f"{path} (kinedyn robot file)")
    js_urdf = json.loads(ok(capsys, "robot", ABB, "--json"))
    js_toml = json.loads(ok(capsys, "robot", path, "--json"))
    assert js_urdf["left_out_links"] == js_toml["left_out_links"] == ["cylinder", "piston"]
    # a TOML file without the key prints as before: no source lines
    plain = tmp_path / "ur5e.toml"
    save_robot(kd.ur5e(), plain)
    assert "left_out_links" not in plain.read_text()
    out = ok(capsys, "robot", plain)
    assert "read from" not in out and "not kept" not in out
    assert "left_out_links" not in json.loads(ok(capsys, "robot", plain, "--json"))


@pytest.mark.parametrize("value, message", [
    ('"cylinder"', "left_out_links must be a list of link names (non-empty strings), got \"cylinder\""),
    ('["cylinder", 3]', "left_out_links must be a list of link names (non-empty strings), got"),
    ('[""]', "left_out_links must be a list of link names (non-empty strings)"),
    ('["piston", "piston"]', "left_out_links names \"piston\" twice"),
])
def test_a_bad_left_out_links_is_one_line_naming_the_key(tmp_path, capsys, value, message):
    text = robot_to_toml(kd.rrr()).replace('convention = "mdh"', f'convention = "mdh"\nleft_out_links = {value}')
    with pytest.raises(ConfigError, match="^arm.toml: " + re.escape(message)):
        robot_from_toml(text, source="arm.toml")
    path = tmp_path / "arm.toml"
    path.write_text(text)
    code, out, err = cli(capsys, "robot", path)
    assert code == 2 and out == "" and err.count("\n") == 1 and "left_out_links" in err and "Traceback" not in err


def test_robot_from_toml_keeps_left_out_links_on_its_source():
    text = robot_to_toml(kd.rrr()).replace('convention = "mdh"', 'convention = "mdh"\nleft_out_links = ["a", "b"]')
    robot = robot_from_toml(text, source="arm.toml")
    assert robot == kd.rrr() and robot.source.left_out == ("a", "b") and robot.source.kind == "toml"
    assert robot_from_toml(robot_to_toml(kd.rrr())).source is None          # without the key: as before
    assert robot.replace(name="x").source.left_out == ("a", "b")


# -- kinedyn urdf prints the import's notes ------------------------------------------------------------------------
def _notes(robot):
    return "\n".join(robot.source.lines())


def test_kinedyn_urdf_prints_the_import_notes(tmp_path, capsys):
    robot = kd.load_robot(ABB)
    out = ok(capsys, "urdf", ABB, "-o", tmp_path / "a.urdf")
    first, _, rest = out.partition("\n")
    assert first == f"wrote {tmp_path / 'a.urdf'} ({robot.name}, 6 joints)"
    assert rest == _notes(robot) + "\n"                                          # as kinedyn robot prints them
    flat = " ".join(rest.split())
    for said in ("visual and collision shapes (meshes) ignored: 1 element", "not kept: the links cylinder, piston",
                 "held off the chain: cylinder_joint = 0 rad", f"read from {ABB} (URDF): chain base_link -> link_1"):
        assert said in flat
    assert rest in ok(capsys, "robot", ABB)
    # to stdout: the URDF alone there (it parses, and is to_urdf's text), the notes on stderr
    code, out, err = cli(capsys, "urdf", ABB)
    assert code == 0 and out == _export(robot)[0]
    ET.fromstring(out)
    assert _notes(robot) in err and "kinedyn: warning: not exported: the links cylinder, piston" in err


def test_kinedyn_urdf_of_a_saved_toml_and_of_other_arms(tmp_path, capsys):
    path = save_robot(kd.load_robot(ABB), tmp_path / "saved.toml")
    out = ok(capsys, "urdf", path, "-o", tmp_path / "b.urdf")
    assert out.splitlines()[1] == f"read from {path} (kinedyn robot file)"
    assert "not kept: the links cylinder, piston of the URDF file the arm was read from" in " ".join(out.split())
    assert (tmp_path / "b.urdf").read_text() == _export(kd.load_robot(ABB))[0]
    # a built-in arm and a plain TOML file: nothing to note, the one line
    assert ok(capsys, "urdf", "ur5e", "-o", tmp_path / "u.urdf") == f"wrote {tmp_path / 'u.urdf'} (UR5e, 6 joints)\n"
    plain = save_robot(kd.rrr(), tmp_path / "rrr.toml")
    out = ok(capsys, "urdf", plain, "-o", tmp_path / "r.urdf")
    assert out.count("\n") == 1 and out.startswith("wrote ")
    code, out, err = cli(capsys, "urdf", "ur5e")
    assert code == 0 and err == "" and out.startswith("<?xml")
    # the SCARA: its only note (its URDF frames kept) printed, nothing left out
    scara = DATA / "scara_cobra_like.urdf"
    out = ok(capsys, "urdf", scara, "-o", tmp_path / "s.urdf")
    assert "note: the URDF link frames are not the DH frames" in out and "not kept" not in out
