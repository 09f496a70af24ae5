"""What the IK holds along a Cartesian path: the task coordinates of one kind of arm.

A path gives the hand position p(s), 0 <= s <= 1. The task adds what else the arm's IK is asked
for at each instant, and turns the path's rates into joint rates exactly:

* :class:`PositionTask` (a 3-joint arm): the tool point only. ``J_v qd = pd``.
* :class:`PoseTask` (a 6-joint arm with a closed-form pose IK): the tool orientation too, ``R(s)``
  turned from the start's to the end's at a constant rate about one fixed axis (the slerp
  :class:`Slerp`; held when both are the same). ``J qd = [pd; w]`` with the world angular
  velocity ``w = k s'`` (k the slerp's rotation vector) and ``J qdd = [pdd; k s''] - Jdot qd``.

Each task answers the same questions for the checks (:mod:`.checks`): the IK target and the
branch's solution at a batch of path states, the task Jacobian (square, rows in consistent units:
the angular rows times the arm's reach, so that its smallest singular value is a length like the
3-joint arm's translational one) and the point whose passage across joint 1's axis leaves q1
undetermined (the tool point; the wrist point of a 6R arm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import InputError


@dataclass(frozen=True, eq=False)
class State:
    """Path states at a batch of instants: the time law ``s, sd, sdd`` (N,) and the hand position,
    velocity and acceleration ``p, pd, pdd`` (N, 3) (m, m/s, m/s^2)."""

    s: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    p: np.ndarray
    pd: np.ndarray
    pdd: np.ndarray


def _rotation_vector(R) -> np.ndarray:
    """The rotation vector (3,) of a rotation matrix (3, 3): axis times angle in [0, pi]."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(R).as_rotvec()


def _exp(k, s) -> np.ndarray:
    """Rodrigues: the rotations (N, 3, 3) by ``s k`` for a rotation vector k (3,) and s (N,)."""
    angle = float(np.linalg.norm(k))
    N = s.shape[0]
    if angle == 0.0:
        return np.broadcast_to(np.eye(3), (N, 3, 3)).copy()
    u = k / angle
    K = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    th = (s * angle)[:, None, None]
    return np.eye(3) + np.sin(th) * K + (1.0 - np.cos(th)) * (K @ K)


@dataclass(frozen=True, eq=False)
class Slerp:
    """The tool orientation turned from ``start`` to ``end`` (each (3, 3)) at a constant rate about
    one fixed axis: ``R(s) = Exp(s k) start`` with ``k`` (3,) the world rotation vector of
    ``end start^T`` (the shorter way round, angle in [0, pi]; at exactly pi either way is the
    shorter, and scipy's choice is taken). ``start == end`` holds the orientation."""

    start: np.ndarray
    end: np.ndarray

    @property
    def rotation_vector(self) -> np.ndarray:
        """k (3,), rad: the world axis times the angle from start to end."""
        return _rotation_vector(self.end @ self.start.T)

    @property
    def angle(self) -> float:
        """rad, in [0, pi]."""
        return float(np.linalg.norm(self.rotation_vector))

    def __call__(self, s) -> np.ndarray:
        """R(s) (N, 3, 3) for s (N,)."""
        return _exp(self.rotation_vector, np.asarray(s, dtype=float)) @ self.start


def rotation_array(R, name) -> np.ndarray:
    """A rotation matrix (3, 3) as given, checked: orthonormal to 1e-6 and det +1."""
    a = np.asarray(R, dtype=float)
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        raise InputError(f"{name} must be a finite rotation matrix (3, 3), got shape {a.shape}")
    if np.abs(a @ a.T - np.eye(3)).max() > 1e-6 or np.linalg.det(a) <= 0:
        raise InputError(f"{name} must be a rotation (orthonormal, det +1); it is not")
    return a


class PositionTask:
    """The tool point of a 3-joint arm (see the module docstring)."""

    kind = "position"

    def __init__(self, robot):
        self.robot = robot

    def targets(self, st: State) -> np.ndarray:
        return st.p

    def waist_points(self, st: State) -> np.ndarray:
        return st.p

    def jacobian(self, q) -> np.ndarray:
        """(N, 3, 3): the translational Jacobian, m."""
        from ...kinematics import jacobian

        return jacobian(self.robot, q)[:, :3, :]

    def rates(self, q, st: State):
        from ...kinematics.differential import joint_rates

        return joint_rates(self.robot, q, st.pd, st.pdd)

    def ik_branch(self, st: State, label):
        return _ik_branch(self.robot, self.targets(st), label)


class PoseTask:
    """The tool pose of a 6-joint arm: position on the path, orientation by :class:`Slerp`."""

    kind = "pose"

    def __init__(self, robot, orientation: Slerp):
        self.robot = robot
        self.orientation = orientation
        self._k = orientation.rotation_vector
        self._wrist = np.asarray(robot.ik_geometry.pose.c_tool, dtype=float)

    def rotations(self, st: State) -> np.ndarray:
        return self.orientation(st.s)

    def angular(self, st: State):
        """World angular velocity and acceleration (N, 3), rad/s and rad/s^2."""
        return np.outer(st.sd, self._k), np.outer(st.sdd, self._k)

    def targets(self, st: State) -> np.ndarray:
        T = np.zeros(st.p.shape[:1] + (4, 4))
        T[:, :3, :3] = self.rotations(st)
        T[:, :3, 3] = st.p
        T[:, 3, 3] = 1.0
        return T

    def waist_points(self, st: State) -> np.ndarray:
        """The wrist point (N, 3): on joint 1's axis it leaves q1 undetermined."""
        return st.p + self.rotations(st) @ self._wrist

    def jacobian(self, q) -> np.ndarray:
        """(N, 6, 6): the geometric Jacobian with its angular rows times the reach, m."""
        from ...kinematics import jacobian

        J = jacobian(self.robot, q)
        J[:, 3:, :] *= self.robot.reach
        return J

    def rates(self, q, st: State):
        from ...kinematics.differential import pose_rates

        w, wd = self.angular(st)
        return pose_rates(self.robot, q, np.concatenate([st.pd, w], 1), np.concatenate([st.pdd, wd], 1))

    def ik_branch(self, st: State, label):
        return _ik_branch(self.robot, self.targets(st), label)


def _ik_branch(robot, target, branch):
    from ...kinematics import ik
    from ...kinematics.inverse_analytic import canonical_branch

    sol = ik(robot, target)
    q, _ = sol.branch(branch)
    # the branch's geometry (reaches, not valid): the path's own check says where a joint leaves its limits
    ok = sol.reaches[..., sol.branches.index(canonical_branch(branch))]
    return np.array(q, dtype=float), np.asarray(ok, dtype=bool) & np.all(np.isfinite(q), axis=-1)
