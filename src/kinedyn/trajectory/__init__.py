"""Trajectories: joint-space polynomials, trapezoids, via points, Cartesian paths, time scaling.

Every result is a frozen object with ``.duration`` (s), ``.n`` (joints), ``.sample(t) -> (q, qd,
qdd)`` of shape (len(t), n), ``traj(t) -> q``, and ``.scaled(k)``. Sample times outside
[0, duration] hold the end state: the arm stands still at the first or last position with zero
velocity and acceleration.

Cartesian hand paths (:func:`cartesian_line`, :func:`cartesian_arc`,
:func:`cartesian_arc_through`) return a :class:`CartesianTrajectory`, raise :class:`PathError`
where the path cannot be followed, and list near-singular passages in ``.warnings``.
"""

from ._base import PiecewiseTrajectory, PolynomialTrajectory, TimingError, Trajectory, time_grid
from .cartesian import (
    CartesianTrajectory,
    PathError,
    PathWarning,
    cartesian_arc,
    cartesian_arc_through,
    cartesian_line,
    hand_limited_duration,
)
from .polynomial import cubic, quintic
from .scaling import (
    hand_limit_factor,
    limit_factor,
    scale_to_hand_limits,
    scale_to_limits,
    scale_to_torque_limits,
    time_scale,
    torque_limit_factor,
)
from .spline import ViaPointTrajectory, quintic_blend, spline, via_velocities
from .trapezoidal import TrapezoidalTrajectory, minimum_time, trapezoidal

__all__ = [
    "CartesianTrajectory",
    "PathError",
    "PathWarning",
    "PiecewiseTrajectory",
    "PolynomialTrajectory",
    "TimingError",
    "TrapezoidalTrajectory",
    "Trajectory",
    "ViaPointTrajectory",
    "cartesian_arc",
    "cartesian_arc_through",
    "cartesian_line",
    "cubic",
    "hand_limit_factor",
    "hand_limited_duration",
    "limit_factor",
    "minimum_time",
    "quintic",
    "quintic_blend",
    "scale_to_hand_limits",
    "scale_to_limits",
    "scale_to_torque_limits",
    "spline",
    "time_grid",
    "time_scale",
    "torque_limit_factor",
    "trapezoidal",
    "via_velocities",
]
