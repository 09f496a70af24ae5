"""Closed-form tool-pose IK per family (UR5e: three parallel axes; KUKA KR 6 R900: spherical wrist with a
shoulder offset; PUMA 560: spherical wrist), all eight branches, beside EAIK (subproblem decomposition,
C++) in the same run. Run: ``python benchmarks/bench_ik_pose.py [--before OLD_PKG_PARENT]`` (needs ``eaik``;
without it, its columns are left out).

Also a batch of the same 200,000 poses with every tenth moved out of reach (its position three times as far
from the base: those slots then hold each branch's nearest configuration, found by a search over q1), the
cost of a batch in which some poses cannot be reached; EAIK is not timed on it.

What a user does, timed whole: ``sol = kd.ik(robot, T)`` and then reading ``sol.q`` and ``sol.valid`` (the
joint limits and the angle rule are applied on that first read). Batched: 200,000 poses (input checks,
solve, result, q and valid) against EAIK's per-pose ``IK`` in a loop and its 2-thread ``IK_batched`` (on
50,000 poses, reported per pose; its solutions ``.Q`` read in the loop). One pose: one 4x4 against EAIK's
``IK(T)`` and its ``.Q``. ``--before`` adds an older kinedyn (the package ``kinedyn_old`` under
OLD_PKG_PARENT, e.g. main's ``src/kinedyn`` copied there) timed on the same poses, interleaved with this one.

Each number is the best of several rounds (the implementations take turns within a round), both as CPU time
of this process (all threads; ``time.process_time``) and as wall-clock time: on a shared machine the CPU time
moves less with the load, and the ratios measured in the same run are the numbers to compare across runs.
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


def _race(fns: dict, repeat: int, number: int = 1) -> dict:
    """{name: (wall, cpu)}: best seconds per call of each function over ``repeat`` rounds of ``number``
    calls, the functions taking turns within a round (so a change of load hits them alike)."""
    best = {name: [float("inf"), float("inf")] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            w, c = time.perf_counter(), time.process_time()
            for _ in range(number):
                fn()
            b = best[name]
            b[0], b[1] = min(b[0], (time.perf_counter() - w) / number), min(b[1], (time.process_time() - c) / number)
    return {name: tuple(b) for name, b in best.items()}


def eaik_robot(robot):
    """The same arm for EAIK (axes and offsets at q = 0); EAIK's tool frame is the world's at q = 0."""
    from eaik.IK_HP import HPRobot

    from kinedyn.kinematics.inverse_pose_geometry import zero_pose_axes

    h, o, T0 = zero_pose_axes(robot)
    flip = np.where(np.abs(np.cross(h, h[1])).sum(-1) < 1e-9, np.sign(h @ h[1]), 1.0)  # (see tests/test_ik_pose.py)
    P = np.vstack([o[0], np.diff(o, axis=0), T0[:3, 3] - o[-1]])
    return HPRobot(h * flip[:, None], P), T0[:3, :3]


ARMS = (("UR5e (three parallel axes)", "ur5e"), ("KUKA KR 6 R900 (spherical wrist, shoulder offset)", "kr6_r900"),
        ("PUMA 560 (spherical wrist)", "puma560"))


def _read(module, robot, target):
    """A user's call: solve, then read q and valid."""
    def call():
        sol = module.ik(robot, target)
        sol.q, sol.valid   # noqa: B018
    return call


def measure(name, eaik=True, old=None):
    """{(measure, clock): {implementation: value}} for one arm: batched poses/s and one-pose seconds."""
    robot = getattr(kd, name)()
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (N, 6))
    poses = kd.fk(robot, q)
    assert kd.ik(robot, poses[:10]).reaches.any(-1).all()   # (valid also asks for the joint limits)
    T = poses[7].copy()
    far = poses.copy()
    far[::10, :3, 3] *= 3.0 + 2.0 * robot.reach / np.maximum(np.linalg.norm(far[::10, :3, 3], axis=-1, keepdims=True),
                                                             1e-9)
    assert not kd.ik(robot, far[:10]).reachable[0] and kd.ik(robot, far[:10]).reachable[1:].all()
    batch, one = {"kinedyn": _read(kd, robot, poses)}, {"kinedyn": _read(kd, robot, T)}
    outside = {"kinedyn": _read(kd, robot, far)}
    if old is not None:
        old_robot = getattr(old, name)()
        assert np.allclose(old.fk(old_robot, q[:50]), poses[:50], atol=1e-12), "the old tree's arm differs"
        assert np.array_equal(old.ik(old_robot, T).valid, kd.ik(robot, T).valid)
        batch["before"], one["before"] = _read(old, old_robot, poses), _read(old, old_robot, T)
        outside["before"] = _read(old, old_robot, far)
    if eaik:
        bot, R0 = eaik_robot(robot)
        pe = poses[:N_EAIK].copy()
        pe[:, :3, :3] = pe[:, :3, :3] @ R0.T
        assert bot.IK(pe[0]).num_solutions() > 0
        Te = pe[7].copy()
        one["EAIK loop"] = lambda: bot.IK(Te).Q
    out = {}

    def put(what, impl, wall, cpu):
        for clock, v in (("cpu", cpu), ("wall", wall)):
            out.setdefault((what, clock), {})[impl] = v

    for impl, (wall, cpu) in _race(batch, 4).items():
        put("batch", impl, N / wall, N / cpu)
    for impl, (wall, cpu) in _race(outside, 2).items():
        put("outside", impl, N / wall, N / cpu)
    if eaik:
        for impl, (wall, cpu) in _race({"EAIK loop": lambda: [bot.IK(x).Q for x in pe],
                                        "EAIK IK_batched (2 threads)": lambda: bot.IK_batched(pe, 2)}, 3).items():
            put("batch", impl, N_EAIK / wall, N_EAIK / cpu)
    for impl, (wall, cpu) in _race(one, 7, ONE).items():
        put("one", impl, wall, cpu)
    return out


def _vs(ours, theirs, higher_is_better):
    if theirs is None:
        return "-"
    r = ours / theirs if higher_is_better else theirs / ours
    return f"{r:.2f}x" if r >= 1 else f"{r:.2f}x ({1 / r:.1f}x slower)"


def _num(v, fmt):
    return "-" if v is None else format(v, fmt)


def main(before: str | None = None) -> str:
    try:
        import eaik  # noqa: F401
        have = True
    except ImportError:
        have = False
        print("eaik not installed: its columns are left out", file=sys.stderr)
    old = None
    if before is not None:
        sys.path.insert(0, before)
        import kinedyn_old as old
    load0 = os.getloadavg()[0]
    lines = ["### Tool-pose closed forms by family: kd.ik and reading q and valid, beside EAIK in the same run",
             "",
             "| arm | measure | kinedyn | before | EAIK loop | EAIK IK_batched (2 threads) | kinedyn vs EAIK loop "
             "| kinedyn / before | target |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, name in ARMS:
        res = measure(name, have, old)
        for clock, cname in (("cpu", "per CPU second"), ("wall", "wall clock")):
            r = res[("batch", clock)]
            k, b = r["kinedyn"], r.get("before")
            ok = "met" if k >= RATE_TARGET else "NOT met"
            lines.append(f"| {label} | batch of 200k, all branches, q and valid read: poses/s {cname} | "
                         f"{k:,.0f} | {_num(b, ',.0f')} | {_num(r.get('EAIK loop'), ',.0f')} | "
                         f"{_num(r.get('EAIK IK_batched (2 threads)'), ',.0f')} | {_vs(k, r.get('EAIK loop'), True)} | "
                         f"{'-' if b is None else f'{k / b:.2f}x'} | {RATE_TARGET:,} ({ok}) |")
        for clock, cname in (("cpu", "per CPU second"), ("wall", "wall clock")):
            r = res[("outside", clock)]
            k, b = r["kinedyn"], r.get("before")
            lines.append(f"| {label} | batch of 200k, every tenth out of reach: poses/s {cname} | {k:,.0f} | "
                         f"{_num(b, ',.0f')} | - | - | - | {'-' if b is None else f'{k / b:.2f}x'} | - |")
        for clock, cname in (("cpu", "CPU"), ("wall", "wall clock")):
            r = res[("one", clock)]
            k, b, e = r["kinedyn"], r.get("before"), r.get("EAIK loop")
            ok = "met" if k <= LATENCY_TARGET else "NOT met"
            lines.append(f"| {label} | one pose, kd.ik + q + valid: us of {cname} | {k * 1e6:.1f} | "
                         f"{'-' if b is None else f'{b * 1e6:.1f}'} | {'-' if e is None else f'{e * 1e6:.1f}'} | - | "
                         f"{_vs(k, e, False)} | {'-' if b is None else f'{k / b:.2f}x'} | "
                         f"<= {LATENCY_TARGET * 1e6:.0f} ({ok}) |")
    lines += ["", f"(load average {load0:.1f} at the start of the run, {os.getloadavg()[0]:.1f} at the end; the "
              "'vs EAIK' column is kinedyn's rate over EAIK's, or EAIK's time over kinedyn's; 'kinedyn / before' "
              "is this tree's rate or time over the older one's)"]
    return "\n".join(lines)


if __name__ == "__main__":
    args = sys.argv[1:]
    print(main(args[args.index("--before") + 1] if "--before" in args else None))
