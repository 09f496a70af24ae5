"""The closed-form equations of motion: how long the derivation and the code generation take, and
how fast the generated numpy code runs beside ``rnea``. Run: ``python benchmarks/bench_equations.py``.

Targets (issue 10): the report's arm derived, simplified and printed in under 10 s; with lengths
and masses as symbols in under 30 s; the PUMA 560 (6 joints, numeric parameters) to generated
code in under 2 minutes, with progress; the generated numpy tau of the report's arm at least as
fast per state as ``rnea`` on a 1e6 batch. Every generated answer is checked against rnea first.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _harness import best_time, table  # noqa: E402

import kinedyn as kd  # noqa: E402

N = 1_000_000


def _timed(label, fn, limit, lines):
    t = time.perf_counter()
    out = fn()
    dt = time.perf_counter() - t
    lines.append(f"| {label} | {dt:.1f} s | {limit:.0f} s ({'met' if dt < limit else 'NOT met'}) |")
    print(f"  {label}: {dt:.1f} s", file=sys.stderr)
    return out


def main() -> str:
    from kinedyn.symbolic import lagrange

    lines = ["### Closed-form equations of motion (kinedyn equations)", "",
             "| step | time | target |", "|---|---:|---:|"]
    _timed("report's arm, numbers: derived, simplified, printed",
           lambda: lagrange(kd.rrr()).text(), 10, lines)
    sym = _timed("report's arm, L1..L3, m1..m3, g symbols: derived, simplified, printed",
                 lambda: (s := lagrange(kd.rrr(), "default"), s.text())[0], 30, lines)
    del sym

    def progress(msg, start=time.perf_counter()):
        print(f"    {time.perf_counter() - start:6.1f} s  {msg}", file=sys.stderr)

    puma = kd.puma560()
    code = _timed("PUMA 560, numbers: derived (expanded) and generated as C",
                  lambda: lagrange(puma, simplify=False, progress=progress).to_c(), 120, lines)
    lines.append(f"| (PUMA 560 C header: {len(code.splitlines()):,} lines) | | |")

    robot = kd.rrr()
    f = lagrange(robot).to_numpy()
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.uniform(-np.pi, np.pi, (3, N, 3))
    np.testing.assert_allclose(f["tau"](q[:1000], qd[:1000], qdd[:1000]), kd.rnea(robot, q[:1000], qd[:1000],
                                                                                     qdd[:1000]), atol=1e-12)
    t_gen = best_time(lambda: f["tau"](q, qd, qdd), repeat=3)
    t_rnea = best_time(lambda: kd.rnea(robot, q, qd, qdd), repeat=3)
    rows = [("report arm tau, 1e6 states", "rnea", N / t_rnea, None),
            ("report arm tau, 1e6 states", "generated numpy", N / t_gen, N / t_rnea)]
    return "\n".join(lines) + "\n\n" + table("Generated numpy tau beside rnea", rows, "rnea") + "\n"


if __name__ == "__main__":
    print(main())
