"""A motor through a gearbox on one joint's history: motor-side speed and torque, and the checks.

With gear ratio N (motor turns per joint turn), efficiency eta and gearbox inertia J_g (motor side),
a motor of rotor inertia J_m turns at ``N q'`` and must give, at each sample,

    T = tau / (N eta) + (J_m + J_g) N q'' + T_f sign(q') + B_m N q'     while the motor drives the load
    T = tau eta / N   + (J_m + J_g) N q'' + T_f sign(q') + B_m N q'     while the load drives back

(driving: tau q' >= 0, holding included; T_f, B_m the motor's own Coulomb and viscous friction when
the catalogue gives them). Written ``T = a / N + b N + c`` with a, b, c independent of N, which is
what makes the exact ratio intervals of :mod:`kinedyn.sizing.ratios` possible.

A motor + ratio is feasible when, with every torque need multiplied by the safety factor s:

- RMS torque over the cycle <= rated (continuous) torque;
- every rest pose of the cycle can be held continuously: |g(q)| / (N eta) <= rated torque;
- peak |T| <= peak torque;
- every operating point (|N q'|, |T|) lies under the intermittent envelope: the straight line
  through the rated point (rated_speed, rated_torque) and (no_load_speed, 0), or the catalogue's
  own curve;
- peak speed N |q'| <= the speed limit (max_speed, else no_load_speed; no safety factor);
- with a gearbox: peak joint torque <= the gearbox's max_torque; and N <= the motor's max_ratio.

Margins are rating / need (>= s means feasible); the thermal margin is the RMS margin squared
(copper losses go with torque squared).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .cycle import JointLoad

__all__ = ["CONSTRAINTS", "DriveCheck", "Gearbox", "Motor", "check_drive", "motor_torque"]

# name -> what it is called in messages; the order is the order they are reported in
CONSTRAINTS = {"rms": "RMS torque", "holding": "holding torque", "peak": "peak torque",
               "envelope": "torque-speed envelope", "speed": "speed", "gearbox": "gearbox torque",
               "max_ratio": "ratio"}
TOL = 1e-9  # relative slack on every check, for end points computed by root finding


def _pos(name, where, x, allow_zero=False):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise InputError(f"{where}: {name} must be a number, got {x!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise InputError(f"{where}: {name} must be {'>= 0' if allow_zero else '> 0'}, got {x!r}")
    return v


@dataclass(frozen=True)
class Motor:
    """One motor of a catalogue (SI: N m, rad/s, kg m^2, kg).

    ``curve``, when given, is the intermittent torque limit as ((speed, torque), ...) with speeds
    increasing from 0; beyond its last speed the motor gives no torque. ``extra`` keeps the
    catalogue's other columns as (name, text) pairs.
    """

    name: str
    rated_torque: float
    peak_torque: float
    rated_speed: float
    no_load_speed: float
    rotor_inertia: float
    mass: float
    price: float | None = None
    torque_constant: float | None = None
    resistance: float | None = None
    max_ratio: float | None = None
    max_speed: float | None = None
    friction_torque: float = 0.0
    viscous_friction: float = 0.0
    curve: tuple | None = None
    extra: tuple = field(default=())

    def __post_init__(self):
        w = f"motor {self.name!r}"
        for k in ("rated_torque", "peak_torque", "rated_speed", "no_load_speed"):
            object.__setattr__(self, k, _pos(k, w, getattr(self, k)))
        for k in ("rotor_inertia", "mass", "friction_torque", "viscous_friction"):
            object.__setattr__(self, k, _pos(k, w, getattr(self, k), allow_zero=True))
        for k in ("price", "torque_constant", "resistance", "max_ratio", "max_speed"):
            if getattr(self, k) is not None:
                object.__setattr__(self, k, _pos(k, w, getattr(self, k), allow_zero=k in ("price", "resistance")))
        if self.peak_torque < self.rated_torque:
            raise InputError(f"{w}: peak_torque {self.peak_torque:g} is below rated_torque {self.rated_torque:g}")
        if self.no_load_speed <= self.rated_speed:
            raise InputError(f"{w}: no_load_speed {self.no_load_speed:g} must exceed rated_speed "
                             f"{self.rated_speed:g}")
        if self.curve is not None:
            c = np.asarray(self.curve, dtype=float)
            if c.ndim != 2 or c.shape[1] != 2 or c.shape[0] < 2 or c[0, 0] != 0 or np.any(np.diff(c[:, 0]) <= 0) \
                    or np.any(c[:, 1] < 0) or not np.all(np.isfinite(c)):
                raise InputError(f"{w}: curve must be (speed, torque) points from speed 0 with increasing speeds "
                                 "and torques >= 0")
            object.__setattr__(self, "curve", tuple(map(tuple, c.tolist())))

    @property
    def speed_limit(self) -> float:
        """rad/s: ``max_speed`` when given, else the no-load speed."""
        return self.max_speed if self.max_speed is not None else self.no_load_speed

    def envelope(self, speed):
        """The intermittent torque limit at |speed| (N m), without the peak torque cap."""
        w = np.abs(np.asarray(speed, dtype=float))
        if self.curve is not None:
            c = np.asarray(self.curve)
            return np.interp(w, c[:, 0], c[:, 1], right=0.0)
        return self.rated_torque * (self.no_load_speed - w) / (self.no_load_speed - self.rated_speed)


@dataclass(frozen=True)
class Gearbox:
    """One gearbox: ratio N (> 0), efficiency in (0, 1], max output torque (N m), inertia at its input
    (kg m^2), mass (kg)."""

    name: str
    ratio: float
    efficiency: float = 1.0
    max_torque: float = math.inf
    inertia: float = 0.0
    mass: float = 0.0
    price: float | None = None
    extra: tuple = field(default=())

    def __post_init__(self):
        w = f"gearbox {self.name!r}"
        object.__setattr__(self, "ratio", _pos("ratio", w, self.ratio))
        eta = _pos("efficiency", w, self.efficiency)
        if eta > 1:
            raise InputError(f"{w}: efficiency must be in (0, 1], got {self.efficiency!r}")
        object.__setattr__(self, "efficiency", eta)
        object.__setattr__(self, "max_torque", _pos("max_torque", w, self.max_torque))
        for k in ("inertia", "mass"):
            object.__setattr__(self, k, _pos(k, w, getattr(self, k), allow_zero=True))
        if self.price is not None:
            object.__setattr__(self, "price", _pos("price", w, self.price, allow_zero=True))


def coefficients(load: JointLoad, efficiency, inertia, friction=0.0, viscous=0.0):
    """``(a, b, c)`` with ``T(N) = a / N + b N + c`` per sample, broadcast: efficiency, inertia
    (J_m + J_g), friction and viscous of shape S give arrays S + (K,)."""
    eta = np.asarray(efficiency, dtype=float)[..., None]
    drive = load.tau * load.qd >= 0
    a = np.where(drive, load.tau / eta, load.tau * eta)
    b = np.asarray(inertia, dtype=float)[..., None] * load.qdd + np.asarray(viscous, dtype=float)[..., None] * load.qd
    c = np.asarray(friction, dtype=float)[..., None] * np.sign(load.qd)
    return a, b, c


def motor_torque(load: JointLoad, motor: Motor, ratio, efficiency=1.0, gear_inertia=0.0):
    """Motor-side operating points along the cycle.

    Returns
    -------
    speed : ndarray (..., K)
        Motor speed N q', rad/s (``ratio`` may be an array of shape (...)).
    torque : ndarray (..., K)
        Motor torque, N m.
    driving : ndarray (K,) of bool
        True where the motor drives the load (tau q' >= 0), False where the load drives back.
    """
    N = np.asarray(ratio, dtype=float)[..., None]
    a, b, c = coefficients(load, efficiency, motor.rotor_inertia + gear_inertia, motor.friction_torque,
                           motor.viscous_friction)
    return N * load.qd, a / N + b * N + c, load.tau * load.qd >= 0


@dataclass(frozen=True)
class _Params:
    """Catalogue columns as arrays (M, 1) for batched checks."""

    rated: np.ndarray
    peak: np.ndarray
    w_rated: np.ndarray
    w_nl: np.ndarray
    w_max: np.ndarray
    J: np.ndarray
    Tf: np.ndarray
    Bm: np.ndarray
    max_ratio: np.ndarray
    curves: tuple

    @classmethod
    def of(cls, motors):
        col = lambda f: np.array([f(m) for m in motors], dtype=float)[:, None]  # noqa: E731
        return cls(col(lambda m: m.rated_torque), col(lambda m: m.peak_torque), col(lambda m: m.rated_speed),
                   col(lambda m: m.no_load_speed), col(lambda m: m.speed_limit), col(lambda m: m.rotor_inertia),
                   col(lambda m: m.friction_torque), col(lambda m: m.viscous_friction),
                   col(lambda m: m.max_ratio if m.max_ratio is not None else math.inf),
                   tuple(m.curve for m in motors))


def margins(load: JointLoad, motors, ratio, efficiency=1.0, gear_inertia=0.0, gear_max_torque=math.inf):
    """Every check's margin (rating / need) for ``M`` motors at ratios of shape (M, R) (or broadcast).

    Returns a dict of arrays (M, R): "rms", "holding", "peak", "envelope", "speed", "gearbox" (each
    feasible when >= the safety factor, speed when >= 1) and the needs "T_rms", "T_peak", "T_hold",
    "w_peak" (N m, rad/s); "max_ratio" is 1 when N <= the motor's max_ratio, else 0.
    """
    P = motors if isinstance(motors, _Params) else _Params.of(motors)
    N = np.asarray(ratio, dtype=float)
    eta = np.asarray(efficiency, dtype=float)
    Jg = np.asarray(gear_inertia, dtype=float)
    shape = np.broadcast_shapes(P.rated.shape, N.shape, eta.shape, Jg.shape)
    N, eta, Jg = (np.broadcast_to(x, shape) for x in (N, eta, Jg))
    a, b, c = coefficients(load, eta, P.J + Jg, P.Tf, P.Bm)
    Nk = N[..., None]
    T = np.abs(a / Nk + b * Nk + c)
    W = load.duration
    T_rms = np.sqrt(np.einsum("...k,k->...", T * T, load.weights) / W) if W > 0 else T.max(axis=-1)
    T_peak = T.max(axis=-1)
    qd_peak = float(np.max(np.abs(load.qd)))
    w_peak = N * qd_peak
    h = float(load.hold.max()) if load.hold.size else 0.0
    T_hold = h / (N * eta)
    speed = np.abs(Nk * load.qd)
    sigma = P.rated / (P.w_nl - P.w_rated)
    E = sigma[..., None] * (P.w_nl[..., None] - speed)
    for i, curve in enumerate(P.curves):
        if curve is not None:
            cv = np.asarray(curve)
            E[i] = np.interp(speed[i], cv[:, 0], cv[:, 1], right=0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        env = np.where(T > 0, E / T, np.where(E >= 0, np.inf, 0.0)).min(axis=-1)
        out = {"rms": P.rated / T_rms, "holding": P.rated / T_hold, "peak": P.peak / T_peak,
               "envelope": env, "speed": P.w_max / w_peak,
               "gearbox": np.broadcast_to(np.asarray(gear_max_torque, dtype=float)
                                          / float(np.max(np.abs(load.tau))), shape)}
    out = {k: np.where(np.isnan(v), np.inf, v) for k, v in out.items()}
    out["max_ratio"] = (N <= P.max_ratio * (1 + TOL)).astype(float)
    out.update(T_rms=T_rms, T_peak=T_peak, T_hold=T_hold, w_peak=w_peak)
    return out


def normalized(m: dict, safety: float) -> np.ndarray:
    """The smallest margin relative to what it must reach (>= 1 means feasible)."""
    parts = [m[k] / safety for k in ("rms", "holding", "peak", "envelope", "gearbox")] + [m["speed"]]
    out = np.minimum.reduce(parts)
    return np.where(m["max_ratio"] > 0, out, 0.0)


def feasible(m: dict, safety: float) -> np.ndarray:
    return normalized(m, safety) >= 1 - TOL


@dataclass(frozen=True)
class DriveCheck:
    """One motor + ratio on one joint: feasible or not, why, and the numbers behind it.

    ``inertia_ratio`` is (M_ii / N^2 + J_g) / J_m, the largest load inertia over the cycle seen from the
    motor against its rotor (None without a robot or rotor inertia). ``margins`` maps "rms", "holding",
    "peak", "envelope", "speed", "gearbox" and "thermal" to rating / need; ``margin`` is the smallest
    relative to what it must reach (>= 1 feasible). ``failures`` are one-line reasons, empty when
    feasible, and ``failed`` the checks' keys. Currents (A) and copper loss (W) are None unless the
    catalogue gives the torque constant (and resistance).
    """

    motor: Motor
    ratio: float
    efficiency: float
    gear_inertia: float
    safety: float
    feasible: bool
    margin: float
    margins: dict
    rms_torque: float
    peak_torque: float
    holding_torque: float
    peak_speed: float
    inertia_ratio: float | None
    current_rms: float | None
    current_peak: float | None
    copper_loss: float | None
    failures: tuple
    failed: tuple = ()
    gearbox: Gearbox | None = None

    @property
    def mass(self) -> float:
        return self.motor.mass + (self.gearbox.mass if self.gearbox else 0.0)

    @property
    def price(self) -> float | None:
        if self.motor.price is None or (self.gearbox is not None and self.gearbox.price is None):
            return None
        return self.motor.price + (self.gearbox.price or 0.0 if self.gearbox else 0.0)

    @property
    def limiting(self) -> str:
        """The check with the least room."""
        rel = {k: v / (1.0 if k == "speed" else self.safety) for k, v in self.margins.items() if k != "thermal"}
        return min(rel, key=rel.get)


def check_drive(load: JointLoad, motor: Motor, ratio: float, efficiency: float = 1.0, gear_inertia: float = 0.0,
                safety: float = 1.0, gearbox: Gearbox | None = None, unit: str = "N m") -> DriveCheck:
    """Check one motor at one ratio on one joint's history (see the module docstring).

    With ``gearbox`` its ratio, efficiency, inertia and max torque are used instead of ``ratio``,
    ``efficiency`` and ``gear_inertia``.
    """
    if gearbox is not None:
        ratio, efficiency, gear_inertia = gearbox.ratio, gearbox.efficiency, gearbox.inertia
    gmax = gearbox.max_torque if gearbox is not None else math.inf
    m = {k: float(np.asarray(v).reshape(-1)[0])
         for k, v in margins(load, [motor], np.array([[ratio]]), efficiency, gear_inertia, gmax).items()}
    marg = {k: m[k] for k in ("rms", "holding", "peak", "envelope", "speed", "gearbox")}
    marg["thermal"] = m["rms"] ** 2
    norm = min([marg[k] / safety for k in ("rms", "holding", "peak", "envelope", "gearbox")] + [marg["speed"]])
    fail = []  # (check, reason)
    s = safety
    if marg["rms"] * (1 + TOL) < s:
        fail.append(("rms", f"RMS torque {m['T_rms'] * s:.4g} N m > rated {motor.rated_torque:.4g} N m"))
    if marg["holding"] * (1 + TOL) < s:
        fail.append(("holding", f"holding torque {m['T_hold'] * s:.4g} N m > rated {motor.rated_torque:.4g} N m"))
    if marg["peak"] * (1 + TOL) < s:
        fail.append(("peak", f"peak torque {m['T_peak'] * s:.4g} N m > {motor.peak_torque:.4g} N m"))
    if marg["envelope"] * (1 + TOL) < s:
        # a negative margin is a speed past the no-load speed (the straight line gives a negative torque there)
        what = (f"beyond the no-load speed {motor.no_load_speed:.4g} rad/s" if marg["envelope"] < 0
                else f"margin {marg['envelope']:.3g}")
        fail.append(("envelope", f"operating points outside the torque-speed envelope ({what})"))
    if marg["speed"] * (1 + TOL) < 1:
        fail.append(("speed", f"speed {m['w_peak']:.4g} rad/s ({m['w_peak'] * 30 / math.pi:.0f} rpm) > "
                              f"{motor.speed_limit:.4g} rad/s"))
    if marg["gearbox"] * (1 + TOL) < s:
        fail.append(("gearbox", f"gearbox torque {float(np.max(np.abs(load.tau))) * s:.4g} {unit} > {gmax:.4g} {unit}"))
    if m["max_ratio"] == 0:
        fail.append(("max_ratio", f"ratio {ratio:g} > the motor's max_ratio {motor.max_ratio:g}"))
        norm = 0.0
    kt, R = motor.torque_constant, motor.resistance
    J = load.load_inertia
    return DriveCheck(
        motor=motor, ratio=float(ratio), efficiency=float(efficiency), gear_inertia=float(gear_inertia),
        safety=float(safety), feasible=not fail, margin=float(norm), margins=marg,
        rms_torque=m["T_rms"], peak_torque=m["T_peak"], holding_torque=m["T_hold"], peak_speed=m["w_peak"],
        inertia_ratio=None if J is None or motor.rotor_inertia == 0
        else (J / ratio**2 + gear_inertia) / motor.rotor_inertia,
        current_rms=None if kt is None else m["T_rms"] / kt, current_peak=None if kt is None else m["T_peak"] / kt,
        copper_loss=None if kt is None or R is None else R * (m["T_rms"] / kt) ** 2,
        failures=tuple(t for _, t in fail), failed=tuple(k for k, _ in fail),
        gearbox=gearbox)
