"""The arm as one chain of joint frames, for both DH conventions: stated once (``Robot.joint_frames``,
built with the robot), walked by forward kinematics, the Jacobians and the Newton-Euler recursions.

*Joint frame* i is reached from joint frame i - 1 (the base frame for i = 1) by a fixed
``Rx(alpha) Tx(a)`` and then the joint's own motion ``Rz(theta) Tz(d)`` (theta = theta0 + s q for
a revolute joint, d = d0 + s q for a prismatic one, s = the link's ``direction``, +1 or -1), so its
z axis is joint i's axis. This is the one place the joint value q enters the chain: every walk of it
(forward kinematics, the Jacobians, Newton-Euler) reads theta0, d0 and s from here, and turns a
DH-frame velocity about z into the joint's own by the same s (a joint axis ``s z``, a joint
torque ``s tau_z``).

- Modified DH (Craig): joint frame i is link i's frame and ``(alpha, a)`` are row i's, since
  ``T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`` (row i stores alpha_{i-1}, a_{i-1}).
- Standard DH: ``T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``, so ``(alpha, a)`` of joint
  frame i are row i-1's (none for i = 1), and link i's frame, at the link's far end, is joint
  frame i moved by ``Tx(a_i) Rx(alpha_i)`` (:attr:`JointFrames.link_offsets`); the last of those
  is folded into :attr:`JointFrames.T_joint_tool`.

``Rx Tx`` and ``Rz Tz`` commute, so either order of each pair is the same transform.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def snap(x: float) -> float:
    """A float with rounding noise around 0, 1 and -1 removed (cos(pi/2) -> 0.0), so that a right
    angle costs a swap, not products, and a zero term is skipped."""
    x = float(x)
    if abs(x) < 1e-15:
        return 0.0
    if abs(abs(x) - 1.0) < 1e-15:
        return math.copysign(1.0, x)
    return x


@dataclass(frozen=True)
class JointStep:
    """From joint frame i - 1 to joint frame i: ``Rx(alpha) Tx(a)`` then ``Rz(theta) Tz(d)``.

    ``ca, sa`` are cos and sin of alpha (snapped, see :func:`snap`), ``a`` in m. A revolute joint
    has theta = theta0 + s q (rad) and d = d0 (m); a prismatic one theta = theta0 and
    d = d0 + s q, with ``s = direction`` (+1.0 or -1.0: the joint turns the other way).
    """

    ca: float
    sa: float
    a: float
    revolute: bool
    theta0: float
    d0: float
    direction: float = 1.0


@dataclass(frozen=True)
class JointFrames:
    """The chain of one robot in joint-frame form (see the module docstring).

    Attributes
    ----------
    steps : tuple of JointStep
        One per joint.
    link_offsets : tuple of (ca, sa, a) or None
        Link i's frame in joint frame i as ``Tx(a) Rx(alpha)``: None for modified DH (they are the
        same frame), ``(cos alpha_i, sin alpha_i, a_i)`` of row i for standard DH.
    T_joint_tool : ndarray (4, 4)
        The tool in the last joint frame.
    """

    steps: tuple
    link_offsets: tuple
    T_joint_tool: np.ndarray


def _rx_tx(ca, sa, a):
    F = np.eye(4)
    F[1:3, 1:3] = [[ca, -sa], [sa, ca]]
    F[0, 3] = a
    return F


def joint_frames(links, convention, T_tool) -> JointFrames:
    """The joint-frame form of a chain of ``links`` in ``convention`` ("mdh" or "dh") with the
    tool at ``T_tool`` (4, 4) in the last link frame. Robot builds it once, as ``robot.joint_frames``."""
    mdh = convention == "mdh"
    steps, offsets = [], []
    for i, lk in enumerate(links):
        if mdh:
            alpha, a = lk.alpha, lk.a
        else:
            alpha, a = (links[i - 1].alpha, links[i - 1].a) if i > 0 else (0.0, 0.0)
        if lk.is_revolute:
            theta0, d0 = lk.theta + lk.offset, lk.d
        else:
            theta0, d0 = lk.theta, lk.d + lk.offset
        steps.append(JointStep(snap(math.cos(alpha)), snap(math.sin(alpha)), float(a),
                               bool(lk.is_revolute), float(theta0), float(d0), float(lk.direction)))
        offsets.append(None if mdh else (snap(math.cos(lk.alpha)), snap(math.sin(lk.alpha)), float(lk.a)))
    T = np.array(T_tool, dtype=float)
    if not mdh:
        T = _rx_tx(*offsets[-1]) @ T
    T.setflags(write=False)
    return JointFrames(tuple(steps), tuple(offsets), T)
