"""Run every benchmark in this folder in one process and write benchmarks/RESULTS.md.

Usage: ``python3 benchmarks/run_all.py`` (needs ``pip install '.[bench]'``). Each ``bench_*.py`` module
exposes ``main() -> str`` returning a markdown section. The machine is shared and noisy: the tables give
best-of-N rates and ratios against a peer measured in the same run; read the ratios, not the absolute rates.
"""

from __future__ import annotations

import datetime
import importlib
import platform
import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))


def main() -> None:
    names = sorted(p.stem for p in HERE.glob("bench_*.py"))
    sections = []
    for name in names:
        print(f"running {name} ...", file=sys.stderr)
        sections.append(importlib.import_module(name).main())
    import numpy as np

    import kinedyn

    head = [
        "# Benchmark results",
        "",
        f"Date: {datetime.date.today().isoformat()}. kinedyn {kinedyn.__version__}, numpy {np.__version__}, "
        f"Python {platform.python_version()}, {platform.machine()}, "
        f"{__import__('os').cpu_count()} cores (shared machine: compare ratios).",
        "",
        "Produced by `python3 benchmarks/run_all.py`. Rates are items per second, best of several runs;",
        "peers that have no batched API are called in a Python loop, which is how a user would call them.",
        "",
    ]
    text = "\n".join(head) + "\n\n".join(sections) + "\n"
    (HERE / "RESULTS.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
