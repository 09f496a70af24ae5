"""Trajectory sampling and Cartesian paths through IK, side by side with the Robotics Toolbox.

Run: ``python benchmarks/bench_trajectory.py`` (the toolbox rows need the ``bench`` extra).
Prints a markdown table of samples (instants) per second.
Goals: a 3-joint trajectory at 1,000,000 instants in < 0.1 s; a Cartesian line of 100,000
samples through the IK (with exact joint velocities and accelerations) in < 0.2 s.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _harness import best_time, table  # noqa: E402

import kinedyn as kd  # noqa: E402
from kinedyn.trajectory import cubic, quintic, spline, trapezoidal  # noqa: E402
from kinedyn.trajectory.cartesian import cartesian_line  # noqa: E402

N = 1_000_000
N_CART = 100_000


def main() -> str:
    q0, qf = np.array([0.7854, -2.6642, 2.5102]), np.array([0.8961, -2.0733, 1.8813])
    t = np.linspace(0, 2.0, N)
    rows = []
    target = N / 0.1
    for name, traj in [("cubic", cubic(q0, qf, 2.0)), ("quintic", quintic(q0, qf, 2.0)),
                       ("trapezoidal", trapezoidal(q0, qf, 2.0)),
                       ("spline, 10 via points", spline(np.linspace(q0, qf, 10)
                                                        + 0.1 * np.sin(np.arange(10))[:, None],
                                                        durations=np.full(9, 2.0 / 9)))]:
        s = best_time(lambda traj=traj: traj.sample(t))
        rows.append((f"{name}, 3 joints, q/qd/qdd at 1M instants", "kinedyn", N / s, target))
    q1 = quintic(q0[:1], qf[:1], 2.0)
    s = best_time(lambda: q1.sample(t))
    rows.append(("quintic, 1 joint, q/qd/qdd at 1M instants", "kinedyn", N / s, None))
    tr1 = trapezoidal(q0[:1], qf[:1], 2.0)
    s = best_time(lambda: tr1.sample(t))
    rows.append(("trapezoidal, 1 joint, q/qd/qdd at 1M instants", "kinedyn", N / s, None))
    try:
        import roboticstoolbox as rtb

        s = best_time(lambda: rtb.jtraj(q0, qf, t), repeat=3)
        rows.append(("quintic, 3 joints, q/qd/qdd at 1M instants", "Robotics Toolbox jtraj", N / s, None))
        ref = rtb.jtraj(q0, qf, t[::1000])  # (jtraj scales time by t[-1])
        assert np.allclose(ref.q, quintic(q0, qf, t[::1000][-1])(t[::1000]), atol=1e-12)
        s = best_time(lambda: rtb.quintic(q0[0], qf[0], t), repeat=3)
        rows.append(("quintic, 1 joint, q/qd/qdd at 1M instants", "Robotics Toolbox quintic", N / s, None))
        s = best_time(lambda: rtb.trapezoidal(q0[0], qf[0], t), repeat=3)
        rows.append(("trapezoidal, 1 joint, q/qd/qdd at 1M instants", "Robotics Toolbox trapezoidal",
                     N / s, None))
        tt = t[::1000]
        ref = rtb.trapezoidal(q0[0], qf[0], tt)  # (duration tt[-1])
        assert np.allclose(ref.q, trapezoidal(q0[:1], qf[:1], tt[-1])(tt)[:, 0], atol=1e-12)
    except ImportError:
        print("roboticstoolbox not installed: its rows are left out", file=sys.stderr)

    robot = kd.rrr()
    a, b = [1.3, 1.3, 1.3], [2.0, 2.5, 2.5]
    tc = np.linspace(0, 2.0, N_CART)
    line = cartesian_line(robot, a, b, 2.0, branch="front-down")
    s = best_time(lambda: line.sample(tc))
    rows.append(("Cartesian line, 100k samples through IK (q, exact qd, qdd)", "kinedyn", N_CART / s,
                 N_CART / 0.2))
    s = best_time(lambda: cartesian_line(robot, a, b, 2.0, branch="front-down").sample(tc))
    rows.append(("Cartesian line, build + check + 100k samples", "kinedyn", N_CART / s, N_CART / 0.2))
    s = best_time(lambda: kd.ik(robot, line.sample_path(tc)[0]))
    rows.append(("IK alone, 100k targets (all four branches)", "kinedyn", N_CART / s, None))
    return table("Trajectories (samples per second)", rows, reference="kinedyn")


if __name__ == "__main__":
    print(main())
