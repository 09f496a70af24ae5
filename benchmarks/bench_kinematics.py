"""Forward and inverse kinematics of the report's arm, side by side with Pinocchio and the Robotics
Toolbox, in one process. Run: ``python benchmarks/bench_kinematics.py`` (needs the ``bench`` extra).

Prints a markdown table of configurations (or targets) per second and ratios against Pinocchio.
"""

from __future__ import annotations

import sys
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _harness import best_time, table  # noqa: E402

import kinedyn as kd  # noqa: E402

N = 1_000_000
N_LOOP = 100_000  # peers called in a Python loop are timed on fewer items and reported per item


def pinocchio_model(robot):
    import pinocchio as pin

    from kinedyn.transforms import dh_matrix

    model = pin.Model()
    parent = 0
    for i, link in enumerate(robot.links):
        T = dh_matrix(link.alpha, link.a, link.offset, link.d)
        parent = model.addJoint(parent, pin.JointModelRZ(), pin.SE3(T[:3, :3], T[:3, 3]), f"j{i}")
    T = robot.T_tool
    model.addFrame(pin.Frame("tool", parent, 0, pin.SE3(T[:3, :3], T[:3, 3]), pin.FrameType.OP_FRAME))
    return model


def main() -> str:
    robot = kd.rrr()
    rng = np.random.default_rng(0)
    q = rng.uniform(-np.pi, np.pi, (N, 3))
    rows = []

    t = best_time(lambda: kd.fk(robot, q), repeat=5)
    rows.append(("fk, batch of 1M (full 4x4 pose)", "kinedyn", N / t, 5e6))
    single = min(timeit.repeat(lambda: kd.fk(robot, q[0]), number=2000, repeat=5)) / 2000
    rows.append(("fk, one configuration", "kinedyn", 1 / single, 1 / 20e-6))

    import pinocchio as pin

    model = pinocchio_model(robot)
    data = model.createData()
    fid = model.getFrameId("tool")
    qs = q[:N_LOOP]

    def pin_loop():
        for qi in qs:
            pin.framesForwardKinematics(model, data, qi)
            data.oMf[fid]

    t = best_time(pin_loop, repeat=3)
    rows.append(("fk, batch of 1M (full 4x4 pose)", "Pinocchio (loop)", N_LOOP / t, None))
    single_pin = min(timeit.repeat(lambda: pin.framesForwardKinematics(model, data, q[0]), number=2000,
                                   repeat=5)) / 2000
    rows.append(("fk, one configuration", "Pinocchio (loop)", 1 / single_pin, None))

    try:
        import roboticstoolbox as rtb

        rtb_robot = rtb.DHRobot([rtb.RevoluteMDH(d=1.0), rtb.RevoluteMDH(alpha=np.pi / 2, offset=np.pi / 2),
                                 rtb.RevoluteMDH(a=3.0)], tool=__import__("spatialmath").SE3(3, 0, 0))
        qr = q[:20_000]
        t = best_time(lambda: rtb_robot.fkine(qr), repeat=2)
        rows.append(("fk, batch of 1M (full 4x4 pose)", "Robotics Toolbox fkine (batch)", len(qr) / t, None))
        assert np.allclose(rtb_robot.fkine(q[0]).A, kd.fk(robot, q[0]), atol=1e-12)
    except ImportError:
        print("roboticstoolbox not installed: its rows are left out", file=sys.stderr)

    if hasattr(kd, "ik"):
        targets = kd.fk(robot, q)[:, :3, 3]
        try:
            kd.ik(robot, targets[:10])
        except NotImplementedError:
            targets = None
        if targets is not None:
            t = best_time(lambda: kd.ik(robot, targets), repeat=3)
            rows.append(("ik, all four branches, batch of 1M", "kinedyn", N / t, 3e6))
            single = min(timeit.repeat(lambda: kd.ik(robot, targets[0]), number=1000, repeat=5)) / 1000
            rows.append(("ik, one target (all branches)", "kinedyn", 1 / single, 1 / 20e-6))
            try:
                import roboticstoolbox as rtb  # noqa: F811

                tg = [__import__("spatialmath").SE3(*p) for p in targets[:2000]]
                mask = [1, 1, 1, 0, 0, 0]
                t = best_time(lambda: [rtb_robot.ik_LM(T, mask=mask, q0=np.zeros(3)) for T in tg], repeat=1)
                rows.append(("ik, all four branches, batch of 1M", "Robotics Toolbox ik_LM (1 solution)",
                             len(tg) / t, None))
            except ImportError:
                pass
    # (the pose closed forms of the UR, KUKA and PUMA families beside EAIK: bench_ik_pose.py)
    return table("Kinematics, report's RRR arm", rows, reference="Pinocchio (loop)") + "\n\n" + puma_poses()


def puma_poses() -> str:
    """Tool-pose IK of the PUMA 560 (spherical wrist): kinedyn's closed form (all eight solutions) next
    to the Robotics Toolbox's closed form ``ikine_a`` (one configuration per call, in a loop)."""
    robot = kd.puma560()
    q = np.random.default_rng(2).uniform(-np.pi, np.pi, (100_000, 6))
    poses = kd.fk(robot, q)
    kd.ik(robot, poses[:10])
    case_b, case_1 = "pose ik, PUMA 560, batch of 100k", "pose ik, PUMA 560, one pose"
    rows = []
    t = best_time(lambda: kd.ik(robot, poses), repeat=3)
    rows.append((case_b, "kinedyn closed form (8 solutions)", len(poses) / t, None))
    single = min(timeit.repeat(lambda: kd.ik(robot, poses[0]), number=200, repeat=5)) / 200
    rows.append((case_1, "kinedyn closed form (8 solutions)", 1 / single, None))
    t = best_time(lambda: kd.ik(robot, poses[:200], method="numeric"), repeat=1)
    rows.append((case_b, "kinedyn numeric (multi-start)", 200 / t, None))
    try:
        import roboticstoolbox as rtb
        from spatialmath import SE3

        puma = rtb.models.DH.Puma560()
        tg = [SE3(T, check=False) for T in poses[:2000]]
        sol = puma.ikine_a(tg[0])
        assert np.allclose(puma.fkine(sol.q).A, poses[0], atol=1e-9)
        t = best_time(lambda: [puma.ikine_a(T) for T in tg], repeat=1)
        rows.append((case_b, "Robotics Toolbox ikine_a (loop)", len(tg) / t, None))
        single = min(timeit.repeat(lambda: puma.ikine_a(tg[0]), number=200, repeat=5)) / 200
        rows.append((case_1, "Robotics Toolbox ikine_a (loop)", 1 / single, None))
        ref = "Robotics Toolbox ikine_a (loop)"
    except ImportError:
        print("roboticstoolbox not installed: its rows are left out", file=sys.stderr)
        ref = "kinedyn closed form (8 solutions)"
    return table("Tool poses, PUMA 560 (poses per second; RTB ikine_a returns one of the eight)", rows,
                 reference=ref)


if __name__ == "__main__":
    print(main())
