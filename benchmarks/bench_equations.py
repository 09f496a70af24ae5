"""The closed-form equations of motion: how long the derivation and the code generation take, and
how fast the generated numpy code runs beside ``rnea``. Run: ``python benchmarks/bench_equations.py``.

Before/after: ``python benchmarks/bench_equations.py --against OLD_SRC [rounds]`` times each case of
:data:`CASES` in a fresh process (no sympy cache carried over), the old tree's ``src`` and this one's
in turn, round after round (interleaved, so that the machine's load falls on both alike), and prints
the CPU seconds of each and their ratios.

C of 6-axis arms: ``python benchmarks/bench_equations.py --codegen [OLD_SRC]`` times the C header of
the PUMA 560, UR5e, KR 6 R900 (link masses invented: KUKA publishes none) and a random 6R modified-DH
arm, each in a fresh process (CPU seconds: ``kinedyn equations --c`` as a user runs it), then the
compiler at ``cc -O2`` and the compiled ``tau`` in states per second beside ``kinedyn.rnea`` on a batch
and Pinocchio's ``rnea`` in a Python loop (every answer checked against rnea first). With OLD_SRC (a
``src`` folder of an earlier tree) the PUMA 560 alone is also run there, interleaved with this tree,
time-boxed (the earlier trees took 15 s to minutes per arm in common subexpressions of the expanded
closed forms).

Targets (issue 10): the report's arm derived, simplified and printed in under 10 s; with lengths
and masses as symbols in under 30 s; the PUMA 560 (6 joints, numeric parameters) to generated
code in under 2 minutes, with progress (now seconds: see ``--codegen``); the generated numpy tau of
the report's arm at least as fast per state as ``rnea`` on a 1e6 batch. Every generated answer is
checked against rnea first.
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

    puma = kd.puma560()
    code = _timed("PUMA 560, numbers: derived (expanded) and generated as C",
                  lambda: lagrange(puma, simplify=False).to_c(), 120, lines)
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


# -- C of 6-axis arms ----------------------------------------------------------------------------------
SIX_AXIS = ("puma560", "ur5e", "kr6_r900 with masses", "random 6R mdh")


def _six_axis(name):
    sys.path.insert(0, str(Path(__file__).parent.parent / "tests"))
    from test_codegen_six_axis import arm

    return arm(name)


def _header_case(name):
    """``kinedyn equations --c`` on one 6-axis arm, in this process (works with any tree's ``src``)."""
    import tempfile

    from kinedyn.cli import main as cli_main

    robot = _six_axis(name)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "arm.toml"
        kd.save_robot(robot, path)
        out = Path(tmp) / "eom.h"
        wall, cpu = time.perf_counter(), time.process_time()
        code = cli_main(["equations", "--robot", str(path), "--c", "-o", str(out), "--quiet"])
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        assert code == 0
        lines = len(out.read_text().splitlines())
    print(f"{cpu:.3f} {wall:.3f} {lines}")


def _run_header(src, name, timeout):
    import os
    import subprocess

    env = dict(os.environ, PYTHONPATH=src)
    try:
        out = subprocess.run([sys.executable, __file__, "--header", name], env=env, capture_output=True, text=True,
                             check=True, timeout=timeout).stdout.strip().splitlines()[-1].split()
    except subprocess.TimeoutExpired:
        return None
    return float(out[0]), float(out[1]), int(out[2])


def _compiled_tau(header, tmp):
    """The header's tau over a batch (a C loop), through ctypes: f(q, qd, qdd) (N, 6) -> (N, 6)."""
    import ctypes
    import subprocess

    (tmp / "eom.h").write_text(header)
    (tmp / "batch.c").write_text('#include "eom.h"\nvoid tau_batch(long N, const double *q, const double *qd, '
                                 'const double *qdd, double *out) { for (long k = 0; k < N; k++) '
                                 'eom_tau(q + 6 * k, qd + 6 * k, qdd + 6 * k, out + 6 * k); }\n')
    t = time.perf_counter()
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Werror", "-shared", "-fPIC", "batch.c", "-o", "libeom.so",
                    "-lm"], cwd=tmp, check=True, capture_output=True)
    t_cc = time.perf_counter() - t
    lib = ctypes.CDLL(str(tmp / "libeom.so"))
    ptr = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
    lib.tau_batch.argtypes = [ctypes.c_long, ptr, ptr, ptr, ptr]
    lib.tau_batch.restype = None

    def tau(q, qd, qdd):
        out = np.empty_like(q)
        lib.tau_batch(len(q), q, qd, qdd, out)
        return out

    return tau, t_cc


def codegen(old_src=None, rounds=2, timeout=120.0):
    """The C of the 6-axis arms (module docstring); returns markdown."""
    import os

    sys.path.insert(0, str(Path(__file__).parent.parent / "tests"))
    new_src = str(Path(__file__).parent.parent / "src")
    loads = [os.getloadavg()[0]]
    lines = ["### C of 6-axis arms (kinedyn equations --c)", "",
             "| arm | header (CPU, fresh process) | wall | lines | cc -O2 (wall) | tau: C (1e5 batch) | "
             "kinedyn.rnea (1e5 batch) | Pinocchio rnea (loop) |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name in SIX_AXIS:
        lines.append(_arm_row(name, new_src))
    loads.append(os.getloadavg()[0])
    if old_src:
        lines += ["", f"PUMA 560 header, this tree against {old_src} (CPU s, fresh processes, interleaved, "
                  f"old time-boxed at {timeout:.0f} s wall):", "", "| round | old | new | old/new |",
                  "|---|---:|---:|---:|"]
        for r in range(rounds):
            old = _run_header(old_src, "puma560", timeout)
            new = _run_header(new_src, "puma560", 600)
            o = f"{old[0]:.2f} s" if old else f"> {timeout:.0f} s wall"
            lines.append(f"| {r + 1} | {o} | {new[0]:.2f} s | {old[0] / new[0]:.1f}x |" if old else
                         f"| {r + 1} | {o} | {new[0]:.2f} s | - |")
            print(f"  round {r + 1}: old {o}, new {new[0]:.2f} s", file=sys.stderr)
        loads.append(os.getloadavg()[0])
    lines += ["", f"load average (1 min) {min(loads):.1f}-{max(loads):.1f} during the run"]
    return "\n".join(lines) + "\n"


def _arm_row(name, new_src):
    import tempfile

    from kinedyn.symbolic.codegen import c_source, generated

    cpu, wall, n_lines = _run_header(new_src, name, 600)
    robot = _six_axis(name)
    with tempfile.TemporaryDirectory() as tmp:
        tau_c, t_cc = _compiled_tau(c_source(generated(robot)), Path(tmp))
        N = 100_000
        q, qd, qdd = (np.ascontiguousarray(x) for x in np.random.default_rng(0).uniform(-2, 2, (3, N, 6)))
        ref = kd.rnea(robot, q, qd, qdd)
        assert np.allclose(tau_c(q, qd, qdd), ref, rtol=0, atol=1e-10 * max(1.0, float(np.abs(ref).max())))
        rate_c = N / best_time(lambda: tau_c(q, qd, qdd), repeat=3)
        rate_k = N / best_time(lambda: kd.rnea(robot, q, qd, qdd), repeat=3)
        rate_p = _pinocchio_rate(robot, q, qd, qdd, ref)
    print(f"  {name}: header {cpu:.2f} s CPU, cc {t_cc:.1f} s", file=sys.stderr)
    return (f"| {name} | {cpu:.2f} s | {wall:.2f} s | {n_lines:,} | {t_cc:.1f} s | {rate_c:,.0f}/s | "
            f"{rate_k:,.0f}/s | {rate_p} |")


def _pinocchio_rate(robot, q, qd, qdd, ref, count=20_000):
    try:
        import pinocchio as pin
        from test_pinocchio import pin_from_dh
    except ImportError:
        return "-"
    model = pin_from_dh(robot)
    data = model.createData()
    assert np.allclose(pin.rnea(model, data, q[3], qd[3], qdd[3]), ref[3], atol=1e-9)
    qs, qds, qdds = q[:count], qd[:count], qdd[:count]

    def loop():
        for a, b, c in zip(qs, qds, qdds, strict=True):
            pin.rnea(model, data, a, b, c)

    return f"{count / best_time(loop, repeat=3):,.0f}/s"


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--header":
        _header_case(sys.argv[2])
    elif len(sys.argv) > 1 and sys.argv[1] == "--codegen":
        print(codegen(sys.argv[2] if len(sys.argv) > 2 else None))
    elif len(sys.argv) > 2 and sys.argv[1] == "--case":
        _one_case(sys.argv[2])
    elif len(sys.argv) > 2 and sys.argv[1] == "--against":
        print(against(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 3))
    else:
        print(main())
