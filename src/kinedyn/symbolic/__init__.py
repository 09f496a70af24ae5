"""Symbolic kinematics and dynamics with sympy (imported here only, never by ``import kinedyn``).

- :func:`symbolic_fk`: the tool pose in closed form (``fk``), with :func:`short_latex` and
  :func:`short_form` for the textbook shorthand (s1, c23).
- :func:`lagrange`: the equations of motion by the Lagrangian route, per link (centre-of-mass
  velocity, angular velocity, K_i, U_i), then M(q), the Christoffel C(q, qd), V = C qd, G(q) and
  tau; printed or as LaTeX (``lagrange``); numpy or C code of the same functions from the recursive
  Newton-Euler algorithm on symbols (``codegen``, ``newton_euler``).
- :func:`check_derivation`: a hand derivation of M, V, G or tau compared entry by entry with the
  true model (``check``).
"""

from .fk import REPORT_NAMES, short_form, short_latex, symbolic_fk
from .lagrangian import SymbolicDynamics, lagrange

__all__ = ["REPORT_NAMES", "SymbolicDynamics", "lagrange", "short_form", "short_latex", "symbolic_fk"]
