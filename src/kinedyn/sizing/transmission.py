"""What turns a prismatic joint's motor: a screw (ball or lead screw) or a belt pulley / rack pinion, and the
screw's own limits (critical speed, buckling, load rating and life).

A slider's joint side is a force F (N) at a speed v (m/s). A motor gives a torque (N m) at a speed
(rad/s), so a slider is sized through its transmission, which turns the joint's history into the
history of a rotating shaft (the screw, or the pulley / pinion), with ratio

    k = 2 pi / lead   (screw: lead in m per revolution)       k = 1 / radius   (pulley or pinion, m)

in rad/m, forward efficiency eta (the shaft drives the slider), back efficiency eta' (the slider drives
the shaft) and the shaft's own inertia J_s (kg m^2, about its axis). At each sample, by the sign of the
power F v the joint delivers:

    shaft speed        w = k v,            shaft acceleration  w' = k v'
    shaft torque       tau_s = F / (k eta)  + J_s k v'    F v > 0: the shaft drives the slider
                       tau_s = F eta' / k   + J_s k v'    F v < 0: the slider drives back
                       tau_s = F / (k eta)  + J_s k v'    v = 0 (starting, stopping: the larger of the two)
                       tau_s = 0                          at rest (v = v' = 0, :func:`at_rest`) on a self-locking
                                                          screw
    holding a pose     |g| / (k eta), or 0 on a self-locking screw
    load inertia       M_ii / k^2 + J_s                    (the slider's mass seen from the shaft)

A screw of lead angle lambda (tan lambda = lead / (pi d), d its nominal diameter) and friction angle phi
(tan phi = mu) has eta = tan(lambda) / tan(lambda + phi) and eta' = tan(lambda - phi) / tan(lambda) (the
classical square-thread results, the ball screw's with mu its equivalent rolling friction). Where
lambda <= phi, eta' <= 0: the screw is **self-locking**. The one formula F eta' / k then still holds: its
sign is the speed's, so the motor drives the screw even while the load goes its way (lowering a vertical
slider), against friction; and standing still the screw holds the load by itself. Given the efficiency
alone, eta' comes from the same pair: with the diameter, phi = atan(tan(lambda) / eta) - lambda exactly;
without it, the small-angle form of the pair, eta' = 2 - 1 / eta (self-locking for eta <= 1/2). A pulley or
pinion has no lead angle: eta' = eta.

The shaft is then an ordinary rotating joint: the gearbox (ratio N, efficiency eta_g, inertia J_g) and the
motor of :mod:`kinedyn.sizing.drive` go between it and the motor as on a revolute joint, with the gearbox's
own power direction from tau_s w (a self-locking screw being lowered is driven through the gearbox). A
gearbox's max_torque is checked against the shaft torque, in N m.

The screw's own checks (:func:`check_screw`), steel (E = 206 GPa, rho = 7850 kg/m^3), root diameter d_r,
unsupported length L, end fixity with its first bending eigenvalue (beta L)^2 and Euler coefficient C:

    critical speed   w_cr = (beta L)^2 d_r / (4 L^2) sqrt(E / rho),   peak k |v| <= f_w w_cr   (f_w = 0.8)
    buckling         P_cr = C pi^2 E (pi d_r^4 / 64) / L^2,           peak |F| <= f_b P_cr     (f_b = 0.5)
    load rating      peak |F| <= C_a,   L10 = (C_a / F_m)^3 10^6 revolutions,
                     F_m = (integral |F|^3 |w| dt / integral |w| dt)^(1/3) (the cubic mean load by revolutions)

    fixity                 (beta L)^2   C
    fixed-fixed            22.373       4
    fixed-supported        15.418       2.046
    supported-supported    pi^2         1
    fixed-free             3.516        0.25
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .cycle import JointLoad

__all__ = ["DEFAULT_EFFICIENCY", "FIXITIES", "MOUNT_KEYS", "STEEL", "Screw", "ScrewCheck", "Transmission",
           "check_screw", "mounted", "slider_note"]

DEFAULT_EFFICIENCY = 0.9
#: steel: Young's modulus (Pa) and density (kg/m^3), the ball-screw catalogues' values
STEEL = (2.06e11, 7850.0)
#: end fixity -> (first bending eigenvalue (beta L)^2 of a uniform shaft, Euler end coefficient C)
FIXITIES = {"fixed-fixed": (4.730040744862704**2, 4.0),
            "fixed-supported": (3.926602312047919**2, (4.493409457909064 / math.pi) ** 2),
            "supported-supported": (math.pi**2, 1.0),
            "fixed-free": (1.875104068711961**2, 0.25)}
DEFAULT_FIXITY = "fixed-supported"
SPEED_FACTOR = 0.8     # the peak screw speed may reach this share of the critical speed
BUCKLING_FACTOR = 0.5  # the peak axial force may reach this share of the Euler load


def _number(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _positive(key, v, hi, unit, allow_zero=False):
    ok = _number(v) and (0 <= v if allow_zero else 0 < v) and v <= hi
    if not ok:
        raise InputError(f"transmission {key} must be a number {'>= 0' if allow_zero else '> 0'} and at most "
                         f"{hi:g}{unit}, got {v!r}")
    return float(v)


@dataclass(frozen=True)
class Transmission:
    """A prismatic joint's screw (``lead``, m per revolution) or pulley / pinion (``radius``, m): exactly one
    of the two.

    ``efficiency`` in [0.01, 1] (default 0.9; or, on a screw with ``diameter``, ``friction`` mu instead, from
    which it follows); ``inertia`` of the shaft about its axis, kg m^2. A screw's limits, each optional:
    ``diameter`` (nominal, m), ``root_diameter`` (m, below the diameter), ``length`` (the unsupported length
    between its bearings, or from the fixed bearing to the nut at its farthest, m), ``fixity`` (a key of
    :data:`FIXITIES`), ``load_rating`` (dynamic axial load rating C_a, N), ``min_life`` (h, the L10 life the
    cycle must leave), ``speed_factor`` and ``buckling_factor`` (the share of the critical speed and of the
    Euler load allowed). ``name``, ``mass`` (kg), ``price`` and ``max_length`` (m) come with a catalogue's
    screw (:class:`Screw`).
    """

    lead: float | None = None
    radius: float | None = None
    efficiency: float | None = None
    inertia: float = 0.0
    friction: float | None = None
    diameter: float | None = None
    root_diameter: float | None = None
    length: float | None = None
    fixity: str = DEFAULT_FIXITY
    load_rating: float | None = None
    min_life: float | None = None
    speed_factor: float = SPEED_FACTOR
    buckling_factor: float = BUCKLING_FACTOR
    name: str | None = None
    mass: float = 0.0
    price: float | None = None
    max_length: float | None = None

    def __post_init__(self):
        if (self.lead is None) == (self.radius is None):
            raise InputError("a transmission takes a screw's lead (m per revolution) or a pulley's or pinion's "
                             "radius (m), one of the two")
        for key in ("lead", "radius"):
            v = getattr(self, key)
            if v is not None:
                object.__setattr__(self, key, _positive(key, v, 10, " m"))
        screw_only = ("friction", "diameter", "root_diameter", "length", "load_rating", "min_life", "max_length")
        if self.radius is not None:
            given = [k for k in screw_only if getattr(self, k) is not None]
            if given:
                raise InputError(f"transmission {given[0]} is a screw's: a pulley or pinion (radius) has none")
        for key, hi, unit in (("diameter", 10, " m"), ("root_diameter", 10, " m"), ("length", 100, " m"),
                              ("load_rating", 1e12, " N"), ("min_life", 1e9, " h"), ("max_length", 100, " m")):
            v = getattr(self, key)
            if v is not None:
                object.__setattr__(self, key, _positive(key, v, hi, unit))
        if self.root_diameter is not None and self.diameter is not None and self.root_diameter >= self.diameter:
            raise InputError(f"transmission root_diameter {self.root_diameter:g} m must be below the diameter "
                             f"{self.diameter:g} m")
        if self.fixity not in FIXITIES:
            raise InputError(f"transmission fixity must be one of {', '.join(FIXITIES)}, got {self.fixity!r}")
        for key in ("speed_factor", "buckling_factor"):
            v = getattr(self, key)
            if not _number(v) or not 0 < v <= 1:
                raise InputError(f"transmission {key} must be a number in (0, 1], got {v!r}")
            object.__setattr__(self, key, float(v))
        if self.friction is not None:
            if self.efficiency is not None:
                raise InputError("transmission efficiency and friction: give one of the two (the efficiency "
                                 "follows from the friction and the lead angle)")
            if not _number(self.friction) or not 0 <= self.friction < 1:
                raise InputError(f"transmission friction must be a number from 0 to below 1, got {self.friction!r}")
            if self.diameter is None:
                raise InputError("transmission friction needs the screw's diameter (m): the lead angle comes "
                                 "from lead / (pi diameter)")
            object.__setattr__(self, "friction", float(self.friction))
            lam, phi = self.lead_angle, math.atan(self.friction)
            eta = math.tan(lam) / math.tan(lam + phi) if lam + phi < math.pi / 2 else 0.0
            if eta < 0.01:
                raise InputError(f"transmission friction {self.friction:g} at a lead angle of "
                                 f"{math.degrees(lam):.3g} deg leaves an efficiency of {eta:.3g}, below 0.01")
            object.__setattr__(self, "efficiency", eta)
        eta = DEFAULT_EFFICIENCY if self.efficiency is None else self.efficiency
        if not _number(eta) or not (0.01 <= eta <= 1):
            raise InputError(f"transmission efficiency must be a number from 0.01 to 1, got {eta!r}")
        object.__setattr__(self, "efficiency", float(eta))
        object.__setattr__(self, "inertia", _positive("inertia", self.inertia, 1e6, " kg m^2", allow_zero=True))
        object.__setattr__(self, "mass", _positive("mass", self.mass, 1e6, " kg", allow_zero=True))
        if self.price is not None:
            object.__setattr__(self, "price", _positive("price", self.price, 1e15, "", allow_zero=True))

    @property
    def kind(self) -> str:
        """"screw" or "pinion" (a belt pulley or a rack pinion)."""
        return "screw" if self.lead is not None else "pinion"

    @property
    def ratio(self) -> float:
        """k, rad/m: shaft rad/s per m/s of the slider (2 pi / lead, or 1 / radius)."""
        return 2 * math.pi / self.lead if self.lead is not None else 1.0 / self.radius

    @property
    def lead_angle(self) -> float | None:
        """lambda, rad: atan(lead / (pi diameter)); None without the diameter (or on a pinion)."""
        if self.lead is None or self.diameter is None:
            return None
        return math.atan(self.lead / (math.pi * self.diameter))

    @property
    def friction_angle(self) -> float | None:
        """phi, rad: atan(friction), or from the efficiency and the lead angle
        (tan(lambda + phi) = tan(lambda) / eta); None without the lead angle."""
        lam = self.lead_angle
        if lam is None:
            return None
        if self.friction is not None:
            return math.atan(self.friction)
        return math.atan(math.tan(lam) / self.efficiency) - lam

    @property
    def back_efficiency(self) -> float:
        """eta', the efficiency with the slider driving the shaft (<= 0: self-locking): a screw's
        tan(lambda - phi) / tan(lambda), or 2 - 1 / eta without its diameter; a pulley's or pinion's eta."""
        if self.lead is None:
            return self.efficiency
        lam = self.lead_angle
        if lam is None:
            return 2.0 - 1.0 / self.efficiency
        return math.tan(lam - self.friction_angle) / math.tan(lam)

    @property
    def self_locking(self) -> bool:
        """True when the load cannot turn the screw (eta' <= 0, lambda <= phi)."""
        return self.back_efficiency <= 0

    @property
    def label(self) -> str:
        """The catalogue name, else ``screw, lead 5 mm`` (``pulley/pinion, radius 15 mm``)."""
        return self.name if self.name else self.describe().split(" (")[0]

    def describe(self) -> str:
        """One phrase: ``screw, lead 20 mm (314.2 rad/m), efficiency 0.9``; a screw's back efficiency,
        self-locking, diameters, length and fixity when given."""
        size = (f"screw, lead {self.lead * 1e3:.4g} mm" if self.lead is not None
                else f"pulley/pinion, radius {self.radius * 1e3:.4g} mm")
        if self.name:
            size = f"{self.name}: {size}"
        parts = [f"{size} ({self.ratio:.4g} rad/m), efficiency {self.efficiency:.3g}"]
        if self.lead is not None:
            eb = self.back_efficiency
            parts.append("self-locking" if eb <= 0 else f"back-driven {eb:.3g}")
        if self.inertia:
            parts.append(f"inertia {self.inertia:.3g} kg m^2")
        if self.diameter is not None or self.root_diameter is not None:
            d = "" if self.diameter is None else f"d {self.diameter * 1e3:.4g} mm"
            r = "" if self.root_diameter is None else f"root {self.root_diameter * 1e3:.4g} mm"
            parts.append(" ".join(x for x in (d, r) if x))
        if self.length is not None:
            parts.append(f"{self.length:.4g} m {self.fixity}")
        return ", ".join(parts)

    def as_dict(self) -> dict:
        return {"kind": self.kind, "name": self.name, "lead": self.lead, "radius": self.radius, "ratio": self.ratio,
                "efficiency": self.efficiency, "back_efficiency": self.back_efficiency,
                "self_locking": self.self_locking, "inertia": self.inertia, "friction": self.friction,
                "diameter": self.diameter, "root_diameter": self.root_diameter, "length": self.length,
                "fixity": self.fixity if self.lead is not None else None, "load_rating": self.load_rating,
                "min_life": self.min_life, "mass": self.mass, "price": self.price}

    def shaft(self, load: JointLoad) -> JointLoad:
        """The slider's history ``load`` (N, m/s, m/s^2) as the history of the shaft (N m, rad/s, rad/s^2);
        see the module docstring."""
        k, eta, eb, J = self.ratio, self.efficiency, self.back_efficiency, self.inertia
        F, v, a = load.tau, load.qd, load.qdd
        tau = np.where(F * v < 0, F * eb / k, F / (k * eta))
        hold = load.hold / (k * eta)
        if eb <= 0:  # self-locking: standing still, the screw holds the load by itself
            tau = np.where(at_rest(v, a), 0.0, tau)
            hold = np.zeros_like(hold)
        return JointLoad(tau=tau + J * k * a, qd=k * v, qdd=k * a, weights=load.weights, hold=hold,
                         revolute=True,
                         load_inertia=None if load.load_inertia is None else load.load_inertia / k**2 + J)

    # -- a screw's limits ------------------------------------------------------------------------------
    @property
    def critical_speed(self) -> float | None:
        """w_cr, rad/s: the first bending frequency of the screw between its bearings (no factor); None
        without root diameter and length."""
        if self.lead is None or self.root_diameter is None or self.length is None:
            return None
        E, rho = STEEL
        return FIXITIES[self.fixity][0] * self.root_diameter / (4 * self.length**2) * math.sqrt(E / rho)

    @property
    def buckling_load(self) -> float | None:
        """P_cr, N: the Euler load of the screw's root section over its length (no factor); None without
        root diameter and length."""
        if self.lead is None or self.root_diameter is None or self.length is None:
            return None
        I = math.pi * self.root_diameter**4 / 64  # noqa: E741
        return FIXITIES[self.fixity][1] * math.pi**2 * STEEL[0] * I / self.length**2


@dataclass(frozen=True)
class ScrewCheck:
    """A screw's own checks on one slider's cycle (:func:`check_screw`).

    Speeds in rad/s (the screw's), forces in N. ``allowed_speed`` = speed_factor x critical speed and
    ``allowed_force`` = buckling_factor x Euler load (None where the screw's data do not give them);
    ``margins`` maps "critical_speed", "buckling", "load_rating", "life", "length" to allowed / need (>= 1
    passes; only the checks made); ``mean_load`` is the cubic mean F_m, ``revolutions`` per cycle,
    ``life_revolutions`` L10 and ``life_hours`` (None without a load rating); ``failures`` one line each,
    ``unchecked`` what the data leave out.
    """

    transmission: Transmission
    peak_speed: float
    peak_force: float
    critical_speed: float | None
    allowed_speed: float | None
    buckling_load: float | None
    allowed_force: float | None
    mean_load: float
    revolutions: float
    life_revolutions: float | None
    life_hours: float | None
    margins: dict
    failures: tuple
    failed: tuple
    unchecked: tuple = field(default=())

    @property
    def feasible(self) -> bool:
        return not self.failures

    @property
    def margin(self) -> float:
        """The smallest margin (>= 1 passes; inf when nothing is checked)."""
        return min(self.margins.values(), default=math.inf)

    def summary(self) -> str:
        """The checks in one line: ``critical speed margin 5.88 (peak 1980 rpm, allowed 11645 rpm = 0.8 x
        14556); buckling margin 444 (...); ...``, and what is not checked."""
        m, t = self.margins, self.transmission

        def n(x):
            return "inf" if math.isinf(x) else f"{x:.0f}" if 1e4 <= abs(x) < 1e7 else f"{x:.4g}"

        parts = []
        if "critical_speed" in m:
            parts.append(f"critical speed margin {m['critical_speed']:.3g} (peak {n(_rpm(self.peak_speed))} rpm, "
                         f"allowed {n(_rpm(self.allowed_speed))} rpm = {t.speed_factor:g} x "
                         f"{n(_rpm(self.critical_speed))})")
            parts.append(f"buckling margin {m['buckling']:.3g} (peak {n(self.peak_force)} N, allowed "
                         f"{n(self.allowed_force)} N = {t.buckling_factor:g} x {n(self.buckling_load)})")
        if "load_rating" in m:
            parts.append(f"load rating margin {m['load_rating']:.3g}, L10 life {n(self.life_hours)} h (cubic mean "
                         f"load {n(self.mean_load)} N, {n(self.revolutions)} rev per cycle)")
        if "length" in m:
            parts.append(f"length {t.length:g} m of at most {t.max_length:g} m")
        if self.unchecked:
            parts.append("not checked: " + ", ".join(self.unchecked))
        return "; ".join(parts)


REST = 1e-9  # |v| and |v'| at most this share of the cycle's largest: at rest (sampling noise of a zero)


def at_rest(v, a) -> np.ndarray:
    """Where a slider stands still: v and v' both zero to REST of their largest values over the history
    (a planned motion's end sample may carry an acceleration of 1e-15 for its exact 0), shape of v."""
    v, a = np.abs(v), np.abs(a)
    return (v <= REST * v.max(initial=0.0)) & (a <= REST * a.max(initial=0.0))


def _rpm(w):
    return w * 30 / math.pi


def check_screw(load: JointLoad, screw: Transmission) -> ScrewCheck:
    """The screw's critical speed, buckling, load rating, life and length against one slider's cycle.

    Parameters
    ----------
    load : JointLoad
        The slider's history at the joint (N, m/s, m/s^2; :meth:`DutyCycle.joint_side`), shape (K,) each.
    screw : Transmission
        A screw (``lead``); a check needs its data (root diameter and length for speed and buckling,
        ``load_rating`` for the rating and life, ``min_life`` for a life bound, ``max_length``).

    The axial force is taken as compressive in either direction (where the thrust bearing sits is not
    known), over the whole cycle, holds included.
    """
    if screw.lead is None:
        raise InputError("check_screw needs a screw (a transmission with a lead)")
    k = screw.ratio
    F, v, w8 = np.abs(load.tau), np.abs(load.qd), load.weights
    w = k * v
    peak_w = float(w.max(initial=0.0))
    peak_F = float(F.max(initial=0.0))
    turns = float(np.sum(w8 * w))  # rad per cycle
    mean = float((np.sum(w8 * w * F**3) / turns) ** (1 / 3)) if turns > 0 else peak_F
    margins, fail, unchecked = {}, [], []
    crit, buck = screw.critical_speed, screw.buckling_load
    allowed_w = None if crit is None else screw.speed_factor * crit
    allowed_F = None if buck is None else screw.buckling_factor * buck
    if crit is None:
        unchecked.append("critical speed and buckling (give root_diameter and length)")
    else:
        margins["critical_speed"] = allowed_w / peak_w if peak_w > 0 else math.inf
        if peak_w > allowed_w:
            fail.append(("critical_speed", f"peak screw speed {peak_w:.4g} rad/s ({_rpm(peak_w):.0f} rpm) > "
                                           f"{screw.speed_factor:g} x critical speed {crit:.4g} rad/s "
                                           f"({_rpm(crit):.0f} rpm, {screw.length:g} m {screw.fixity})"))
        margins["buckling"] = allowed_F / peak_F if peak_F > 0 else math.inf
        if peak_F > allowed_F:
            fail.append(("buckling", f"peak axial force {peak_F:.4g} N > {screw.buckling_factor:g} x "
                                     f"buckling load {buck:.4g} N ({screw.length:g} m {screw.fixity})"))
    life_rev = life_h = None
    C = screw.load_rating
    if C is None:
        unchecked.append("load rating and life (give load_rating)")
    else:
        margins["load_rating"] = C / peak_F if peak_F > 0 else math.inf
        if peak_F > C:
            fail.append(("load_rating", f"peak axial force {peak_F:.4g} N > dynamic load rating {C:.4g} N"))
        life_rev = (C / mean) ** 3 * 1e6 if mean > 0 else math.inf
        per_cycle = turns / (2 * math.pi)
        life_h = life_rev / per_cycle * float(np.sum(w8)) / 3600 if per_cycle > 0 else math.inf
        if screw.min_life is not None:
            margins["life"] = life_h / screw.min_life
            if life_h < screw.min_life:
                fail.append(("life", f"L10 life {life_h:.4g} h < the {screw.min_life:g} h asked "
                                     f"(cubic mean load {mean:.4g} N)"))
    if screw.max_length is not None and screw.length is not None:
        margins["length"] = screw.max_length / screw.length
        if screw.length > screw.max_length:
            fail.append(("length", f"length {screw.length:g} m > its longest {screw.max_length:g} m"))
    return ScrewCheck(transmission=screw, peak_speed=peak_w, peak_force=peak_F, critical_speed=crit,
                      allowed_speed=allowed_w, buckling_load=buck, allowed_force=allowed_F, mean_load=mean,
                      revolutions=turns / (2 * math.pi), life_revolutions=life_rev, life_hours=life_h,
                      margins=margins, failures=tuple(t for _, t in fail), failed=tuple(k for k, _ in fail),
                      unchecked=tuple(unchecked))


@dataclass(frozen=True)
class Screw:
    """A screw of a catalogue (SI): ``diameter`` (nominal), ``lead``, ``root_diameter`` (m), ``efficiency``
    or ``friction``, ``inertia_per_length`` (kg m^2/m; default: a steel rod of the nominal diameter,
    rho pi d^4 / 32), ``mass_per_length`` (kg/m; default rho pi d^2 / 4), ``max_length`` (m), ``load_rating``
    (N), ``price``. :meth:`on` makes it a :class:`Transmission` of a given length and fixity."""

    name: str
    diameter: float
    lead: float
    root_diameter: float
    efficiency: float | None = None
    friction: float | None = None
    inertia_per_length: float | None = None
    mass_per_length: float | None = None
    max_length: float | None = None
    load_rating: float | None = None
    price: float | None = None
    extra: tuple = field(default=())

    def __post_init__(self):
        self.on(1.0)  # every check of Transmission, once

    def on(self, length: float, fixity: str = DEFAULT_FIXITY, **factors) -> Transmission:
        """This screw ``length`` m between its bearings with ``fixity`` (``factors``: min_life,
        speed_factor, buckling_factor)."""
        rho = STEEL[1]
        d = self.diameter
        J = self.inertia_per_length if self.inertia_per_length is not None else rho * math.pi * d**4 / 32
        m = self.mass_per_length if self.mass_per_length is not None else rho * math.pi * d**2 / 4
        L = float(length) if _number(length) else length
        return Transmission(lead=self.lead, efficiency=self.efficiency, friction=self.friction, diameter=d,
                            root_diameter=self.root_diameter, length=L, fixity=fixity, load_rating=self.load_rating,
                            name=self.name, inertia=J * L if _number(L) else 0.0, mass=m * L if _number(L) else 0.0,
                            price=self.price, max_length=self.max_length, **factors)


MOUNT_KEYS = ("length", "fixity", "min_life", "speed_factor", "buckling_factor")


def mounted(screws, mount: dict) -> tuple:
    """Every :class:`Screw` of ``screws`` as a :class:`Transmission` mounted as ``mount`` says (a dict of
    :data:`MOUNT_KEYS`; ``length`` required), in catalogue order."""
    if mount.get("length") is None:
        raise InputError("a screw catalogue needs the screw's length (m, unsupported, between its bearings)")
    kw = {k: v for k, v in mount.items() if k in MOUNT_KEYS and k != "length" and v is not None}
    return tuple(s.on(mount["length"], **kw) for s in screws)


def slider_note(joint: int) -> str:
    """What to give for a slider sized without a transmission (``joint`` 1-based), one line."""
    return (f"joint {joint} is prismatic (its force in N is no motor's torque): give what turns its motor, a screw "
            f"(--screw {joint}:LEAD with the lead in m per revolution, or [[sizing.transmission]] joint = {joint}, "
            f"lead = ... in the study) or a belt pulley / rack pinion (--pinion {joint}:RADIUS in m, or radius = ...)")

