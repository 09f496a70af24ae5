"""What the IK holds along a Cartesian path: the task coordinates of one kind of arm.

A path gives the hand position p(s), 0 <= s <= 1. The task adds what else the arm's IK is asked
for at each instant, and turns the path's rates into joint rates exactly:

* :class:`PositionTask` (a 3-joint arm): the tool point only. ``J_v qd = pd``.
* :class:`PoseTask` (a 6-joint arm with a closed-form pose IK): the tool orientation too, ``R(s)``
  turned from the start's to the end's at a constant rate about one fixed axis (the slerp
  :class:`Slerp`; held when both are the same). ``J qd = [pd; w]`` with the world angular
  velocity ``w = k s'`` (k the slerp's rotation vector) and ``J qdd = [pdd; k s''] - Jdot qd``.
* :class:`PitchTask` (a 4-joint arm with a waist and three parallel pitch axes): the tool's pitch
  too (:func:`~kinedyn.kinematics.inverse_lowdof.tool_pitch`), ``phi(s) = phi0 + s dphi`` (held
  when ``dphi = 0``; ``dphi`` the shorter way round). The pitch is the angle of the approach
  direction within the arm's plane, so its rate is the tool's angular velocity about the plane's
  normal ``n = r x u`` (r the plane's horizontal direction away from the waist axis, u up):
  ``phi' = n . w = n . J_w qd``; n turns with the waist, ``n' = (J_w,1 qd_1) x n``, so
  ``phi'' = n . (J_w qdd + Jdot_w qd) + n' . J_w qd``. The four rows ``[J_v; n . J_w]`` give
  ``qd`` and ``qdd`` as for the other tasks.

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


def rotation_array(R, name, error=InputError) -> np.ndarray:
    """A rotation matrix (3, 3) as given, checked: orthonormal to 1e-6 and det +1; refused with one
    ``error`` line (an InputError subclass) naming ``name``."""
    a = np.asarray(R, dtype=float)
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        raise error(f"{name} must be a finite rotation matrix (3, 3), got shape {a.shape}")
    if np.abs(a @ a.T - np.eye(3)).max() > 1e-6 or np.linalg.det(a) <= 0:
        raise error(f"{name} must be a rotation (orthonormal, det +1); it is not")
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

    def solve(self, st: State):
        """Every IK solution (an IKSolutions) at the states' targets."""
        from ...kinematics import ik

        return ik(self.robot, self.targets(st))

    def ik_branch(self, st: State, label):
        return _branch(self.solve(st), label)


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

    def solve(self, st: State):
        """Every IK solution (an IKSolutions) at the states' targets."""
        from ...kinematics import ik

        return ik(self.robot, self.targets(st))

    def ik_branch(self, st: State, label):
        return _branch(self.solve(st), label)


class PitchTask:
    """The tool point and pitch of a 4-joint pitch arm: position on the path, pitch linear in s."""

    kind = "pitch"

    def __init__(self, robot, start: float, end: float):
        import math

        self.robot = robot
        self.start = float(start)
        self.delta = math.remainder(float(end) - self.start, 2 * math.pi)  # the shorter way round
        g = robot.ik_geometry.lowdof
        self._up = g.up * np.asarray(g.h1, dtype=float)
        self._o1 = np.asarray(g.o1, dtype=float)

    @property
    def end(self) -> float:
        return self.start + self.delta

    def pitches(self, st: State) -> np.ndarray:
        """phi(s) (N,), rad."""
        return self.start + self.delta * st.s

    def pitch_rates(self, st: State):
        """phi' and phi'' (N,), rad/s and rad/s^2."""
        return self.delta * st.sd, self.delta * st.sdd

    def targets(self, st: State) -> np.ndarray:
        return st.p

    def waist_points(self, st: State) -> np.ndarray:
        return st.p

    def _normal(self, J, p):
        """n (N, 3): the unit normal ``r x u`` of the arm's plane, from joint 2's axis (J_w column 2)."""
        h = J[:, 3:, 1]
        r = np.cross(h, self._up)
        r /= np.linalg.norm(r, axis=1, keepdims=True)
        v = p - self._o1
        r *= np.where(np.einsum("ni,ni->n", r, v) < 0, -1.0, 1.0)[:, None]
        return np.cross(r, self._up)

    def _rows(self, q):
        from ...kinematics import fk, jacobian

        J = jacobian(self.robot, q)
        n = self._normal(J, fk(self.robot, q)[:, :3, 3])
        A = np.concatenate([J[:, :3, :], np.einsum("ni,nij->nj", n, J[:, 3:, :])[:, None, :]], 1)
        return A, J, n

    def jacobian(self, q) -> np.ndarray:
        """(N, 4, 4): ``[J_v; n . J_w]`` with the pitch row times the reach, m."""
        A = self._rows(q)[0]
        A[:, 3, :] *= self.robot.reach
        return A

    def rates(self, q, st: State):
        from ...kinematics.differential import jacobian_dot, solve_square

        A, J, n = self._rows(q)
        f, fd = self.pitch_rates(st)
        qd = solve_square(A, np.concatenate([st.pd, f[:, None]], 1))
        Jd = jacobian_dot(self.robot, q, qd)
        w = np.einsum("nij,nj->ni", J[:, 3:, :], qd)
        nd = np.cross(J[:, 3:, 0] * qd[:, :1], n)
        acc_v = st.pdd - np.einsum("nij,nj->ni", Jd[:, :3, :], qd)
        acc_f = fd - np.einsum("ni,nij,nj->n", n, Jd[:, 3:, :], qd) - np.einsum("ni,ni->n", nd, w)
        qdd = solve_square(A, np.concatenate([acc_v, acc_f[:, None]], 1))
        return qd, qdd

    def solve(self, st: State):
        """Every IK solution (an IKSolutions) at the states' positions and pitches."""
        from ...kinematics import ik

        return ik(self.robot, st.p, pitch=self.pitches(st))

    def ik_branch(self, st: State, label):
        return _branch(self.solve(st), label)


def _branch(sol, label):
    """One label's solutions (N, n) and where the branch reaches the target and is finite (N,): its
    geometry (``reaches``, not ``valid``), so that the path's own check says where a joint leaves
    its limits."""
    from ...kinematics.inverse_analytic import canonical_branch

    q, _ = sol.branch(label)
    ok = sol.reaches[..., sol.branches.index(canonical_branch(label))]
    return np.array(q, dtype=float), np.asarray(ok, dtype=bool) & np.all(np.isfinite(q), axis=-1)
