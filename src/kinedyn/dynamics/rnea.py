"""Recursive Newton-Euler inverse dynamics, batched over leading axes.

Internally every arm, modified or standard DH, is one chain of *joint frames*: joint frame i
is reached from joint frame i-1 (the base frame for i = 1) by a fixed ``Rx(alpha) Tx(a)`` and then
the joint's own motion ``Rz(theta) Tz(d)`` (theta = q + offset for a revolute joint, d = q +
offset for a prismatic one), so its z axis is joint i's axis. For modified DH, joint frame i is
link i's frame and ``(alpha, a)`` are row i's. For standard DH, ``(alpha, a)`` are row i-1's
(none for i = 1), and link i's frame (at the far end) is joint frame i moved by
``Tx(a_i) Rx(alpha_i)``; link inertias given in that frame are moved into joint frame i once.

The recursion runs in joint-frame coordinates, component by component on arrays of shape (B,)
for chunks of B states, with the robot's constants folded in (see ``_ops``): it is the general
algorithm for any n, unrolled by Python over links and vector components.
"""

from __future__ import annotations

import math

import numpy as np

from ..kinematics._input import joint_array
from . import _ops as o

CHUNK = 16384  # states per pass: amortises the per-operation numpy overhead, still cache-sized
_ZERO3 = (0.0, 0.0, 0.0)


class _Link:
    __slots__ = ("revolute", "ca", "sa", "a", "d0", "theta0", "ct", "st", "P", "m", "h", "I",
                 "rotor", "viscous", "coulomb", "coulomb_neg", "has_mass")


class _Model:
    """The robot's constants in joint-frame form (built per call: cheap, no cache)."""

    def __init__(self, robot, need_inertia=True):
        if need_inertia:
            require_inertia(robot)
        self.robot = robot
        self.n = robot.dof
        mdh = robot.convention == "mdh"
        links = robot.links
        self.links = []
        for i, lk in enumerate(links):
            L = _Link()
            L.revolute = lk.is_revolute
            if mdh:
                alpha, a = lk.alpha, lk.a
            else:
                alpha, a = (links[i - 1].alpha, links[i - 1].a) if i > 0 else (0.0, 0.0)
            L.ca, L.sa, L.a = o.snap(math.cos(alpha)), o.snap(math.sin(alpha)), float(a)
            if L.revolute:
                L.theta0 = float(lk.theta + lk.offset)
                L.d0 = float(lk.d)
                L.ct = L.st = None
                L.P = (L.a, o.mul(-L.sa, L.d0), o.mul(L.ca, L.d0))
            else:
                L.theta0 = float(lk.theta)
                L.d0 = float(lk.d + lk.offset)
                L.ct, L.st = o.snap(math.cos(L.theta0)), o.snap(math.sin(L.theta0))
                L.P = None
            L.rotor = float(lk.motor_inertia * lk.gear_ratio**2)
            L.viscous, L.coulomb = float(lk.viscous), float(lk.coulomb)
            L.coulomb_neg = float(lk.coulomb_pair[0])
            m, c, Ic = 0.0, np.zeros(3), np.zeros((3, 3))
            if lk.inertial is not None:
                m, c, Ic = lk.inertial.mass, np.array(lk.inertial.com), np.array(lk.inertial.inertia)
                if not mdh:  # link frame -> joint frame: Tx(a_i) Rx(alpha_i)
                    R = _rx(lk.alpha)
                    c = R @ c + np.array([lk.a, 0.0, 0.0])
                    Ic = R @ Ic @ R.T
            L.m, L.h, L.I = _about_origin(m, c, Ic)
            self.links.append(L)
        # tool pose in the last joint frame
        T = np.asarray(robot.T_tool, dtype=float)
        if not mdh:
            last = links[-1]
            F = np.eye(4)
            F[:3, :3] = _rx(last.alpha)
            F[0, 3] = last.a
            T = F @ T
        self.T_joint_tool = T
        if robot.payload is not None:
            pl = robot.payload
            R, p = T[:3, :3], T[:3, 3]
            mp, hp, Ip = _about_origin(pl.mass, R @ pl.com + p, R @ pl.inertia @ R.T)
            L = self.links[-1]
            L.m = L.m + mp
            L.h = tuple(x + y for x, y in zip(L.h, hp, strict=True))
            L.I = tuple(tuple(L.I[r][k] + Ip[r][k] for k in range(3)) for r in range(3))
        for L in self.links:
            L.has_mass = L.m != 0.0 or any(x != 0.0 for x in L.h) or any(
                x != 0.0 for row in L.I for x in row)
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
        return tuple(0.0 if abs(x) <= tiny else -float(x) for x in g)


def _rx(alpha):
    c, s = o.snap(math.cos(alpha)), o.snap(math.sin(alpha))
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _about_origin(m, c, Ic):
    """Mass, first moment m c and inertia about the frame origin, as Python floats."""
    c = np.asarray(c, dtype=float)
    Io = np.asarray(Ic, dtype=float) + m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    Io = 0.5 * (Io + Io.T)
    scale = float(np.max(np.abs(Io))) if Io.size else 0.0
    Io = np.where(np.abs(Io) <= 1e-15 * scale, 0.0, Io)
    return (float(m), tuple(float(x) for x in m * c),
            tuple(tuple(float(x) for x in row) for row in Io))


def require_inertia(robot):
    """Raise ValueError naming the first link that has no mass properties."""
    for i, lk in enumerate(robot.links, 1):
        if lk.inertial is None:
            raise ValueError(f"dynamics needs mass properties for every link: link {i} "
                             f"({lk.name!r}) has no inertial (mass, com, inertia)")


def _kin(model, qc):
    """Per-link (ct, st, P) for a chunk; qc is a list of n (B,) arrays, or of n floats."""
    out = []
    for i, L in enumerate(model.links):
        if L.revolute:
            th = qc[i] + L.theta0 if L.theta0 != 0.0 else qc[i]
            if type(th) is float:
                out.append((math.cos(th), math.sin(th), L.P))
            else:
                out.append((np.cos(th), np.sin(th), L.P))
        else:
            d = qc[i] + L.d0 if L.d0 != 0.0 else qc[i]
            out.append((L.ct, L.st, (L.a, o.mul(-L.sa, d), o.mul(L.ca, d))))
    return out


def _core(model, kin, qd, qdd, a0, start=0, stop=0, tip=None):
    """Newton-Euler recursion on one chunk.

    qd, qdd: lists of n quantities (arrays (B,) or floats); a0: base acceleration (3 floats).
    Links before ``start`` are taken to be at rest with zero acceleration (only valid with a0 = 0);
    torques are returned for joints ``stop``..n-1 (entries before ``stop`` are None).
    ``tip``: (force, moment) applied by the last joint frame's body on the environment, in
    last-joint-frame coordinates, moment about that frame's origin.
    """
    n = model.n
    links = model.links
    W, WD, A = [_ZERO3] * n, [_ZERO3] * n, [_ZERO3] * n
    w, wd, acc = _ZERO3, _ZERO3, a0
    for i in range(start, n):
        L = links[i]
        ct, st, P = kin[i]
        b = o.vadd(acc, o.cross(wd, P))
        b = o.vadd(b, o.cross(w, o.cross(w, P)))
        wr = o.rotz_t(ct, st, o.rotx_t(L.ca, L.sa, w))
        wdr = o.rotz_t(ct, st, o.rotx_t(L.ca, L.sa, wd))
        br = o.rotz_t(ct, st, o.rotx_t(L.ca, L.sa, b))
        qdi, qddi = qd[i], qdd[i]
        if L.revolute:
            w = (wr[0], wr[1], o.add(wr[2], qdi))
            wd = (o.add(wdr[0], o.mul(qdi, wr[1])), o.sub(wdr[1], o.mul(qdi, wr[0])),
                  o.add(wdr[2], qddi))
            acc = br
        else:
            w, wd = wr, wdr
            q2 = o.mul(2.0, qdi)
            acc = (o.add(br[0], o.mul(q2, wr[1])), o.sub(br[1], o.mul(q2, wr[0])), o.add(br[2], qddi))
        W[i], WD[i], A[i] = w, wd, acc
    tau = [None] * n
    f = nm = None
    if tip is not None:
        f, nm = tip
    for i in range(n - 1, stop - 1, -1):
        L = links[i]
        w, wd, acc = W[i], WD[i], A[i]
        if L.has_mass:
            h, I = L.h, L.I
            F = o.vadd(o.vadd(o.vscale(L.m, acc), o.cross(wd, h)), o.cross(w, o.cross(w, h)))
            N = o.vadd(o.vadd(o.matvec(I, wd), o.cross(w, o.matvec(I, w))), o.cross(h, acc))
        else:
            F = N = _ZERO3
        if f is not None:
            if i + 1 < n:
                Ln = links[i + 1]
                ct, st, P = kin[i + 1]
                fr = o.rotx(Ln.ca, Ln.sa, o.rotz(ct, st, f))
                nr = o.rotx(Ln.ca, Ln.sa, o.rotz(ct, st, nm))
                F = o.vadd(F, fr)
                N = o.vadd(o.vadd(N, nr), o.cross(P, fr))
            else:
                F = o.vadd(F, f)
                N = o.vadd(N, nm)
        f, nm = F, N
        tau[i] = N[2] if L.revolute else F[2]
    return tau


def _velocities(model, kin, qd):
    """Angular velocity and origin velocity of every joint frame (frame coordinates)."""
    w = v = _ZERO3
    out = []
    for i, L in enumerate(model.links):
        ct, st, P = kin[i]
        b = o.vadd(v, o.cross(w, P))
        wr = o.rotz_t(ct, st, o.rotx_t(L.ca, L.sa, w))
        br = o.rotz_t(ct, st, o.rotx_t(L.ca, L.sa, b))
        if L.revolute:
            w, v = (wr[0], wr[1], o.add(wr[2], qd[i])), br
        else:
            w, v = wr, (br[0], br[1], o.add(br[2], qd[i]))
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
        raise ValueError(f"batch shapes do not broadcast: {desc}") from None
    n = robot.dof
    flat = [np.broadcast_to(a, batch + (n,)).reshape(-1, n) for a in arrays]
    return batch, flat


def _tip_array(f_tip):
    arr = np.asarray(f_tip, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 6:
        raise ValueError(f"f_tip must have shape (..., 6) [force; moment], got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("f_tip must be finite")
    return arr


def _state_index(batch, flat):
    """The batch index (a tuple) of flat state number ``flat``; () for one unbatched state."""
    return tuple(int(v) for v in np.unravel_index(flat, batch)) if batch else ()


def overflow_error(func, batch, flat, inputs, extra=()):
    """The ValueError for a non-finite result at flat state ``flat``.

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
        return ValueError(f"{where}: {names} {verb} too large (|{who}| up to {big:.3g})")
    return ValueError(f"{where}: the robot's masses, lengths or inertias are too large "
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
        raise ValueError(f"gravity must be a finite vector of shape (3,) in m/s^2, got {gravity!r}")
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
    friction is ``viscous * qd + coulomb * sign(qd)`` per joint. A payload (``robot.payload``)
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
    ValueError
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
        for s in range(0, N, CHUNK):
            e = min(s + CHUNK, N)
            kin = _kin(model, _rows(q2[s:e]))
            tip = None if tip2 is None else _tip_in_last_frame(model, q2[s:e], tip2[s:e])
            tau = _core(model, kin, _rows(qd2[s:e]), _rows(qdd2[s:e]), a0, tip=tip)
            for i in range(n):
                out[s:e, i] = tau[i]
        if np.any(model.rotor):
            out += model.rotor * qdd2
        if np.any(model.viscous) or model.has_coulomb:
            out += joint_friction(model, qd2)
    inputs = [("q", q2), ("qd", qd2), ("qdd", qdd2)] + ([] if tip2 is None else [("f_tip", tip2)])
    check_finite("rnea", out, batch, inputs, [("gravity", g)])
    return out.reshape(batch + (n,))


inverse_dynamics = rnea


def _tip_in_last_frame(model, qc, wrench):
    """World-frame tool wrench (B, 6) -> (force, moment) in the last joint frame."""
    from ..kinematics.forward import forward_kinematics

    R = forward_kinematics(model.robot, qc)[:, :3, :3]  # world <- tool
    f_t = np.einsum("bji,bj->bi", R, wrench[:, :3])
    m_t = np.einsum("bji,bj->bi", R, wrench[:, 3:])
    Rt, pt = model.T_joint_tool[:3, :3], model.T_joint_tool[:3, 3]
    f = f_t @ Rt.T
    m = m_t @ Rt.T + np.cross(pt, f)
    return tuple(np.ascontiguousarray(f.T)), tuple(np.ascontiguousarray(m.T))
