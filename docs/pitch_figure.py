"""Draw docs/pitch.png: what the pitch of a 4-axis arm's tool is (docs/conventions.md).

Run from the repository: ``PYTHONPATH=src python docs/pitch_figure.py``. The arm is the desktop arm
of docs/conventions.md (waist, shoulder, elbow, wrist pitch; 0.25 / 0.30 / 0.25 / 0.10 m), solved by
``kinedyn.ik(robot, p, pitch=...)`` and drawn by forward kinematics in its plane.
"""

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import kinedyn as kd  # noqa: E402
from kinedyn import Frame, Link, Robot  # noqa: E402
from kinedyn.kinematics.forward import fk_frames  # noqa: E402


def desk_arm():
    links = [Link(alpha=0.0, a=0.0, d=0.25), Link(alpha=math.pi / 2, a=0.0, d=0.0), Link(alpha=0.0, a=0.30, d=0.0),
             Link(alpha=0.0, a=0.25, d=0.0)]
    return Robot(links, convention="mdh", tool=Frame.from_xyz_rpy((0.10, 0.0, 0.0)), name="desk arm")


def panel(ax, robot, p, pitch_deg, title):
    sol = kd.ik(robot, p, pitch=math.radians(pitch_deg))
    q, ok = sol.branch("front-up")
    assert ok
    F = fk_frames(robot, q)
    pts = F[[1, 2, 3, 4, 5], :3, 3]                 # waist foot, shoulder, elbow, wrist, tool point
    pts = np.vstack([[0.0, 0.0, 0.0], pts])
    r = np.hypot(pts[:, 0], pts[:, 1])              # the arm's plane: distance from the waist axis, height
    z = pts[:, 2]
    ax.axvline(0.0, color="0.6", ls="-.", lw=1)
    ax.text(0.01, 0.55, "waist axis", color="0.4", fontsize=8, rotation=90, va="top")
    ax.plot(r[:5], z[:5], "-o", color="tab:blue", lw=4, ms=7, solid_capstyle="round")
    ax.plot(r[4:], z[4:], "-", color="tab:orange", lw=5, solid_capstyle="butt")
    ax.plot(r[5], z[5], "o", color="k", ms=5)
    ax.annotate("tool point", (r[5], z[5]), (-58, 4) if pitch_deg > 0 else (8, -4), textcoords="offset points",
                fontsize=8)
    # the approach direction (the tool's x axis here: this arm's tool frame is set by an offset only)
    a = F[5, :3, 0]
    ar = (a[0] * pts[5, 0] + a[1] * pts[5, 1]) / max(r[5], 1e-12)
    ax.annotate("", (r[5] + 0.12 * ar, z[5] + 0.12 * a[2]), (r[5], z[5]),
                arrowprops=dict(arrowstyle="->", color="tab:red", lw=2))
    ax.text(r[5] + 0.13 * ar + 0.01, z[5] + 0.13 * a[2], "approach\ndirection", color="tab:red", fontsize=8)
    # the horizontal through the wrist, pointing away from the waist axis, and the angle
    ax.plot([r[4], r[4] + 0.16], [z[4], z[4]], "--", color="0.3", lw=1)
    ax.text(r[4] + 0.165, z[4], "horizontal,\naway from\nthe waist axis", fontsize=7, va="center", color="0.3")
    t = np.radians(np.linspace(0.0, pitch_deg, 40))
    ax.plot(r[4] + 0.07 * np.cos(t), z[4] + 0.07 * np.sin(t), color="tab:red", lw=1.2)
    mid = math.radians(pitch_deg / 2)
    ax.text(r[4] + 0.075 * math.cos(mid) + 0.01, z[4] + 0.075 * math.sin(mid) - 0.012, "pitch", color="tab:red",
            fontsize=8)
    ax.text(0.72, 0.56, f"pitch = {pitch_deg:+g} deg", color="tab:red", fontsize=10, ha="right", va="top")
    ax.axhline(0.0, color="k", lw=1)
    ax.set_title(title, fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlim(-0.05, 0.75)
    ax.set_ylim(-0.12, 0.6)
    ax.set_xlabel("distance from the waist axis (m)")
    ax.set_ylabel("height (m)")


def main(out=Path(__file__).with_name("pitch.png")):
    robot = desk_arm()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True)
    panel(axes[0], robot, np.array([0.45, 0.0, 0.35]), 30.0, "kd.ik(robot, p, pitch=math.radians(30)),\nfront-up")
    panel(axes[1], robot, np.array([0.40, 0.0, 0.10]), -90.0, "kinedyn ik 0.4 0 0.1 --pitch -90 --deg --robot desk4.toml,\nfront-up")
    fig.suptitle("pitch: the angle of the tool's approach direction from the horizontal (positive up)", fontsize=11)
    fig.savefig(out, dpi=110)
    return out


if __name__ == "__main__":
    print(main())
