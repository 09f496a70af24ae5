"""Every script in examples/ runs as a user would run it, and prints what it promises."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
EXPECT = {
    "quickstart.py": ["front-down", "out of reach by 10.76 m", "(1000000, 3)"],
    "report_motion.py": ["-2.6642", "1.7726", "-1.1817", "symmetric: True"],
    "custom_arm.py": ["my arm", "analytic", "g(q)"],
    "simulate_tracking.py": ["tracking error"],
    "figures.py": ["arm.png, joints.png, torques.png"],
}


def test_every_example_is_listed():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(EXPECT)


@pytest.mark.parametrize("name", sorted(EXPECT))
def test_example_runs(name, tmp_path):
    proc = subprocess.run([sys.executable, str(EXAMPLES / name), str(tmp_path)], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    for text in EXPECT[name]:
        assert text in proc.stdout, (text, proc.stdout)


def test_the_readme_python_tour_runs(tmp_path):
    """The README's Python block, run as it is written (a newcomer pastes it)."""
    import re

    text = (EXAMPLES.parent / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks
    code = "\n".join(blocks) + "\nprint(sols.q.shape, sols.branches[0], sols.reaches.any(axis=-1).all())\n"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "(1000, 8, 6) front-up-noflip True" in proc.stdout and "front-down" in proc.stdout


def test_the_readme_command_line_tour_runs(tmp_path):
    """Every command of the README's command-line tour, in order, in a fresh folder, exits 0. (The two
    `kinedyn analyze` lines are left to tests/test_report.py, which runs them as they are written.)"""
    import shlex

    text = (EXAMPLES.parent / "README.md").read_text()
    block = text.split("### Command line", 1)[1].split("```", 2)[1]
    commands = [line.split("#")[0].strip() for line in block.strip().splitlines()]
    commands = [c for c in commands if c]
    assert len(commands) > 15 and all(c.startswith("kinedyn") for c in commands)
    for cmd in commands:
        if cmd.startswith("kinedyn analyze"):
            continue
        argv = shlex.split(cmd)
        proc = subprocess.run([sys.executable, "-m", "kinedyn", *argv[1:]], capture_output=True, text=True,
                              timeout=120, cwd=tmp_path)
        assert proc.returncode == 0, (cmd, proc.stderr)
    assert (tmp_path / "line.csv").exists() and (tmp_path / "my_arm.urdf").exists()


def test_the_sizing_doc_python_blocks_run(tmp_path):
    """docs/sizing.md's Python blocks, run as written (with the example catalogue as motors.csv)."""
    import re
    import shutil

    import kinedyn

    text = (EXAMPLES.parent / "docs" / "sizing.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 2
    shutil.copy(Path(kinedyn.__file__).parent / "data" / "motors_example.csv", tmp_path / "motors.csv")
    code = "\n".join(blocks) + "\nprint(sz.feasible_ratios(cycle.joint(1), motor, efficiency=0.9), sel.feasible)\n"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "[15.37, 526.3]" in proc.stdout
