"""The exact set of gear ratios for which a motor can do a joint's job (van de Straete et al. 1998).

With ``T_k(N) = a_k / N + b_k N + c_k`` (see :mod:`kinedyn.sizing.drive`), every check changes its
verdict only where a polynomial in N crosses zero:

- RMS: ``N^2 (mean T^2 - R^2)`` is a quartic in N (a quadratic in N^2 without motor friction,
  the case of van de Straete et al.); its positive roots;
- holding: one bound ``N >= s h / (eta R)``;
- peak and envelope, per sample: ``|b N^2 + c N + a| <= p N^2 + q N`` (peak: p = 0, q = T_peak / s;
  envelope line: p = -sigma |q'| / s, q = sigma w_nl / s), i.e. the roots of two quadratics;
  a given curve adds one pair per segment and the ratios where a sample crosses a curve point;
- speed: ``N <= w_max / max |q'|``; the motor's max_ratio.

Between consecutive roots each check keeps its verdict, so testing the midpoint of every gap on the
history itself (:func:`kinedyn.sizing.drive.margins`) gives the feasible set exactly: a union of
closed intervals whose end points are roots (up to rounding, 1e-9 relative).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .cycle import JointLoad
from .drive import CONSTRAINTS, TOL, Motor, _Params, coefficients, margins

__all__ = ["RatioSet", "feasible_ratios"]

N_CAP = 1e6  # the search's upper end when nothing else bounds the ratio (a joint that never moves)


@dataclass(frozen=True)
class RatioSet:
    """A union of closed intervals of gear ratios, and the search range it was found in."""

    intervals: tuple
    low: float
    high: float

    @property
    def empty(self) -> bool:
        return not self.intervals

    def __contains__(self, N) -> bool:
        return any(a * (1 - TOL) <= N <= b * (1 + TOL) for a, b in self.intervals)

    def clip(self, low: float, high: float) -> RatioSet:
        out = tuple((max(a, low), min(b, high)) for a, b in self.intervals if b >= low and a <= high)
        return RatioSet(out, max(self.low, low), min(self.high, high))

    def __str__(self) -> str:
        if not self.intervals:
            return "none"
        return " and ".join(f"[{a:.4g}, {b:.4g}]" for a, b in self.intervals)


def _quad_roots(A, B, C) -> np.ndarray:
    """Real positive roots of A N^2 + B N + C (arrays, elementwise), flattened."""
    A, B, C = (np.asarray(x, dtype=float).ravel() for x in np.broadcast_arrays(A, B, C))
    out = []
    scale = np.abs(A) + np.abs(B) + np.abs(C)
    lin = np.abs(A) <= 1e-300 + 1e-15 * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        out.append(np.where(lin & (B != 0), -C / B, np.nan))
        disc = B * B - 4 * A * C
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        qq = -0.5 * (B + np.copysign(sq, B))
        out.append(np.where(~lin, qq / A, np.nan))
        out.append(np.where(~lin, C / qq, np.nan))
    r = np.concatenate(out)
    return r[np.isfinite(r) & (r > 0)]


def _poly_roots(coef) -> np.ndarray:
    """Real positive roots of a polynomial (highest power first): eigenvalues of its companion matrix,
    each real one polished by Newton steps in plain floats."""
    c = [float(x) for x in coef]
    big = max(abs(x) for x in c)
    if big == 0:
        return np.zeros(0)
    c = [0.0 if abs(x) < 1e-15 * big else x for x in c]
    while c and c[0] == 0.0:
        c.pop(0)
    if len(c) < 2:
        return np.zeros(0)
    n = len(c) - 1
    C = np.zeros((n, n))
    C[0, :] = [-x / c[0] for x in c[1:]]
    if n > 1:
        C[np.arange(1, n), np.arange(n - 1)] = 1.0
    out = []
    for r in np.linalg.eigvals(C):
        x = float(r.real)
        if abs(r.imag) > 1e-7 * max(1.0, abs(r)) or x <= 0:
            continue
        for _ in range(3):
            p, d = 0.0, 0.0
            for a in c:  # Horner: the value and the derivative together
                d = d * x + p
                p = p * x + a
            if d == 0 or abs(p / d) >= 0.1 * x:
                break
            x -= p / d
        out.append(x)
    return np.array(out)


def _breakpoints(load: JointLoad, motor: Motor, eta: float, Jg: float, s: float, which) -> np.ndarray:
    a, b, c = coefficients(load, eta, motor.rotor_inertia + Jg, motor.friction_torque, motor.viscous_friction)
    out = []
    w = load.weights / load.duration if load.duration > 0 else np.full(load.tau.size, 1.0 / load.tau.size)
    if "rms" in which:
        R = motor.rated_torque / s
        out.append(_poly_roots([w @ (b * b), 2 * w @ (b * c), w @ (c * c) + 2 * w @ (a * b) - R * R,
                                2 * w @ (a * c), w @ (a * a)]))
    if "holding" in which and load.hold.size:
        out.append(np.array([float(load.hold.max()) * s / (eta * motor.rated_torque)]))
    absqd = np.abs(load.qd)

    def band(p, q):  # |b N^2 + c N + a| = p N^2 + q N
        out.append(_quad_roots(b - p, c - q, a))
        out.append(_quad_roots(b + p, c + q, a))

    if "peak" in which:
        band(0.0, motor.peak_torque / s)
    if "envelope" in which:
        if motor.curve is None:
            sig = motor.rated_torque / (motor.no_load_speed - motor.rated_speed) / s
            band(-sig * absqd, sig * motor.no_load_speed)
        else:
            cv = np.asarray(motor.curve)
            for (w0, t0), (w1, t1) in zip(cv[:-1], cv[1:], strict=True):
                beta = (t1 - t0) / (w1 - w0) / s
                band(beta * absqd, (t0 / s - beta * w0))
            moving = absqd > 0
            out.append((cv[:, 0][:, None] / absqd[moving][None, :]).ravel())
            out.append(_quad_roots(b, c, a))
    if "speed" in which:
        qmax = float(absqd.max())
        if qmax > 0:
            out.append(np.array([motor.speed_limit / qmax]))
    if "max_ratio" in which and motor.max_ratio is not None:
        out.append(np.array([motor.max_ratio]))
    return np.concatenate(out) if out else np.zeros(0)


def _test(load, motor, eta, Jg, s, which, N) -> np.ndarray:
    m = margins(load, motor if isinstance(motor, _Params) else [motor], np.asarray(N, dtype=float)[None, :], eta, Jg)
    ok = np.ones(len(N), dtype=bool)
    for k in which:
        need = 1.0 if k in ("speed", "max_ratio") else s
        ok &= m[k][0] >= need * (1 - TOL)
    return ok


def feasible_ratios(load: JointLoad, motor: Motor, efficiency: float = 1.0, gear_inertia: float = 0.0,
                    safety: float = 1.0, low: float = 1e-3, high: float | None = None,
                    only: str | None = None) -> RatioSet:
    """The exact set of ratios N in [low, high] at which ``motor`` is feasible on ``load``.

    Parameters
    ----------
    load : JointLoad
        One joint of a :class:`~kinedyn.sizing.DutyCycle`.
    motor : Motor
    efficiency, gear_inertia : float
        Gearbox efficiency (0, 1] and inertia at its input, kg m^2.
    safety : float
        Factor on every torque need.
    low, high : float
        Search range (``high`` default: the speed bound, else 1e6).
    only : str, optional
        One check alone ("rms", "holding", "peak", "envelope", "speed", "max_ratio"): the set that
        check allows, to say which one rules a motor out.

    Returns
    -------
    RatioSet
    """
    which = tuple(k for k in CONSTRAINTS if k != "gearbox") if only is None else (only,)
    if only is not None and only not in CONSTRAINTS:
        raise InputError(f"only must be one of {', '.join(CONSTRAINTS)}, got {only!r}")
    qmax = float(np.max(np.abs(load.qd)))
    if high is None:
        high = min(N_CAP, motor.speed_limit / qmax if qmax > 0 else N_CAP)
        if motor.max_ratio is not None:
            high = min(high, motor.max_ratio)
        high = max(high, low)
    params = _Params.of([motor])
    if only is None:  # the few roots of the cheap checks first; the per-sample ones only where those pass
        cheap = ("rms", "holding", "speed", "max_ratio")
        first = _sweep(load, params, efficiency, gear_inertia, safety, cheap, low, high,
                       _breakpoints(load, motor, efficiency, gear_inertia, safety, cheap))
        br = _breakpoints(load, motor, efficiency, gear_inertia, safety, ("peak", "envelope"))
        keep = np.zeros(br.shape, dtype=bool)
        for a, b in first:
            keep |= (br >= a) & (br <= b)
        br = np.concatenate([br[keep], np.ravel(first)])
        spans = first
    else:
        br = _breakpoints(load, motor, efficiency, gear_inertia, safety, which)
        spans = [(low, high)]
    out = []
    for a, b in spans:
        out += _sweep(load, params, efficiency, gear_inertia, safety, which, a, b, br)
    # pieces that touch (a root of one check where another's piece starts) are one interval
    merged = []
    for a, b in out:
        if merged and a <= merged[-1][1] * (1 + 1e-12):
            merged[-1] = (merged[-1][0], max(b, merged[-1][1]))
        else:
            merged.append((a, b))
    return RatioSet(tuple(merged), float(low), float(high))


def _sweep(load, motor, eta, Jg, s, which, low, high, br) -> list:
    """The closed intervals of [low, high] where every check in ``which`` passes, given all places
    ``br`` where one of them may change its verdict: the midpoint of every gap is tested."""
    pts = np.unique(np.concatenate([[low, high], br[(br > low) & (br < high)]]))
    if pts.size == 1:
        ok = _test(load, motor, eta, Jg, s, which, pts)
        return [(float(low), float(high))] if ok[0] else []
    mids = 0.5 * (pts[:-1] + pts[1:])
    ok = _test(load, motor, eta, Jg, s, which, mids)
    out = []
    start = None
    for i, good in enumerate(ok):
        if good and start is None:
            start = pts[i]
        if not good and start is not None:
            out.append((float(start), float(pts[i])))
            start = None
    if start is not None:
        out.append((float(start), float(pts[-1])))
    return out


def best_ratio(load, motor, ratios: RatioSet, efficiency=1.0, gear_inertia=0.0, safety=1.0, grid: int = 48):
    """The ratio in ``ratios`` with the largest normalized margin (golden-section refined), or None."""
    from .drive import normalized

    if ratios.empty:
        return None

    def score(N):
        m = margins(load, [motor], np.asarray(N, dtype=float)[None, :], efficiency, gear_inertia)
        return normalized(m, safety)[0]

    best_N, best_v = None, -math.inf
    for a, b in ratios.intervals:
        xs = np.geomspace(a, b, grid) if b > a else np.array([a])
        v = score(xs)
        k = int(np.argmax(v))
        lo, hi = xs[max(k - 1, 0)], xs[min(k + 1, xs.size - 1)]
        g = (math.sqrt(5) - 1) / 2
        for _ in range(40):  # golden section on the bracket around the best grid point
            if hi - lo <= 1e-10 * hi:
                break
            x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
            v1, v2 = score(np.array([x1, x2]))
            if v1 >= v2:
                hi = x2
            else:
                lo = x1
        cands = np.array([xs[k], 0.5 * (lo + hi)])
        vc = score(cands)
        j = int(np.argmax(vc))
        if vc[j] > best_v:
            best_N, best_v = float(cands[j]), float(vc[j])
    return best_N
