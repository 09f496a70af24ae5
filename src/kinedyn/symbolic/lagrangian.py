"""The equations of motion in closed form, by the Lagrangian route.

Per body (each link, then the payload): the pose of its frame in the world, the centre-of-mass
position ``p_c`` and velocity ``v_c = (dp_c/dq) qd``, the angular velocity ``w`` in the body's
frame (``w_i = R_{i-1,i}^T w_{i-1} + qd_i z_i`` for a revolute joint), the kinetic energy
``K_i = m v_c.v_c / 2 + w.I_c w / 2`` and the potential ``U_i = -m g.p_c``. Then

- ``M(q) = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i`` (the Hessian of K in qd), plus each joint's
  reflected rotor inertia on the diagonal,
- ``C_ij = sum_k Gamma_ijk qd_k``, ``Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2``,
- ``V = C qd``, ``G = dU/dq``, friction ``F = fv qd + fc sign(qd)``,
- ``tau = M qdd + V + G + F``.

Each entry is simplified into the report's reading (:mod:`kinedyn.symbolic.readable`, on the ring's
polynomials): products of sines and cosines folded into sines and cosines of angle sums
(``s2 c3 + c2 s3 -> s23``), each angle's squares as ``c^2`` or ``s^2``, whichever is shorter, terms
expanded; the printers collect them (:mod:`kinedyn.symbolic.collect`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import sympy as sp

from .parameters import Parameters, number
from .readable import Reader
from .trigpoly import NotExact, TrigRing


@dataclass(frozen=True)
class Body:
    """One rigid body of the chain, with its kinematics and energies (sympy expressions).

    ``frame`` is the body's frame (link i's DH frame, or the tool frame for the payload);
    ``p_c`` (3, 1) its centre of mass in the world, ``v_c`` (3, 1) that point's velocity in the
    world, ``w`` (3, 1) the angular velocity in the body's frame, ``mass``, ``com`` (3, 1, body
    frame), ``inertia`` (3, 3) about the com, ``kinetic`` and ``potential`` energies.
    """

    name: str
    mass: object
    com: object
    inertia: object
    p_c: object
    v_c: object
    w: object
    kinetic: object
    potential: object
    M: object = None  # this body's share of M(q) (kept during the derivation only)


class SymbolicDynamics:
    """The equations of motion ``tau = M(q) qdd + C(q, qd) qd + G(q) (+ F(qd))`` in closed form.

    Build it with :func:`lagrange`. Attributes (sympy objects):

    - ``q``, ``qd``, ``qdd``: tuples of the joint symbols q1..qn, qd1..qdn, qdd1..qddn;
    - ``M`` (n, n), ``C`` (n, n), ``V`` (n, 1) = C qd, ``G`` (n, 1), ``F`` (n, 1) friction,
      ``tau`` (n, 1);
    - ``kinetic``, ``potential``: per body (links 1..n, then the payload if any), K_i and U_i;
      ``bodies``: the per-body kinematics (:class:`Body`); ``rotor_kinetic``: the rotors' energy;
    - ``parameters``: the :class:`~kinedyn.symbolic.parameters.Parameters` (``.symbols`` by name,
      their values, units and meaning).

    Units SI: M in kg m^2 (revolute rows and columns) or kg (prismatic); torques N m or N.
    """

    def __init__(self, robot, params, bodies, M, C, V, G, F, rotor_kinetic, timings, notes=()):
        self.robot = robot
        self.notes = tuple(notes)  #: what the derivation says of its printed forms (the readable cap)
        self.parameters = params
        n = robot.dof
        self.q = sp.symbols(f"q1:{n + 1}", real=True)
        self.qd = sp.symbols(f"qd1:{n + 1}", real=True)
        self.qdd = sp.symbols(f"qdd1:{n + 1}", real=True)
        self.bodies = tuple(bodies)
        self.M, self.C, self.V, self.G, self.F = M, C, V, G, F
        self.tau = (M * sp.Matrix(self.qdd) + V + G + F).applyfunc(sp.expand)
        self.kinetic = tuple(b.kinetic for b in bodies)
        self.potential = tuple(b.potential for b in bodies)
        self.rotor_kinetic = rotor_kinetic
        self.timings = timings

    @property
    def n(self) -> int:
        return self.robot.dof

    @property
    def symbols(self) -> dict:
        """The parameters kept as symbols: name -> sympy Symbol."""
        return dict(self.parameters.symbols)

    def __repr__(self):
        names = ", ".join(self.parameters.symbols) or "none"
        return f"SymbolicDynamics({self.robot.name!r}, {self.n} joints, symbols: {names})"

    def substitute(self, expr, values=None):
        """``expr`` with every parameter symbol replaced by the robot's value (or ``values[name]``)."""
        return expr.xreplace({s: number(v) for s, v in self.parameters.substitutions(values).items()})

    # -- outputs (see printing.py and codegen.py) ---------------------------------------------------
    def text(self, parts=("energies", "M", "V", "G", "tau")) -> str:
        """Readable plain text with the shorthand s2, c23 (the syntax ``check-derivation`` reads)."""
        from .printing import text

        return text(self, parts)

    def __str__(self):
        return self.text()

    def latex(self, parts=("energies", "M", "V", "G", "tau")) -> str:
        r"""LaTeX (amsmath) of the derivation with the shorthand ``s_{2}``, ``c_{23}``, ``\dot q_{1}``."""
        from .printing import latex

        return latex(self, parts)

    def python_source(self, name: str = "eom") -> str:
        """A standalone numpy module (no kinedyn needed): ``M(q)``, ``C(q, qd)``, ``V``, ``G``, ``F``,
        ``tau``, the same values as these closed forms, written out from the recursive Newton-Euler
        algorithm on symbols (:mod:`kinedyn.symbolic.newton_euler`; seconds for a 6-axis arm)."""
        from .codegen import python_source

        return python_source(self, name)

    def to_numpy(self) -> dict:
        """Vectorized numpy callables ``{"M", "C", "V", "G", "F", "tau"}`` over leading batch axes.

        ``M(q)`` (..., n, n), ``C(q, qd)`` (..., n, n), ``V(q, qd)``, ``G(q)``, ``F(qd)``,
        ``tau(q, qd, qdd)`` (..., n); parameters kept as symbols are keyword arguments that
        default to the robot's values. They run the code of :meth:`python_source`.
        """
        from .codegen import to_numpy

        return to_numpy(self)

    def to_c(self, name: str = "eom") -> str:
        """A C99 header, ``math.h`` only: ``static inline`` functions ``<name>_M(q, out)``, ``_C(q, qd, out)``,
        ``_V``, ``_G``, ``_F``, ``_tau(q, qd, qdd, out)`` (``par`` before ``out`` when parameters are
        symbols), M and C row-major. The same values as these closed forms, written out from the
        recursive Newton-Euler algorithm on symbols, one intermediate value per link quantity
        (:mod:`kinedyn.symbolic.newton_euler`; seconds for a 6-axis arm); the header's comment says
        what each function computes, the argument order, the units and the frames."""
        from .codegen import c_source

        return c_source(self, name)


def lagrange(robot, symbols=None, simplify: bool = True, progress=None) -> SymbolicDynamics:
    """The equations of motion of ``robot`` in closed form, by the Lagrangian route.

    Parameters
    ----------
    robot : Robot
        Any arm: modified or standard DH, revolute and prismatic joints, base and tool frames,
        payload, rotor inertia and friction. Every link needs mass properties.
    symbols : None, "default", list of str or dict
        Parameters kept as symbols (see :mod:`kinedyn.symbolic.parameters`): ``None`` all
        numeric; ``"default"`` every mass m_i, length L_i and g; a list such as
        ``["L1", "L2", "L3", "m1", "m2", "m3", "g"]``; or ``{name: (row, field)}``.
    simplify : bool
        True (default): every entry in the readable form of :mod:`~kinedyn.symbolic.readable`
        (angle sums folded, squares as c^2 or s^2, whichever is shorter; an entry of more than
        ``readable.MAX_TERMS`` terms in each joint's own angles only, said in ``notes``). False: the
        expanded normal form (``c^2 = 1 - s^2``; the same values, longer, and no faster to print).
    progress : callable(str) or None
        Called with a line before each long step.

    Returns
    -------
    SymbolicDynamics
    """
    from ..dynamics.rnea import require_inertia

    require_inertia(robot)
    params = Parameters(robot, symbols)
    try:
        return _derive(robot, params, simplify, progress, exact=True)
    except NotExact:
        if progress:
            progress("some parameters are not simple fractions: again in floating point")
        return _derive(robot, params, simplify, progress, exact=False)


def _derive(robot, params, simplify, progress, exact):
    say = progress or (lambda _msg: None)
    clock = time.perf_counter()
    timings = {}
    n = robot.dof
    ring = TrigRing(robot.revolute, list(params.symbols.values()), exact=exact)
    P = ring.from_expr
    red = ring.reduce
    q, qd = ring.q, ring.qd
    zero, one = ring.R(0), ring.R(1)

    def matmul(A, B):
        return [[red(sum((A[i][k] * B[k][j] for k in range(len(B))), zero)) for j in range(len(B[0]))]
                for i in range(len(A))]

    def row(i, lk):
        alpha = params.dh(i, "alpha")
        ca, sa = ring.const(sp.cos(alpha)), ring.const(sp.sin(alpha))
        a, d = P(params.dh(i, "a")), P(params.dh(i, "d"))
        shift = params.dh(i, "theta") + params.dh(i, "offset")
        if lk.is_revolute:  # the DH joint variable is offset + direction * q
            ct, st = ring.cos_sin(i - 1, shift, lk.direction)
        else:
            th = params.dh(i, "theta")
            ct, st = ring.const(sp.cos(th)), ring.const(sp.sin(th))
            d = d + lk.direction * ring.sym(q[i - 1]) + P(params.dh(i, "offset"))
        if robot.convention == "mdh":
            return [[ct, -st, zero, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d],
                    [zero, zero, zero, one]]
        return [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [zero, sa, ca, d],
                [zero, zero, zero, one]]

    def const_matrix(M):
        return [[P(M[r, c]) for c in range(M.shape[1])] for r in range(M.shape[0])]

    say(f"kinematics of {n} links")
    g = [P(x) for x in params.gravity()]
    T = const_matrix(params.base())
    w = [zero, zero, zero]
    bodies = []
    for i, lk in enumerate(robot.links, 1):
        A = row(i, lk)
        T = matmul(T, A)
        w = [red(sum((A[k][r] * w[k] for k in range(3)), zero)) for r in range(3)]  # R^T w
        if lk.is_revolute:
            axis = [zero, zero, one] if robot.convention == "mdh" else [A[2][0], A[2][1], A[2][2]]
            w = [w[r] + lk.direction * axis[r] * ring.sym(qd[i - 1]) for r in range(3)]
        bodies.append(_body(ring, f"link {i}", params.mass(i), *params.com_and_inertia(i), T, w, g))
    if robot.payload is not None:
        Tt = const_matrix(params.tool())
        Tp = matmul(T, Tt)
        wp = [red(sum((Tt[k][r] * w[k] for k in range(3)), zero)) for r in range(3)]
        bodies.append(_body(ring, "payload", params.mass("payload"), *params.com_and_inertia("payload"),
                            Tp, wp, g))
    timings["kinematics"] = time.perf_counter() - clock

    say("mass matrix M(q)")
    Mp = [[sum((b.M[i][j] for b in bodies), zero) for j in range(n)] for i in range(n)]
    rotor = [params.joint_term(i, "rotor") for i in range(1, n + 1)]
    for i in range(n):
        Mp[i][i] = Mp[i][i] + P(rotor[i])
    timings["M"] = time.perf_counter() - clock - sum(timings.values())

    say(f"Christoffel symbols of C(q, qd) ({n**3} of them)")
    dM = [[[ring.diff_q(Mp[i][j], k) if j >= i else None for j in range(n)] for i in range(n)] for k in range(n)]

    def dMk(k, i, j):
        return dM[k][i][j] if j >= i else dM[k][j][i]

    qdp = [ring.sym(v) for v in qd]
    Cp = [[sum(((dMk(k, i, j) + dMk(j, i, k) - dMk(i, j, k)) * qdp[k] for k in range(n)), zero) * ring.const(
        sp.Rational(1, 2)) for j in range(n)] for i in range(n)]
    Vp = [sum((Cp[i][j] * qdp[j] for j in range(n)), zero) for i in range(n)]
    timings["C"] = time.perf_counter() - clock - sum(timings.values())

    say("gravity G(q)")
    U = sum((b.potential for b in bodies), zero)
    Gp = [ring.diff_q(U, i) for i in range(n)]
    timings["G"] = time.perf_counter() - clock - sum(timings.values())

    say("readable forms of M" if simplify else "expressions")
    reader = Reader(ring, parallel_groups(robot))
    nice = reader.readable if simplify else ring.to_expr
    M = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            M[i, j] = M[j, i] = nice(Mp[i][j])
    if simplify:
        say("readable forms of C")
    C = sp.Matrix(n, n, lambda i, j: nice(Cp[i][j]))
    if simplify:
        say("readable forms of V, G and the energies")
    V = sp.Matrix([nice(v) for v in Vp])
    G = sp.Matrix([nice(v) for v in Gp])
    F = sp.Matrix([_friction(params, i, qd[i - 1]) for i in range(1, n + 1)])
    out_bodies = []
    for b in bodies:
        out_bodies.append(Body(
            b.name, b.mass, b.com, b.inertia,
            sp.Matrix([nice(x) for x in b.p_c]), sp.Matrix([nice(x) for x in b.v_c]),
            sp.Matrix([nice(x) for x in b.w]), nice(b.kinetic), nice(b.potential)))
    rotor_k = sum((r * v**2 / 2 for r, v in zip(rotor, qd, strict=True)), sp.Integer(0))
    timings["print"] = time.perf_counter() - clock - sum(timings.values())
    notes = []
    if reader.capped:
        k = len(reader.capped)
        notes.append(f"{k} {'entry' if k == 1 else 'entries'} of more than {reader.max_terms} terms (the largest "
                     f"{max(reader.capped)}) {'is' if k == 1 else 'are'} read in each joint's own angles only, "
                     f"not in the cumulative angles of the parallel joints, to keep the derivation short")
        say(notes[-1])
    return SymbolicDynamics(robot, params, out_bodies, M, C, V, G, F, rotor_k, timings, notes)


def _body(ring, name, mass, com, inertia, T, w, g):
    """One body's kinematics and energies in the ring (p_c, v_c, w, K, U and its share of M)."""
    n = ring.n
    P, red, zero = ring.from_expr, ring.reduce, ring.R(0)
    m = P(mass)
    c = [P(x) for x in com]
    Ic = [[P(inertia[r, k]) for k in range(3)] for r in range(3)]
    p_c = [red(sum((T[r][k] * c[k] for k in range(3)), zero) + T[r][3]) for r in range(3)]
    Jv = [[ring.diff_q(p_c[r], j) for j in range(n)] for r in range(3)]
    Jw = [[ring.diff(w[r], ring.qd[j]) for j in range(n)] for r in range(3)]
    qdp = [ring.sym(v) for v in ring.qd]
    v_c = [sum((Jv[r][j] * qdp[j] for j in range(n)), zero) for r in range(3)]
    IJw = [[sum((Ic[r][k] * Jw[k][j] for k in range(3)), zero) for j in range(n)] for r in range(3)]
    Mb = [[None] * n for _ in range(n)]
    for i in range(n):
        for j in range(i, n):
            e = m * sum((Jv[r][i] * Jv[r][j] for r in range(3)), zero) + sum(
                (Jw[r][i] * IJw[r][j] for r in range(3)), zero)
            Mb[i][j] = Mb[j][i] = red(e)
    half = ring.const(sp.Rational(1, 2))
    kinetic = red(sum((Mb[i][j] * qdp[i] * qdp[j] for i in range(n) for j in range(n)), zero) * half)
    potential = red(-m * sum((g[r] * p_c[r] for r in range(3)), zero))
    return Body(name, mass, com, inertia, p_c, v_c, w, kinetic, potential, Mb)


def parallel_groups(robot):
    """Runs of consecutive revolute joints with parallel axes (0-based indices, runs of 2 or more):
    their angles add up (the report's q2 + q3)."""
    import math

    groups, run = [], [0] if robot.links[0].is_revolute else []
    for i in range(1, robot.dof):
        lk = robot.links[i]
        alpha = lk.alpha if robot.convention == "mdh" else robot.links[i - 1].alpha
        parallel = abs(math.remainder(alpha, 2 * math.pi)) < 1e-12
        if lk.is_revolute and robot.links[i - 1].is_revolute and parallel and run:
            run.append(i)
        else:
            if len(run) > 1:
                groups.append(tuple(run))
            run = [i] if lk.is_revolute else []
    if len(run) > 1:
        groups.append(tuple(run))
    return tuple(groups)


def _friction(params, i, qd):
    """Joint i's friction: ``fv qd + fc sign(qd)``; with Coulomb friction that differs by direction
    (``fc`` for qd > 0, ``fcn`` for qd < 0), ``(fc + fcn)/2 sign(qd) + (fc - fcn)/2 sign(qd)^2``."""
    fv = params.joint_term(i, "viscous")
    fc, fcn = params.joint_term(i, "coulomb"), params.joint_term(i, "coulomb_negative")
    s = sp.sign(qd)
    if fc == fcn:
        return fv * qd + fc * s
    return fv * qd + (fc + fcn) / 2 * s + (fc - fcn) / 2 * s**2
