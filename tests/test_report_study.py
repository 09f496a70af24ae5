"""Which study is the original report's own: its arm, its IK points, its circle and its one motion. Only that
study gets the sentences about the original report and the errata section; the report's arm with other
points or times is a user's study like any other."""

from __future__ import annotations

import dataclasses

import pytest

from kinedyn.cli import main
from kinedyn.io.study import default_study, load_study
from kinedyn.planning.study import REPORT_MOTION, Circle, Motion
from kinedyn.report.build import _subtitle, report_sections

USER_STUDY = """
title = "my pick"
[ik]
points = [[1.0, 1.5, 2.0]]
[[motion]]
name = "pick"
from = [1.0, 1.5, 2.0]
to = [2.0, 2.5, 2.5]
duration = 2.0
"""


def _has_report_remarks(study) -> bool:
    return "errata" in report_sections(study) and "original report" in _subtitle(study)


def test_the_built_in_study_is_the_reports_and_gets_its_remarks():
    study = default_study()
    assert study.is_report_study and _has_report_remarks(study)


def test_the_study_init_study_writes_is_the_reports(tmp_path, capsys):
    path = tmp_path / "study.toml"
    assert main(["init-study", str(path)]) == 0
    study = load_study(path)
    assert study.is_report_study and _has_report_remarks(study)
    # sampling, title and output do not make it another study
    text = path.read_text().replace("dt = 0.01 ", "dt = 0.02 ").replace('"RRR arm: kinematics', '"Mine: kinematics')
    path.write_text(text)
    study = load_study(path)
    assert study.dt == 0.02 and study.title.startswith("Mine") and study.is_report_study


def test_the_reports_arm_with_other_points_or_times_is_a_user_study(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(USER_STUDY)  # no [robot]: the report's arm
    study = load_study(path)
    assert study.robot == default_study().robot
    assert not study.is_report_study and not _has_report_remarks(study)
    assert "errata" in study.sections  # asked for (the default list), left out because it does not apply


@pytest.mark.parametrize("change", [
    dict(motions=(dataclasses.replace(REPORT_MOTION, duration=2.0),)),
    dict(motions=(dataclasses.replace(REPORT_MOTION, end=(2.0, 2.5, 2.4)),)),
    dict(motions=(dataclasses.replace(REPORT_MOTION, profile="quintic"),)),
    dict(motions=(dataclasses.replace(REPORT_MOTION, branch="back-up"),)),
    dict(motions=(REPORT_MOTION, Motion("back", start=(2.0, 2.5, 2.5), end=(1.3, 1.3, 1.3)))),
    dict(motions=()),
    dict(ik_points=((1.3, 1.3, 1.3),)),
    dict(circle=Circle(radius=0.5)),
    dict(circle=None),
], ids=["duration", "end point", "profile", "branch", "two motions", "no motion", "ik points", "circle",
        "no circle"])
def test_any_change_to_what_the_report_computed_makes_it_a_user_study(change):
    assert not dataclasses.replace(default_study(), **change).is_report_study


def test_the_motions_name_and_an_unwritten_default_branch_keep_it_the_reports():
    same = dataclasses.replace(REPORT_MOTION, name="the move", branch=None)  # None: front-down on this arm
    assert dataclasses.replace(default_study(), motions=(same,), dt=0.02, sweep_duration=2.0).is_report_study
