"""Choose a drive (motor + gear ratio or gearbox) per joint from a catalogue, ranked by an objective.

Three ways to pick the ratio:

- ``gearboxes``: every motor with every gearbox of a catalogue (its ratio, efficiency, inertia and
  max torque);
- ``ratios``: a list of standard ratios, all with one ``efficiency`` and ``gear_inertia``;
- neither (continuous): any ratio in the motor's exact feasible set (:func:`feasible_ratios`)
  from 1 up to ``max_ratio`` (the catalogue's column, else the argument).

Every feasible motor + ratio (or gearbox) is ranked by the objective: "mass" (motor + gearbox), "price"
(missing prices last) or "margin". Ties on the objective go to the next criterion: mass -> margin, price,
name; price -> mass, margin, name; margin -> mass, price, name. Per motor the best ratio is therefore
the one with the most room (largest normalized margin: a ratio changes neither mass nor price), while
from a gearbox catalogue it is the lightest (cheapest) gearbox that fits, the roomiest among equals; the
motors are then ranked by their best.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from .cycle import DutyCycle, JointLoad
from .drive import CONSTRAINTS, TOL, DriveCheck, Motor, _Params, check_drive, margins, normalized
from .ratios import RatioSet, best_ratio, feasible_ratios
from .transmission import check_screw, slider_note

__all__ = ["JointSelection", "OBJECTIVES", "Selection", "select_drives", "explain"]

OBJECTIVES = ("mass", "price", "margin")
DEFAULT_MAX_RATIO = 200.0
DEFAULT_EFFICIENCY = 0.9


@dataclass(frozen=True)
class JointSelection:
    """The outcome for one joint: ``best`` (None when no candidate fits), the next ``runners_up``,
    ``interval`` (the best motor's exact feasible ratio set), ``feasible_count`` of
    ``candidate_count`` motors, and for a joint without a drive ``rejected``: the closest motors,
    each (motor name, why) where why names the quantity that rules it out. A slider without a
    transmission (a screw or pinion, :class:`kinedyn.sizing.Transmission`) is not sized: ``best`` is None
    and ``note`` says what to give (its force in N is no motor's torque)."""

    joint: int
    best: DriveCheck | None
    runners_up: tuple
    interval: RatioSet | None
    feasible_count: int
    candidate_count: int
    rejected: tuple = ()
    note: str | None = None
    screw: object = None
    screw_runners_up: tuple = ()
    screw_count: tuple | None = None

    @property
    def transmission(self):
        """The chosen screw (a :class:`kinedyn.sizing.Transmission`), or None."""
        return None if self.screw is None else self.screw.transmission


@dataclass(frozen=True)
class Selection:
    """The drive per joint; ``feasible`` is True when every joint has one. A slider's screw, when checked or
    chosen from a screw catalogue, is ``JointSelection.screw`` (a :class:`kinedyn.sizing.ScrewCheck`)."""

    joints: tuple
    objective: str
    safety: float
    mode: str  # "gearboxes", "ratios" or "continuous"
    ratios: tuple | None = None
    efficiency: float = DEFAULT_EFFICIENCY

    @property
    def feasible(self) -> bool:
        return all(j.best is not None for j in self.joints)

    @property
    def drives(self) -> tuple:
        return tuple(j.best for j in self.joints)

    def transmissions(self, cycle) -> tuple | None:
        """Per joint the screw chosen (from a screw catalogue) or ``cycle``'s transmission: what the chosen
        drives run on, for re-checking them (fastest, payload)."""
        out = tuple(j.transmission if j.transmission is not None else cycle.transmission(j.joint)
                    for j in self.joints)
        full = [cycle.transmission(i) for i in range(cycle.n)]
        for j, t in zip(self.joints, out, strict=True):
            full[j.joint] = t
        return tuple(full) if any(t is not None for t in full) else None

    @property
    def unsized(self) -> tuple:
        """The joints (0-based) not sized: sliders without a transmission."""
        return tuple(j.joint for j in self.joints if j.note is not None)


def _key(objective):
    def price(c):
        return c.price if c.price is not None else math.inf

    if objective == "mass":
        return lambda c: (c.mass, -c.margin, price(c), c.motor.name)
    if objective == "price":
        return lambda c: (price(c), c.mass, -c.margin, c.motor.name)
    return lambda c: (-c.margin, c.mass, price(c), c.motor.name)


def _per_motor_best(objective, checks):
    """The best feasible check per motor (by objective, then margin), in catalogue order."""
    key = _key(objective)
    best = {}
    for c in checks:
        if c.feasible and (c.motor.name not in best or key(c) < key(best[c.motor.name])):
            best[c.motor.name] = c
    return list(best.values())


def select_drives(cycle: DutyCycle, motors, *, ratios=None, gearboxes=None, efficiency=DEFAULT_EFFICIENCY,
                  gear_inertia=0.0, safety=1.0, objective="mass", max_ratio=DEFAULT_MAX_RATIO,
                  runners_up=3, joints=None, screws=None) -> Selection:
    """The best drive of ``motors`` for each joint of ``cycle``.

    Parameters
    ----------
    cycle : DutyCycle
    motors : sequence of Motor
    ratios : sequence of float, optional
        Standard ratios to choose from (with ``efficiency`` and ``gear_inertia``).
    gearboxes : sequence of Gearbox, optional
        A gearbox catalogue instead (each with its own ratio, efficiency, inertia, max torque).
    efficiency, gear_inertia : float
        Of the gearbox when ``ratios`` or continuous ratios are used.
    safety : float
        Factor (>= 1 usually) on every torque need.
    objective : {"mass", "price", "margin"}
    max_ratio : float
        Upper end of continuous ratios for motors without a max_ratio column.
    runners_up : int
        How many next-best motors to keep per joint.
    joints : sequence of int, optional
        0-based joints to size (default all).
    screws : dict, optional
        0-based slider joint -> the screws (:class:`kinedyn.sizing.Transmission`, mounted: length and
        fixity given) to choose from; each must pass :func:`kinedyn.sizing.check_screw`, then gets the best
        drive on its shaft, and the pairs are ranked by the objective. A slider's single screw (the
        cycle's transmission) is checked the same way: over its limits, the joint has no drive.
    """
    motors = tuple(motors)
    if not motors:
        raise InputError("the motor catalogue is empty")
    if objective not in OBJECTIVES:
        raise InputError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    if not (math.isfinite(safety) and safety > 0):
        raise InputError(f"safety must be > 0, got {safety!r}")
    if not (0 < efficiency <= 1):
        raise InputError(f"efficiency must be in (0, 1], got {efficiency!r}")
    if ratios is not None and gearboxes is not None:
        raise InputError("give ratios or gearboxes, not both")
    if ratios is not None:
        ratios = tuple(float(r) for r in ratios)
        if not ratios or any(not (math.isfinite(r) and r > 0) for r in ratios):
            raise InputError(f"ratios must be numbers > 0, got {ratios!r}")
    mode = "gearboxes" if gearboxes is not None else "ratios" if ratios is not None else "continuous"
    params = _Params.of(motors)
    sizing = (motors, params, ratios, gearboxes, efficiency, gear_inertia, safety, max_ratio, mode)
    out = []
    for i in range(cycle.n) if joints is None else joints:
        if not cycle.revolute[i] and cycle.transmission(i) is None and not (screws and screws.get(i)):
            # N is no motor's N m: say what to give
            out.append(JointSelection(joint=i, best=None, runners_up=(), interval=None, feasible_count=0,
                                      candidate_count=len(motors), note=slider_note(i + 1)))
            continue
        tr = cycle.transmission(i)
        if screws is not None and screws.get(i):
            out.append(_select_screw(cycle.joint_side(i), i, screws[i], objective, runners_up, sizing))
            continue
        screw = None
        if tr is not None and tr.kind == "screw":  # the screw's own limits first: over them, no motor helps
            screw = check_screw(cycle.joint_side(i), tr)
            if not screw.feasible:
                out.append(JointSelection(joint=i, best=None, runners_up=(), interval=None, feasible_count=0,
                                          candidate_count=len(motors), screw=screw,
                                          rejected=((tr.label, "; ".join(screw.failures)),)))
                continue
        out.append(replace(_select_joint(cycle.joint(i), i, objective, runners_up, sizing), screw=screw))
    return Selection(joints=tuple(out), objective=objective, safety=float(safety), mode=mode, ratios=ratios,
                     efficiency=float(efficiency))


def _select_joint(load, i, objective, runners_up, sizing) -> JointSelection:
    """The best drive of the catalogue on one joint's history ``load`` (a slider's on its shaft)."""
    motors, params, ratios, gearboxes, efficiency, gear_inertia, safety, max_ratio, mode = sizing
    unit = "N m"
    if mode == "continuous":
        checks = _continuous(load, motors, efficiency, gear_inertia, safety, max_ratio, unit)
        ranked = sorted(_per_motor_best(objective, checks), key=_key(objective))
        count = len(ranked)
    else:
        ranked, count = _discrete(load, motors, params, ratios, gearboxes, efficiency, gear_inertia, safety,
                                  objective, unit, 1 + runners_up)
        ranked = sorted(ranked, key=_key(objective))  # the same order, now from the full checks
    best = ranked[0] if ranked else None
    interval = None
    if best is not None:
        interval = feasible_ratios(load, best.motor, best.efficiency, best.gear_inertia, safety, low=1.0)
    rejected = () if best is not None else tuple(
        (m.name, explain(load, m, ratios=ratios, gearboxes=gearboxes, efficiency=efficiency,
                         gear_inertia=gear_inertia, safety=safety, max_ratio=max_ratio, unit=unit))
        for m in _closest(load, motors, params, ratios, gearboxes, efficiency, gear_inertia, safety, max_ratio))
    return JointSelection(joint=i, best=best, runners_up=tuple(ranked[1:1 + runners_up]), interval=interval,
                          feasible_count=count, candidate_count=len(motors), rejected=rejected)


def _pair_key(objective):
    """Rank (screw check, joint selection) pairs as drives are ranked, the screw's mass and price added and
    its margin among the drive's."""
    def total(p):
        sc, js = p
        price = js.best.price
        price = math.inf if price is None or sc.transmission.price is None else price + sc.transmission.price
        return js.best.mass + sc.transmission.mass, price, min(js.best.margin, sc.margin)

    if objective == "mass":
        return lambda p: (total(p)[0], -total(p)[2], total(p)[1], p[0].transmission.label)
    if objective == "price":
        return lambda p: (total(p)[1], total(p)[0], -total(p)[2], p[0].transmission.label)
    return lambda p: (-total(p)[2], total(p)[0], total(p)[1], p[0].transmission.label)


def _select_screw(side, i, candidates, objective, runners_up, sizing) -> JointSelection:
    """A slider's screw from a catalogue (each candidate mounted as the study says) and the drive on it: every
    screw that passes its own checks gets the catalogue's best drive on its shaft; the pairs are ranked by the
    objective (mass and price of screw + motor + gearbox; margin the smallest of the screw's and the drive's)."""
    pairs, rejected = [], []
    for tr in candidates:
        sc = check_screw(side, tr)
        if not sc.feasible:
            rejected.append((sc, tr.label, "; ".join(sc.failures)))
            continue
        js = _select_joint(tr.shaft(side), i, objective, runners_up, sizing)
        if js.best is None:
            why = f"no motor on it (closest, {js.rejected[0][0]}: {js.rejected[0][1]})" if js.rejected else "no motor"
            rejected.append((sc, tr.label, why))
        else:
            pairs.append((sc, js))
    count = (len(pairs), len(candidates))
    if not pairs:  # the screws that come closest first: those whose own checks pass, then by margin
        rejected.sort(key=lambda r: (not r[0].feasible, -r[0].margin))
        return JointSelection(joint=i, best=None, runners_up=(), interval=None, feasible_count=0,
                              candidate_count=len(sizing[0]), rejected=tuple((n, w) for _, n, w in rejected[:5]),
                              screw_count=count)
    pairs.sort(key=_pair_key(objective))
    sc, js = pairs[0]
    return replace(js, screw=sc, screw_count=count,
                   screw_runners_up=tuple((s, j.best) for s, j in pairs[1:1 + runners_up]))


def _discrete(load, motors, params, ratios, gearboxes, efficiency, gear_inertia, safety, objective, unit,
              keep):
    """Every motor at every listed ratio (or gearbox), checked at once in arrays; per motor its best
    feasible column by the objective (ties: most room); the ``keep`` best motors as full checks."""
    if gearboxes is not None:
        gb = tuple(gearboxes)
        N = np.array([g.ratio for g in gb])[None, :]
        eta = np.array([g.efficiency for g in gb])[None, :]
        Jg = np.array([g.inertia for g in gb])[None, :]
        gmax = np.array([g.max_torque for g in gb])[None, :]
        gmass = np.array([g.mass for g in gb])[None, :]
        gprice = np.array([math.inf if g.price is None else g.price for g in gb])[None, :]
    else:
        gb = None
        N, eta, Jg, gmax = np.array(ratios)[None, :], efficiency, gear_inertia, math.inf
        gmass = gprice = np.zeros((1, 1))
    score = normalized(margins(load, params, N, eta, Jg, gmax), safety)
    ok = score >= 1 - TOL
    mass = np.array([m.mass for m in motors])[:, None] + gmass
    price = np.array([math.inf if m.price is None else m.price for m in motors])[:, None] + gprice
    names = [m.name for m in motors]
    if objective == "mass":
        keys = (mass, -score, price)
    elif objective == "price":
        keys = (price, mass, -score)
    else:
        keys = (-score, mass, price)
    keys = tuple(np.broadcast_to(k, score.shape) for k in keys)
    best = []
    for i in np.flatnonzero(ok.any(axis=1)):
        cols = np.flatnonzero(ok[i])
        j = min(cols, key=lambda c, i=i: (keys[0][i, c], keys[1][i, c], keys[2][i, c]))
        best.append(((keys[0][i, j], keys[1][i, j], keys[2][i, j], names[i]), i, j))
    best.sort(key=lambda x: x[0])
    out = []
    for _, i, j in best[:keep]:
        if gb is None:
            out.append(check_drive(load, motors[i], float(N[0, j]), efficiency, gear_inertia, safety, unit=unit))
        else:
            out.append(check_drive(load, motors[i], 0.0, safety=safety, gearbox=gb[j], unit=unit))
    return out, len(best)


def _continuous(load, motors, efficiency, gear_inertia, safety, max_ratio, unit):
    checks = []
    for mot in motors:
        hi = mot.max_ratio if mot.max_ratio is not None else max_ratio
        S = feasible_ratios(load, mot, efficiency, gear_inertia, safety).clip(1.0, hi)
        N = best_ratio(load, mot, S, efficiency, gear_inertia, safety)
        if N is not None:
            c = check_drive(load, mot, N, efficiency, gear_inertia, safety, unit=unit)
            if c.feasible:
                checks.append(c)
    return checks


def _closest(load, motors, params, ratios, gearboxes, efficiency, gear_inertia, safety, max_ratio, count=5):
    """The motors that come closest (largest normalized margin at some candidate ratio)."""
    if gearboxes is not None:
        N = np.array([g.ratio for g in gearboxes])[None, :]
        m = margins(load, params, N, np.array([g.efficiency for g in gearboxes])[None, :],
                    np.array([g.inertia for g in gearboxes])[None, :],
                    np.array([g.max_torque for g in gearboxes])[None, :])
    else:
        N = np.array(ratios)[None, :] if ratios is not None else np.geomspace(1.0, max_ratio, 64)[None, :]
        m = margins(load, params, N, efficiency, gear_inertia)
    score = normalized(m, safety).max(axis=1)
    order = np.argsort(-score, kind="stable")[:count]
    return [motors[i] for i in order]


def _range_text(lo, hi):
    return f"[{lo:.4g}, {hi:.4g}]"


def explain(load: JointLoad, motor: Motor, *, ratios=None, gearboxes=None, efficiency=DEFAULT_EFFICIENCY,
            gear_inertia=0.0, safety=1.0, max_ratio=DEFAULT_MAX_RATIO, unit="N m") -> str:
    """Why ``motor`` fits at no candidate ratio: the quantity that rules it out, in one line.

    E.g. "peak torque 3.1 N m > 2.8 N m at every ratio in [5, 40]", or, when no single check is to
    blame, the ratio ranges the checks allow ("RMS torque needs N >= 12, speed allows N <= 8.1").
    """
    if gearboxes is not None or ratios is not None:
        if gearboxes is not None:
            cands = [(g.ratio, g) for g in gearboxes]
        else:
            cands = [(r, None) for r in ratios]
        checks = [check_drive(load, motor, r, efficiency, gear_inertia, safety, gearbox=g, unit=unit)
                  for r, g in cands]
        lo, hi = min(r for r, _ in cands), max(r for r, _ in cands)
        common = set.intersection(*(set(c.failed) for c in checks))
        what = "gearbox" if gearboxes is not None else "listed ratio"
        for k in CONSTRAINTS:
            if k in common:  # one check fails everywhere: quote it where it comes closest
                best = max(checks, key=lambda c: c.margins.get(k, 0.0) if k != "max_ratio" else c.ratio)
                text = best.failures[best.failed.index(k)]
                return f"{text} at every {what} in {_range_text(lo, hi)} (least at N = {best.ratio:g})"
        parts = [f"N = {c.ratio:g}: {c.failures[0]}" for c in checks]
        return f"no {what} passes every check: " + "; ".join(parts)
    hi = motor.max_ratio if motor.max_ratio is not None else max_ratio
    lo = 1.0
    names = {"rms": "RMS torque", "holding": "holding torque", "peak": "peak torque",
             "envelope": "torque-speed envelope", "speed": "speed"}
    allowed = {}
    for k in names:
        S = feasible_ratios(load, motor, efficiency, gear_inertia, safety, only=k, low=lo, high=hi)
        allowed[k] = S
        if S.empty:
            grid = np.geomspace(lo, hi, 200)
            m = margins(load, [motor], grid[None, :], efficiency, gear_inertia)
            j = int(np.argmax(m[k][0]))
            c = check_drive(load, motor, float(grid[j]), efficiency, gear_inertia, safety, unit=unit)
            need = {"rms": (c.rms_torque * safety, motor.rated_torque, "N m"),
                    "holding": (c.holding_torque * safety, motor.rated_torque, "N m"),
                    "peak": (c.peak_torque * safety, motor.peak_torque, "N m"),
                    "speed": (c.peak_speed, motor.speed_limit, "rad/s")}.get(k)
            if need is None:
                return f"{names[k]}: operating points outside the envelope at every ratio in {_range_text(lo, hi)}"
            has = "rated " if k in ("rms", "holding") else ""
            return (f"{names[k]} {need[0]:.4g} {need[2]} > {has}{need[1]:.4g} {need[2]} at every ratio in "
                    f"{_range_text(lo, hi)} (least at N = {grid[j]:.4g})")
    return "no ratio satisfies all checks at once: " + "; ".join(
        f"{names[k]} allows N in {S}" for k, S in allowed.items())
