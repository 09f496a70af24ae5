"""Trajectories: joint-space polynomials, trapezoids, via points, Cartesian paths, time scaling.

Every result is a frozen object with ``.duration`` (s), ``.n`` (joints), ``.sample(t) -> (q, qd,
qdd)`` of shape (len(t), n), ``traj(t) -> q``, and ``.scaled(k)``. Sample times outside
[0, duration] hold the end state: the arm stands still at the first or last position with zero
velocity and acceleration.
"""

from ._base import PiecewiseTrajectory, PolynomialTrajectory, Trajectory, time_grid
from .polynomial import cubic, quintic
from .scaling import (
    limit_factor,
    scale_to_limits,
    scale_to_torque_limits,
    time_scale,
    torque_limit_factor,
)
from .spline import ViaPointTrajectory, quintic_blend, spline, via_velocities
from .trapezoidal import TrapezoidalTrajectory, minimum_time, trapezoidal

__all__ = [
    "PiecewiseTrajectory",
    "PolynomialTrajectory",
    "TrapezoidalTrajectory",
    "Trajectory",
    "ViaPointTrajectory",
    "cubic",
    "limit_factor",
    "minimum_time",
    "quintic",
    "quintic_blend",
    "scale_to_limits",
    "scale_to_torque_limits",
    "spline",
    "time_grid",
    "time_scale",
    "torque_limit_factor",
    "trapezoidal",
    "via_velocities",
]
