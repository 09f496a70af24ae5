"""Wall time of what a user starts: `import kinedyn`, `kinedyn --help`, `kinedyn analyze` (fast and full).

Each is a fresh process (as a user runs it), best of a few runs, next to the bare interpreter's start-up
on the same machine in the same run, so the table shows what kinedyn itself adds.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _walls(argv, repeat=3, cwd=None) -> list[float]:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True, cwd=cwd)
        times.append(time.perf_counter() - t)
    return sorted(times)


def _wall(argv, repeat=3, cwd=None) -> float:
    return _walls(argv, repeat, cwd)[0]


def _compile_package() -> None:
    """Byte-compile kinedyn as ``pip install`` does, so that a source checkout run with
    PYTHONDONTWRITEBYTECODE does not time the compiler."""
    import compileall

    import kinedyn

    compileall.compile_dir(str(Path(kinedyn.__file__).parent), quiet=1)


def main() -> str:
    py = sys.executable
    kd = [py, "-m", "kinedyn"]
    rows = [("python3 -c pass (interpreter start-up)", _wall([py, "-c", "pass"], 5), None),
            ("python3 -c 'import numpy'", _wall([py, "-c", "import numpy"], 5), None),
            ("python3 -c 'import kinedyn'", _wall([py, "-c", "import kinedyn"], 5), 0.2),
            ("kinedyn --help", _wall(kd + ["--help"], 5), 0.3)]
    _compile_package()
    with tempfile.TemporaryDirectory() as tmp:
        fast = _walls(kd + ["analyze", "--no-animation", "--quiet", "--force"], 5, cwd=tmp)
        rows.append(("kinedyn analyze --no-animation", fast[0], 3.0))
        rows.append(("kinedyn analyze --no-animation (median of 5)", fast[len(fast) // 2], 3.0))
        rows.append(("kinedyn analyze (with animations)", _wall(kd + ["analyze", "--quiet", "--force"], 2, cwd=tmp),
                     20.0))
        size = sum(p.stat().st_size for p in Path(tmp, "kinedyn-report").rglob("*") if p.is_file())
    out = ["### Commands (wall time of a fresh process, best of several)", "",
           "| command | seconds | target |", "|---|---:|---:|"]
    for name, sec, target in rows:
        tgt = "-" if target is None else f"< {target:g} s ({'met' if sec < target else 'NOT met'})"
        out.append(f"| {name} | {sec:.2f} | {tgt} |")
    out.append(f"\nThe default report folder holds {size / 1e6:.1f} MB (report.html alone inlines plotly.js, "
               "about 4.7 MB, so that it opens offline).")
    return "\n".join(out)


def side_by_side(before: str, repeat: int = 5) -> str:
    """`kinedyn analyze --no-animation` with the source folder ``before`` (e.g. an older checkout's src/)
    and with this tree's, run alternately in one session so both see the same machine load."""
    import os

    py = sys.executable
    here = str(Path(__file__).resolve().parents[1] / "src")
    argv = [py, "-m", "kinedyn", "analyze", "--no-animation", "--quiet", "--force"]
    import compileall

    for src in (before, here):  # as pip install does: no run times the compiler
        compileall.compile_dir(os.path.join(src, "kinedyn"), quiet=1)
    times: dict = {"before": [], "after": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeat):
            for label, src in (("before", before), ("after", here)):
                env = dict(os.environ, PYTHONPATH=src)
                t = time.perf_counter()
                subprocess.run(argv + ["-o", label], check=True, capture_output=True, cwd=tmp, env=env)
                times[label].append(time.perf_counter() - t)
    b, a, m = sorted(times["before"]), sorted(times["after"]), repeat // 2
    return ("| kinedyn analyze --no-animation | before (s) | after (s) | after / before |\n|---|---:|---:|---:|\n"
            f"| best of {repeat} | {b[0]:.2f} | {a[0]:.2f} | {a[0] / b[0]:.2f} |\n"
            f"| median of {repeat} | {b[m]:.2f} | {a[m]:.2f} | {a[m] / b[m]:.2f} |")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--before":
        print(side_by_side(sys.argv[2]))
    else:
        print(main())
