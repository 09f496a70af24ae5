"""A robot's parameters as sympy expressions: exact numbers, or symbols where the user asks.

Which parameters become symbols, and their names, is the user's choice (``symbols=``):

- ``None``: every parameter is a number (exact where it is a simple fraction or a multiple of pi).
- ``"default"``: every mass ``m1..mn``, every length ``L1..Ln`` that can be found, and ``g``.
- a list of names among the defaults below, e.g. ``["L1", "L2", "L3", "m1", "m2", "m3", "g"]``.
- a dict ``{name: where}``, where ``where`` is a default name (a renaming, ``{"l2": "L2"}``) or a
  place ``(row, field)``: ``row`` 1..n, "tool", "base" or "payload", ``field`` one of "alpha",
  "a", "d", "theta", "offset" (DH entries), "mass", "length", "rotor", "viscous", "coulomb".

The default names:

=========  =====================================================================================
``m_i``    mass of link i, kg
``L_i``    length of link i, m (below)
``g``      the magnitude of gravity, m/s^2 (its direction stays the robot's)
``mp``     the payload's mass, kg
``Ir_i``   joint i's reflected rotor inertia ``motor_inertia * gear_ratio**2`` (kg m^2, or kg)
``fv_i``   joint i's viscous friction (N m s/rad, or N s/m)
``fc_i``   joint i's Coulomb friction (N m, or N); for qd > 0 when it differs by direction
``fcn_i``  joint i's Coulomb friction for qd < 0, when it differs
=========  =====================================================================================

**How a length maps to the DH table.** A link whose inertia is a bar shorthand ("isotropic",
"rod", "cylinder") is a uniform bar from its frame's origin to twice its centre of mass, so its
length is ``L_i = 2 |com_i|``. ``L_i`` replaces that length in the centre of mass
(``com = L_i u / 2``, u the bar's direction) and in the inertia (``m L_i^2 / 12``), and in every
DH entry that spans exactly the same segment of the link frame: for modified DH, row i's ``d``
(when the bar runs down the joint axis, ``-d_i z``), the next row's ``a`` (``a x``) or ``d``
(along the next axis), or the tool row's ``a`` / ``d`` for the last link; for standard DH, row
i's own ``a`` (``-a_i x``) or, with ``a_i = 0``, its ``d``, or the next row's ``d``. For the
report's arm that is ``d1 = L1``, ``a`` of row 3 ``= L2`` and the tool's ``a = L3``. A link
without a bar has no ``L_i``; name its DH entries as places instead (``{"a2": (3, "a")}``). A
tensor inertia given as numbers stays numeric when its mass becomes a symbol.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

import numpy as np
import sympy as sp

from .._text import unit_exponents, unit_of
from ..errors import InputError

DH_FIELDS = ("alpha", "a", "d", "theta", "offset")
LINK_FIELDS = DH_FIELDS + ("mass", "length", "rotor", "viscous", "coulomb", "coulomb_negative")



def number(x: float):
    """A float as an exact sympy number (simple fraction, multiple of pi), else a sympy Float."""
    x = float(x)
    if x == 0:
        return sp.Integer(0)
    for den in (1, 2, 3, 4, 6, 12):
        k = x / math.pi * den
        if abs(k - round(k)) < 1e-12 and round(k) != 0:
            return sp.Rational(round(k), den) * sp.pi
    fr = Fraction(x).limit_denominator(100000)
    if fr != 0 and abs(float(fr) - x) <= 1e-13 * abs(x):
        return sp.Rational(fr.numerator, fr.denominator)
    return sp.Float(x, 17)


class Parameters:
    """The robot's parameters as sympy expressions (see the module docstring for ``symbols``).

    Attributes: ``symbols`` (name -> Symbol, in the user's order), ``values`` (Symbol -> the
    robot's float), ``units`` (Symbol -> (kg, m, s) exponents, for the derivation check's units),
    ``unit_names`` (Symbol -> the unit as printed, ``"N m s/rad"``: the radian, dimensionless in SI,
    appears only in the name), ``where`` (name -> description).
    """

    def __init__(self, robot, symbols=None):
        self.robot = robot
        self.n = robot.dof
        self.symbols: dict = {}
        self.values: dict = {}
        self.units: dict = {}
        self.unit_names: dict = {}
        self.where: dict = {}
        self._place: dict = {}  # (row, field) -> Symbol
        self._lengths = {i: self._bar(i) for i in range(1, self.n + 1)}
        for name, place in self._requests(symbols):
            self._add(name, place)

    # -- what the user asked for -------------------------------------------------------------------
    def default_names(self) -> list[str]:
        """Every default name this robot has, in the order m_i, L_i, g, mp, Ir_i, fv_i, fc_i."""
        n, links = self.n, self.robot.links
        out = [f"m{i}" for i in range(1, n + 1) if links[i - 1].inertial is not None]
        out += [f"L{i}" for i in range(1, n + 1) if self._lengths[i] is not None]
        out.append("g")
        if self.robot.payload is not None:
            out.append("mp")
        out += [f"Ir{i}" for i, lk in enumerate(links, 1) if lk.motor_inertia * lk.gear_ratio**2]
        out += [f"fv{i}" for i, lk in enumerate(links, 1) if lk.viscous]
        out += [f"fc{i}" for i, lk in enumerate(links, 1) if lk.coulomb]
        out += [f"fcn{i}" for i, lk in enumerate(links, 1) if lk.coulomb_negative is not None]
        return out

    def _requests(self, symbols):
        if symbols is None:
            return []
        if isinstance(symbols, str):
            if symbols != "default":
                raise InputError(f"symbols must be None, 'default', a list of names or a dict, got {symbols!r}")
            return [(name, self._default_place(name)) for name in self.default_names()]
        if isinstance(symbols, dict):
            out = []
            for name, where in symbols.items():
                _check_name(name)
                place = self._default_place(where) if isinstance(where, str) else self._explicit(name, where)
                out.append((name, place))
            return out
        out = []
        for name in symbols:
            _check_name(name)
            out.append((name, self._default_place(name)))
        return out

    def _default_place(self, name):
        known = self.default_names()
        if name == "g":
            return ("gravity", "g")
        if name == "mp" and "mp" in known:
            return ("payload", "mass")
        m = re.fullmatch(r"(m|L|Ir|fv|fcn|fc)(\d+)", str(name))
        if m and name in known:
            field = {"m": "mass", "L": "length", "Ir": "rotor", "fv": "viscous", "fc": "coulomb",
                     "fcn": "coulomb_negative"}[m.group(1)]
            return (int(m.group(2)), field)
        hint = ""
        if m and m.group(1) == "L" and 1 <= int(m.group(2)) <= self.n:
            hint = (f" (link {m.group(2)} has no bar-shaped inertia to take a length from; name a DH "
                    f"entry instead, e.g. {{'a{m.group(2)}': ({m.group(2)}, 'a')}})")
        raise InputError(f"symbols: unknown parameter {name!r} for {self.robot.name!r}{hint}; "
                         f"this robot's are {', '.join(known)}")

    def _explicit(self, name, where):
        if not (isinstance(where, tuple | list) and len(where) == 2):
            raise InputError(f"symbols: {name!r} must map to a default name or (row, field), got {where!r}")
        row, field = where
        if row == "payload":
            if field != "mass" or self.robot.payload is None:
                raise InputError(f"symbols: {name!r}: only ('payload', 'mass') of a robot with a payload")
            return ("payload", "mass")
        if row == "tool":
            if self.robot.tool.kind != "dh" or field not in ("alpha", "a", "d", "theta"):
                raise InputError(f"symbols: {name!r}: ('tool', field) needs a DH tool and one of alpha, a, d, "
                                 "theta")
            return ("tool", field)
        if not isinstance(row, int) or isinstance(row, bool) or not 1 <= row <= self.n:
            raise InputError(f"symbols: {name!r}: row must be 1..{self.n}, 'tool' or 'payload', got {row!r}")
        if field not in LINK_FIELDS:
            raise InputError(f"symbols: {name!r}: field must be one of {', '.join(LINK_FIELDS)}, got {field!r}")
        if field == "length" and self._lengths[row] is None:
            raise InputError(f"symbols: {name!r}: link {row} has no bar-shaped inertia to take a length from")
        if field == "mass" and self.robot.links[row - 1].inertial is None:
            raise InputError(f"symbols: {name!r}: link {row} has no mass")
        return (row, field)

    def _add(self, name, place):
        if name in self.symbols:
            raise InputError(f"symbols: {name!r} is given twice")
        if place in self._place:
            other = next(k for k, v in self.symbols.items() if v is self._place[place])
            raise InputError(f"symbols: {name!r} and {other!r} name the same parameter")
        row, field = place
        robot = self.robot
        if place == ("gravity", "g"):
            value, unit, desc = float(np.linalg.norm(robot.gravity)), "m/s^2", "magnitude of gravity"
            if value == 0:
                raise InputError("symbols: 'g' needs a non-zero gravity")
        elif row == "payload":
            value, unit, desc = robot.payload.mass, "kg", "payload mass"
        elif row == "tool":
            al, a, th, d, _ = robot.tool.values
            value = {"alpha": al, "a": a, "theta": th, "d": d}[field]
            unit = "m" if field in ("a", "d") else "rad"
            desc = f"tool {field}"
        else:
            lk = robot.links[row - 1]
            rev = lk.is_revolute
            if field in DH_FIELDS:
                value = getattr(lk, field)
                lengthy = field in ("a", "d") or (field == "offset" and not rev)
                unit, desc = ("m" if lengthy else "rad"), f"{field} of row {row}"
            elif field == "mass":
                value, unit, desc = lk.inertial.mass, "kg", f"mass of link {row}"
            elif field == "length":
                value, unit, desc = self._lengths[row][0], "m", f"length of link {row}"
            elif field == "rotor":
                value = lk.motor_inertia * lk.gear_ratio**2
                unit, desc = unit_of("reflected_inertia", rev), f"reflected rotor inertia of joint {row}"
            elif field == "viscous":
                value, desc = lk.viscous, f"viscous friction of joint {row}"
                unit = unit_of("viscous", rev)
            elif field == "coulomb":
                value, desc = lk.coulomb, f"Coulomb friction of joint {row}"
                unit = unit_of("coulomb", rev)
            else:
                value, desc = lk.coulomb_pair[0], f"Coulomb friction of joint {row}, negative direction"
                unit = unit_of("coulomb", rev)
        positive = field in ("mass", "length", "g", "rotor", "viscous", "coulomb", "coulomb_negative") and value > 0
        sym = sp.Symbol(str(name), positive=True) if positive else sp.Symbol(str(name), real=True)
        self.symbols[name] = sym
        self.values[sym] = float(value)
        self.units[sym] = unit_exponents(unit)
        self.unit_names[sym] = unit
        self.where[name] = desc
        self._place[place] = sym

    # -- the bar of a link and the DH entries it spans ------------------------------------------------
    def _bar(self, i):
        """(length, direction, DH places) of link i's bar, or None when it has no bar shorthand."""
        lk = self.robot.links[i - 1]
        inert = lk.inertial
        if inert is None or inert.model not in ("isotropic", "rod", "cylinder"):
            return None
        c = np.asarray(inert.com, dtype=float)
        length = 2.0 * float(np.linalg.norm(c))
        if length == 0:
            return None
        bar = 2.0 * c
        places = []
        for place, vec in self._segments(i):
            if vec is not None and np.allclose(vec, bar, rtol=0, atol=1e-12 * max(1.0, length)):
                places.append(place)
        return length, c / np.linalg.norm(c), places

    def _segments(self, i):
        """Candidate DH segments of link i's frame: ((row, field), vector in link i's frame)."""
        robot, n = self.robot, self.n
        links = robot.links
        lk = links[i - 1]
        out = []
        nxt = links[i] if i < n else None
        if robot.convention == "mdh":
            if lk.is_revolute:
                out.append(((i, "d"), np.array([0.0, 0.0, -lk.d])))
            if nxt is not None:
                ca, sa = math.cos(nxt.alpha), math.sin(nxt.alpha)
                out.append(((i + 1, "a"), np.array([nxt.a, 0.0, 0.0])))
                if nxt.is_revolute and nxt.a == 0:
                    out.append(((i + 1, "d"), np.array([0.0, -sa * nxt.d, ca * nxt.d])))
            elif robot.tool.kind == "dh" and robot.tool.values[4] == "mdh":
                al, a, th, d, _ = robot.tool.values
                out.append((("tool", "a"), np.array([a, 0.0, 0.0]) if d == 0 else None))
                if a == 0:
                    out.append((("tool", "d"), np.array([0.0, -math.sin(al) * d, math.cos(al) * d])))
        else:
            sa, ca = math.sin(lk.alpha), math.cos(lk.alpha)
            out.append(((i, "a"), np.array([-lk.a, 0.0, 0.0])))
            if lk.is_revolute and lk.a == 0:
                out.append(((i, "d"), np.array([0.0, -sa * lk.d, -ca * lk.d])))
            if nxt is not None and nxt.is_revolute:
                out.append(((i + 1, "d"), np.array([0.0, 0.0, nxt.d])))
            elif nxt is None and robot.tool.kind == "dh" and robot.tool.values[4] == "dh":
                al, a, th, d, _ = robot.tool.values
                if a == 0:
                    out.append((("tool", "d"), np.array([0.0, 0.0, d])))
        return out

    # -- the parameters as expressions ----------------------------------------------------------------
    def _length_symbol(self, i):
        return self._place.get((i, "length"))

    def dh(self, row, field):
        """DH entry ``field`` of ``row`` (1..n or "tool") as an expression."""
        if (row, field) in self._place:
            return self._place[(row, field)]
        for i, sym in self._lengths_placed():
            if (row, field) in self._lengths[i][2]:
                value = self._dh_value(row, field)
                return sym if value > 0 else -sym
        return number(self._dh_value(row, field))

    def _lengths_placed(self):
        for (i, field), sym in self._place.items():
            if field == "length":
                yield i, sym

    def _dh_value(self, row, field):
        if row == "tool":
            al, a, th, d, _ = self.robot.tool.values
            return {"alpha": al, "a": a, "theta": th, "d": d}[field]
        return getattr(self.robot.links[row - 1], field)

    def mass(self, i):
        """Mass of link i (1-based), or of the payload for i = "payload"."""
        if i == "payload":
            return self._place.get(("payload", "mass"), number(self.robot.payload.mass))
        lk = self.robot.links[i - 1]
        if lk.inertial is None:
            return sp.Integer(0)
        return self._place.get((i, "mass"), number(lk.inertial.mass))

    def com_and_inertia(self, i):
        """(com (3, 1), inertia about the com (3, 3)) of link i, or of the payload ("payload")."""
        inert = self.robot.payload if i == "payload" else self.robot.links[i - 1].inertial
        if inert is None:
            return sp.zeros(3, 1), sp.zeros(3, 3)
        m = self.mass(i)
        L = None if i == "payload" else self._length_symbol(i)
        if i != "payload" and inert.model in ("isotropic", "rod", "cylinder") and self._lengths[i] is not None:
            length, u, _ = self._lengths[i]
            u = sp.Matrix([number(x) for x in u])
            L = L if L is not None else number(length)
            com = u * L / 2
            across = m * L**2 / 12
            uu = u * u.T
            if inert.model == "isotropic":
                inertia = across * sp.eye(3)
            elif inert.model == "rod":
                inertia = across * (sp.eye(3) - uu)
            else:
                r = number(inert.radius)
                inertia = (across + m * r**2 / 4) * (sp.eye(3) - uu) + m * r**2 / 2 * uu
            return com, inertia
        com = sp.Matrix([number(x) for x in inert.com])
        if inert.model in ("isotropic", "rod", "cylinder"):  # a bar of length 0: no inertia
            return com, sp.zeros(3, 3)
        return com, sp.Matrix(3, 3, [number(x) for x in np.asarray(inert.inertia).ravel()])

    def joint_term(self, i, field):
        """Rotor inertia, viscous or Coulomb friction (either direction) of joint i as an expression."""
        lk = self.robot.links[i - 1]
        if field == "coulomb_negative" and (i, field) not in self._place and lk.coulomb_negative is None:
            return self.joint_term(i, "coulomb")  # the same both ways
        value = {"rotor": lk.motor_inertia * lk.gear_ratio**2, "viscous": lk.viscous, "coulomb": lk.coulomb,
                 "coulomb_negative": lk.coulomb_pair[0]}[field]
        return self._place.get((i, field), number(value))

    def gravity(self):
        """World gravity (3, 1)."""
        g = np.asarray(self.robot.gravity, dtype=float)
        sym = self._place.get(("gravity", "g"))
        if sym is None:
            return sp.Matrix([number(x) for x in g])
        u = g / np.linalg.norm(g)
        return sp.Matrix([number(x) for x in u]) * sym

    def tool(self):
        """Pose (4, 4) of the tool in the last link's frame."""
        tool = self.robot.tool
        if tool.kind == "dh":
            conv = tool.values[4]
            return dh_matrix(*(self.dh("tool", f) for f in ("alpha", "a", "theta", "d")), conv)
        return _matrix(tool.matrix)

    def base(self):
        return _matrix(self.robot.T_world_base)

    def substitutions(self, values=None):
        """{Symbol: number}: the robot's values (or ``values`` by name) for every symbol."""
        values = values or {}
        return {s: values.get(name, self.values[s]) for name, s in self.symbols.items()}


def _matrix(T):
    T = np.asarray(T, dtype=float)
    return sp.Matrix(4, 4, [number(x) for x in T.ravel()])


def dh_matrix(alpha, a, theta, d, convention):
    """One DH row as a sympy (4, 4): MDH ``Rx(alpha) Tx(a) Rz(theta) Tz(d)``, DH ``Rz Tz Tx Rx``."""
    ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
    if convention == "mdh":
        return sp.Matrix([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d],
                          [0, 0, 0, 1]])
    return sp.Matrix([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d],
                      [0, 0, 0, 1]])


_RESERVED = re.compile(r"(q|qd|qdd|theta|thetad|thetadd|s|c)\d+$")


def _check_name(name):
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z_0-9]*", name):
        raise InputError(f"symbols: a name must be a plain identifier, got {name!r}")
    if _RESERVED.fullmatch(name) or name in ("pi", "E", "I", "sign", "numpy", "out", "par", "q", "qd", "qdd"):
        raise InputError(f"symbols: {name!r} is reserved for joint variables, s_i/c_i or constants")
