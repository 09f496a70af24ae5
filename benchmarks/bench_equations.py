"""The closed-form equations of motion: how long the derivation and the code generation take, and
how fast the generated numpy code runs beside ``rnea``. Run: ``python benchmarks/bench_equations.py``.

Before/after: ``python benchmarks/bench_equations.py --against OLD_SRC [rounds]`` times each case of
:data:`CASES` in a fresh process (no sympy cache carried over), the old tree's ``src`` and this one's
in turn, round after round (interleaved, so that the machine's load falls on both alike), and prints
the CPU seconds of each and their ratios.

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


ARM4 = Path(__file__).parent.parent / "tests" / "data" / "engineer_arm.toml"


def _report_section(robot):
    """What the report's section derives and prints: the readable forms, each entry as LaTeX and MathML."""
    from kinedyn.report.sections.equations import readable_dynamics
    from kinedyn.symbolic import printing

    sd = readable_dynamics(robot)
    n = robot.dof
    exprs = [sd.M[i, j] for i in range(n) for j in range(i, n)] + list(sd.V) + list(sd.G)
    exprs += [e for b in sd.bodies for e in (b.kinetic, b.potential)]
    return [(printing.to_latex(e), printing.to_mathml("x", e)) for e in exprs]


#: name -> what it times (after ``import kinedyn``)
CASES = {
    "report's arm, numbers (kinedyn equations)": lambda: __import__("kinedyn.symbolic").symbolic.lagrange(
        kd.rrr()).text(),
    "report's arm, symbols (kinedyn equations --symbols default)": lambda: __import__(
        "kinedyn.symbolic").symbolic.lagrange(kd.rrr(), "default").text(),
    "report's arm, the report's section": lambda: _report_section(kd.rrr()),
    "4-axis arm, symbols (kinedyn equations --symbols default)": lambda: __import__(
        "kinedyn.symbolic").symbolic.lagrange(kd.load_robot(ARM4), "default").text(),
    "4-axis arm, the report's section": lambda: _report_section(kd.load_robot(ARM4)),
}


def _one_case(name):
    import sympy  # noqa: F401  (imported before the clock starts, as in a report run)

    wall, cpu = time.perf_counter(), time.process_time()
    CASES[name]()
    print(f"{time.process_time() - cpu:.3f} {time.perf_counter() - wall:.3f}")


def against(old_src, rounds=3):
    """Interleaved before/after of :data:`CASES` (module docstring); returns a markdown table."""
    import os
    import statistics
    import subprocess

    new_src = str(Path(__file__).parent.parent / "src")
    times = {name: {"old": [], "new": []} for name in CASES}
    loads = [os.getloadavg()[0]]
    for r in range(rounds):
        for name in CASES:
            for which, src in (("old", old_src), ("new", new_src)):
                env = dict(os.environ, PYTHONPATH=src)
                out = subprocess.run([sys.executable, __file__, "--case", name], env=env, capture_output=True,
                                     text=True, check=True).stdout.split()
                times[name][which].append(float(out[0]))
                print(f"  round {r + 1} {which} {name}: {out[0]} s CPU, {out[1]} s wall", file=sys.stderr)
        loads.append(os.getloadavg()[0])
    lines = [f"load average (1 min) {min(loads):.1f}-{max(loads):.1f} during the run; CPU seconds per case, "
             f"each in a fresh process, {rounds} rounds interleaved old/new", "",
             "| case | old (best) | new (best) | new/old per round | median |", "|---|---:|---:|---|---:|"]
    for name, t in times.items():
        ratios = [b / a for a, b in zip(t["old"], t["new"], strict=True)]
        lines.append(f"| {name} | {min(t['old']):.2f} s | {min(t['new']):.2f} s | "
                     f"{', '.join(f'{x:.2f}' for x in ratios)} | {statistics.median(ratios):.2f}x |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--case":
        _one_case(sys.argv[2])
    elif len(sys.argv) > 2 and sys.argv[1] == "--against":
        print(against(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 3))
    else:
        print(main())
