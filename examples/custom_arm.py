"""Your own arm: build it from DH rows, save it as TOML, load it back, and use it.

Run: python3 examples/custom_arm.py [folder]   (writes my_arm.toml into folder, default: a temp folder)
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

import kinedyn as kd

# A 3-joint arm with a shoulder offset (d2 = 0.2 m), modified DH: a 3 kg pedestal cylinder, rods of 2 and 1.5 kg.
links = [
    kd.Link(alpha=0.0, a=0.0, d=0.5, inertial=kd.Inertial.from_spec(3.0, (0, 0, -0.25), {"cylinder": 0.05})),
    kd.Link(alpha=np.pi / 2, a=0.0, d=0.2, inertial=kd.Inertial.from_spec(2.0, (0.4, 0, 0), "rod")),
    kd.Link(alpha=0.0, a=0.8, d=0.0, inertial=kd.Inertial.from_spec(1.5, (0.3, 0, 0), "rod"),
            limits=(-2.5, 2.5)),
]
robot = kd.Robot(links, tool=kd.Frame.from_dh(a=0.6), name="my arm")
print(robot)

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp())
folder.mkdir(parents=True, exist_ok=True)
path = folder / "my_arm.toml"
kd.save_robot(robot, path)
assert kd.load_robot(path) == robot  # the round trip is exact
print(f"\nsaved to {path}")

target = (0.6, 0.5, 0.9)
sol = kd.ik(robot, target)  # closed form: this arm is of the waist-shoulder-elbow family
print(f"\nIK for {target} ({sol.method}):")
print(sol)

# Statics: the torque that holds the arm still at each solution.
for label, q in sol.solutions:
    print(f"{label:>11}: g(q) = {kd.gravity_torque(robot, q).round(3) + 0.0} N m")
