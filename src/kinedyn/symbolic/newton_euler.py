"""The equations of motion as straight-line code: the recursive Newton-Euler algorithm run once on
symbols, every link quantity kept as a named intermediate value (what generated-code robot libraries
do), so no expression grows with the number of joints.

This is the recursion of :func:`kinedyn.dynamics.reference.rnea` (Featherstone's, Table 5.1), spatial
vectors ``[angular; linear]`` in each link's own frame, written with 3-vectors: body i's velocity
``v_i = X_i v_{i-1} + S_i qd_i``, acceleration ``a_i = X_i a_{i-1} + S_i qdd_i + v_i x S_i qd_i``, net
force ``f_i = I_i a_i + v_i x* I_i v_i``, then inwards ``tau_i = S_i . f_i``, ``f_{i-1} += X_i^T f_i``.
The base accelerates upwards (``a_0 = [0; -R_base^T g]``) to stand in for gravity.

Every function of :mod:`kinedyn.symbolic.codegen` comes from that one recursion:

- ``tau(q, qd, qdd)``: the recursion with gravity, plus the rotor inertia ``Ir_i qdd_i`` and the friction;
- ``M(q)``: column j is the recursion at rest without gravity, ``qdd = e_j`` (plus ``Ir_j`` on the diagonal);
- ``G(q)``: at rest with gravity; ``V(q, qd)``: without gravity, ``qdd = 0``;
- ``C(q, qd)``: the velocity torques ``h(v) = C(q, v) v`` are a quadratic form in v, ``h_i = sum_jk
  Gamma_ijk v_j v_k`` with the Christoffel symbols (symmetric in j, k), so ``C e_j = B(qd, e_j)`` with
  ``B`` the symmetric bilinear form of ``h``: the recursion with two velocities ``u``, ``w`` and every
  velocity product taken half each way round (``(v^u x S w + v^w x S u) / 2``), ``u = qd``, ``w = e_j``;
  with ``u = w = qd`` it is the recursion itself. (:func:`kinedyn.dynamics.coriolis_matrix` takes the
  same route numerically: ``C e_j = (h(qd + e_j) - h(qd - e_j)) / 4``.)

A :class:`Program` holds the intermediate values in order; equal expressions are held once, and
products with a zero vanish as they are formed (sympy's arithmetic), so a joint axis along z or an
``alpha`` of 90 degrees costs nothing.
"""

from __future__ import annotations

import sympy as sp

from .lagrangian import _friction

ZERO = sp.Integer(0)
_AXES = "xyz"


class Program:
    """A straight-line program: ``steps`` [(Symbol, expression)] in order, each expression a few
    operations on inputs, parameters and earlier steps. :meth:`let` adds one (or finds it)."""

    def __init__(self, taken=()):
        self.steps: list = []
        self._seen: dict = {}
        self._taken = set(taken)

    def let(self, expr, name: str):
        """``expr`` as a step named ``name`` (made unique), or ``expr`` itself when it is a number, a
        symbol or a number times a symbol; an expression already held returns its step."""
        expr = sp.sympify(expr)
        if _trivial(expr):
            return expr
        hit = self._seen.get(expr)
        if hit is not None:
            return hit
        sym = sp.Symbol(self._fresh(name))
        self.steps.append((sym, expr))
        self._seen[expr] = sym
        return sym

    def vec(self, xs, name: str):
        """A 3-vector, each component a step ``name_x``, ``name_y``, ``name_z``."""
        return tuple(self.let(x, f"{name}_{a}") for x, a in zip(xs, _AXES, strict=True))

    def _fresh(self, name):
        out, k = name, 1
        while out in self._taken:
            k += 1
            out = f"{name}_{k}"
        self._taken.add(out)
        return out

    def needed(self, outputs):
        """The steps ``outputs`` depend on, in program order."""
        need = set().union(*(sp.sympify(e).free_symbols for e in outputs)) if outputs else set()
        keep = []
        for sym, expr in reversed(self.steps):
            if sym in need:
                keep.append((sym, expr))
                need |= expr.free_symbols
        return keep[::-1]


def _trivial(expr):
    if expr.is_Atom:
        return True
    return expr.is_Mul and len(expr.args) == 2 and expr.args[0].is_Number and expr.args[1].is_Atom


def _num(x):
    """A constant of the robot: exact rationals and symbols as they are, other numbers (sqrt(3)/2,
    cos(1/3)) as floats, so that the code computes no constant at run time."""
    x = sp.sympify(x)
    if x.is_number and not x.is_Rational:
        return x.evalf(17)
    return x


# -- 3-vector algebra on sympy expressions ------------------------------------------------------------
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def add(*vs):
    return tuple(sp.Add(*c) for c in zip(*vs, strict=True))


def scale(k, v):
    return tuple(k * x for x in v)


def matvec(R, v):
    return tuple(sp.Add(*(R[r][k] * v[k] for k in range(3))) for r in range(3))


def matTvec(R, v):
    return tuple(sp.Add(*(R[k][r] * v[k] for k in range(3))) for r in range(3))


def dot(a, b):
    return sp.Add(*(x * y for x, y in zip(a, b, strict=True)))


Z3 = (ZERO, ZERO, ZERO)


class _Link:
    """Link i's joint in the program: rotation R and origin p of frame i in frame i - 1 (sympy, their
    sines and cosines as steps), the motion subspace S = (S_w, S_v) in frame i, and the body's
    mass m, first moment h = m c and inertia about the frame origin Io (constants)."""

    __slots__ = ("R", "p", "S", "m", "h", "Io")


class Model:
    """The robot's chain and bodies as program values (see the module docstring).

    ``q``, ``qd``, ``qdd``: the joint symbols; ``params``: the
    :class:`~kinedyn.symbolic.parameters.Parameters`; ``program``: the :class:`Program` every
    quantity goes into.
    """

    def __init__(self, robot, params):
        n = robot.dof
        self.robot, self.params, self.n = robot, params, n
        self.q = sp.symbols(f"q1:{n + 1}")
        self.qd = sp.symbols(f"qd1:{n + 1}")
        self.qdd = sp.symbols(f"qdd1:{n + 1}")
        taken = {"q", "qd", "qdd", "out", "par"} | set(params.symbols)
        taken |= {f"{p}{i}" for p in ("q", "qd", "qdd") for i in range(1, n + 1)}
        self.program = P = Program(taken)
        self.links = []
        for i, lk in enumerate(robot.links, 1):
            L = _Link()
            L.R, L.p, L.S = self._joint(P, i, lk, robot.convention)
            self.links.append(L)
        bodies = [_about_origin(params.mass(i), *params.com_and_inertia(i)) for i in range(1, n + 1)]
        if robot.payload is not None:  # a rigid part of the last body, moved into its frame
            T = params.tool()
            Rt, pt = T[:3, :3].applyfunc(_num), T[:3, 3].applyfunc(_num)
            com, inertia = params.com_and_inertia("payload")
            mp, hp, Ip = _about_origin(params.mass("payload"), Rt * com + pt, Rt * inertia * Rt.T)
            m, h, Io = bodies[-1]
            bodies[-1] = (m + mp, h + hp, Io + Ip)
        for i, (L, (m, h, Io)) in enumerate(zip(self.links, bodies, strict=True), 1):
            L.m = P.let(sp.expand(m), f"mass{i}")
            L.h = P.vec([sp.expand(x) for x in h], f"h{i}")
            L.Io = [[P.let(sp.expand(Io[r, k]), f"I{i}_{_AXES[min(r, k)]}{_AXES[max(r, k)]}") for k in range(3)]
                    for r in range(3)]
        Rb = params.base()[:3, :3].applyfunc(_num)
        g = params.gravity().applyfunc(_num)
        self.a0 = (Z3, P.vec(-(Rb.T * g), "a0"))

    def _joint(self, P, i, lk, convention):
        params = self.params
        alpha = params.dh(i, "alpha")  # exact: cos(pi/2) is 0
        ca, sa = P.let(_num(sp.cos(alpha)), f"ca{i}"), P.let(_num(sp.sin(alpha)), f"sa{i}")
        a, d = _num(params.dh(i, "a")), _num(params.dh(i, "d"))
        theta, offset = params.dh(i, "theta"), params.dh(i, "offset")
        k = lk.direction
        if lk.is_revolute:  # the DH angle is theta + offset + direction q: in c_i = cos q_i, s_i = sin q_i
            c = P.let(sp.cos(self.q[i - 1]), f"c{i}")
            s = P.let(sp.sin(self.q[i - 1]), f"s{i}")
            shift = theta + offset
            cs, ss = _num(sp.cos(shift)), _num(sp.sin(shift))
            ct, st = P.let(cs * c - k * ss * s, f"ct{i}"), P.let(ss * c + k * cs * s, f"st{i}")
        else:
            ct, st = P.let(_num(sp.cos(theta)), f"ct{i}"), P.let(_num(sp.sin(theta)), f"st{i}")
            d = P.let(d + _num(offset) + k * self.q[i - 1], f"d{i}")
        if convention == "mdh":  # Rx(alpha) Tx(a) Rz(theta) Tz(d); the axis: frame i's z through its origin
            R = [[ct, -st, ZERO], [st * ca, ct * ca, -sa], [st * sa, ct * sa, ca]]
            p = (a, -sa * d, ca * d)
            u, o = (ZERO, ZERO, sp.Integer(1)), Z3
        else:  # Rz(theta) Tz(d) Tx(a) Rx(alpha); the axis: frame i-1's z, in frame i (0, sa, ca) through (-a, 0, 0)
            R = [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [ZERO, sa, ca]]
            p = (a * ct, a * st, d)
            u, o = (ZERO, sa, ca), (-a, ZERO, ZERO)
        R = [[P.let(x, f"R{i}_{r}{col}") for col, x in enumerate(row, 1)] for r, row in enumerate(R, 1)]
        p = P.vec(p, f"p{i}")
        u = scale(k, u)
        S = (u, P.vec(cross(o, u), f"S{i}v")) if lk.is_revolute else (Z3, u)
        return R, p, S

    # -- the recursion ------------------------------------------------------------------------------
    def newton_euler(self, u, w, qdd, gravity: bool, first: int = 0, tag: str = ""):
        """Joint torques (list of n expressions) of the recursion with joint velocities ``u``, ``w``
        (lists of n expressions; the velocity products are the symmetric bilinear form, the plain
        recursion when ``u is w``), accelerations ``qdd`` and gravity or not. Links before ``first``
        are at rest (``u``, ``w``, ``qdd`` zero there; only without gravity). ``tag`` names the steps."""
        P, links, n = self.program, self.links, self.n
        same = u is w
        vu = vw = acc = (Z3, Z3)
        if gravity:
            acc = self.a0
        forces = [None] * n
        for i in range(first, n):
            L, j = links[i], i + 1
            Su, Sw = _smul(L.S, u[i]), _smul(L.S, w[i])
            vu = _sadd(self._to_child(L, vu, f"v{j}"), Su)
            vu = (P.vec(vu[0], f"w{j}"), P.vec(vu[1], f"v{j}"))
            if same:
                vw = vu
                prod = _cross_motion(vu, Su)
            else:
                vw = _sadd(self._to_child(L, vw, f"e{tag}{j}"), Sw)
                vw = (P.vec(vw[0], f"ew{tag}{j}"), P.vec(vw[1], f"ev{tag}{j}"))
                one = _cross_motion(vu, Sw)
                two = _cross_motion(vw, Su)
                prod = tuple(scale(sp.Rational(1, 2), add(x, y)) for x, y in zip(one, two, strict=True))
            acc = _sadd(self._to_child(L, acc, f"a{tag}{j}"), _smul(L.S, qdd[i]), prod)
            acc = (P.vec(acc[0], f"dw{tag}{j}"), P.vec(acc[1], f"dv{tag}{j}"))
            Ia = self._inertia_times(L, acc, f"Ia{tag}{j}")
            if same:
                gyro = _cross_force(vu, self._inertia_times(L, vu, f"Iv{j}"))
            else:
                one = _cross_force(vu, self._inertia_times(L, vw, f"Iew{tag}{j}"))
                two = _cross_force(vw, self._inertia_times(L, vu, f"Iv{j}"))
                gyro = tuple(scale(sp.Rational(1, 2), add(x, y)) for x, y in zip(one, two, strict=True))
            f = _sadd(Ia, gyro)
            forces[i] = (P.vec(f[0], f"n{tag}{j}"), P.vec(f[1], f"f{tag}{j}"))
        tau = [ZERO] * n
        for i in range(n - 1, first - 1, -1):
            L, f = links[i], forces[i]
            tau[i] = P.let(dot(L.S[0], f[0]) + dot(L.S[1], f[1]), f"t{tag}{i + 1}")
            if i > first:  # R n + p x (R f), R f
                Rn, Rf = matvec(L.R, f[0]), P.vec(matvec(L.R, f[1]), f"Rf{tag}{i + 1}")
                back = add(Rn, cross(L.p, Rf)), Rf
                forces[i - 1] = (P.vec(add(forces[i - 1][0], back[0]), f"N{tag}{i}"),
                                 P.vec(add(forces[i - 1][1], back[1]), f"F{tag}{i}"))
        return tau

    def _to_child(self, L, v, name):
        """``X_i v``: a spatial motion vector from frame i - 1's coordinates to frame i's:
        ``[R^T w; R^T (v - p x w)]``."""
        w, lin = v
        if w == Z3 and lin == Z3:
            return (Z3, Z3)
        rel = self.program.vec(add(lin, scale(-1, cross(L.p, w))), f"{name}p")
        return matTvec(L.R, w), matTvec(L.R, rel)

    def _inertia_times(self, L, x, name):
        """``I_i x`` for the motion vector x = (alpha, a): ``[Io alpha + h x a; m a - h x alpha]``."""
        al, a = x
        if al == Z3 and a == Z3:
            return (Z3, Z3)
        ang = add(matvec(L.Io, al), cross(L.h, a))
        lin = add(scale(L.m, a), scale(-1, cross(L.h, al)))
        return self.program.vec(ang, f"{name}n"), self.program.vec(lin, f"{name}f")

    # -- the functions --------------------------------------------------------------------------------
    def rotor(self, i):
        return _num(self.params.joint_term(i + 1, "rotor"))

    def friction(self, i):
        return _friction(self.params, i + 1, self.qd[i]).xreplace(
            {x: _num(x) for x in (self.params.joint_term(i + 1, f) for f in ("viscous", "coulomb",
                                                                               "coulomb_negative"))})

    def outputs(self, name):
        """The entries of function ``name`` (M, C row-major n x n; V, G, F, tau n) as expressions
        of the program's steps."""
        n, zero = self.n, [ZERO] * self.n
        if name == "M":
            M = [[ZERO] * n for _ in range(n)]
            for j in range(n):
                col = self.newton_euler(zero, zero, [sp.Integer(int(k == j)) for k in range(n)], False, first=j,
                                        tag=f"M{j + 1}_")
                for i in range(j, n):
                    M[i][j] = M[j][i] = col[i] + (self.rotor(i) if i == j else ZERO)
            return [M[i][j] for i in range(n) for j in range(n)]
        if name == "C":
            qd = list(self.qd)
            cols = [self.newton_euler(qd, [sp.Integer(int(k == j)) for k in range(n)], zero, False,
                                      tag=f"C{j + 1}_") for j in range(n)]
            return [cols[j][i] for i in range(n) for j in range(n)]
        if name == "V":
            qd = list(self.qd)
            return self.newton_euler(qd, qd, zero, False, tag="V")
        if name == "G":
            return self.newton_euler(zero, zero, zero, True, tag="G")
        if name == "F":
            return [self.friction(i) for i in range(n)]
        if name == "tau":
            qd = list(self.qd)
            tau = self.newton_euler(qd, qd, list(self.qdd), True)
            return [tau[i] + self.rotor(i) * self.qdd[i] + self.friction(i) for i in range(n)]
        raise KeyError(name)


def _about_origin(m, com, Ic):
    """(m, h = m c (3, 1), inertia about the frame origin Ic + m (c.c 1 - c c^T) (3, 3))."""
    com = sp.Matrix(com).applyfunc(_num)
    Ic = sp.Matrix(Ic).applyfunc(_num)
    m = _num(m)
    return m, m * com, Ic + m * ((com.T * com)[0, 0] * sp.eye(3) - com * com.T)


def _smul(S, x):
    return (scale(x, S[0]), scale(x, S[1]))


def _sadd(*vs):
    return (add(*(v[0] for v in vs)), add(*(v[1] for v in vs)))


def _cross_motion(v, m):
    """``v x m`` on motion vectors: ``[w x m_w; w x m_v + v x m_w]``."""
    w, lin = v
    return cross(w, m[0]), add(cross(w, m[1]), cross(lin, m[0]))


def _cross_force(v, f):
    """``v x* f`` on force vectors: ``[w x n + v x f; w x f]``."""
    w, lin = v
    return add(cross(w, f[0]), cross(lin, f[1])), cross(w, f[1])
