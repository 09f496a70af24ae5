"""Forward dynamics qdd = M(q)^-1 (tau - C(q, qd) qd - g(q) - friction(qd)), batched, and
time simulation with scipy's ``solve_ivp`` under a torque function or a controller."""

from __future__ import annotations

import numpy as np

from .._batch import chunks
from ..errors import InfeasibleError, InputError
from .rnea import (
    _broadcast,
    _kin,
    _Model,
    _rows,
    check_finite,
    gravity_vector,
    joint_friction,
    overflow_error,
)
from .terms import _bias_chunk, _mass_chunk

#: A pivot of the mass matrix's LDL^T factorisation below this fraction of its largest diagonal
#: entry counts as singular (rounding noise in M is ~1e-16 of it).
SINGULAR_RTOL = 1e-12


class SingularMassMatrixError(InputError):
    """M(q) is singular (some joint motion needs no torque): forward dynamics is undefined."""


def _ldl_solve(M, b, n, where):
    """Solve M x = b by an unrolled LDL^T factorisation ``M = L D L^T``.

    ``M[i][j]`` and ``b[i]`` are arrays of shape (B,), one system per state, or Python floats for
    a single state (the simulator's right-hand side): the same code serves both. A pivot
    ``D[k]`` not above ``SINGULAR_RTOL`` times the largest diagonal entry means M is singular:
    ``where(k, index, pivot, scale)`` builds the error to raise, ``index`` the state's position
    in the chunk (0 for floats).
    """
    diag = [M[j][j] for j in range(n)]
    scale = max(diag) if type(diag[0]) is float else np.max(diag, axis=0)
    tol = SINGULAR_RTOL * scale
    D = [None] * n
    L = [[None] * n for _ in range(n)]
    for j in range(n):
        dj = M[j][j]
        for k in range(j):
            dj = dj - L[j][k] * L[j][k] * D[k]
        idx = _first_not_above(dj, tol)
        if idx is not None:
            raise where(j, idx, float(np.ravel(dj)[idx]), float(np.ravel(scale)[idx]))
        D[j] = dj
        inv = 1.0 / dj
        for i in range(j + 1, n):
            x = M[i][j]
            for k in range(j):
                x = x - L[i][k] * L[j][k] * D[k]
            L[i][j] = x * inv
    y = [None] * n  # L y = b
    for i in range(n):
        x = b[i]
        for k in range(i):
            x = x - L[i][k] * y[k]
        y[i] = x
    xs = [None] * n  # D L^T x = y
    for i in range(n - 1, -1, -1):
        x = y[i] / D[i]
        for k in range(i + 1, n):
            x = x - L[k][i] * xs[k]
        xs[i] = x
    return xs


def _first_not_above(x, tol):
    """Index of the first state where ``x > tol`` fails (NaN fails too), or None."""
    if type(x) is float:
        return None if x > tol else 0
    bad = ~(x > tol)
    return int(np.argmax(bad)) if bad.any() else None


def _fmt_q(q) -> str:
    return "[" + ", ".join(f"{float(x):.6g}" for x in np.ravel(q)) + "]"


def _singular_error(batch, q2, offset, inputs=(), extra=()):
    def build(k, idx, pivot, scale):
        flat = offset + idx
        if not (np.isfinite(pivot) and np.isfinite(scale)):
            # an overflowed M (huge prismatic q or robot constants), not a singular one
            return overflow_error("forward_dynamics", batch, flat, inputs, extra)
        index = tuple(int(v) for v in np.unravel_index(flat, batch)) if batch else ()
        qs = _fmt_q(q2[flat])
        return SingularMassMatrixError(
            f"mass matrix is singular at q = {qs} (state index {index}): pivot {k + 1} of its "
            f"LDL^T factorisation is {pivot:.3g} against a largest diagonal entry {scale:.3g}; "
            f"the arm has no inertia against some motion there (e.g. a slender rod turning "
            f"about its own axis), so qdd is undefined")
    return build


def forward_dynamics(robot, q, qd, tau, gravity=None):
    """Joint accelerations produced by joint torques.

    Solves ``M(q) qdd = tau - C(q, qd) qd - g(q) - friction(qd)`` (the inverse of
    :func:`kinedyn.dynamics.rnea`, without a tool wrench).

    Parameters
    ----------
    q, qd : array_like, shape (..., n)
        Joint positions (rad, m) and velocities (rad/s, m/s).
    tau : array_like, shape (..., n)
        Joint torques (N m) / forces (N). The three batch shapes broadcast.
    gravity : array_like (3,), optional
        World-frame gravity, m/s^2 (default ``robot.gravity``).

    Returns
    -------
    qdd : ndarray, shape (..., n)
        rad/s^2, m/s^2.

    Raises
    ------
    SingularMassMatrixError (an InputError, a ValueError)
        When M(q) is singular at some state; the message gives the state.
    InputError (a ValueError)
        When finite inputs are so large that M or qdd overflows (never NaN or inf).
    """
    model = _Model(robot)
    batch, (q2, qd2, tau2) = _broadcast(robot, (("q", q), ("qd", qd), ("tau", tau)))
    n = robot.dof
    g = gravity_vector(robot, gravity)
    a0 = model.a0(g)
    inputs, extra = [("q", q2), ("qd", qd2), ("tau", tau2)], [("gravity", g)]
    N = q2.shape[0]
    out = np.empty((N, n))
    with np.errstate(over="ignore", invalid="ignore"):
        rhs_all = tau2 - joint_friction(model, qd2) if (np.any(model.viscous)
                                                        or model.has_coulomb) else tau2
        for s in chunks(N, width=n):
            kin = _kin(model, _rows(q2[s]))
            bias = _bias_chunk(model, kin, _rows(qd2[s]), a0)
            rhs = _rows(rhs_all[s])
            b = [rhs[i] - bias[i] for i in range(n)]
            M = _mass_chunk(model, kin, s.stop - s.start)
            x = _ldl_solve(M, b, n, _singular_error(batch, q2, s.start, inputs, extra))
            for i in range(n):
                out[s, i] = x[i]
    check_finite("forward_dynamics", out, batch, inputs, extra)
    return out.reshape(batch + (n,))


# ---------------------------------------------------------------------------------------------
# One state at a time, in Python floats (the simulator's right-hand side calls this thousands of
# times; numpy's per-call overhead would dominate on arrays of one element).

class _Scalar:
    """Dynamics of one state with Python floats; same recursion as the batched path."""

    def __init__(self, robot, gravity=None):
        self.robot = robot
        self.model = _Model(robot)
        self.n = robot.dof
        self.a0 = self.model.a0(gravity_vector(robot, gravity))
        self.friction = bool(np.any(self.model.viscous) or self.model.has_coulomb)

    def _kin(self, q):
        return _kin(self.model, [float(x) for x in q])

    def _friction(self, qd):
        m = self.model
        return [m.viscous[i] * qd[i] + (m.coulomb[i] if qd[i] > 0 else -m.coulomb_neg[i] if qd[i] < 0
                                        else 0.0) for i in range(self.n)]

    def rnea(self, q, qd, qdd):
        from .rnea import _core

        qd = [float(x) for x in qd]
        qdd = [float(x) for x in qdd]
        tau = _core(self.model, self._kin(q), qd, qdd, self.a0)
        out = np.array([float(t) for t in tau]) + self.model.rotor * np.array(qdd)
        if self.friction:
            out += self._friction(qd)
        return out

    def gravity(self, q):
        from .rnea import _core

        z = [0.0] * self.n
        return np.array([float(t) for t in _core(self.model, self._kin(q), z, z, self.a0)])

    def forward(self, q, qd, tau):
        qd = [float(x) for x in qd]
        kin = self._kin(q)
        bias = _bias_chunk(self.model, kin, qd, self.a0)
        b = [float(tau[i]) - float(bias[i]) for i in range(self.n)]
        if self.friction:
            f = self._friction(qd)
            b = [b[i] - f[i] for i in range(self.n)]
        M = _mass_chunk(self.model, kin, None)
        return np.array([float(x) for x in _ldl_solve(M, b, self.n, _singular_scalar(q))])


def _singular_scalar(q):
    def build(k, idx, pivot, scale):
        return SingularMassMatrixError(
            f"mass matrix is singular at q = {_fmt_q(q)}: pivot {k + 1} of its LDL^T factorisation "
            f"is {pivot:.3g} against a largest diagonal entry {scale:.3g}; the arm has no inertia "
            f"against some motion there, so qdd is undefined")
    return build


# ---------------------------------------------------------------------------------------------
# Controllers: callables controller(robot, t, q, qd) -> tau (n,).

def _vector(value, n, name):
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise InputError(f"{name} must be a number or a vector of {n} values, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def _reference(trajectory, t):
    """(q, qd, qdd) of a trajectory at time t (the trajectory decides what happens past its end:
    kinedyn's trajectories hold the end state at rest)."""
    q, qd, qdd = trajectory.sample(np.array([t]))
    return np.asarray(q, float).reshape(-1), np.asarray(qd, float).reshape(-1), \
        np.asarray(qdd, float).reshape(-1)


class Controller:
    """Base class: ``controller(robot, t, q, qd) -> tau`` (n,) in N m / N."""

    def __call__(self, robot, t, q, qd):
        return self._torque(_Scalar(robot), float(t), np.asarray(q, float), np.asarray(qd, float))

    def _torque(self, dyn, t, q, qd):  # pragma: no cover - abstract
        raise NotImplementedError


class ZeroTorque(Controller):
    """No actuation: the arm falls under gravity (and friction)."""

    def _torque(self, dyn, t, q, qd):
        return np.zeros(dyn.n)

    def __repr__(self):
        return "ZeroTorque()"


class GravityCompensation(Controller):
    """tau = g(q): an arm at rest stays at rest; a moving one coasts (friction aside)."""

    def _torque(self, dyn, t, q, qd):
        return dyn.gravity(q)

    def __repr__(self):
        return "GravityCompensation()"


class PD(Controller):
    """Joint-space PD: ``tau = kp (q_ref - q) + kd (qd_ref - qd) [+ g(q)]``.

    Parameters
    ----------
    kp, kd : float or array_like (n,)
        Gains, N m/rad and N m s/rad (N/m, N s/m for prismatic joints).
    target : array_like (n,) or trajectory
        A fixed joint target (qd_ref = 0), or any object with ``.sample(t) -> (q, qd, qdd)``.
    gravity_compensation : bool
        Add g(q) (default True), so that the arm settles exactly on a fixed target.
    """

    def __init__(self, kp, kd, target, gravity_compensation=True):
        self.kp, self.kd, self.target = kp, kd, target
        self.gravity_compensation = bool(gravity_compensation)

    def _torque(self, dyn, t, q, qd):
        kp, kd = _vector(self.kp, dyn.n, "kp"), _vector(self.kd, dyn.n, "kd")
        if hasattr(self.target, "sample"):
            qr, qdr, _ = _reference(self.target, t)
        else:
            qr, qdr = _vector(self.target, dyn.n, "target"), np.zeros(dyn.n)
        tau = kp * (qr - q) + kd * (qdr - qd)
        if self.gravity_compensation:
            tau = tau + dyn.gravity(q)
        return tau

    def __repr__(self):
        return f"PD(kp={self.kp!r}, kd={self.kd!r})"


class ComputedTorque(Controller):
    """Computed torque (inverse dynamics) tracking of a trajectory.

    ``tau = rnea(q, qd, qdd_ref + kd (qd_ref - qd) + kp (q_ref - q))``: with an exact model the
    tracking error obeys ``e'' + kd e' + kp e = 0`` on every joint.

    Parameters
    ----------
    trajectory : object with ``.sample(t) -> (q, qd, qdd)``, each (len(t), n)
        Sampled at every integrator time, also past its end (kinedyn's trajectories then hold
        the end position at rest).
    kp, kd : float or array_like (n,)
        Gains, 1/s^2 and 1/s (default 100 and 20: critically damped at 10 rad/s).
    """

    def __init__(self, trajectory, kp=100.0, kd=20.0):
        if not hasattr(trajectory, "sample"):
            raise InputError("trajectory must have a .sample(t) -> (q, qd, qdd) method, got "
                             f"{type(trajectory).__name__}")
        self.trajectory, self.kp, self.kd = trajectory, kp, kd

    def _torque(self, dyn, t, q, qd):
        kp, kd = _vector(self.kp, dyn.n, "kp"), _vector(self.kd, dyn.n, "kd")
        qr, qdr, qddr = _reference(self.trajectory, t)
        return dyn.rnea(q, qd, qddr + kd * (qdr - qd) + kp * (qr - q))

    def __repr__(self):
        return f"ComputedTorque(kp={self.kp!r}, kd={self.kd!r})"


_NAMED = {"zero": ZeroTorque, "none": ZeroTorque, "gravity": GravityCompensation,
          "gravity-compensation": GravityCompensation}


# ---------------------------------------------------------------------------------------------

class SimulationError(InfeasibleError, RuntimeError):
    """The simulation could not continue (diverged, singular M, integrator failure).

    ``.result`` holds the samples computed before it stopped (or None).
    """

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


class SimulationResult:
    """Samples of a simulation, time first (read-only arrays).

    Attributes
    ----------
    t : ndarray (T,)
        s.
    q, qd, qdd : ndarray (T, n)
        Joint positions, velocities, accelerations.
    tau : ndarray (T, n)
        The applied joint torques (N m) / forces (N).
    message : str
        The integrator's closing message.
    """

    __slots__ = ("t", "q", "qd", "qdd", "tau", "message")

    def __init__(self, t, q, qd, qdd, tau, message=""):
        for key, val in (("t", t), ("q", q), ("qd", qd), ("qdd", qdd), ("tau", tau)):
            arr = np.array(val, dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        object.__setattr__(self, "message", str(message))

    def __setattr__(self, key, value):
        raise AttributeError("SimulationResult is read-only")

    def __repr__(self):
        return f"SimulationResult(samples={len(self.t)}, duration={self.t[-1] if len(self.t) else 0:g} s)"


def _positive(value, name):
    from .._checks import positive_number

    return positive_number(value, name, "a positive finite number")

#: The integrator tolerances :func:`simulate` accepts: below them its error norm overflows or scipy
#: raises them itself with a warning.
RTOL_RANGE, ATOL_RANGE = (1e-13, 1.0), (1e-30, 1e3)
#: The default joint speed (rad/s, m/s) at which a simulation counts as diverged.
MAX_SPEED = 1e4


def simulate(robot, q0, qd0=None, duration=1.0, torque=None, controller=None, *, dt=0.01,
             rtol=1e-8, atol=1e-10, method="DOP853", gravity=None, max_speed=MAX_SPEED, progress=None):
    """Integrate the arm's equation of motion in time with ``scipy.integrate.solve_ivp``.

    Parameters
    ----------
    q0, qd0 : array_like (n,)
        Initial joint positions (rad, m) and velocities (default zero).
    duration : float
        Simulated time, s.
    torque : callable ``torque(t, q, qd) -> (n,)`` or array_like (n,), optional
        Applied joint torques. Give this or ``controller``, not both; neither means zero torque.
    controller : Controller, callable ``controller(robot, t, q, qd) -> (n,)`` or str, optional
        ``ZeroTorque()``, ``GravityCompensation()``, ``PD(kp, kd, target)``,
        ``ComputedTorque(trajectory, kp, kd)``, or the names "zero", "gravity".
    dt : float
        Output sample spacing, s (the integrator picks its own steps).
    rtol, atol : float
        Integrator tolerances.
    method : str
        A ``solve_ivp`` method (default "DOP853").
    gravity : array_like (3,), optional
        World-frame gravity, m/s^2 (default ``robot.gravity``).
    max_speed : float
        A joint speed (rad/s, m/s) above which the simulation counts as diverged.
    progress : callable ``progress(t, duration)``, optional
        Called as the integration advances (at most about 100 times).

    Returns
    -------
    SimulationResult
        ``t`` (T,), ``q``, ``qd``, ``qdd``, ``tau`` (T, n), time first.

    Raises
    ------
    SimulationError
        When the motion diverges (a speed passes ``max_speed`` or the state stops being finite),
        M(q) becomes singular, or the integrator fails; ``err.result`` has the samples before.
    """
    from scipy.integrate import solve_ivp

    dyn = _Scalar(robot, gravity)
    n = robot.dof
    q0 = _vector(q0, n, "q0")
    qd0 = np.zeros(n) if qd0 is None else _vector(qd0, n, "qd0")
    duration = _positive(duration, "duration")
    dt = _positive(dt, "dt")
    max_speed = _positive(max_speed, "max_speed")
    for name, tol, (lo, hi) in (("rtol", rtol, RTOL_RANGE), ("atol", atol, ATOL_RANGE)):
        if not lo <= _positive(tol, name) <= hi:  # outside, the integrator's error norm under- or overflows
            raise InputError(f"{name} must be from {lo:g} to {hi:g}, got {tol:g}")
    if np.max(np.abs(qd0)) > max_speed:  # a start beyond it would never cross it: integrated for ever
        raise InputError(f"qd0 must be within +-max_speed = {max_speed:g} (rad/s, m/s; beyond it a simulation "
                         f"counts as diverged), got {float(np.max(np.abs(qd0))):g}")
    from .._checks import check_work

    # t, q, q', q'', tau per output sample: refused before the integration starts
    check_work(duration / dt + 1, 4 * n + 1, f"a {duration:g} s simulation sampled every {dt:g} s")
    if torque is not None and controller is not None:
        raise InputError("give either torque or controller, not both")
    if isinstance(controller, str):
        key = controller.lower()
        if key not in _NAMED:
            raise InputError(f"controller must be one of {sorted(_NAMED)} or a Controller, "
                             f"got {controller!r}")
        controller = _NAMED[key]()
    if torque is None and controller is None:
        controller = ZeroTorque()
    if controller is not None:
        if isinstance(controller, Controller):
            def applied(t, q, qd):
                return controller._torque(dyn, t, q, qd)
        elif callable(controller):
            def applied(t, q, qd):
                return controller(robot, t, q, qd)
        else:
            raise InputError(f"controller must be callable, got {type(controller).__name__}")
    elif callable(torque):
        applied = torque
    else:
        const = _vector(torque, n, "torque")

        def applied(t, q, qd):
            return const

    def tau_at(t, q, qd):
        tau = np.asarray(applied(t, q, qd), dtype=float)
        if tau.shape != (n,):
            raise InputError(f"the torque function must return shape ({n},), got {tau.shape}")
        if not np.all(np.isfinite(tau)):
            raise SimulationError(f"simulation diverged at t = {t:.6g} s: the torque is not "
                                  f"finite ({tau.tolist()})")
        return tau

    last = [0.0]
    step = duration / 100.0

    def rhs(t, y):
        q, qd = y[:n], y[n:]
        if not np.all(np.isfinite(y)):
            raise SimulationError(f"simulation diverged at t = {t:.6g} s: the state is not finite")
        if progress is not None and t - last[0] >= step:
            last[0] = t
            progress(t, duration)
        try:
            qdd = dyn.forward(q, qd, tau_at(t, q, qd))
        except SingularMassMatrixError as exc:
            raise SimulationError(f"simulation stopped at t = {t:.6g} s: {exc}") from None
        return np.concatenate([qd, qdd])

    def too_fast(t, y):
        return max_speed - np.max(np.abs(y[n:]))

    too_fast.terminal = True
    count = int(np.floor(duration / dt + 1e-9))
    t_eval = np.minimum(np.arange(count + 1) * dt, duration)  # 24 * 0.05 is a hair past 1.2: the end itself
    if t_eval[-1] < duration - 1e-12 * duration:
        t_eval = np.append(t_eval, duration)
    sol = solve_ivp(rhs, (0.0, duration), np.concatenate([q0, qd0]), method=method, t_eval=t_eval,
                    rtol=rtol, atol=atol, events=too_fast)
    ts, ys = sol.t, sol.y.T
    qs, qds = ys[:, :n], ys[:, n:]
    taus = np.array([tau_at(t, q, qd) for t, q, qd in zip(ts, qs, qds, strict=True)]).reshape(-1, n)
    qdds = np.array([dyn.forward(q, qd, tau) for q, qd, tau in zip(qs, qds, taus, strict=True)]
                    ).reshape(-1, n)
    result = SimulationResult(ts, qs, qds, qdds, taus, sol.message)
    if sol.status == 1:
        te = float(sol.t_events[0][0])
        raise SimulationError(f"simulation diverged at t = {te:.6g} s: a joint speed reached "
                              f"{max_speed:g} (max_speed)", result)
    if sol.status != 0:
        raise SimulationError(f"integration failed at t = {ts[-1] if len(ts) else 0.0:.6g} s: "
                              f"{sol.message}", result)
    if progress is not None:
        progress(duration, duration)
    return result
