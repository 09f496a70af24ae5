"""The closest pose an arm of fewer than 6 joints can take to a tool pose it cannot hold, when no closed
form covers the arm: the minimum of the numeric solver's weighted least-squares cost.

The cost is that of :func:`kinedyn.kinematics.inverse_lm.solve`, ``|e|^2`` with
``e = (sqrt(w_p) (p_target - p) / L, sqrt(w_o) phi)``: the position error over the arm's size L and the
rotation vector phi of ``R_target R^T``, each component times the root of its weight (1 without weights).
Levenberg-Marquardt from the numeric search's starts brings each start near a local minimum (it stops
when it stalls); the best end point of each target is then polished by Levenberg-Marquardt on the exact
gradient of the cost, with the rotation vector's rate ``-Jr^-1(phi) omega`` (the search uses the angular
rows alone, which are exact only where phi = 0, at a solution, not at a minimum where phi stays).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import inverse_lm as _lm
from .jacobian import _tool_and_jacobian

#: Polishing stops when an accepted step lowers the cost by less than this fraction of it.
POLISH_RTOL = 1e-14
POLISH_ITER = 200


@dataclass(frozen=True, eq=False)
class ClosestPose:
    """The closest poses for B targets: ``q`` (B, n), the tool's ``angle`` (rad) and ``distance`` (m) from
    the target there, and the weighted ``cost`` ``|e|^2`` (B,)."""

    q: np.ndarray
    angle: np.ndarray
    distance: np.ndarray
    cost: np.ndarray


def residual(robot, q, tp, tR, L, sw):
    """The cost's residual e (M, 6) at q (M, n) for targets ``tp`` (M, 3), ``tR`` (M, 3, 3), root weights
    ``sw`` (6,), and its exact Jacobian de/dq (M, 6, n), in joint units (prismatic columns per metre)."""
    pos, rot, J = _tool_and_jacobian(robot, q, rotation=True, angular=True)
    phi = _lm.rotation_vector(tR @ np.swapaxes(rot, -1, -2))
    e = np.concatenate([(tp - pos) * sw[:3] / L, phi * sw[3:]], -1)
    D = np.concatenate([-J[:, :3] * (sw[:3] / L)[:, None], -_lm.log_jacobian_inverse(phi, J[:, 3:]) * sw[3:, None]],
                       -2)
    return e, D


def _polish(robot, q, tp, tR, L, sw):
    """Levenberg-Marquardt on the exact residual from q (M, n) until a step gains less than
    :data:`POLISH_RTOL` of the cost (or :data:`POLISH_ITER` iterations). Returns q (M, n), cost (M,)."""
    n = robot.dof
    colscale = np.where(robot.revolute, 1.0, L)
    q = np.array(q, dtype=float)
    e, D = residual(robot, q, tp, tR, L, sw)
    cost = np.einsum("ij,ij->i", e, e)
    lam = np.full(q.shape[0], 1e-6)
    active = np.ones(q.shape[0], bool)
    for _ in range(POLISH_ITER):
        if not active.any():
            break
        Dw = D * colscale
        A = np.swapaxes(Dw, -1, -2) @ Dw
        scale = np.maximum(np.einsum("mii->m", A) / n, 1e-300)
        A += (lam * scale)[:, None, None] * np.eye(n)   # damping relative to J^T J's size
        step = -_lm.damped_step(A, np.einsum("mji,mj->mi", Dw, e)) * colscale
        qc = q + step
        ec, Dc = residual(robot, qc, tp, tR, L, sw)
        cc = np.einsum("ij,ij->i", ec, ec)
        acc = active & (cc < cost)
        gain = np.where(acc, cost - cc, 0.0)
        q[acc], e[acc], D[acc] = qc[acc], ec[acc], Dc[acc]
        cost = np.where(acc, cc, cost)
        lam = np.where(acc, np.maximum(lam * 0.3, 1e-15), lam * 10.0)
        active &= ~(acc & (gain <= POLISH_RTOL * cost)) & (lam < 1e10)
    return q, cost


def closest_pose(robot, tp, tR, starts, tol, max_iter, weights, L) -> ClosestPose:
    """The closest pose for each target ``tp`` (B, 3), ``tR`` (B, 3, 3): Levenberg-Marquardt
    (:func:`~kinedyn.kinematics.inverse_lm.solve`) from each of ``starts`` (B, S, n), the best end
    point by the cost, then polished on the exact gradient. Revolute joints wrapped to (-pi, pi]."""
    B, S, n = starts.shape
    rep = lambda a: np.repeat(a, S, axis=0)  # noqa: E731
    q, _, _, _ = _lm.solve(robot, rep(tp), rep(tR), starts.reshape(B * S, n), tol, max_iter, weights)
    sw = _lm.root_weights(weights, True)
    e, _ = residual(robot, q, rep(tp), rep(tR), L, sw)
    cost = np.einsum("ij,ij->i", e, e).reshape(B, S)
    best = q.reshape(B, S, n)[np.arange(B), np.argmin(cost, axis=-1)]
    q, cost = _polish(robot, best, tp, tR, L, sw)
    _lm.wrap_revolute(q, robot.revolute)
    pos, rot, _ = _tool_and_jacobian(robot, q, rotation=True, angular=False)
    angle = np.linalg.norm(_lm.rotation_vector(tR @ np.swapaxes(rot, -1, -2)), axis=-1)
    return ClosestPose(q=q, angle=angle, distance=np.linalg.norm(tp - pos, axis=-1), cost=cost)
