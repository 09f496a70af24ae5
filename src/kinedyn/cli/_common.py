"""Helpers shared by the CLI commands: robot option, number formatting, JSON and safe writes."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np


class UsageError(ValueError):
    """Bad command-line input; printed as one line, exit code 2."""


def add_robot_option(parser) -> None:
    parser.add_argument("--robot", metavar="FILE",
                        help="robot description (TOML); default: the report's RRR arm")


def load_robot_arg(args):
    """The robot named by ``--robot``, or the report's arm."""
    from .. import rrr

    path = getattr(args, "robot", None)
    if path is None:
        return rrr()
    from ..io.config import load_robot

    return load_robot(path)


def to_jsonable(obj):
    """numpy arrays and scalars to lists and floats, recursively."""
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    return obj


def dumps(obj) -> str:
    return json.dumps(to_jsonable(obj), indent=2, allow_nan=False)


def fmt(x, width: int = 9, digits: int = 4) -> str:
    return f"{x:{width}.{digits}f}"


def write_atomic(path, data: str | bytes, force: bool = False) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    Refuses to overwrite an existing file unless ``force`` (UsageError, exit 2).
    """
    path = Path(path)
    if path.exists() and not force:
        raise UsageError(f"{path} exists; use --force to overwrite it")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise UsageError(f"{path}: folder {parent} does not exist")
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=parent)
    try:
        with os.fdopen(fd, mode) as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
