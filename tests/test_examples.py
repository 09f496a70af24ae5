"""Every script in examples/ runs as a user would run it, and prints what it promises; docs/sizing.md's
Python blocks run. (README's tours and every command in the docs: tests/test_doc_commands.py.)"""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
EXPECT = {
    "quickstart.py": ["front-down", "out of reach by 10.76 m", "(1000000, 3)", "[0.7303 0.2259 6.0577] m"],
    "report_motion.py": ["-2.6642", "1.7726", "-1.1817", "symmetric: True"],
    "custom_arm.py": ["my arm", "analytic", "4 valid solutions of 4 slots", "g(q)"],
    "simulate_tracking.py": ["tracking error: 0.050 rad at t = 0, "],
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
    if name == "simulate_tracking.py":  # the controller pulls the arm onto the path: "2.45e-07 rad at t = 1.5 s"
        final = float(re.search(r"rad at t = 0, (\S+) rad at t = 1.5 s", proc.stdout).group(1))
        assert final < 1e-5, proc.stdout
    if name == "figures.py":  # three real pictures, not blank canvases
        from PIL import Image

        for png in ("arm.png", "joints.png", "torques.png"):
            with Image.open(tmp_path / png) as im:
                gray = np.asarray(im.convert("L"), dtype=float)
            assert gray.shape[0] > 300 and gray.shape[1] > 300 and gray.std() > 10, (png, gray.shape, gray.std())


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
