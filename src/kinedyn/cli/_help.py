"""The "examples:" block at the end of ``kinedyn --help`` and of each command's ``--help``.

One table, so that tests/test_cli_help.py can run every example as written: each block, in its order, in an
empty folder, as after ``pip install kinedyn``. An example needs nothing but kinedyn: a built-in arm
(``ur5e``, ``puma560``), or a file an earlier line of the same block writes (``kinedyn init my_arm.toml``,
``kinedyn init --preset desktop4 arm_deg.toml`` for the 4-axis arm written in degrees, ``kinedyn init-study
study.toml``). A command without an entry here has no examples block; every command should have one.
"""

from __future__ import annotations

import argparse

#: The line that writes the 4-axis desktop arm in degrees that the examples of a pitch arm use.
DESKTOP = ("kinedyn init --preset desktop4 arm_deg.toml", "writes arm_deg.toml, a 4-axis arm in degrees, for the "
           "examples below")

# command -> [(the command line, what it shows)]
EXAMPLES: dict[str, list[tuple[str, str]]] = {
    "analyze": [
        ("kinedyn analyze", "the report's study -> ./kinedyn-report/report.html"),
        ("kinedyn init-study study.toml", "writes the report's study as a file to edit"),
        ("kinedyn analyze study.toml -o out --no-animation", "your study, its report in ./out, without GIFs"),
    ],
    "init-study": [
        ("kinedyn init-study study.toml", "then edit it: robot = \"ur5e\" or your file, your motions"),
        ("kinedyn init-study ur5e_study.toml --robot ur5e", "a study of the UR5e: IK poses chosen for it, one line"),
    ],
    "robot": [
        ("kinedyn robot --list", "the built-in arms, one a line"),
        ("kinedyn robot", "the report's RRR arm"),
        ("kinedyn robot puma560 --deg", "a built-in arm, angles in degrees"),
        ("kinedyn init my_arm.toml", "writes my_arm.toml, the report's arm with every key explained"),
        ("kinedyn robot my_arm.toml", "your own file"),
        DESKTOP,
        ("kinedyn robot arm_deg.toml --rad", "a file written in degrees, printed in radians"),
    ],
    "fk": [
        ("kinedyn fk 0.3 -0.7 1.1", "the report's arm, q in rad"),
        ("kinedyn fk 0 -90 90 0 90 0 --deg --robot ur5e", "a built-in arm (radians) given degrees"),
        DESKTOP,
        ("kinedyn fk 0 45 -90 0 --robot arm_deg.toml", "a file with angle_unit = \"deg\": q in degrees, no flag"),
        ("kinedyn fk 0 45 -90 0 --robot arm_deg.toml --frames --json", "every frame, as JSON"),
    ],
    "ik": [
        ("kinedyn ik 1.3 1.3 1.3", "every solution, labelled front/back-up/down"),
        ("kinedyn ik 1.3 1.3 1.3 --branch elbow-up --deg", "one branch (textbook names work)"),
        ("kinedyn ik 0.4 0.2 0.5 --rpy 180 0 90 --deg --robot ur5e", "a whole tool pose: 8 solutions"),
        DESKTOP,
        ("kinedyn ik 0.35 0.1 0.05 --pitch -90 --robot arm_deg.toml",
         "a 4-axis arm in degrees: the tool pointing down"),
        ("kinedyn ik 0.5 0 0.5 --rpy 180 0 0 --deg --robot panda --near 0 0 0 -90 0 90 45",
         "7 joints: the solution nearest --near"),
        ("kinedyn ik 1.3 1.3 1.3 --json ik.json", "the text, and every solution as JSON in ik.json"),
    ],
    "traj": [
        ("kinedyn traj", "the report's cubic, (1.3, 1.3, 1.3) to (2, 2.5, 2.5) m in 1 s"),
        ("kinedyn traj --from-q 0 -30 20 --to-q 45 -60 90 --vmax 90 --deg", "joint values, timed to a limit"),
        DESKTOP,
        ("kinedyn traj --robot arm_deg.toml --from-q 0 30 -60 0 --to-q 45 45 -90 0 --vmax 90",
         "the file's degrees: --vmax in deg/s"),
        ("kinedyn traj --line 1.3 1.3 1.3 2 2.5 2.5 --hand-speed 0.5 --csv line.csv", "a straight line"),
        ("kinedyn traj --circle --center 1.5 1.5 2 --radius 0.3 --normal 0 0 1 --duration 4", "a whole circle"),
        ("kinedyn traj --robot arm_deg.toml --line 0.35 0.1 0.05 0.3 -0.15 0.05 --pitch -90",
         "a 4-axis arm's line, the tool pointing down all along"),
        ("kinedyn traj --robot ur5e --line 0.4 0.2 0.5 0.3 -0.3 0.4 --rpy 180 0 90 --deg",
         "a 6-joint arm's line: the tool pose held"),
        ("kinedyn traj --robot ur5e --from 0.4 0.2 0.5 --rpy 180 0 90 --to 0.3 -0.3 0.4 --to-rpy 180 0 0 --deg",
         "joint space between two tool poses"),
        ("kinedyn traj --robot arm_deg.toml --from 0.3 0.2 0.05 --to 0.3 0.1 0.3 --branch front-up",
         "a 4-axis arm: each point as kinedyn ik solves it, tool down"),
        ("kinedyn traj --duration 2 -o slow.json", "-o: the format from the extension (.csv, .json, .npz)"),
        ("kinedyn traj --robot ur5e --from-q 0 -90 90 0 90 0 --to-q 30 -60 60 0 90 0 --deg --profile quintic",
         "another arm"),
    ],
    "dynamics": [
        ("kinedyn dynamics --q 0.3 -0.7 1.1 --qd 0.5 -0.4 0.3 --qdd 1 0.5 -0.2", "tau, its parts, M, C, g"),
        ("kinedyn dynamics --q 0 -90 90 0 90 0 --deg --robot ur5e --f-tip 0 0 -10 0 0 0",
         "holding, pushing down 10 N"),
    ],
    "torques": [
        ("kinedyn torques", "along the report's motion"),
        ("kinedyn torques --from 1.3 1.3 1.3 --to 2 2.5 2.5 --profile quintic --csv tau.csv", "every sample"),
        ("kinedyn torques --robot ur5e --from-q 0 -90 90 0 90 0 --to-q 30 -60 60 0 90 0 --deg", "another arm"),
        DESKTOP,
        ("kinedyn torques --robot arm_deg.toml --from 0.35 0.1 0.05 --to 0.3 -0.15 0.05 --pitch -90 --duration 2",
         "a 4-axis arm's pick and place, the tool pointing down at both ends"),
    ],
    "size": [
        ("kinedyn size", "what each joint of the report's study needs"),
        ("kinedyn size --catalog example --gearboxes example --safety 1.5", "a motor + gearbox per joint"),
        ("kinedyn init-study study.toml", "writes the report's study as a file to edit"),
        ("kinedyn size study.toml --catalog example --ratios 10 20 50", "your study (another arm: its robot key)"),
    ],
    "simulate": [
        ("kinedyn simulate --q0 0 -1 1 --duration 2", "no torque: the arm falls"),
        ("kinedyn simulate --q0 0 -1 1 --duration 2 --controller pd --target 0 -0.5 0.5", "PD to a target"),
        ("kinedyn traj --line 1.3 1.3 1.3 2 2.5 2.5 --hand-speed 0.5 --csv line.csv", "writes a motion to track"),
        ("kinedyn simulate --controller computed-torque --track line.csv",
         "tracking a `kinedyn traj --csv` file (from its first sample, for its time span)"),
        ("kinedyn simulate --robot ur5e --q0 0 -90 90 0 90 0 --deg --duration 1 --controller gravity",
         "another arm, held by gravity compensation"),
    ],
    "equations": [
        ("kinedyn equations --symbols L1 L2 L3 m1 m2 m3 g", "M, V, G, tau with symbols"),
        ("kinedyn equations --latex -o eom.tex", "as LaTeX"),
        ("kinedyn init my_arm.toml", "writes my_arm.toml, the report's arm with every key explained"),
        ("kinedyn equations --robot my_arm.toml --c -o eom.h", "your arm's, as a C header"),
    ],
    "check-derivation": [
        ("kinedyn check-derivation --report", "the original report's own M, V, G (exit 1: it has errors)"),
        ("kinedyn check-derivation --write my_derivation.toml", "the report's derivation as a file to correct"),
        ("kinedyn check-derivation my_derivation.toml", "yours (as written, the report's: exit 1, what is wrong)"),
    ],
    "urdf": [
        ("kinedyn init my_arm.toml", "writes my_arm.toml, the report's arm with every key explained"),
        ("kinedyn urdf my_arm.toml -o my_arm.urdf", "your arm as URDF"),
        ("kinedyn urdf ur5e -o ur5e.urdf", "a built-in arm"),
        ("kinedyn urdf --robot my_arm.toml", "the robot as --robot, as every command takes it; to stdout"),
    ],
    "init": [
        ("kinedyn init my_arm.toml", "the report's arm, every key commented"),
        ("kinedyn init --preset ur5e ur.toml", "a built-in arm as a file to edit"),
        DESKTOP[:1] + ("the 4-axis arm of the examples, in degrees",),
    ],
}


#: The examples of ``kinedyn --help`` itself: a first look, each line runnable in an empty folder in order.
TOP_EXAMPLES = [
    ("kinedyn analyze", "the report's study -> ./kinedyn-report/report.html"),
    ("kinedyn robot --list", "the built-in arms"),
    ("kinedyn ik 0.4 0.2 0.5 --rpy 180 0 90 --deg --robot ur5e", "every IK solution of a tool pose"),
    ("kinedyn torques --robot ur5e --from-q 0 -90 90 0 90 0 --to-q 30 -60 60 0 90 0 --deg",
     "joint torques along a motion"),
    ("kinedyn init my_arm.toml", "your own arm: a commented file to edit"),
    ("kinedyn robot my_arm.toml", "... and what kinedyn reads in it"),
    ("kinedyn traj --help", "a command's options, and its own examples (every command has them)"),
]


def top_epilog() -> str:
    """The ``examples:`` block of ``kinedyn --help``, and where each command's own are."""
    return "\n".join(["examples:", *(f"  {line}\n      {note}" for line, note in TOP_EXAMPLES)])


def examples_epilog(command: str) -> str | None:
    """The ``examples:`` block of ``command``'s help: each example's line, and what it shows beneath."""
    rows = EXAMPLES.get(command)
    if not rows:
        return None
    return "\n".join(["examples:", *(f"  {line}\n      {note}" for line, note in rows)])


class HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, except that an ``examples:`` block keeps its lines as written."""

    def _fill_text(self, text, width, indent):
        if text.startswith("examples:\n"):
            return "".join(indent + line + "\n" for line in text.splitlines()).rstrip("\n")
        return super()._fill_text(text, width, indent)
