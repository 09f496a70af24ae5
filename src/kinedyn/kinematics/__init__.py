"""Forward and inverse kinematics, Jacobians and singularity measures (batched)."""

from .forward import fk, fk_frames, joint_axes, tool_position
from .inverse import IKSolutions, ik, nearest_turn
from .inverse_geometry import IKGeometry, ik_geometry
from .jacobian import jacobian, manipulability, singular_values, singularity_measure

__all__ = ["IKGeometry", "IKSolutions", "fk", "fk_frames", "ik", "ik_geometry", "jacobian", "joint_axes",
           "manipulability", "nearest_turn", "singular_values", "singularity_measure", "tool_position"]
