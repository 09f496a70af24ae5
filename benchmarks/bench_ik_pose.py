"""Closed-form tool-pose IK per family (UR5e: three parallel axes; KUKA KR 6 R900: spherical wrist with a
shoulder offset; PUMA 560: spherical wrist), all eight branches, beside EAIK (subproblem decomposition,
C++) in the same run. Run: ``python benchmarks/bench_ik_pose.py`` (needs ``eaik``; without it, its
columns are left out).

Batched: ``kd.ik(robot, poses)`` on 200,000 poses (input checks, solve, result object) against EAIK's
per-pose ``IK`` in a loop and its 2-thread ``IK_batched`` (on 50,000 poses, reported per pose). One
pose: ``kd.ik(robot, T)`` for one 4x4 against EAIK's ``IK(T)``. Each number is the best of several
runs, both as CPU time of this process (all threads; ``time.process_time``) and as wall-clock time:
on a shared machine the CPU time moves less with the load, and the ratio to EAIK, measured in the same
run, is the number to compare across runs.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

import kinedyn as kd

N = 200_000
N_EAIK = 50_000   # EAIK is timed on fewer poses and reported per pose
ONE = 2_000       # one-pose calls per timing
RATE_TARGET = 200_000    # poses/s, batched, all branches
LATENCY_TARGET = 50e-6   # s, one pose


def _best(fn, repeat, number=1):
    """Best (wall, cpu) seconds per call of ``fn`` over ``repeat`` runs of ``number`` calls."""
    wall = cpu = float("inf")
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        for _ in range(number):
            fn()
        wall, cpu = min(wall, (time.perf_counter() - w) / number), min(cpu, (time.process_time() - c) / number)
    return wall, cpu


def eaik_robot(robot):
    """The same arm for EAIK (axes and offsets at q = 0); EAIK's tool frame is the world's at q = 0."""
    from eaik.IK_HP import HPRobot

    from kinedyn.kinematics.inverse_pose_geometry import zero_pose_axes

    h, o, T0 = zero_pose_axes(robot)
    flip = np.where(np.abs(np.cross(h, h[1])).sum(-1) < 1e-9, np.sign(h @ h[1]), 1.0)  # (see tests/test_ik_pose.py)
    P = np.vstack([o[0], np.diff(o, axis=0), T0[:3, 3] - o[-1]])
    return HPRobot(h * flip[:, None], P), T0[:3, :3]


ARMS = (("UR5e (three parallel axes)", kd.ur5e), ("KUKA KR 6 R900 (spherical wrist, shoulder offset)", kd.kr6_r900),
        ("PUMA 560 (spherical wrist)", kd.puma560))


def measure(make, eaik=True):
    """{(measure, clock): {implementation: value}} for one arm: batched poses/s and one-pose seconds."""
    robot = make()
    poses = kd.fk(robot, np.random.default_rng(3).uniform(-np.pi, np.pi, (N, 6)))
    assert kd.ik(robot, poses[:10]).reaches.any(-1).all()   # (valid also asks for the joint limits)
    out = {}

    def put(what, impl, wall, cpu):
        for clock, v in (("cpu", cpu), ("wall", wall)):
            out.setdefault((what, clock), {})[impl] = v

    wall, cpu = _best(lambda: kd.ik(robot, poses), 5)
    put("batch", "kinedyn", N / wall, N / cpu)
    T = poses[7].copy()
    wall, cpu = _best(lambda: kd.ik(robot, T), 5, ONE)
    put("one", "kinedyn", wall, cpu)
    if eaik:
        bot, R0 = eaik_robot(robot)
        pe = poses[:N_EAIK].copy()
        pe[:, :3, :3] = pe[:, :3, :3] @ R0.T
        assert bot.IK(pe[0]).num_solutions() > 0
        wall, cpu = _best(lambda: [bot.IK(x) for x in pe], 3)
        put("batch", "EAIK loop", N_EAIK / wall, N_EAIK / cpu)
        wall, cpu = _best(lambda: bot.IK_batched(pe, 2), 3)
        put("batch", "EAIK IK_batched (2 threads)", N_EAIK / wall, N_EAIK / cpu)
        Te = pe[7]
        wall, cpu = _best(lambda: bot.IK(Te), 5, ONE)
        put("one", "EAIK loop", wall, cpu)
    return out


def _vs(ours, theirs, higher_is_better):
    if theirs is None:
        return "-"
    r = ours / theirs if higher_is_better else theirs / ours
    return f"{r:.2f}x" if r >= 1 else f"{r:.2f}x ({1 / r:.1f}x slower)"


def main() -> str:
    try:
        import eaik  # noqa: F401
        have = True
    except ImportError:
        have = False
        print("eaik not installed: its columns are left out", file=sys.stderr)
    lines = ["### Tool-pose closed forms by family, beside EAIK in the same run",
             "",
             "| arm | measure | kinedyn | EAIK loop | EAIK IK_batched (2 threads) | kinedyn vs EAIK loop | target |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for label, make in ARMS:
        res = measure(make, have)
        for clock, name in (("cpu", "per CPU second"), ("wall", "wall clock")):
            r = res[("batch", clock)]
            ok = "met" if r["kinedyn"] >= RATE_TARGET else "NOT met"
            el, eb = (r.get(k) for k in ("EAIK loop", "EAIK IK_batched (2 threads)"))
            lines.append(f"| {label} | batch of 200k, all branches: poses/s {name} | {r['kinedyn']:,.0f} | "
                         f"{'-' if el is None else f'{el:,.0f}'} | {'-' if eb is None else f'{eb:,.0f}'} | "
                         f"{_vs(r['kinedyn'], r.get('EAIK loop'), True)} | {RATE_TARGET:,} ({ok}) |")
        for clock, name in (("cpu", "CPU"), ("wall", "wall clock")):
            r = res[("one", clock)]
            ok = "met" if r["kinedyn"] <= LATENCY_TARGET else "NOT met"
            e = r.get("EAIK loop")
            lines.append(f"| {label} | one pose: us of {name} | {r['kinedyn'] * 1e6:.1f} | "
                         f"{'-' if e is None else f'{e * 1e6:.1f}'} | - | {_vs(r['kinedyn'], e, False)} | "
                         f"<= {LATENCY_TARGET * 1e6:.0f} ({ok}) |")
    lines += ["", f"(load average {os.getloadavg()[0]:.1f} at the end of the run; the 'x' column is kinedyn's rate "
              "over EAIK's, or EAIK's time over kinedyn's)"]
    return "\n".join(lines)


if __name__ == "__main__":
    print(main())
