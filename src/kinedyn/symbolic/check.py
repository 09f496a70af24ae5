"""Check a hand derivation of M, V (or C), G and tau against the closed forms of :func:`lagrange`.

The file format (TOML, docs/equations.md)::

    robot = "arm.toml"          # optional; the report's arm when omitted (or a built-in name)
    symbols = ["L1", "L2", "L3", "m1", "m2", "m3", "g"]   # kept symbolic; the rest take the robot's values
    angles = "joint"            # or "dh": q_i, s_i, c_i are the DH angles (offset included)
    [M]                         # any subset of entries, 1-based "row,col"
    "2,3" = "m3*L3**2/3 + m3*L2*L3*c3/2"
    [V]                         # V(q, qd) = C(q, qd) qd, 1-based index
    [C]                         # C(q, qd), "row,col"
    [G]
    "3" = "-m3*g*L3*s23/2"
    [tau]

Each entry is plain math text: ``+ - * / ** ^ ( )``, numbers, ``pi``, ``sin cos sqrt``, the joint
variables q1..qn, qd1..qdn, qdd1..qddn (aliases theta1, thetad1, thetadd1), the shorthand s2, c23,
s123 (sine or cosine of the sum of the joints named by the digits; ``s_1_10`` for joint 10 and up)
and the symbols listed. Every given entry is compared exactly (in the normal form of
:mod:`kinedyn.symbolic.trigpoly`), and the checks of the structure follow.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import sympy as sp

from ..errors import InputError
from .readable import squares_as
from .simplify import canonical, readable, readable_together

SECTIONS = ("M", "C", "V", "G", "tau")
#: An entry with decimals is correct when it is within this fraction of its size at every sampled state.
ROUNDING = 1e-6
TOP_KEYS = ("robot", "symbols", "angles") + SECTIONS


def report_derivation_path():
    """The shipped transcription of the original report's own M, V and G (kinedyn/data)."""
    from importlib.resources import files

    return files("kinedyn") / "data" / "report_derivation.toml"


def report_entries(res: CheckResult) -> list[list[str]]:
    """Rows (entry, the report's, the right one, verdict) of a check of the report's derivation."""
    from .printing import expr_str

    rows = []
    for e in res.entries:
        if e.correct and not e.units:
            verdict = "correct"
        else:
            verdict = "; ".join(e.notes + [u.split(", expected")[0] for u in e.units]) or "wrong"
        rows.append([e.label, expr_str(e.yours, res.kinds), expr_str(e.right, res.kinds), verdict])
    return rows


class DerivationFileError(InputError):
    """A malformed derivation file: one line naming the file, the section and the entry."""


@dataclass
class EntryResult:
    """One checked entry: ``section`` ("M", "V", ...), ``index`` (1-based tuple), ``given`` text."""

    section: str
    index: tuple
    given: str
    correct: bool
    right: object = None  # the true closed form
    yours: object = None
    difference: object = None  # yours - right, readable
    notes: list = field(default_factory=list)  # "missing m3*L2*L3*c3/2", ...
    state: dict | None = None  # where it differs the most among the sampled states
    units: list = field(default_factory=list)  # terms with the wrong units
    rounding: float = 0.0  # when correct to rounding: the largest difference at the sampled states

    @property
    def label(self) -> str:
        return f"{self.section}[{','.join(map(str, self.index))}]"


@dataclass
class StructureResult:
    name: str
    ok: bool | None  # None: not checked (message says why)
    message: str


@dataclass
class CheckResult:
    """All of a derivation file's checks. ``ok`` is True when every entry and structure check passes."""

    path: str
    robot_name: str
    symbols: list
    angles: str
    entries: list
    structure: list
    units_checked: bool
    units_note: str = ""
    kinds: dict = field(default_factory=dict)  # parameter name -> "mass", "length", "g", "other"

    @property
    def ok(self) -> bool:
        return all(e.correct and not e.units for e in self.entries) and all(
            s.ok is not False for s in self.structure)


# -- reading the file ---------------------------------------------------------------------------------
def read_derivation(path):
    """The parsed TOML of ``path`` (DerivationFileError on a syntax error)."""
    import tomllib

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise DerivationFileError(f"{path}: {exc.strerror or exc}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DerivationFileError(f"{path}: not valid TOML: {exc}") from None


_ALLOWED_TEXT = re.compile(r"^[A-Za-z0-9_+\-*/^(). \t]*$")


class _Reader:
    def __init__(self, path, n, revolute, offsets, names, angles):
        self.path, self.n = path, n
        self.q = sp.symbols(f"q1:{n + 1}", real=True)
        self.qd = sp.symbols(f"qd1:{n + 1}", real=True)
        self.qdd = sp.symbols(f"qdd1:{n + 1}", real=True)
        self.names = names  # name -> Symbol (parameters)
        self.revolute, self.offsets, self.angles = revolute, offsets, angles

    def angle(self, i):
        """Joint i's angle as the user means it (0-based i)."""
        if self.angles == "dh" and self.revolute[i]:
            return self.q[i] + self.offsets[i]
        return self.q[i]

    def symbol(self, name, where):
        names = self.names
        if name in names:
            return names[name]
        m = re.fullmatch(r"(q|qd|qdd|theta|thetad|thetadd)(\d+)", name)
        if m:
            i = int(m.group(2))
            if not 1 <= i <= self.n:
                raise DerivationFileError(f"{where}: {name}: joint {i} out of range 1..{self.n}")
            kind = {"q": "q", "theta": "q", "qd": "qd", "thetad": "qd", "qdd": "qdd", "thetadd": "qdd"}[m.group(1)]
            if kind == "q":
                return self.angle(i - 1)
            return getattr(self, kind)[i - 1]
        m = re.fullmatch(r"(s|c)(\d+)", name) or re.fullmatch(r"(s|c)((?:_\d+)+)", name)
        if m:
            digits = m.group(2)
            idx = [int(x) for x in digits.strip("_").split("_")] if digits.startswith("_") else [int(x) for x in
                                                                                                    digits]
            for i in idx:
                if not 1 <= i <= self.n:
                    raise DerivationFileError(f"{where}: {name}: joint {i} out of range 1..{self.n}")
                if not self.revolute[i - 1]:
                    raise DerivationFileError(f"{where}: {name}: joint {i} is prismatic (no angle)")
            arg = sp.Add(*(self.angle(i - 1) for i in idx))
            return sp.sin(arg) if m.group(1) == "s" else sp.cos(arg)
        return None

    def parse(self, text, where):
        from sympy.parsing.sympy_parser import (
            auto_number,
            convert_xor,
            factorial_notation,
            parse_expr,
        )

        if isinstance(text, bool) or not isinstance(text, str | int | float):
            raise DerivationFileError(f"{where}: expected a string of math, got {type(text).__name__}")
        text = str(text)
        if not text.strip():
            raise DerivationFileError(f"{where}: empty entry")
        if not _ALLOWED_TEXT.match(text) or "__" in text:
            bad = next((ch for ch in text if not _ALLOWED_TEXT.match(ch)), "__")
            raise DerivationFileError(f"{where}: character {bad!r} not allowed (use + - * / ** ^ and parentheses)")
        local = {}
        for tok in set(re.findall(r"(?<![0-9.])[A-Za-z_][A-Za-z_0-9]*", text)):
            if tok in ("sin", "cos", "sqrt"):
                local[tok] = getattr(sp, tok)
                continue
            if tok == "pi":
                local[tok] = sp.pi
                continue
            sym = self.symbol(tok, where)
            if sym is None:
                known = ", ".join(self.names) or "none"
                raise DerivationFileError(f"{where}: unknown symbol {tok!r} (symbols: {known}; joint variables "
                                          f"q1..q{self.n}, qd.., qdd.., shorthand s1, c23, ...)")
            local[tok] = sym
        glob = {"__builtins__": {}, "Integer": sp.Integer, "Float": sp.Float, "Rational": sp.Rational,
                "Symbol": sp.Symbol}
        try:
            expr = parse_expr(text, local_dict=local, global_dict=glob,
                              transformations=(auto_number, factorial_notation, convert_xor), evaluate=True)
        except Exception as exc:  # sympy raises SyntaxError, TypeError, TokenError, ...
            msg = " ".join(str(exc).split()) or type(exc).__name__
            raise DerivationFileError(f"{where}: cannot read {text!r}: {msg}") from None
        if not isinstance(expr, sp.Expr):
            raise DerivationFileError(f"{where}: {text!r} is not an expression")
        return expr


# -- units --------------------------------------------------------------------------------------------
def _term_unit(term, units):
    """(kg, m, s) exponents of one product term, or None when it has no single unit."""
    total = [0, 0, 0]
    for f in sp.Mul.make_args(term):
        base, exp = f.as_base_exp()
        if base.is_number:
            continue
        if isinstance(base, sp.sin | sp.cos | sp.sign):
            continue
        if base.is_Symbol and exp.is_Integer:
            u = units.get(base)
            if u is None:
                return None
            for k in range(3):
                total[k] += u[k] * int(exp)
            continue
        return None
    return tuple(total)


def entry_unit(section, index, revolute):
    """The unit an entry must have: tau_i is N m (revolute) or N, M_ij = tau_i / [qdd_j], ..."""
    def q_unit(j):
        return (0, 0, 0) if revolute[j] else (0, 1, 0)

    i = index[0] - 1
    tau = (1, 2 - q_unit(i)[1], -2)
    if section in ("V", "G", "tau"):
        return tau
    j = index[1] - 1
    if section == "M":
        return (1, tau[1] - q_unit(j)[1], 0)
    return (1, tau[1] - q_unit(j)[1], -1)  # C: tau / [qd_j]


# -- the check ------------------------------------------------------------------------------------------
def check_derivation(path, robot=None, samples: int = 64, seed: int = 0) -> CheckResult:
    """Check the derivation file ``path`` (see the module docstring).

    Returns a :class:`CheckResult`; raises :class:`DerivationFileError` (a ValueError) naming the
    file, section and entry when the file is malformed. ``robot`` overrides the file's robot.
    """
    path = Path(path)
    data = read_derivation(path)
    for key in data:
        if key not in TOP_KEYS:
            raise DerivationFileError(f"{path}: unknown key {key!r} (expected {', '.join(TOP_KEYS)})")
    for sec in SECTIONS:
        if sec in data and not isinstance(data[sec], dict):
            raise DerivationFileError(f"{path}: {sec} must be a table ([{sec}]), got {type(data[sec]).__name__}")
    if not any(sec in data for sec in SECTIONS):
        raise DerivationFileError(f"{path}: no entries: give at least one of [M], [C], [V], [G], [tau]")
    if robot is None:
        robot = _robot(path, data.get("robot"))
    angles = data.get("angles", "joint")
    if angles not in ("joint", "dh"):
        raise DerivationFileError(f"{path}: angles must be \"joint\" or \"dh\", got {angles!r}")
    if angles == "dh" and robot.has_reversed_joints:
        turned = ", ".join(lk.name for lk in robot.links if lk.direction < 0)
        raise DerivationFileError(f"{path}: angles = \"dh\" is for arms whose joints all turn about +z; "
                                  f"here {turned} turn the other way (direction = -1): write the entries "
                                  "in the joint angles (angles = \"joint\")")
    from ..dynamics.rnea import require_inertia
    from .lagrangian import lagrange
    from .parameters import Parameters

    try:
        require_inertia(robot)
    except ValueError as exc:
        raise DerivationFileError(f"{path}: robot: {exc}") from None
    known = Parameters(robot).default_names()
    symbols = data.get("symbols")
    if symbols is None:  # the robot's default names that the entries use
        words = set()
        for sec in SECTIONS:
            for v in data.get(sec, {}).values():
                words |= set(re.findall(r"(?<![0-9.])[A-Za-z_][A-Za-z_0-9]*", str(v)))
        symbols = [k for k in known if k in words]
    if not isinstance(symbols, list) or not all(isinstance(s, str) for s in symbols):
        raise DerivationFileError(f"{path}: symbols must be a list of names, got {symbols!r}")
    try:
        sd = lagrange(robot, symbols or None)
    except ValueError as exc:
        raise DerivationFileError(f"{path}: {exc}") from None
    n = robot.dof
    offsets = [float(lk.offset + lk.theta) for lk in robot.links]
    from .parameters import number

    reader = _Reader(path, n, list(robot.revolute), [number(o) for o in offsets], sd.parameters.symbols, angles)
    given = {}
    for sec in SECTIONS:
        table = data.get(sec, {})
        for key, text in table.items():
            where = f"{path}: [{sec}] {key!r}"
            idx = _index(key, sec, n, where)
            if (sec, idx) in given:
                raise DerivationFileError(f"{where}: given twice")
            given[(sec, idx)] = (text, reader.parse(text, where))
    return _compare(path, robot, sd, given, reader, angles, samples, seed)


def _robot(path, spec):
    from ..model.presets import builtin_robot, rrr

    if spec is None:
        return rrr()
    if not isinstance(spec, str):
        raise DerivationFileError(f"{path}: robot must be a file name or a built-in arm, got {spec!r}")
    file = (path.parent / spec)
    if not file.exists() and builtin_robot(spec) is not None:
        return builtin_robot(spec)
    from ..io.config import load_robot

    try:
        return load_robot(file)
    except (ValueError, OSError) as exc:
        raise DerivationFileError(f"{path}: robot {spec!r}: {' '.join(str(exc).split())}") from None


def _index(key, sec, n, where):
    parts = [p.strip() for p in str(key).split(",")]
    want = 2 if sec in ("M", "C") else 1
    if len(parts) != want or not all(re.fullmatch(r"\d+", p) for p in parts):
        form = '"row,col" such as "2,3"' if want == 2 else 'a joint number such as "2"'
        raise DerivationFileError(f"{where}: the key must be {form}")
    idx = tuple(int(p) for p in parts)
    if not all(1 <= i <= n for i in idx):
        raise DerivationFileError(f"{where}: index out of range 1..{n}")
    return idx


def _truth(sd, sec, idx):
    i = idx[0] - 1
    if sec == "M":
        return sd.M[i, idx[1] - 1]
    if sec == "C":
        return sd.C[i, idx[1] - 1]
    return {"V": sd.V, "G": sd.G, "tau": sd.tau}[sec][i]


def _compare(path, robot, sd, given, reader, angles, samples, seed):
    from .printing import expr_str, unit_str

    n = robot.dof
    params = sd.parameters
    kinds = {name: ("mass" if d.startswith(("mass", "payload")) else "length" if d.startswith("length")
                    else "g" if d.startswith("magnitude") else "other") for name, d in params.where.items()}
    units = dict(params.units)
    for i in range(n):
        units[sd.q[i]] = (0, 0, 0) if robot.revolute[i] else (0, 1, 0)
        units[sd.qd[i]] = (0, 0, -1) if robot.revolute[i] else (0, 1, -1)
        units[sd.qdd[i]] = (0, 0, -2) if robot.revolute[i] else (0, 1, -2)
    # units are checked when the true model is dimensionally homogeneous in the symbols kept
    units_ok = bool(params.symbols)
    if units_ok:
        for sec, mat in (("M", sd.M), ("G", sd.G)):
            for k, e in enumerate(mat):
                idx = (k // n + 1, k % n + 1) if sec == "M" else (k + 1,)
                want = entry_unit(sec, idx, robot.revolute)
                for t in sp.Add.make_args(sp.expand(e)):
                    if t != 0 and _term_unit(t, units) != want:
                        units_ok = False
    note = "" if units_ok else ("units not checked: keep the masses, lengths and g as symbols to check them"
                                if not params.symbols else "units not checked: some parameters that carry "
                                "units are numbers (keep every mass, length and g as symbols)")
    rng = np.random.default_rng(seed)
    states = {"q": rng.uniform(-math.pi, math.pi, (samples, n)), "qd": rng.uniform(-2, 2, (samples, n)),
              "qdd": rng.uniform(-2, 2, (samples, n))}
    values = params.substitutions()
    variables = (*sd.q, *sd.qd, *sd.qdd)

    def evaluate(expr):
        f = sp.lambdify(variables, expr.xreplace(values), "numpy")
        out = f(*states["q"].T, *states["qd"].T, *states["qdd"].T)
        return np.broadcast_to(np.asarray(out, dtype=float), (samples,))

    entries = []
    for (sec, idx), (text, yours) in given.items():
        right = _truth(sd, sec, idx)
        diff = canonical(yours - right)
        res = EntryResult(sec, idx, str(text), diff == 0, right, yours)
        if diff != 0 and diff.has(sp.Float):
            # decimals (yours, or the robot's): equal to the 6 significant digits `kinedyn equations` prints
            scale = max(float(np.max(np.abs(evaluate(right)))), float(np.max(np.abs(evaluate(yours)))), 1e-300)
            off = float(np.max(np.abs(evaluate(diff))))
            if off <= ROUNDING * scale:
                res.correct = True
                res.rounding = off
        if not res.correct:
            q = sd.q
            groups = _groups(sd)
            y_r, r_r, res.difference = squares_as(readable_together([yours, right, diff], q, groups), right, q)
            res.notes = _explain(y_r, r_r, res.difference, kinds)
            dv = evaluate(res.difference)
            k = int(np.argmax(np.abs(dv)))
            yv, rv = evaluate(yours)[k], evaluate(right)[k]
            res.state = {"q": states["q"][k], "qd": states["qd"][k], "qdd": states["qdd"][k],
                         "yours": float(yv), "right": float(rv), "difference": float(dv[k])}
        want = entry_unit(sec, idx, robot.revolute)
        # an entry whose true form mixes units (a friction or rotor term given as a number) is not checked
        if units_ok and all(_term_unit(t, units) == want for t in sp.Add.make_args(sp.expand(right)) if t != 0):
            for t in sp.Add.make_args(sp.expand(yours)):
                if t == 0:
                    continue
                u = _term_unit(t, units)
                if u != want:
                    got = "no single unit" if u is None else (unit_str(u) or "no unit")
                    res.units.append(f"term {expr_str(t, kinds)} has units {got}, expected {unit_str(want)}")
        entries.append(res)
    entries.sort(key=lambda e: (SECTIONS.index(e.section), e.index))
    structure = _structure(sd, given, evaluate, states, robot)
    return CheckResult(str(path), robot.name, list(params.symbols), angles, entries, structure, units_ok, note,
                       kinds)


def _groups(sd):
    from .lagrangian import parallel_groups

    return parallel_groups(sd.robot)


def _split(expr):
    """{monomial (no numeric coefficient): coefficient} of an expanded expression."""
    out = {}
    for t in sp.Add.make_args(sp.expand(expr)):
        if t == 0:
            continue
        c, rest = t.as_coeff_Mul()
        out[rest] = out.get(rest, 0) + c
    return out


def _explain(yours, right, difference, kinds):
    """The difference in words: "missing m3*L2*L3*c3/2", "extra ...", "m3*L3**2: 1/4 instead of 1/3".

    Said in the terms of the two entries as printed (``yours`` and ``right`` in their shared readable
    form) when that takes no more words than the terms of ``difference``, so that a reader finds every
    "missing" term in the right column and every "extra" one in theirs; otherwise in the terms of the
    difference (where the two forms differ, e.g. ``s3`` against ``c2*s23 - s2*c23``)."""
    from .printing import expr_str

    Y, R, D = _split(yours), _split(right), _split(difference)
    direct = {m: Y.get(m, 0) - R.get(m, 0) for m in {**Y, **R}}
    direct = {m: k for m, k in direct.items() if k != 0}
    if len(direct) <= len(D):
        D = direct
    notes = []
    for mono, k in D.items():
        if mono in R and mono not in Y and k == -R[mono]:
            notes.append(f"missing {expr_str(R[mono] * mono, kinds)}")
        elif mono in Y and mono not in R and k == Y[mono]:
            notes.append(f"extra {expr_str(Y[mono] * mono, kinds)}")
        elif mono in Y and mono in R:
            notes.append(f"{expr_str(Y[mono] * mono, kinds)} should be {expr_str(R[mono] * mono, kinds)}")
        elif k > 0:
            notes.append(f"extra {expr_str(k * mono, kinds)}")
        else:
            notes.append(f"missing {expr_str(-k * mono, kinds)}")
    return notes


def _structure(sd, given, evaluate, states, robot):
    n = robot.dof
    out = []
    M = {idx: e for (sec, idx), (_, e) in given.items() if sec == "M"}
    # symmetry
    pairs = [(i, j) for i in range(1, n + 1) for j in range(i + 1, n + 1) if (i, j) in M and (j, i) in M]
    bad = [(i, j) for i, j in pairs if canonical(M[(i, j)] - M[(j, i)]) != 0]
    from .printing import expr_str

    kinds = {name: ("mass" if d.startswith(("mass", "payload")) else "length" if d.startswith("length")
                    else "g" if d.startswith("magnitude") else "other") for name, d in sd.parameters.where.items()}
    if not pairs:
        out.append(StructureResult("M symmetric", None, "not checked: no pair M[i,j], M[j,i] given"))
    elif bad:
        i, j = bad[0]
        d = readable(canonical(M[(i, j)] - M[(j, i)]), sd.q, _groups(sd))
        more = f" (and {len(bad) - 1} more pairs)" if len(bad) > 1 else ""
        out.append(StructureResult("M symmetric", False, f"M[{i},{j}] - M[{j},{i}] = {expr_str(d, kinds)}{more}"))
    else:
        plural = "s" if len(pairs) > 1 else ""
        out.append(StructureResult("M symmetric", True, f"{len(pairs)} pair{plural} M[i,j] = M[j,i]"))
    full = {}
    for i in range(1, n + 1):
        for j in range(1, n + 1):
            e = M.get((i, j), M.get((j, i)))
            if e is not None:
                full[(i, j)] = e
    if len(full) == n * n:
        Mv = np.empty((states["q"].shape[0], n, n))
        for (i, j), e in full.items():
            Mv[:, i - 1, j - 1] = evaluate(e)
        eig = np.linalg.eigvalsh(0.5 * (Mv + np.swapaxes(Mv, 1, 2)))
        k = int(np.argmin(eig[:, 0]))
        if eig[k, 0] > 0:
            out.append(StructureResult("M positive definite", True, f"at {len(eig)} sampled states (smallest "
                                       f"eigenvalue {eig[:, 0].min():.4g})"))
        else:
            out.append(StructureResult("M positive definite", False,
                                       f"not at q = {_vec(states['q'][k])}: smallest eigenvalue {eig[k, 0]:.4g}"))
        C = {idx: e for (sec, idx), (_, e) in given.items() if sec == "C"}
        V = {idx: e for (sec, idx), (_, e) in given.items() if sec == "V"}
        q, qd = sd.q, sd.qd
        Mm = sp.Matrix(n, n, lambda i, j: full[(i + 1, j + 1)])
        Mdot = sp.Matrix(n, n, lambda i, j: sum(sp.diff(Mm[i, j], q[k]) * qd[k] for k in range(n)))
        if len(C) == n * n:
            Cm = sp.Matrix(n, n, lambda i, j: C[(i + 1, j + 1)])
            S = Mdot - 2 * Cm
            badS = [(i + 1, j + 1) for i in range(n) for j in range(i, n) if canonical(S[i, j] + S[j, i]) != 0]
            out.append(StructureResult("dM/dt - 2C skew-symmetric", not badS,
                                       "yes" if not badS else f"no: entries {badS[0]} and its mirror"))
        elif len(V) == n:
            power = canonical(sum(qd[i] * V[(i + 1,)] for i in range(n))
                              - (sp.Matrix(qd).T * Mdot * sp.Matrix(qd))[0, 0] / 2)
            out.append(StructureResult(
                "qd.V = qd.(dM/dt)qd/2 (dM/dt - 2C skew)", power == 0,
                "yes" if power == 0 else "qd.V differs from qd.(dM/dt)qd/2, so no C with dM/dt - 2C skew "
                "gives this V (with this M)"))
        else:
            out.append(StructureResult("dM/dt - 2C skew-symmetric", None, "not checked: give all of C or V"))
    else:
        out.append(StructureResult("M positive definite", None, f"not checked: give all of M ({len(full)} of "
                                   f"{n * n} entries known)"))
    G = {idx[0]: e for (sec, idx), (_, e) in given.items() if sec == "G"}
    if len(G) == n:
        badG = [(i, j) for i in range(1, n + 1) for j in range(i + 1, n + 1)
                if canonical(sp.diff(G[i], sd.q[j - 1]) - sp.diff(G[j], sd.q[i - 1])) != 0]
        out.append(StructureResult("G the gradient of a potential", not badG,
                                   "dG_i/dq_j = dG_j/dq_i for every pair" if not badG else
                                   f"no: dG{badG[0][0]}/dq{badG[0][1]} != dG{badG[0][1]}/dq{badG[0][0]}"))
    else:
        out.append(StructureResult("G the gradient of a potential", None, "not checked: give all of G"))
    return out


def _vec(v):
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def format_result(res: CheckResult) -> str:
    """The report printed by ``kinedyn check-derivation``."""
    from .printing import expr_str

    kinds = res.kinds
    syms = ", ".join(res.symbols) or "none (numbers)"
    out = [f"{res.path}: {res.robot_name}; symbols: {syms}; angles: {res.angles}"]
    for e in res.entries:
        if e.correct and not e.units:
            extra = f" (to rounding: within {e.rounding:.2g})" if e.rounding else ""
            out.append(f"  {e.label:<8} correct{extra}")
            continue
        if e.correct:
            out.append(f"  {e.label:<8} equal in value, but its units are wrong")
        else:
            out.append(f"  {e.label:<8} wrong: " + "; ".join(e.notes))
            out.append(f"  {'':<8}   yours - right = {expr_str(e.difference, kinds, exact=True)}")
            s = e.state
            where = f"q = {_vec(s['q'])}"
            names = {str(x) for x in e.difference.free_symbols}
            if any(re.fullmatch(r"qd\d+", x) for x in names):
                where += f", qd = {_vec(s['qd'])}"
            if any(re.fullmatch(r"qdd\d+", x) for x in names):
                where += f", qdd = {_vec(s['qdd'])}"
            out.append(f"  {'':<8}   at {where}: yours {s['yours']:.6g}, right {s['right']:.6g} "
                       f"(off by {s['difference']:.3g})")
        for u in e.units:
            out.append(f"  {'':<8}   units: {u}")
    out.append("structure:")
    for s in res.structure:
        mark = {True: "ok", False: "FAILS", None: "--"}[s.ok]
        out.append(f"  {s.name}: {mark}: {s.message}")
    if res.units_note:
        out.append(res.units_note)
    n_ok = sum(e.correct and not e.units for e in res.entries)
    out.append(f"{n_ok} of {len(res.entries)} entries correct" + ("" if res.ok else "; the derivation has errors"))
    return "\n".join(out) + "\n"
