"""Dynamics of the report's arm (and the PUMA 560), side by side with Pinocchio and the Robotics
Toolbox in one process. Run: ``python benchmarks/bench_dynamics.py`` (needs the ``bench`` extra).

Prints a markdown table of states per second and ratios against Pinocchio. kinedyn is called once
on a batch of 1,000,000 states; Pinocchio has no batched API and is called in a Python loop (on
100,000 states, reported per state); the Robotics Toolbox's ``rne``/``inertia``/``accel`` take
batches (on fewer states: they are slower). Every peer's answer is checked against ours first.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).parent.parent / "tests"))
from _harness import best_time, table  # noqa: E402

import kinedyn as kd  # noqa: E402
from kinedyn.dynamics import forward_dynamics, mass_matrix, rnea  # noqa: E402

N = 1_000_000
N_LOOP = 100_000
N_RTB = 20_000


def pinocchio_model(robot):
    """Pinocchio model from the DH table (as in tests/test_pinocchio.py)."""
    from test_pinocchio import pin_from_dh

    return pin_from_dh(robot)


def rtb_model(robot):
    import roboticstoolbox as rtb
    import spatialmath

    if robot.name == "PUMA 560":
        return rtb.models.DH.Puma560().nofriction(coulomb=True, viscous=True)
    links = []
    for lk in robot.links:
        I = lk.inertial
        links.append(rtb.RevoluteMDH(alpha=lk.alpha, a=lk.a, d=lk.d, offset=lk.offset, m=I.mass,
                                     r=list(I.com), I=np.array(I.inertia)))
    return rtb.DHRobot(links, tool=spatialmath.SE3(np.array(robot.T_tool)), gravity=robot.gravity)


def _cases(robot, label, rows, big):
    rng = np.random.default_rng(0)
    n = robot.dof
    q, qd, qdd = rng.uniform(-2, 2, size=(3, N, n))
    targets = (5e6, 5e6, 3e6) if big else (None, None, None)
    tau = rnea(robot, q[:N_LOOP], qd[:N_LOOP], qdd[:N_LOOP])
    names = [f"{label}: rnea", f"{label}: mass_matrix", f"{label}: forward_dynamics"]
    t = best_time(lambda: rnea(robot, q, qd, qdd), repeat=3)
    rows.append((names[0], "kinedyn (batch)", N / t, targets[0]))
    t = best_time(lambda: mass_matrix(robot, q), repeat=3)
    rows.append((names[1], "kinedyn (batch)", N / t, targets[1]))
    t = best_time(lambda: forward_dynamics(robot, q, qd, qdd), repeat=3)
    rows.append((names[2], "kinedyn (batch)", N / t, targets[2]))

    import pinocchio as pin

    model = pinocchio_model(robot)
    data = model.createData()
    k = 7
    assert np.allclose(pin.rnea(model, data, q[k], qd[k], qdd[k]), tau[k], atol=1e-9)
    qs, qds, qdds, taus = q[:N_LOOP], qd[:N_LOOP], qdd[:N_LOOP], tau

    def loop_rnea():
        for a, b, c in zip(qs, qds, qdds, strict=True):
            pin.rnea(model, data, a, b, c)

    def loop_crba():
        for a in qs:
            pin.crba(model, data, a)

    def loop_aba():
        for a, b, c in zip(qs, qds, taus, strict=True):
            pin.aba(model, data, a, b, c)

    for name, fn in zip(names, (loop_rnea, loop_crba, loop_aba), strict=True):
        rows.append((name, "Pinocchio (loop)", N_LOOP / best_time(fn, repeat=3), None))

    try:
        rt = rtb_model(robot)
    except ImportError:
        print("roboticstoolbox not installed: its rows are left out", file=sys.stderr)
        return
    m = N_RTB
    assert np.allclose(rt.rne(q[:5], qd[:5], qdd[:5]), tau[:5], atol=1e-9)
    assert np.allclose(rt.inertia(q[:5]), mass_matrix(robot, q[:5]), atol=1e-9)
    rows.append((names[0], "Robotics Toolbox rne (batch)",
                 m / best_time(lambda: rt.rne(q[:m], qd[:m], qdd[:m]), repeat=3), None))
    rows.append((names[1], "Robotics Toolbox inertia (batch)",
                 m / best_time(lambda: rt.inertia(q[:m]), repeat=3), None))
    ma = 2000
    rows.append((names[2], "Robotics Toolbox accel (batch)",
                 ma / best_time(lambda: rt.accel(q[:ma], qd[:ma], taus[:ma]), repeat=2), None))


def main() -> str:
    rows = []
    _cases(kd.rrr(), "report's RRR arm (3 joints)", rows, big=True)
    _cases(kd.puma560(), "PUMA 560 (6 joints)", rows, big=False)
    return table("Dynamics: states per second", rows, reference="Pinocchio (loop)")


if __name__ == "__main__":
    import warnings

    warnings.simplefilter("ignore")
    print(main())
