"""Dynamics: inverse dynamics (RNEA), M(q), C(q, qd), g(q), energies, forward dynamics and
simulation. scipy is imported only when :func:`simulate` runs."""

from .forward import (
    PD,
    ComputedTorque,
    Controller,
    GravityCompensation,
    SimulationError,
    SimulationResult,
    SingularMassMatrixError,
    ZeroTorque,
    forward_dynamics,
    simulate,
)
from .rnea import rnea
from .terms import (
    coriolis_matrix,
    gravity_torque,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    torque_components,
)

__all__ = ["PD", "ComputedTorque", "Controller", "GravityCompensation", "SimulationError",
           "SimulationResult", "SingularMassMatrixError", "ZeroTorque", "coriolis_matrix",
           "forward_dynamics", "gravity_torque", "kinetic_energy", "mass_matrix",
           "potential_energy", "rnea", "simulate", "torque_components"]
