"""Wall time of what a user starts: `import kinedyn`, `kinedyn --help`, `kinedyn analyze` (fast and full);
and the size of the default report (report.html and the folder) against its limits.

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
        sizes = report_sizes(Path(tmp, "kinedyn-report"))
    out = ["### Commands (wall time of a fresh process, best of several)", "",
           "| command | seconds | target |", "|---|---:|---:|"]
    for name, sec, target in rows:
        tgt = "-" if target is None else f"< {target:g} s ({'met' if sec < target else 'NOT met'})"
        out.append(f"| {name} | {sec:.2f} | {tgt} |")
    out += ["", "### The default report's size (`kinedyn analyze`, with animations)", "",
            "| what | MB | limit |", "|---|---:|---:|"]
    for name, size, limit in sizes:
        out.append(f"| {name} | {size / 1e6:.2f} | < {limit / 1e6:g} MB ({'met' if size < limit else 'NOT met'}) |")
    out.append("\nreport.html inlines plotly.js once, gzip-compressed (about 2.3 MB), so that it opens offline.")
    return "\n".join(out)


#: Size limits of the default report (bytes): the single-file HTML page and the whole folder.
HTML_LIMIT, FOLDER_LIMIT = 4_000_000, 8_000_000


def report_sizes(folder: Path) -> list[tuple[str, int, int]]:
    """(what, bytes, limit) of a report folder: report.html and the folder as a whole."""
    folder_bytes = sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())
    return [("report.html", (folder / "report.html").stat().st_size, HTML_LIMIT),
            ("report folder (all files)", folder_bytes, FOLDER_LIMIT)]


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
    elif len(sys.argv) == 3 and sys.argv[1] == "--sizes":  # an existing report folder's sizes only
        for what, size, limit in report_sizes(Path(sys.argv[2])):
            print(f"{what}: {size / 1e6:.2f} MB (limit {limit / 1e6:g} MB: {'met' if size < limit else 'NOT met'})")
    else:
        print(main())
