"""The duty cycle: motions in order, with holds (dwell times) between and after them.

A :class:`DutyCycle` is plain sampled data, joint side: time, q, q', q'', the load torque tau and the
gravity torque g(q), plus a trapezoid weight per sample so that time integrals over the cycle are
``sum(w * x)``. Everything in :mod:`kinedyn.sizing` reads it; nothing in it plans a motion.

The load torque is what the joint's output must deliver: inverse dynamics of the arm *without* the
rotor inertias of its robot file (the candidate motor brings its own, see
:mod:`kinedyn.sizing.drive`); the robot's joint friction (viscous, Coulomb) is joint side and stays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

__all__ = ["DutyCycle", "JointLoad", "cycle_from_histories", "duty_cycle", "without_rotors"]


def _ro(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class DutyCycle:
    """One repetition of the work, sampled; joint side.

    Attributes
    ----------
    t : ndarray (K,)
        Time from the start of the cycle, s. Samples where two parts meet appear twice.
    q, qd, qdd : ndarray (K, n)
        Joint positions (rad, m), velocities and accelerations.
    tau : ndarray (K, n)
        Load torque (N m) or force (N) the joint must deliver.
    gravity : ndarray (K, n) or None
        g(q) at each sample (the static part of tau), when the robot is known.
    weights : ndarray (K,)
        Trapezoid weights, s: ``sum(weights * x)`` is the time integral of x over the cycle.
    parts : tuple of (name, kind, start, stop)
        Each motion (kind "motion") or hold (kind "hold") and its sample range ``[start, stop)``.
    hold_tau : ndarray (H, n)
        The torque holding each rest pose of the cycle (the ends of the motions), N m.
    revolute : tuple of bool (n,)
        Joint kinds, for units.
    load_inertia : ndarray (n,) or None
        The largest diagonal entry M_ii(q) of the arm's mass matrix over the cycle (kg m^2, kg),
        rotors excluded: the load inertia a motor sees through its gearbox as M_ii / N^2.
    transmissions : tuple (n,) or None
        Per joint, what turns a slider's motor (a :class:`kinedyn.sizing.Transmission`: screw or
        pinion) or None; :meth:`joint` gives such a joint's history on the shaft side.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    weights: np.ndarray
    parts: tuple
    hold_tau: np.ndarray
    revolute: tuple
    gravity: np.ndarray | None = None
    load_inertia: np.ndarray | None = None
    transmissions: tuple | None = None

    @property
    def n(self) -> int:
        return self.tau.shape[1]

    @property
    def duration(self) -> float:
        """Length of the cycle, s."""
        return float(np.sum(self.weights))

    def transmission(self, i: int):
        """Joint ``i``'s transmission (0-based), or None."""
        return None if self.transmissions is None else self.transmissions[i]

    def with_transmissions(self, transmissions) -> DutyCycle:
        """The same cycle with ``transmissions`` (n,) (None entries: none); checked against the joint kinds."""
        from dataclasses import replace

        return replace(self, transmissions=check_transmissions(transmissions, self.revolute))

    def joint(self, i: int) -> JointLoad:
        """The history of joint ``i`` (0-based) as a :class:`JointLoad`; a slider with a transmission's on
        its shaft (N m, rad/s, rad/s^2; :meth:`kinedyn.sizing.Transmission.shaft`)."""
        load = self.joint_side(i)
        tr = self.transmission(i)
        return load if tr is None else tr.shaft(load)

    def joint_side(self, i: int) -> JointLoad:
        """The history of joint ``i`` (0-based) at the joint itself (N m or N), whatever drives it."""
        return JointLoad(tau=self.tau[:, i], qd=self.qd[:, i], qdd=self.qdd[:, i], weights=self.weights,
                         hold=np.abs(self.hold_tau[:, i]) if self.hold_tau.size else np.zeros(0),
                         revolute=bool(self.revolute[i]),
                         load_inertia=None if self.load_inertia is None else float(self.load_inertia[i]))


@dataclass(frozen=True, eq=False)
class JointLoad:
    """One joint's part of a duty cycle: what a drive is checked against.

    ``tau``, ``qd``, ``qdd`` and ``weights`` have shape (K,); ``hold`` (H,) the |torque| holding each
    rest pose; ``load_inertia`` the largest M_ii over the cycle (or None).
    """

    tau: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    weights: np.ndarray
    hold: np.ndarray
    revolute: bool = True
    load_inertia: float | None = None

    @property
    def duration(self) -> float:
        return float(np.sum(self.weights))


def check_transmissions(transmissions, revolute):
    """``transmissions`` as a tuple of one entry per joint (None: none), each on a prismatic joint."""
    if transmissions is None:
        return None
    tr = tuple(transmissions)
    if len(tr) != len(revolute):
        raise InputError(f"transmissions must have one entry per joint ({len(revolute)}), got {len(tr)}")
    for i, (t, rev) in enumerate(zip(tr, revolute, strict=True), 1):
        if t is not None and rev:
            raise InputError(f"joint {i} is revolute: a screw or pinion drives a prismatic joint")
    return tr if any(t is not None for t in tr) else None


def without_rotors(robot):
    """The robot with every ``motor_inertia`` set to 0: sizing adds the candidate motor's own."""
    if not any(lk.motor_inertia for lk in robot.links):
        return robot
    return robot.replace(links=tuple(lk.replace(motor_inertia=0.0) for lk in robot.links))


def _trapezoid_weights(t: np.ndarray) -> np.ndarray:
    w = np.zeros_like(t)
    if t.size >= 2:
        dt = np.diff(t)
        w[:-1] += dt / 2
        w[1:] += dt / 2
    return w


def _as_history(m, i: int):
    """(t, q, qd, qdd) from a tuple or an object with those attributes."""
    if isinstance(m, Sequence) and len(m) == 4:
        t, q, qd, qdd = m
    elif all(hasattr(m, k) for k in ("t", "q", "qd", "qdd")):
        t, q, qd, qdd = m.t, m.q, m.qd, m.qdd
    else:
        raise InputError(f"motion {i}: expected (t, q, qd, qdd) arrays or an object with those attributes, "
                         f"got {type(m).__name__}")
    t = np.asarray(t, dtype=float)
    arrs = [np.asarray(x, dtype=float) for x in (q, qd, qdd)]
    if t.ndim != 1 or t.size < 2:
        raise InputError(f"motion {i}: t must have shape (K,) with K >= 2, got {t.shape}")
    for name, a in zip(("q", "qd", "qdd"), arrs, strict=True):
        if a.ndim != 2 or a.shape[0] != t.size:
            raise InputError(f"motion {i}: {name} must have shape ({t.size}, n), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise InputError(f"motion {i}: {name} has NaN or inf")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError(f"motion {i}: t must increase strictly and be finite")
    return (t - t[0], *arrs)


def _dwell_list(dwell, count: int) -> list[float]:
    if dwell is None:
        return [0.0] * count
    if np.isscalar(dwell):
        d = [float(dwell)] * count
    else:
        d = [float(x) for x in dwell]
        if len(d) != count:
            raise InputError(f"dwell must be one number or one per motion ({count}), got {len(d)}")
    for x in d:
        if not math.isfinite(x) or x < 0:
            raise InputError(f"dwell times must be >= 0 s, got {x!r}")
    return d


def _assemble(motions, holds, dwell, names, revolute, gravity=None, load_inertia=None) -> DutyCycle:
    """Motions ``(t, q, qd, qdd, tau)``, each followed by a hold of ``dwell`` s at its end pose with
    the torque ``holds[i]`` (or None: no rest pose known), as one :class:`DutyCycle`."""
    ts, qs, qds, qdds, taus, ws, parts, rest = [], [], [], [], [], [], [], []
    t0, k = 0.0, 0
    for name, (t, q, qd, qdd, tau), hold, d in zip(names, motions, holds, dwell, strict=True):
        n = q.shape[1]
        ts.append(t + t0)
        qs.append(q)
        qds.append(qd)
        qdds.append(qdd)
        taus.append(tau)
        ws.append(_trapezoid_weights(t))
        parts.append((name, "motion", k, k + t.size))
        k += t.size
        t0 += float(t[-1])
        if hold is not None:
            rest.append(hold)
        if d > 0:
            ts.append(np.array([t0, t0 + d]))
            qs.append(np.stack([q[-1], q[-1]]))
            z = np.zeros((2, n))
            qds.append(z)
            qdds.append(z)
            taus.append(np.stack([hold, hold]))
            ws.append(np.array([d / 2, d / 2]))
            parts.append((f"hold after {name}", "hold", k, k + 2))
            k += 2
            t0 += d
    n = motions[0][1].shape[1]
    return DutyCycle(t=_ro(np.concatenate(ts)), q=_ro(np.concatenate(qs)), qd=_ro(np.concatenate(qds)),
                     qdd=_ro(np.concatenate(qdds)), tau=_ro(np.concatenate(taus)),
                     weights=_ro(np.concatenate(ws)), parts=tuple(parts),
                     hold_tau=_ro(np.stack(rest) if rest else np.zeros((0, n))), revolute=tuple(revolute),
                     gravity=None if gravity is None else _ro(gravity),
                     load_inertia=None if load_inertia is None else _ro(load_inertia))


def _hold_samples(motions, dwell):
    """Per sample of the assembled cycle, the motion sample it repeats (holds repeat a motion's last)."""
    idx, k = [], 0
    for (t, *_), d in zip(motions, dwell, strict=True):
        idx.append(np.arange(k, k + t.size))
        k += t.size
        if d > 0:
            idx.append(np.array([k - 1, k - 1]))
    return np.concatenate(idx)


def duty_cycle(robot, motions, dwell=None, names=None, transmissions=None) -> DutyCycle:
    """The duty cycle of ``motions`` done one after another, each followed by a hold of ``dwell`` s.

    Parameters
    ----------
    robot : Robot
        With mass properties; its rotor inertias are left out (see :func:`without_rotors`).
    motions : sequence
        Each ``(t, q, qd, qdd)`` with t (K,) s and the others (K, n), or an object with attributes
        ``t, q, qd, qdd`` (a sampled motion of the planning layer).
    dwell : float or sequence of float, optional
        Hold time after each motion, s (default 0). During a hold the joint stands still at the
        motion's end pose and carries its gravity torque g(q).
    names : sequence of str, optional
        Names of the motions (default "motion 1", ...).
    transmissions : sequence (n,) of Transmission or None, optional
        What turns each slider's motor (a screw or a pinion; None for revolute joints).

    Returns
    -------
    DutyCycle
        Every motion's end pose is a rest pose whose gravity torque is in ``hold_tau``.
    """
    from ..dynamics import gravity_torque, mass_matrix, rnea

    motions = list(motions)
    if not motions:
        raise InputError("a duty cycle needs at least one motion")
    names = [f"motion {i}" for i in range(1, len(motions) + 1)] if names is None else list(names)
    dwell = _dwell_list(dwell, len(motions))
    load = without_rotors(robot)
    hist = [_as_history(m, i) for i, m in enumerate(motions, 1)]
    n = robot.dof
    for i, (_, q, _, _) in enumerate(hist, 1):
        if q.shape[1] != n:
            raise InputError(f"motion {i}: q has {q.shape[1]} joints, the robot {n}")
    full = [(t, q, qd, qdd, rnea(load, q, qd, qdd)) for t, q, qd, qdd in hist]
    holds = [gravity_torque(load, q[-1]) for _, q, _, _ in hist]
    q_all = np.concatenate([q for _, q, *_ in full])[_hold_samples(full, dwell)] if any(dwell) else \
        np.concatenate([q for _, q, *_ in full])
    M = mass_matrix(load, q_all)
    cycle = _assemble(full, holds, dwell, names, tuple(bool(r) for r in robot.revolute),
                      gravity=gravity_torque(load, q_all),
                      load_inertia=np.max(np.diagonal(M, axis1=-2, axis2=-1), axis=0))
    return cycle if transmissions is None else cycle.with_transmissions(transmissions)


def cycle_from_histories(histories, dwell=None, names=None, revolute=None) -> DutyCycle:
    """A duty cycle from torque histories alone, without a robot.

    Parameters
    ----------
    histories : sequence of (t, q, qd, qdd, tau)
        t (K,) s; q, qd, qdd, tau (K, n). A motion that ends at rest (qd = qdd = 0 at its last
        sample) has a rest pose whose holding torque is its last torque; one followed by a hold
        (``dwell`` > 0) must end at rest.
    dwell, names : as in :func:`duty_cycle`.
    revolute : sequence of bool, optional
        Joint kinds (default all revolute).
    """
    histories = list(histories)
    if not histories:
        raise InputError("a duty cycle needs at least one motion")
    names = [f"motion {i}" for i in range(1, len(histories) + 1)] if names is None else list(names)
    dwell = _dwell_list(dwell, len(histories))
    full, holds, n = [], [], None
    for i, (h, name, d) in enumerate(zip(histories, names, dwell, strict=True), 1):
        if len(h) != 5:
            raise InputError(f"motion {i}: expected (t, q, qd, qdd, tau)")
        t, q, qd, qdd = _as_history(h[:4], i)
        tau = np.asarray(h[4], dtype=float)
        if tau.shape != q.shape or not np.all(np.isfinite(tau)):
            raise InputError(f"motion {i}: tau must be finite with shape {q.shape}, got {tau.shape}")
        if n is None:
            n = q.shape[1]
        elif q.shape[1] != n:
            raise InputError(f"motion {i}: {q.shape[1]} joints, motion 1 has {n}")
        at_rest = np.allclose(qd[-1], 0.0, atol=1e-12) and np.allclose(qdd[-1], 0.0, atol=1e-12)
        if d > 0 and not at_rest:
            raise InputError(f"motion {i} ({name}) does not end at rest, so its holding torque is unknown "
                             "without the robot: use duty_cycle(robot, ...)")
        full.append((t, q, qd, qdd, tau))
        holds.append(tau[-1] if at_rest else None)
    rev = tuple([True] * n if revolute is None else (bool(r) for r in revolute))
    return _assemble(full, holds, dwell, names, rev)
