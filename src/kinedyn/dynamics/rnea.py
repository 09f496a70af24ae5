"""Recursive Newton-Euler inverse dynamics, batched over leading axes: the fast path.

The recursion runs in the joint frames of ``robot.joint_frames`` (:mod:`kinedyn.model.chain`: joint
frame i is reached from joint frame i - 1 by ``Rx(alpha) Tx(a)`` then ``Rz(theta) Tz(d)``, for
modified and standard DH alike; standard-DH link inertias are moved into the joint frames once).
It is the same recursion as the plain one in :mod:`kinedyn.dynamics.reference` (Craig's, one
configuration, 3x3 matrices), which the tests hold it to, written for speed:

- chunks of B states at a time (:mod:`kinedyn._batch`), every quantity an array of shape (B,);
- vectors as :class:`~kinedyn.dynamics._ops.Vec` of such arrays, or of Python floats where a
  quantity is a constant of the robot (a link length, a mass, a zero velocity), with the
  arithmetic folding those constants: a term that is zero for the arm at hand costs nothing.
"""

from __future__ import annotations

import math

import numpy as np

from .._batch import chunks
from ..errors import InputError
from ..kinematics._input import joint_array
from ..model._validate import ModelError
from . import _ops as o
from ._ops import ZERO, Mat3, Vec, rot_to_child, rot_to_parent


class _Link:
    """One joint and the body it moves, in joint-frame form."""

    __slots__ = ("revolute", "flip", "ca", "sa", "a", "d0", "theta0", "ct", "st", "P", "m", "h", "I",
                 "rotor", "viscous", "coulomb", "coulomb_neg", "has_mass")


class _Model:
    """The robot's constants in joint-frame form (built per call: cheap, no cache)."""

    def __init__(self, robot, need_inertia=True):
        if need_inertia:
            require_inertia(robot)
        self.robot = robot
        self.n = robot.dof
        chain = robot.joint_frames
        self.links = []
        for lk, step, offset in zip(robot.links, chain.steps, chain.link_offsets, strict=True):
            L = _Link()
            L.revolute = step.revolute
            L.flip = step.direction < 0  # the joint turns the other way: q, qd, qdd, tau change sign
            L.ca, L.sa, L.a = step.ca, step.sa, step.a
            L.theta0, L.d0 = step.theta0, step.d0
            if L.revolute:  # theta moves; the origin of joint frame i in frame i - 1 is fixed
                L.ct = L.st = None
                L.P = Vec(L.a, o.mul(-L.sa, L.d0), o.mul(L.ca, L.d0))
            else:  # d moves
                L.ct, L.st = o.snap(math.cos(L.theta0)), o.snap(math.sin(L.theta0))
                L.P = None
            L.rotor = float(lk.motor_inertia * lk.gear_ratio**2)
            L.viscous, L.coulomb = float(lk.viscous), float(lk.coulomb)
            L.coulomb_neg = float(lk.coulomb_pair[0])
            m, c, Ic = 0.0, np.zeros(3), np.zeros((3, 3))
            if lk.inertial is not None:
                m, c, Ic = lk.inertial.mass, np.array(lk.inertial.com), np.array(lk.inertial.inertia)
                if offset is not None:  # standard DH: link frame -> joint frame, Tx(a_i) Rx(alpha_i)
                    R = _rx(offset[0], offset[1])
                    c = R @ c + np.array([offset[2], 0.0, 0.0])
                    Ic = R @ Ic @ R.T
            L.m, L.h, L.I = _about_origin(m, c, Ic)
            self.links.append(L)
        self.T_joint_tool = chain.T_joint_tool  # the tool in the last joint frame
        if robot.payload is not None:  # a rigid part of the last body
            pl = robot.payload
            T = self.T_joint_tool
            R, p = T[:3, :3], T[:3, 3]
            mp, hp, Ip = _about_origin(pl.mass, R @ pl.com + p, R @ pl.inertia @ R.T)
            L = self.links[-1]
            L.m, L.h = L.m + mp, L.h + hp
            L.I = Mat3([[L.I.rows[r][k] + Ip.rows[r][k] for k in range(3)] for r in range(3)])
        for L in self.links:
            L.has_mass = L.m != 0.0 or any(x != 0.0 for x in L.h) or any(
                x != 0.0 for row in L.I.rows for x in row)
        self.R_base = np.asarray(robot.T_world_base, dtype=float)[:3, :3]
        self.rotor = np.array([L.rotor for L in self.links])
        self.viscous = np.array([L.viscous for L in self.links])
        self.coulomb = np.array([L.coulomb for L in self.links])
        self.coulomb_neg = np.array([L.coulomb_neg for L in self.links])
        self.has_coulomb = bool(np.any(self.coulomb) or np.any(self.coulomb_neg))

    def a0(self, gravity):
        """Base-frame acceleration that stands in for gravity (the base accelerates upwards)."""
        g = self.R_base.T @ np.asarray(gravity, dtype=float)
        tiny = 1e-15 * float(np.max(np.abs(g)))
        return Vec(*(0.0 if abs(x) <= tiny else -float(x) for x in g))


def _rx(ca, sa):
    return np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]])


def _about_origin(m, c, Ic):
    """Mass, first moment ``h = m c`` (Vec) and inertia about the frame origin (Mat3), in floats."""
    c = np.asarray(c, dtype=float)
    Io = np.asarray(Ic, dtype=float) + m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    Io = 0.5 * (Io + Io.T)
    scale = float(np.max(np.abs(Io))) if Io.size else 0.0
    Io = np.where(np.abs(Io) <= 1e-15 * scale, 0.0, Io)
    return float(m), Vec(*(float(x) for x in m * c)), Mat3(Io)


def require_inertia(robot):
    """Raise ModelError naming the first link that has no mass properties."""
    for i, lk in enumerate(robot.links, 1):
        if lk.inertial is None:
            named = f" ({lk.name!r})" if lk.name and lk.name != f"link {i}" else ""
            raise ModelError(f"dynamics needs mass properties for every link: link {i}{named} has no inertial "
                             "(give each [[link]] of a robot file mass, com and inertia; `kinedyn init --preset "
                             "NAME FILE` writes a built-in arm as a file to edit)")


def _kin(model, qc):
    """Per joint (cos theta, sin theta, P) for a chunk, P the origin of joint frame i in frame
    i - 1; qc is a list of n (B,) arrays, or of n floats (one state)."""
    out = []
    for i, L in enumerate(model.links):
        qi = -qc[i] if L.flip else qc[i]
        if L.revolute:
            th = qi + L.theta0 if L.theta0 != 0.0 else qi
            if type(th) is float:
                out.append((math.cos(th), math.sin(th), L.P))
            else:
                out.append((np.cos(th), np.sin(th), L.P))
        else:
            d = qi + L.d0 if L.d0 != 0.0 else qi
            out.append((L.ct, L.st, Vec(L.a, o.mul(-L.sa, d), o.mul(L.ca, d))))
    return out


def _core(model, kin, qd, qdd, a0, start=0, stop=0, tip=None):
    """Newton-Euler recursion on one chunk: joint torques (forces for prismatic joints).

    qd, qdd: lists of n quantities (arrays (B,) or floats); a0: base acceleration (Vec).
    Links before ``start`` are taken to be at rest with zero acceleration (only valid with a0 = 0);
    torques are returned for joints ``stop``..n-1 (entries before ``stop`` are None).
    ``tip``: (force, moment) Vecs applied by the last joint frame's body on the environment, in
    last-joint-frame coordinates, moment about that frame's origin.

    qd, qdd and the torques are the joints' own: a joint that turns the other way (``flip``) moves
    by -qd about its frame's z axis, and its torque is minus the moment about z.
    """
    n = model.n
    links = model.links
    qd, qdd = _dh_rates(links, qd), _dh_rates(links, qdd)
    W, WD, A = [ZERO] * n, [ZERO] * n, [ZERO] * n
    w, wd, acc = ZERO, ZERO, a0  # angular velocity, its rate, origin acceleration (frame i - 1)
    # outward: velocities and accelerations of every joint frame, in its own coordinates
    for i in range(start, n):
        L = links[i]
        ct, st, P = kin[i]
        acc = acc + wd.cross(P) + w.cross(w.cross(P))  # of frame i's origin, in frame i - 1
        w, wd, acc = (rot_to_child(L.ca, L.sa, ct, st, w), rot_to_child(L.ca, L.sa, ct, st, wd),
                      rot_to_child(L.ca, L.sa, ct, st, acc))
        if L.revolute:  # wd += w x (qd z) + qdd z;  w += qd z  (z: the joint axis)
            wd = (wd + w.cross_z(qd[i])).plus_z(qdd[i])
            w = w.plus_z(qd[i])
        else:  # acc += 2 w x (qd z) + qdd z
            acc = (acc + w.cross_z(o.mul(2.0, qd[i]))).plus_z(qdd[i])
        W[i], WD[i], A[i] = w, wd, acc
    # inward: the force f and moment nm that body i - 1 exerts on body i, about frame i's origin
    tau = [None] * n
    f = nm = None
    if tip is not None:
        f, nm = tip
    for i in range(n - 1, stop - 1, -1):
        L = links[i]
        w, wd, acc = W[i], WD[i], A[i]
        if L.has_mass:  # Newton and Euler for body i about its frame origin (h = m c)
            F = L.m * acc + wd.cross(L.h) + w.cross(w.cross(L.h))
            N = L.I @ wd + w.cross(L.I @ w) + L.h.cross(acc)
        else:
            F = N = ZERO
        if f is not None:  # plus what body i passes on to body i + 1 (or the tool to the world)
            if i + 1 < n:
                child = links[i + 1]
                ct, st, P = kin[i + 1]
                f = rot_to_parent(child.ca, child.sa, ct, st, f)
                nm = rot_to_parent(child.ca, child.sa, ct, st, nm) + P.cross(f)
            F, N = F + f, N + nm
        f, nm = F, N
        t = N.z if L.revolute else F.z
        tau[i] = o.neg(t) if L.flip else t
    return tau


def _dh_rates(links, x):
    """Joint rates (list of n) as rates of the DH joint variables: minus where the joint turns the
    other way."""
    if not any(L.flip for L in links):
        return x
    return [o.neg(v) if L.flip else v for L, v in zip(links, x, strict=True)]


def _velocities(model, kin, qd):
    """Angular velocity and origin velocity (Vecs) of every joint frame, in its own coordinates."""
    w = v = ZERO
    out = []
    qd = _dh_rates(model.links, qd)
    for i, L in enumerate(model.links):
        ct, st, P = kin[i]
        v = v + w.cross(P)
        w, v = (rot_to_child(L.ca, L.sa, ct, st, x) for x in (w, v))
        if L.revolute:
            w = w.plus_z(qd[i])
        else:
            v = v.plus_z(qd[i])
        out.append((w, v))
    return out


def _full(x, B):
    """A constant as a (B,) array; with B None (the scalar path) a float."""
    if B is None:
        return float(x)
    return np.full(B, x) if type(x) is float else x


def _rows(arr):
    """(B, n) -> list of n contiguous (B,) arrays."""
    t = np.ascontiguousarray(arr.T)
    return list(t)


def _broadcast(robot, named, extra=()):
    """Validate joint arrays, broadcast their batch shapes; return (batch, [(N, n) arrays]).

    ``extra``: more arrays whose leading shapes take part (the tool wrench ``f_tip`` (..., 6))."""
    arrays = [joint_array(robot, v, name) for name, v in named]
    shapes = [a.shape[:-1] for a in arrays] + [e.shape[:-1] for e in extra]
    try:
        batch = np.broadcast_shapes(*shapes)
    except ValueError:
        desc = ", ".join([f"{name} {a.shape}" for (name, _), a in zip(named, arrays, strict=True)]
                         + [f"f_tip {e.shape}" for e in extra])
        raise InputError(f"batch shapes do not broadcast: {desc}") from None
    n = robot.dof
    flat = [np.broadcast_to(a, batch + (n,)).reshape(-1, n) for a in arrays]
    return batch, flat


def _tip_array(f_tip):
    arr = np.asarray(f_tip, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 6:
        raise InputError(f"f_tip must have shape (..., 6) [force; moment], got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError("f_tip must be finite")
    return arr


def _state_index(batch, flat):
    """The batch index (a tuple) of flat state number ``flat``; () for one unbatched state."""
    return tuple(int(v) for v in np.unravel_index(flat, batch)) if batch else ()


def overflow_error(func, batch, flat, inputs, extra=()):
    """The InputError (a ValueError) for a non-finite result at flat state ``flat``.

    ``inputs``: (name, (N, k) array) pairs, one row per state; ``extra``: (name, array) pairs
    shared by every state (gravity). The message names the largest input at that state.
    """
    sizes = [(float(np.max(np.abs(a[flat]))) if a.size else 0.0, name) for name, a in inputs]
    sizes += [(float(np.max(np.abs(a))) if np.size(a) else 0.0, name) for name, a in extra]
    big, who = max(sizes)
    culprits = [name for name, _ in inputs] + [name for name, _ in extra if name == who]
    names = ", ".join(culprits)
    verb = "is" if len(culprits) == 1 else "are"
    where = f"{func}: the result overflowed at state index {_state_index(batch, flat)}"
    if big >= 1e100:
        return InputError(f"{where}: {names} {verb} too large (|{who}| up to {big:.3g})")
    return InputError(f"{where}: the robot's masses, lengths or inertias are too large "
                      f"(the inputs are modest: |{who}| up to {big:.3g})")


def check_finite(func, out, batch, inputs, extra=()):
    """Raise :func:`overflow_error` unless every entry of ``out`` (N, ...) is finite."""
    if np.isfinite(out).all():
        return
    N = out.shape[0]
    bad = ~np.isfinite(out.reshape(N, -1)).all(axis=1)
    raise overflow_error(func, batch, int(np.argmax(bad)), inputs, extra)


def gravity_vector(robot, gravity):
    if gravity is None:
        return np.asarray(robot.gravity, dtype=float)
    g = np.asarray(gravity, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise InputError(f"gravity must be a finite vector of shape (3,) in m/s^2, got {gravity!r}")
    return g


def joint_friction(model, qd):
    """Friction torque viscous * qd + Coulomb (``coulomb`` for qd > 0, ``-coulomb_negative`` for
    qd < 0, 0 at rest), broadcast over qd (..., n)."""
    out = np.zeros_like(qd)
    if np.any(model.viscous):
        out += model.viscous * qd
    if model.has_coulomb:
        out += np.where(qd > 0, model.coulomb, 0.0) - np.where(qd < 0, model.coulomb_neg, 0.0)
    return out


def rnea(robot, q, qd, qdd, gravity=None, f_tip=None):
    """Inverse dynamics by the recursive Newton-Euler algorithm.

    ``tau = M(q) qdd + C(q, qd) qd + g(q) + friction(qd) + J(q)^T f_tip``, where M includes
    each joint's reflected rotor inertia ``motor_inertia * gear_ratio**2`` on its diagonal and
    friction is ``viscous * qd`` plus Coulomb friction (``coulomb`` for qd > 0,
    ``-coulomb_negative`` for qd < 0) per joint. A payload (``robot.payload``)
    is part of the last link.

    Parameters
    ----------
    robot : Robot
        Every link needs mass properties (``Link.inertial``).
    q, qd, qdd : array_like, shape (..., n)
        Joint positions (rad, m), velocities (rad/s, m/s) and accelerations (rad/s^2, m/s^2).
        The three batch shapes broadcast against each other.
    gravity : array_like (3,), optional
        Gravity acceleration in the world frame, m/s^2 (default ``robot.gravity``; pass zeros
        for none).
    f_tip : array_like, shape (..., 6), optional
        Wrench [force (N); moment (N m)] that the tool exerts on its environment, in world
        coordinates, the moment taken about the tool point. Broadcasts with the joint arrays.

    Returns
    -------
    tau : ndarray, shape (..., n)
        Joint torques (N m) and forces (N).

    Raises
    ------
    InputError (a ValueError)
        For bad input, and when finite inputs are so large that the result overflows (the
        message names the state index); never returns NaN or inf.
    """
    model = _Model(robot)
    extra = () if f_tip is None else (_tip_array(f_tip),)
    batch, (q2, qd2, qdd2) = _broadcast(robot, (("q", q), ("qd", qd), ("qdd", qdd)), extra)
    n = robot.dof
    tip2 = None
    if f_tip is not None:
        tip2 = np.broadcast_to(extra[0], batch + (6,)).reshape(-1, 6)
    g = gravity_vector(robot, gravity)
    a0 = model.a0(g)
    N = q2.shape[0]
    out = np.empty((N, n))
    with np.errstate(over="ignore", invalid="ignore"):
        for s in chunks(N, width=n):
            kin = _kin(model, _rows(q2[s]))
            tip = None if tip2 is None else _tip_in_last_frame(model, q2[s], tip2[s])
            tau = _core(model, kin, _rows(qd2[s]), _rows(qdd2[s]), a0, tip=tip)
            for i in range(n):
                out[s, i] = tau[i]
        if np.any(model.rotor):
            out += model.rotor * qdd2
        if np.any(model.viscous) or model.has_coulomb:
            out += joint_friction(model, qd2)
    inputs = [("q", q2), ("qd", qd2), ("qdd", qdd2)] + ([] if tip2 is None else [("f_tip", tip2)])
    check_finite("rnea", out, batch, inputs, [("gravity", g)])
    return out.reshape(batch + (n,))



def _tip_in_last_frame(model, qc, wrench):
    """World-frame tool wrench (B, 6) -> (force, moment) in the last joint frame."""
    from ..kinematics.forward import fk

    R = fk(model.robot, qc)[:, :3, :3]  # world <- tool
    f_t = np.einsum("bji,bj->bi", R, wrench[:, :3])
    m_t = np.einsum("bji,bj->bi", R, wrench[:, 3:])
    Rt, pt = model.T_joint_tool[:3, :3], model.T_joint_tool[:3, 3]
    f = f_t @ Rt.T
    m = m_t @ Rt.T + np.cross(pt, f)
    return Vec(*np.ascontiguousarray(f.T)), Vec(*np.ascontiguousarray(m.T))
