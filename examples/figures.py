"""Figures from Python: the arm, its joint motion and its torques, saved as PNG.

Run: python3 examples/figures.py [folder]   (default: a temp folder)
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

import kinedyn as kd
from kinedyn import viz

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp())
folder.mkdir(parents=True, exist_ok=True)
robot = kd.rrr()
q0, _ = kd.ik(robot, (1.3, 1.3, 1.3)).branch("front-down")
qf, _ = kd.ik(robot, (2.0, 2.5, 2.5)).branch("front-down")
t = np.linspace(0, 1, 101)
q, qd, qdd = kd.cubic(q0, qf, 1.0).sample(t)

fig = viz.plot_arm(robot, q[::20], path=kd.fk(robot, q)[:, :3, 3])
viz.save_figure(fig, folder / "arm.png")
fig = viz.plot_joints(t, q, qd, qdd)
viz.save_figure(fig, folder / "joints.png")
fig = viz.plot_torques(t, kd.torque_components(robot, q, qd, qdd))
viz.save_figure(fig, folder / "torques.png")
print("wrote", ", ".join(sorted(p.name for p in folder.glob("*.png"))), "to", folder)
