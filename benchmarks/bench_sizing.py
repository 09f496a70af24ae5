"""Drive sizing: the report's study against a large motor catalogue.

Run: ``python benchmarks/bench_sizing.py``. Goal: the report's study (its motion and a 0.5 s hold)
against a 1,000-motor catalogue with 10 standard ratios each (10,000 drives per joint, 3 joints) in < 1 s,
and the exact feasible ratio interval of every one of the 1,000 motors (3,000 intervals) reported too.
The catalogue is random but seeded, scaled around the arm's needs so that some motors fit and some do not.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _harness import best_time  # noqa: E402

from kinedyn import sizing as sz  # noqa: E402
from kinedyn.io.study import default_study  # noqa: E402
from kinedyn.sizing.study import study_motions  # noqa: E402

RATIOS = [3, 5, 8, 10, 16, 25, 40, 50, 80, 100]


def catalogue(count=1000, seed=20261216):
    rng = np.random.default_rng(seed)
    rated = 10 ** rng.uniform(-3, 0, count)
    out = []
    for i, r in enumerate(rated):
        ws = rng.uniform(150, 600)
        out.append(sz.Motor(f"M{i:04d}", r, r * rng.uniform(2, 4), ws, ws * rng.uniform(1.2, 1.5),
                            1e-4 * r ** 1.5 * rng.uniform(0.5, 2), 2.5 * r ** 0.7, price=float(rng.uniform(20, 300))))
    return out


def main() -> str:
    study = default_study()
    hist = [h for _, h in study_motions(study)]
    cycle = sz.duty_cycle(study.robot, hist, dwell=[0.5])
    motors = catalogue()
    sel = None

    def run():
        nonlocal sel
        sel = sz.select_drives(cycle, motors, ratios=RATIOS, efficiency=0.9, safety=1.5)

    s = best_time(run, repeat=3)

    def intervals():
        return [sz.feasible_ratios(cycle.joint(j), m, 0.9, safety=1.5) for j in range(3) for m in motors]

    si = best_time(intervals, repeat=1)
    fits = [j.feasible_count for j in sel.joints]
    lines = ["### Drive sizing (the report's study with a 0.5 s hold, 1,000 motors x 10 ratios, 3 joints)", "",
             "| case | seconds | target |", "|---|---:|---:|",
             f"| select_drives: 30,000 motor-ratio checks, best + runners-up per joint | {s:.3f} | "
             f"< 1 s ({'met' if s < 1 else 'NOT met'}) |",
             f"| feasible_ratios: the exact interval of all 1,000 motors on all 3 joints | {si:.3f} | - |", "",
             f"Motors that fit per joint: {fits[0]}, {fits[1]}, {fits[2]} of 1,000."]
    return "\n".join(lines)


if __name__ == "__main__":
    print(main())
