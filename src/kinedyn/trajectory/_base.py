"""The trajectory result objects and the input checks shared by every profile.

Every joint-space profile (cubic, quintic, trapezoid, spline, quintic blend) is a piecewise
polynomial in time: ``breakpoints`` (m + 1,) with ``breakpoints[0] = 0`` and
``breakpoints[-1] = duration``, and ``pieces`` (m, n, d + 1) holding, for piece k and joint i, the
coefficients in ascending powers of the local time ``tau = t - breakpoints[k]``. Sampling is one
``searchsorted`` plus three Horner evaluations, batched over all instants and joints.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .._checks import as_vector, check_work, positive_number, readonly  # noqa: F401  (as_vector, readonly: shared here)
from ..errors import InputError

# --------------------------------------------------------------------------------------- inputs
#: The shortest and the longest motion, s: beyond them the polynomials' coefficients (up to T^-5) leave
#: the float range, and no arm moves in less than a microsecond or for more than 30 years.
MIN_DURATION, MAX_DURATION = 1e-6, 1e9


def as_duration(T, name: str = "duration") -> float:
    """A motion's duration in s: finite, from :data:`MIN_DURATION` to :data:`MAX_DURATION`."""
    T = positive_number(T, name, "a finite duration > 0 s")
    if not MIN_DURATION <= T <= MAX_DURATION:
        raise InputError(f"{name} must be from {MIN_DURATION:g} s to {MAX_DURATION:g} s (about 30 years), "
                         f"got {T:g} s")
    return T


class TimingError(InputError):
    """Limits (joint ``vmax``/``amax``, a hand speed, torque limits) that would time a motion outside
    :data:`MIN_DURATION` .. :data:`MAX_DURATION` (an absurd limit, or one in the wrong unit).

    ``limits`` holds the ``(name, value)`` pairs that chose the time as the caller gave them and
    ``duration`` the time they gave; :meth:`renamed` says the same with the caller's own names for
    them (the command line's ``--vmax`` for ``vmax``) and, with ``shown``, the values as the user typed
    them (``--vmax 1e-09`` in deg/s, where the library holds 1.74533e-11 rad/s), so the message reads as typed.
    """

    def __init__(self, limits, duration, names=None, shown=None):
        self.limits, self.duration, self.names = tuple(limits), float(duration), dict(names or {})
        self.shown = dict(shown or {})
        named = ((self.names.get(k, k), self.shown.get(k) or _shown_limit(v)) for k, v in self.limits)
        # an option reads "--vmax 2", a key "vmax = 2"
        given = " and ".join(f"{k}{' ' if k.startswith('-') else ' = '}{v}" for k, v in named)
        short = self.duration < MIN_DURATION
        super().__init__(f"{given} would time the motion at {self.duration:g} s, "
                         f"{'shorter' if short else 'longer'} than a motion can take ({MIN_DURATION:g} s to "
                         f"{MAX_DURATION:g} s): give {'smaller' if short else 'larger'} limits")

    def renamed(self, names: dict, shown: dict | None = None) -> TimingError:
        """The same error naming each limit ``names.get(name, name)``, its value ``shown[name]`` where given
        (the text of the value as typed, in the caller's unit)."""
        return TimingError(self.limits, self.duration, names, shown)

    def __reduce__(self):  # picklable (report workers hand errors back)
        return TimingError, (self.limits, self.duration, self.names, self.shown)


def _shown_limit(v) -> str:
    a = np.asarray(v, dtype=float)
    return f"{float(a):g}" if a.size == 1 else "[" + ", ".join(f"{x:g}" for x in a.reshape(-1)[:12]) + "]"


def limited_duration(T, limits) -> float:
    """``T`` (s), the duration that ``limits`` (``(name, value)`` pairs) chose, if a motion can take
    it; :class:`TimingError` naming those limits otherwise."""
    T = float(T)
    if not MIN_DURATION <= T <= MAX_DURATION:  # NaN too
        raise TimingError([(k, v) for k, v in limits if v is not None], T)
    return T


def as_limits(x, name: str, n: int) -> np.ndarray:
    """Per-joint limits: a scalar or n values, finite and > 0."""
    arr = as_vector(x, name, n)
    if np.any(arr <= 0):
        raise InputError(f"{name} must be > 0 for every joint, got {arr.tolist()}")
    return arr


def as_times(t) -> tuple[np.ndarray, bool]:
    """Sample times as a finite 1-D array, and whether a scalar was given."""
    try:
        arr = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"t must be a time or a 1-D array of times in s, got {t!r}") from None
    scalar = arr.ndim == 0
    if arr.ndim > 1:
        raise InputError(f"t must be a time or a 1-D array of times, got shape {arr.shape}")
    arr = arr.reshape(-1)
    if not np.all(np.isfinite(arr)):
        raise InputError("t must be finite, got NaN or inf")
    return arr, scalar


def time_grid(duration: float, dt: float, per_sample: int = 1) -> np.ndarray:
    """Instants 0, dt, 2 dt, ... up to and including ``duration`` (appended if not a multiple).

    Refused before anything is allocated (:class:`~kinedyn.errors.WorkLimitError`) when the samples
    times ``per_sample`` values each would pass the work limit (``KINEDYN_MAX_VALUES``)."""
    dt = positive_number(dt, "dt", "a finite step > 0 s")
    duration = as_duration(duration)
    steps = duration / dt
    check_work(steps + 1, per_sample, f"a {duration:g} s motion sampled every {dt:g} s")
    k = round(steps)
    if abs(steps - k) <= 1e-9 * max(1.0, steps):
        return np.linspace(0.0, duration, k + 1)
    t = np.arange(0.0, duration, dt)
    return np.append(t, duration)


# ------------------------------------------------------------------------------ polynomial help
def shift_poly(c: np.ndarray, a) -> np.ndarray:
    """Coefficients of p(a + tau) in tau, given p's ascending coefficients ``c`` (..., d + 1)."""
    c = np.asarray(c, dtype=float)
    d = c.shape[-1] - 1
    out = np.zeros_like(c)
    for k in range(d + 1):
        for j in range(k, d + 1):
            out[..., k] += math.comb(j, k) * c[..., j] * np.asarray(a) ** (j - k)
    return out


def _deriv(c: np.ndarray) -> np.ndarray:
    d = c.shape[-1] - 1
    if d == 0:
        return np.zeros_like(c)
    return c[..., 1:] * np.arange(1, d + 1)


def _horner(c: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Evaluate coefficients ``c`` (n, d+1) (shared) or (N, n, d+1)-like list at tau (N, 1)."""
    d = c.shape[-1] - 1
    out = np.empty(np.broadcast_shapes(c.shape[:-1], tau.shape))
    out[...] = c[..., d]
    for k in range(d - 1, -1, -1):
        out *= tau
        out += c[..., k]
    return out


# --------------------------------------------------------------------------------- base classes
def _tuple(v) -> str:
    """(0.1, -2, 3.14) for a short vector, 4 significant digits: for the one-line summaries."""
    return "(" + ", ".join(f"{round(float(x), 12) + 0.0:.4g}" for x in np.asarray(v).reshape(-1)) + ")"


@dataclass(frozen=True, eq=False, repr=False)
class Trajectory:
    """A joint motion over ``0 <= t <= duration``.

    Sample times outside [0, duration] hold the end state: the arm stands still at the first
    (t < 0) or last (t > duration) position, with zero velocity and acceleration.
    """

    duration: float

    @property
    def n(self) -> int:
        """Number of joints."""
        raise NotImplementedError

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions, velocities and accelerations at the times ``t``.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times in s.

        Returns
        -------
        q, qd, qdd : ndarray, shape (N, n) (or (n,) for a scalar t)
            rad, rad/s, rad/s^2 for revolute joints (m, m/s, m/s^2 for prismatic ones).
        """
        raise NotImplementedError

    def __call__(self, t) -> np.ndarray:
        """Positions only: ``traj(t)`` is ``traj.sample(t)[0]``."""
        return self.sample(t)[0]

    def time_grid(self, dt: float) -> np.ndarray:
        """Instants 0, dt, ... up to and including ``duration``, shape (N,); refused (WorkLimitError)
        when the N samples of q, q', q'' would pass the work limit (docs/conventions.md, Limits)."""
        return time_grid(self.duration, dt, 3 * self.n)

    def scaled(self, factor: float) -> Trajectory:
        """The same path in ``factor`` times the duration (velocities / factor, accelerations
        / factor^2)."""
        raise NotImplementedError

    # -- display: a summary, never the arrays (every subclass is a dataclass with repr=False) ----
    def _summary(self) -> tuple[str, list]:
        """``(line, notes)``: the one-line summary and what the HTML view adds under its table."""
        kind = getattr(self, "kind", "")
        n = self.n
        parts = [kind] if kind else []
        branch = getattr(self, "branch", None)
        if branch:
            parts.append(f"branch {branch}")
        parts += [f"{n} joint{'s' * (n != 1)}", f"{self.duration:.6g} s"]
        pieces = getattr(self, "pieces", None)
        if pieces is not None and len(pieces) > 1:
            parts.append(f"{len(pieces)} pieces")
        points = getattr(self, "points", None)
        if points is not None:
            parts.append(f"{len(points)} via points" if len(points) > 2 else "2 points")
        notes = []
        if hasattr(self, "sample_path"):
            try:
                a, b = self.sample_path(0.0)[0], self.sample_path(self.duration)[0]
                parts.append(f"hand {_tuple(a)} -> {_tuple(b)} m")
            except Exception:  # noqa: BLE001  (a repr never raises; the path says why elsewhere)
                pass
        warnings = getattr(self, "warnings", ())
        if warnings:
            parts.append(f"{len(warnings)} warning{'s' * (len(warnings) != 1)}")
            notes += [str(w) for w in warnings]
        return ", ".join(parts), notes

    def _ends(self):
        """(q_start, q_end), or None when sampling fails (a lost IK branch)."""
        try:
            return np.asarray(self.q_start, dtype=float), np.asarray(self.q_end, dtype=float)
        except Exception:  # noqa: BLE001  (a repr never raises)
            return None

    def __repr__(self) -> str:
        """One line: type, profile, joints, duration, pieces or via points, start and end (up to 7
        joints); no coefficient arrays."""
        line, _ = self._summary()
        ends = self._ends()
        if ends is not None and self.n <= 7:
            line += f", q {_tuple(ends[0])} -> {_tuple(ends[1])}"
        return f"<{type(self).__name__}: {line}>"

    def _repr_html_(self) -> str:
        """The summary and a table: per joint, start, end and change (rad, or m for prismatic)."""
        from .._text import html_table

        line, notes = self._summary()
        ends = self._ends()
        rows = [] if ends is None else [[f"q{j + 1}", f"{a:.6g}", f"{b:.6g}", f"{b - a:+.6g}"]
                                        for j, (a, b) in enumerate(zip(*ends, strict=True))]
        return html_table(["joint", "start", "end", "change"], rows, caption=f"{type(self).__name__}: {line}",
                          notes=["rad for revolute joints, m for prismatic ones", *notes])

    @property
    def q_start(self) -> np.ndarray:
        return self.sample(0.0)[0]

    @property
    def q_end(self) -> np.ndarray:
        return self.sample(self.duration)[0]


@dataclass(frozen=True, eq=False, repr=False)
class PiecewiseTrajectory(Trajectory):
    """A piecewise polynomial joint motion (trapezoids, splines, quintic blends).

    Attributes
    ----------
    duration : float
        s.
    breakpoints : ndarray, shape (m + 1,)
        Piece boundaries in s, from 0 to ``duration``.
    pieces : ndarray, shape (m, n, d + 1)
        Piece k, joint i: ascending coefficients in the local time ``t - breakpoints[k]``.
    kind : str
        Which profile built it.
    end : ndarray, shape (2, n), or None
        q and q' at ``duration`` as the profile states them (a rest end's q' is exactly 0). Samples at
        and after ``duration`` take them, not the last polynomial's rounded value there (4e-15 rad/s
        for a quintic, which would switch Coulomb friction on where the arm stands still).
    """

    breakpoints: np.ndarray = None
    pieces: np.ndarray = None
    kind: str = "piecewise"
    end: np.ndarray = None

    def __post_init__(self):
        b = np.asarray(self.breakpoints, dtype=float)
        p = np.asarray(self.pieces, dtype=float)
        if p.ndim != 3 or b.shape != (p.shape[0] + 1,):
            raise InputError(f"pieces (m, n, d+1) and breakpoints (m+1,) do not match: "
                             f"{p.shape}, {b.shape}")
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(b))):
            raise InputError(f"the {self.kind} motion's polynomials are not finite (duration {self.duration:g} s): "
                             "its values are too large, or its duration too short, for them")
        if self.end is not None:
            e = np.asarray(self.end, dtype=float)
            if e.shape != (2, p.shape[1]):
                raise InputError(f"end must have shape (2, {p.shape[1]}) (q and q' at the end), got {e.shape}")
            object.__setattr__(self, "end", readonly(e))
        object.__setattr__(self, "breakpoints", readonly(b))
        object.__setattr__(self, "pieces", readonly(p))
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray) and v.flags.writeable:
                object.__setattr__(self, f.name, readonly(v))

    @property
    def coefficients(self) -> np.ndarray:
        """Shape (m, n, d + 1): per piece and joint, ascending powers of the local time."""
        return self.pieces

    @property
    def n(self) -> int:
        return self.pieces.shape[1]

    @property
    def degree(self) -> int:
        return self.pieces.shape[2] - 1

    def sample(self, t):
        t, scalar = as_times(t)
        T = self.duration
        tau = np.clip(t, 0.0, T)
        m = self.pieces.shape[0]
        c0 = self.pieces
        c1 = _deriv(c0)
        c2 = _deriv(c1)
        # evaluated joint-major, (n, N), where numpy's loops run over long contiguous rows;
        # returned as (N, n) views
        if m == 1:
            q, qd, qdd = (_horner(c[0][:, None, :], tau).T for c in (c0, c1, c2))
        elif m * 256 <= tau.size and np.all(tau[1:] >= tau[:-1]):
            # sorted times (a time grid): each piece is one slice, evaluated with its own
            # coefficients, so nothing is gathered per instant
            N = tau.size
            cuts = np.searchsorted(tau, self.breakpoints[1:-1], side="left")
            bounds = np.concatenate(([0], cuts, [N]))
            q, qd, qdd = (np.empty((self.n, N)) for _ in range(3))
            for k in range(m):
                s, e = bounds[k], bounds[k + 1]
                if s < e:
                    loc = tau[s:e] - self.breakpoints[k]
                    for out, c in ((q, c0), (qd, c1), (qdd, c2)):
                        out[:, s:e] = _horner(c[k][:, None, :], loc)
            q, qd, qdd = q.T, qd.T, qdd.T
        else:
            idx = np.searchsorted(self.breakpoints[1:-1], tau, side="right")
            loc = tau - self.breakpoints.take(idx)
            # gather each coefficient once; the derivatives reuse them (k c_k, k (k-1) c_k)
            ct = np.ascontiguousarray(np.moveaxis(c0, 0, -1))  # (n, d+1, m)
            G = [np.take(ct[:, k, :], idx, axis=1) for k in range(ct.shape[1])]
            q, qd, qdd = (_horner_scaled(G, loc, order).T for order in (0, 1, 2))
        if self.end is not None:
            at_end = tau == T
            if at_end.any():
                q[at_end] = self.end[0]
                qd[at_end] = self.end[1]
        outside = (t < 0.0) | (t > T)
        if outside.any():
            qd[outside] = 0.0
            qdd[outside] = 0.0
        if scalar:
            return q[0], qd[0], qdd[0]
        return q, qd, qdd

    def scaled(self, factor: float) -> PiecewiseTrajectory:
        k = positive_number(factor, "factor")
        powers = k ** -np.arange(self.pieces.shape[2], dtype=float)
        end = None if self.end is None else self.end * np.array([[1.0], [1.0 / k]])
        return dataclasses.replace(self, duration=self.duration * k,
                                   breakpoints=self.breakpoints * k,
                                   pieces=self.pieces * powers, end=end, **self._scaled_extra(k))

    def _scaled_extra(self, k: float) -> dict:
        return {}

    def peaks(self, order: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """Exact peak of |d^order q / dt^order| per joint over [0, duration], and when.

        Found from the roots of the next derivative on every piece (and the piece ends, so a
        jump in acceleration between pieces counts with both one-sided values).

        Returns
        -------
        peak : ndarray, shape (n,)
        time : ndarray, shape (n,), s
        """
        c = self.pieces
        for _ in range(order):
            c = _deriv(c)
        dc = _deriv(c)
        m, n = c.shape[:2]
        best = np.zeros(n)
        when = np.zeros(n)
        h = np.diff(self.breakpoints)
        for k in range(m):
            for i in range(n):
                cand = [0.0, h[k]]
                r = _roots_in_piece(dc[k, i], h[k])
                cand.extend(r.tolist())
                cand = np.asarray(cand)
                vals = np.abs(np.polynomial.polynomial.polyval(cand, c[k, i]))
                j = int(np.argmax(vals))
                if vals[j] > best[i]:
                    best[i] = vals[j]
                    when[i] = self.breakpoints[k] + cand[j]
        return best, when

    def peak_velocity(self) -> np.ndarray:
        """Exact max |q'| per joint, shape (n,)."""
        return self.peaks(1)[0]

    def peak_acceleration(self) -> np.ndarray:
        """Exact max |q''| per joint, shape (n,)."""
        return self.peaks(2)[0]


def _roots_in_piece(coef, h: float) -> np.ndarray:
    """The real roots in (0, h) of the polynomial with ascending coefficients coef (local time).

    Found in the piece's own time s = t / h (coefficients coef_j h^j), the leading ones that are
    rounding next to the largest (below 1e-10 of it) dropped first and the roots polished by Newton
    on the whole polynomial: a spline piece that is really a parabola carries a cubic term of 1e-16,
    whose companion matrix loses the parabola's root (``polyroots([1, -1, 1e-16])`` gives 0 and 1e16,
    not 1)."""
    P = np.polynomial.polynomial
    scaled = np.asarray(coef, dtype=float) * h ** np.arange(len(coef))
    big = np.max(np.abs(scaled), initial=0.0)
    keep = np.flatnonzero(np.abs(scaled) > 1e-10 * big)
    if keep.size == 0 or keep[-1] == 0:
        return np.zeros(0)
    r = P.polyroots(scaled[: keep[-1] + 1])
    r = r.real[np.abs(r.imag) <= 1e-12]
    d = P.polyder(scaled)
    for _ in range(2):   # Newton on the whole polynomial: the dropped terms' share of the root back
        slope = P.polyval(r, d)
        r = r - np.divide(P.polyval(r, scaled), slope, out=np.zeros_like(r), where=slope != 0)
    return h * r[(r > 0) & (r < 1)]


def _horner_scaled(G, loc, order):
    """sum_k k!/(k-order)! G[k] loc^(k-order), by Horner, for gathered coefficient rows G."""
    d = len(G) - 1
    if order > d:
        return np.zeros_like(G[0])
    f = [math.perm(k, order) for k in range(d + 1)]
    out = G[d] * f[d] if f[d] != 1 else G[d].copy()
    for k in range(d - 1, order - 1, -1):
        out *= loc
        out += G[k] if f[k] == 1 else G[k] * f[k]
    return out


@dataclass(frozen=True, eq=False, repr=False)
class PolynomialTrajectory(PiecewiseTrajectory):
    """One polynomial per joint over the whole motion (cubic or quintic).

    ``coefficients`` has shape (n, d + 1): row i holds joint i's a_i0, a_i1, ... in ascending
    powers of t (s), so ``q_i(t) = sum_k a_ik t^k`` for 0 <= t <= duration.
    """

    kind: str = "polynomial"

    @property
    def coefficients(self) -> np.ndarray:
        return self.pieces[0]


def check_points(points, name: str = "points") -> np.ndarray:
    """Via points (m + 1, n), at least two, finite."""
    try:
        P = np.array(points, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be an array of numbers of shape (m + 1, n), got {points!r}") from None
    if P.ndim == 1:
        P = P[:, None]
    if P.ndim != 2 or P.shape[0] < 2:
        raise InputError(f"{name} must have shape (m + 1, n) with at least 2 rows, got shape {P.shape}")
    if not np.all(np.isfinite(P)):
        raise InputError(f"{name} must be finite, got NaN or inf")
    return P
