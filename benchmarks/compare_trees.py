"""Before/after timing of two kinedyn trees in one process, interleaved, process CPU time, best of N rounds.

Usage: ``python3 benchmarks/compare_trees.py OLD_PKG_PARENT NEW_SRC [rounds]`` where OLD_PKG_PARENT holds a copy
of the old ``kinedyn`` package renamed ``kinedyn_old`` (e.g. ``git archive REV | tar -x -C /tmp/old`` then
``mkdir /tmp/oldpkg && cp -r /tmp/old/src/kinedyn /tmp/oldpkg/kinedyn_old``) and NEW_SRC is a ``src`` folder.
On a shared machine this is far steadier than two runs of the benchmark scripts one after the other.
"""
import sys
import time

import numpy as np

sys.path.insert(0, sys.argv[1])
sys.path.insert(0, sys.argv[2])
import kinedyn_old as old
import kinedyn_old.dynamics
import kinedyn_old.trajectory.cartesian

import kinedyn as new  # noqa: E401
import kinedyn.dynamics
import kinedyn.trajectory.cartesian


def cases(kd):
    out = {}
    for make in (kd.rrr, kd.puma560):
        r = make()
        N = 65536
        q, qd, qdd = np.random.default_rng(0).uniform(-2, 2, (3, N, r.dof))
        tau = kd.dynamics.rnea(r, q, qd, qdd)
        k = r.name[:4]
        out[f"{k} rnea"] = (N, lambda r=r, q=q, qd=qd, qdd=qdd: kd.dynamics.rnea(r, q, qd, qdd))
        out[f"{k} M"] = (N, lambda r=r, q=q: kd.dynamics.mass_matrix(r, q))
        out[f"{k} fd"] = (N, lambda r=r, q=q, qd=qd, tau=tau: kd.dynamics.forward_dynamics(r, q, qd, tau))
        out[f"{k} fk"] = (N, lambda r=r, q=q: kd.fk(r, q))
        out[f"{k} jac"] = (N, lambda r=r, q=q: kd.jacobian(r, q))
        q0 = q[0]
        out[f"{k} fk1"] = (200, lambda r=r, q0=q0: [kd.fk(r, q0) for _ in range(200)])
    r = kd.rrr()
    line = kd.trajectory.cartesian.cartesian_line(r, [1.3, 1.3, 1.3], [2.0, 2.5, 2.5], 2.0, branch="front-down")
    tc = np.linspace(0, 2, 100000)
    out["line sample"] = (100000, lambda: line.sample(tc))
    out["line build"] = (1, lambda: kd.trajectory.cartesian.cartesian_line(r, [1.3, 1.3, 1.3], [2.0, 2.5, 2.5], 2.0,
                                                                            branch="front-down"))
    targets = kd.fk(r, np.random.default_rng(1).uniform(-3, 3, (65536, 3)))[:, :3, 3]
    out["ik rrr"] = (65536, lambda: kd.ik(r, targets))
    pu = kd.puma560()
    poses = kd.fk(pu, np.random.default_rng(2).uniform(-3, 3, (20000, 6)))
    out["pose ik puma"] = (20000, lambda: kd.ik(pu, poses))
    N = 65536
    qq = np.random.default_rng(0).uniform(-2, 2, (2, N, 3))
    out["repo C"] = (N, lambda: kd.dynamics.coriolis_matrix(r, qq[0], qq[1]))
    out["repo g"] = (N, lambda: kd.dynamics.gravity_torque(r, qq[0]))
    out["repo parts"] = (N, lambda: kd.dynamics.torque_components(r, qq[0], qq[1], qq[0]))
    return out

A, B = cases(old), cases(new)
best = {k: [np.inf, np.inf] for k in A}
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 5
for _ in range(rounds):
    for k in A:
        for side, c in ((0, A), (1, B)):
            n, f = c[k]
            t = time.process_time()
            f()
            dt = time.process_time() - t
            best[k][side] = min(best[k][side], dt)
for k, (a, b) in best.items():
    n = A[k][0]
    print(f"{k:12} before {n/a:12,.0f}/s after {n/b:12,.0f}/s  after/before {a/b:5.2f}")
