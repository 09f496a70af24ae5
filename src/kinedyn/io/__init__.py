"""Reading and writing files: robot descriptions (TOML), study files, URDF export."""

from .config import (
    ConfigError,
    init_template,
    load_robot,
    robot_from_dict,
    robot_from_toml,
    robot_to_dict,
    robot_to_toml,
    save_robot,
)
from .study import Motion, Study, default_study, load_study, study_template
from .urdf import to_urdf

__all__ = ["ConfigError", "Motion", "Study", "default_study", "init_template", "load_robot", "load_study",
           "robot_from_dict", "robot_from_toml", "robot_to_dict", "robot_to_toml", "save_robot",
           "study_template", "to_urdf"]
