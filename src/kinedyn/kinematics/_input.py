"""Input checks shared by the kinematics and dynamics functions (they live in ``kinedyn._checks``)."""

from .._checks import joint_array, point_array

__all__ = ["joint_array", "point_array"]
