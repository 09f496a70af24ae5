"""Reading and writing files: robot descriptions (TOML). The only package that touches files."""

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

__all__ = ["ConfigError", "init_template", "load_robot", "robot_from_dict", "robot_from_toml",
           "robot_to_dict", "robot_to_toml", "save_robot"]
