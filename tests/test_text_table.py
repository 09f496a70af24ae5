"""One formatter for the plain-text tables (str(robot), the CLI's tables)."""

from __future__ import annotations

import kinedyn as kd
from kinedyn._text import text_table


def test_columns_align_left_or_right_two_spaces_apart():
    lines = text_table(["branch", "q1"], [["front-up", "0.5"], ["back", "-12.25"]])
    assert lines == ["branch        q1", "front-up     0.5", "back      -12.25"]
    assert text_table(("a", "bb"), [("xyz", "1")], left=(), rule=True, indent="  ") == [
        "    a  bb", "  ---  --", "  xyz   1"]
    assert text_table(None, [["x", ""]]) == ["x"]  # no header; trailing spaces dropped
    assert text_table(None, []) == []


def test_str_of_a_robot_is_its_heading_and_its_summary_lines():
    for robot in (kd.rrr(), kd.ur5e().with_payload(1.0), kd.puma560()):
        head, rows = robot.dh_table()
        lines = robot.summary_lines()
        assert str(robot).splitlines() == [str(robot).splitlines()[0]] + ["  " + line for line in lines]
        assert lines[:len(rows) + 2] == text_table(head, rows, left=(), rule=True)
        assert [line.split()[0] for line in lines[2:len(rows) + 2]] == [r[0] for r in rows]
        assert lines[len(rows) + 2:][-1 if robot.payload is None else -2].startswith("gravity: ")
