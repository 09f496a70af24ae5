"""Quick start: the report's arm, forward and inverse kinematics, the Jacobian.

Run: python3 examples/quickstart.py
"""

import numpy as np

import kinedyn as kd

robot = kd.rrr()  # the report's arm: L = (1, 3, 3) m, modified DH
print(robot)

q = np.array([0.3, -0.7, 1.1])
T = kd.fk(robot, q)  # (4, 4) pose of the hand in the world frame
print("\nhand at q =", q, "->", T[:3, 3].round(4), "m")

J = kd.jacobian(robot, q)  # (6, 3), rows [v; w]
print("hand velocity for q' = (0.1, 0, 0):", (J[:3] @ [0.1, 0, 0]).round(4), "m/s")
print("manipulability:", round(float(kd.manipulability(robot, q)), 4))

for target in [(1.3, 1.3, 1.3), (2.0, 2.5, 2.5)]:
    sol = kd.ik(robot, target)  # every branch, labelled
    print(f"\nIK for {target}:")
    print(sol)
    q_fd, ok = sol.branch("front-down")  # the branch the original report used
    assert ok and np.allclose(kd.fk(robot, q_fd)[:3, 3], target, atol=1e-12)

far = kd.ik(robot, (10.0, 10.0, 10.0))
print("\nunreachable:", far.reason)

# Batched: a million configurations in one call.
qs = np.random.default_rng(0).uniform(-np.pi, np.pi, (1_000_000, 3))
hands = kd.fk(robot, qs)[:, :3, 3]
print("\n1,000,000 hand positions, shape", hands.shape)
