"""Closed-form tool-pose IK per family (UR5e: three parallel axes; KUKA KR 6 R900: spherical wrist with a
shoulder offset; PUMA 560: spherical wrist), all eight branches, beside EAIK (subproblem decomposition,
C++) in the same run. Run: ``python benchmarks/bench_ik_pose.py`` (needs ``eaik``).

Batched: ``kd.ik(robot, poses)`` on 200,000 poses (input checks, solve, result object) against EAIK's
per-pose ``IK`` in a loop and its 2-thread ``IK_batched``. One pose: ``kd.ik(robot, T)`` for one 4x4
against EAIK's ``IK(T)``. Rates are wall-clock best of several runs; the CPU-time rates beside them (this
process's CPU seconds, all threads) move less with the load of a shared machine.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _harness import table  # noqa: E402

import kinedyn as kd  # noqa: E402

N = 200_000
N_EAIK = 50_000   # EAIK is timed on fewer poses and reported per pose
ONE = 2_000       # one-pose calls per timing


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


def main() -> str:
    try:
        import eaik  # noqa: F401
    except ImportError:
        eaik = None
        print("eaik not installed: its rows are left out", file=sys.stderr)
    rows, cpu_rows = [], []
    for label, make in ARMS:
        robot = make()
        poses = kd.fk(robot, np.random.default_rng(3).uniform(-np.pi, np.pi, (N, 6)))
        sol = kd.ik(robot, poses[:10])
        assert sol.valid.any(-1).all()
        batch, one = f"{label}: batch of 200k, all branches", f"{label}: one pose"
        wall, cpu = _best(lambda poses=poses, robot=robot: kd.ik(robot, poses), 5)
        rows.append((batch, "kinedyn closed form", N / wall, 200_000))
        cpu_rows.append((batch, "kinedyn closed form", N / cpu, 200_000))
        T = poses[7].copy()
        wall, cpu = _best(lambda T=T, robot=robot: kd.ik(robot, T), 5, ONE)
        rows.append((one, "kinedyn closed form", 1 / wall, 1 / 50e-6))
        cpu_rows.append((one, "kinedyn closed form", 1 / cpu, 1 / 50e-6))
        if eaik is not None:
            bot, R0 = eaik_robot(robot)
            pe = poses[:N_EAIK].copy()
            pe[:, :3, :3] = pe[:, :3, :3] @ R0.T
            res = bot.IK(pe[0])
            assert res.num_solutions() > 0
            wall, cpu = _best(lambda pe=pe, bot=bot: [bot.IK(T) for T in pe], 3)
            rows.append((batch, "EAIK (loop)", N_EAIK / wall, None))
            cpu_rows.append((batch, "EAIK (loop)", N_EAIK / cpu, None))
            wall, cpu = _best(lambda pe=pe, bot=bot: bot.IK_batched(pe, 2), 3)
            rows.append((batch, "EAIK IK_batched (2 threads)", N_EAIK / wall, None))
            cpu_rows.append((batch, "EAIK IK_batched (2 threads)", N_EAIK / cpu, None))
            Te = pe[7]
            wall, cpu = _best(lambda Te=Te, bot=bot: bot.IK(Te), 5, ONE)
            rows.append((one, "EAIK (loop)", 1 / wall, None))
            cpu_rows.append((one, "EAIK (loop)", 1 / cpu, None))
    ref = "EAIK (loop)" if eaik is not None else "kinedyn closed form"
    return (table("Tool-pose closed forms by family (poses per second, all solutions; wall clock)", rows, reference=ref)
            + "\n\n" + table("The same, per CPU second of this process (all threads)", cpu_rows, reference=ref))


if __name__ == "__main__":
    print(main())
