"""Dynamics: inverse dynamics (RNEA), M(q), C(q, qd), g(q), energies, forward dynamics."""

from .forward import SingularMassMatrixError, forward_dynamics
from .rnea import inverse_dynamics, rnea
from .terms import (
    coriolis_matrix,
    gravity_torque,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    torque_components,
)

__all__ = ["SingularMassMatrixError", "coriolis_matrix", "forward_dynamics", "gravity_torque",
           "inverse_dynamics", "kinetic_energy", "mass_matrix", "potential_energy", "rnea",
           "torque_components"]
