"""Simulate the report's arm tracking its motion with a computed-torque controller.

Run: python3 examples/simulate_tracking.py
"""

import numpy as np

import kinedyn as kd
from kinedyn.dynamics.forward import ComputedTorque

robot = kd.rrr()
q0, _ = kd.ik(robot, (1.3, 1.3, 1.3)).branch("front-down")
qf, _ = kd.ik(robot, (2.0, 2.5, 2.5)).branch("front-down")
motion = kd.cubic(q0, qf, 1.0)

start = q0 + np.array([0.05, -0.05, 0.05])  # start a little off the path
result = kd.simulate(robot, start, np.zeros(3), duration=1.5, controller=ComputedTorque(motion, kp=100, kd=20),
                     dt=0.01)
error = np.abs(result.q - motion.sample(result.t)[0]).max(axis=1)
print(f"tracking error: {error[0]:.3f} rad at t = 0, {error[-1]:.2e} rad at t = {result.t[-1]:.1f} s")
print("peak |tau| per joint (N m):", np.abs(result.tau).max(axis=0).round(4))
