"""The report's motion, done right: IK at both ends, a cubic in joint space, and the torques.

Run: python3 examples/report_motion.py
"""

import numpy as np

import kinedyn as kd

robot = kd.rrr()
q0, ok0 = kd.ik(robot, (1.3, 1.3, 1.3)).branch("front-down")
qf, okf = kd.ik(robot, (2.0, 2.5, 2.5)).branch("front-down")
assert ok0 and okf

motion = kd.cubic(q0, qf, duration=1.0)  # rest to rest
print("coefficients a_i0..a_i3 (one row per joint):")
print(np.round(motion.coefficients, 4))  # joint 2: -2.6642 + 1.7726 t^2 - 1.1817 t^3

t = np.arange(0.0, 1.0 + 1e-9, 0.01)
q, qd, qdd = motion.sample(t)  # (101, 3) each
parts = kd.torque_components(robot, q, qd, qdd)  # inertial, coriolis, gravity, friction, total
tau = parts["total"]
print("\npeak |tau| per joint (N m):", np.abs(tau).max(axis=0).round(4))
k = 50  # t = 0.5 s
print("at t = 0.5 s: tau =", tau[k].round(4), "= M q'' + C q' + g =",
      parts["inertial"][k].round(4), "+", parts["coriolis"][k].round(4), "+", parts["gravity"][k].round(4))

M = kd.mass_matrix(robot, q[k])
print("\nM(q) at t = 0.5 s is symmetric:", np.allclose(M, M.T), "\n", M.round(5))
