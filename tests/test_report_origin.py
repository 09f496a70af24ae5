"""The report says where its arm came from, under "The arm": a built-in arm's name and the source of its
numbers, a robot file's name, a URDF file's name, chain, tip and what the import noted or warned of."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from test_urdf_import import _ur5e_with_a_tilted_elbow

import kinedyn as kd
from kinedyn.report.document import plain_text
from kinedyn.report.sections.arm import origin_blocks

DATA = Path(__file__).parent / "data"


def _said(robot) -> str:
    (block,) = origin_blocks(robot)
    assert block.kind == "note"
    return plain_text(block.text)


def test_a_built_in_arm_says_its_name_and_its_source():
    from kinedyn.model.presets import builtin_robot, builtin_source

    arm = builtin_robot("kr6_r900")
    assert _said(arm) == ("Where it comes from: the built-in arm `kr6_r900`. Source: "
                          + builtin_source("kr6_r900"))
    assert "KUKA publishes no link masses or inertias" in _said(arm)
    assert origin_blocks(kd.kr6_r900()) == []  # an arm made in code says nothing of a file


def test_a_robot_file_says_its_name():
    arm = kd.load_robot(DATA / "engineer_arm.toml")
    assert _said(arm) == "Where it comes from: the robot file `engineer_arm.toml`."


def test_a_robot_file_saved_from_a_urdf_arm_says_the_links_left_out(tmp_path):
    urdf = kd.load_robot(DATA / "abb_irb6700_like.urdf")
    assert "not kept: the links cylinder, piston" in _said(urdf)
    arm = kd.load_robot(kd.save_robot(urdf, tmp_path / "abb.toml"))
    assert _said(arm) == ("Where it comes from: the robot file `abb.toml`. It was read from a URDF file, whose links "
                          "`cylinder`, `piston` behind moving joints off the chain are not kept (`left_out_links`; "
                          "their mass is in the chain links).")


def test_a_urdf_arm_says_its_file_chain_tip_joints_and_the_imports_notes():
    arm = kd.load_robot(DATA / "panda.urdf", tip="panda_hand_tcp")
    text = _said(arm)
    joints = ", ".join(f"q{i} `panda_joint{i}`" for i in range(1, 8))
    assert text == ("Where it comes from: the URDF file `panda.urdf`, its chain from the root link `panda_link0` "
                    "(the world frame) to the tip link `panda_hand_tcp` (the tool frame, chosen by the study's "
                    f"`tip`); joints {joints}. What the import noted: " + "; ".join(arm.source.notes) + ".")
    assert "meshes" in text and "panda_finger_joint1" in text
    ur = _said(kd.load_robot(DATA / "ur5e.urdf"))
    assert "(the tool frame, found by default, as no `tip` is given)" in ur


def test_a_urdf_arm_read_with_angles_written_short_says_so(tmp_path):
    path = tmp_path / "ur5e_short.urdf"
    path.write_text(_ur5e_with_a_tilted_elbow("1.5708"))
    with pytest.warns(UserWarning, match="taken as parallel"):
        arm = kd.load_robot(path)
    text = _said(arm)
    assert ("joints 'shoulder_lift_joint' and 'elbow_joint': their axes are 3.7e-06 rad from parallel and are "
            "taken as parallel, so the arm differs from the file by about that angle (angles written short, "
            "such as 1.5708 for 1.5707963267948966, do this).") in text
    assert str(path) not in text  # the file's name, not its path


def test_a_built_in_arm_without_masses_is_told_how_to_make_a_file_of_it(tmp_path):
    from kinedyn.model.presets import builtin_robot
    from kinedyn.planning.study import Study
    from kinedyn.report.build import build_report

    study = Study(robot=builtin_robot("kr6_r900"), sweep_to=(0.5,) * 6, circle=None, formats=("md",),
                  animation=False, sections=("arm", "dynamics"))
    md = (build_report(study, tmp_path / "r", parallel=False) / "report.md").read_text()
    arm = md[md.index("## The arm"):md.index("## Dynamics")]
    assert ("> This arm has no mass properties (link masses, centres of mass and inertias), so the report computes "
            "no torques: \"Dynamics: joint torques\" says only that. To get them, give every link `mass`, `com` "
            "and `inertia` in a robot file (`kinedyn init --preset kr6_r900 arm.toml` writes this arm as one to "
            "edit) and name that file as the study's `robot`.") in arm
    assert "> Where it comes from: the built-in arm `kr6_r900`." in arm


def test_a_urdf_study_says_where_its_arm_came_from_in_its_report(tmp_path):
    from kinedyn.cli import main
    from kinedyn.io.study import load_study
    from kinedyn.report.build import build_report

    (tmp_path / "panda.urdf").write_text((DATA / "panda.urdf").read_text())
    path = tmp_path / "s.toml"
    assert main(["init-study", str(path), "--robot", str(tmp_path / "panda.urdf"), "--tip", "panda_hand_tcp"]) == 0
    study = dataclasses.replace(load_study(path), sections=("arm",), formats=("md", "html"), animation=False)
    out = build_report(study, tmp_path / "r", parallel=False)
    md = (out / "report.md").read_text()
    assert ("> Where it comes from: the URDF file `panda.urdf`, its chain from the root link `panda_link0` (the "
            "world frame) to the tip link `panda_hand_tcp` (the tool frame, chosen by the study's `tip`)") in md
    assert "<code>panda.urdf</code>" in (out / "report.html").read_text()
