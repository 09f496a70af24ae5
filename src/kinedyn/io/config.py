"""Robot descriptions in TOML: :func:`load_robot` and :func:`save_robot`, with an exact round trip.

The schema (a public contract, see the README and docs/conventions.md)::

    name = "my arm"
    convention = "mdh"           # or "dh"
    angle_unit = "rad"           # or "deg": alpha, theta, rpy, and offset/limits of revolute joints
    gravity = [0.0, 0.0, -9.81]  # m/s^2, world frame
    [[link]]                     # one table per joint, base to tip
    alpha = 0.0                  # required: alpha, a, d
    a = 0.0
    d = 1.0
    offset = 0.0                 # optional (default 0)
    joint = "revolute"           # or "prismatic" (default "revolute")
    direction = 1                # or -1: the joint turns the other way (theta = offset - q)
    limits = [-3.14159, 3.14159] # optional
    mass = 0.05                  # optional; once given, com and inertia are required too
    com = [0.0, 0.0, -0.5]       # in this link's frame
    inertia = "isotropic"        # or "rod", {cylinder = 0.02}, or a 3x3 tensor about the com
    [tool]                       # a DH row (alpha, a, theta, d; MDH unless convention = "dh"),
    alpha = 0.0                  # or xyz = [...] with optional rpy = [...], or matrix = 4x4
    a = 3.0
    d = 0.0

Optional keys beyond that: per link ``theta`` (fixed angle, used by prismatic joints), ``viscous``,
``coulomb`` (a number, or ``[negative, positive]`` when the directions differ), ``motor_inertia``,
``gear_ratio``, ``velocity_limit`` and ``effort_limit`` (the joint's rated speed and torque),
``name`` and ``joint_name`` (the joint's own name, as a URDF file names it) and ``frame`` (the link's
own frame in its joint frame, as a URDF link has it: an inline table of the forms of ``[tool]``,
``frame = {xyz = [0.0, 0.0, 0.1], rpy = [1.5707963267948966, 0.0, 0.0]}``); top-level ``world_name`` and
``tool_name`` (the names of the world and tool frames, a URDF's root and tip links), ``tool_parent`` and
``tool_joint_name`` (the fixed link the tool hangs from and its joint's name: a URDF's ``flange`` and
``flange-tool0``), ``left_out_links`` (the links of the URDF file the arm was read from that it does not keep,
``robot.source.left_out``); ``[[fixed_link]]`` tables (``name``, ``parent`` (the world, a link, the tool or a fixed
link before), ``joint_name`` and the pose in the parent in the forms of ``[tool]``: a URDF's ``flange`` or
``ft_frame``), and per link ``parent`` (the fixed link its joint is mounted on, UR's
``base_link_inertia``); a ``[base]`` table (same
forms as ``[tool]``) and a ``[payload]`` table (``mass``, ``com`` and ``inertia``, by default a point
mass at the tool point). Unknown keys are errors. Every error is a :class:`ConfigError` with one line
that names the file, the table and the key, e.g. ``my_arm.toml: link 2: mass must be >= 0, got -1``.

:func:`save_robot` (in :mod:`.robot_write`) writes every float with ``repr`` and angles in radians, so
``load_robot(p) == robot`` after ``save_robot(robot, p)``, bit for bit.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import stat
import tomllib
import warnings
from pathlib import Path

from .._checks import MAX_JOINTS, printable
from ..errors import InputError
from ..model import CONVENTIONS, FixedLink, Frame, Inertial, Link, ModelError, Robot, RobotSource

__all__ = ["ConfigError", "load_robot", "robot_from_dict", "robot_from_toml"]


class ConfigError(InputError):
    """A robot description is invalid. The one-line message names the file, the table and the key."""


_TOP_KEYS = ("name", "convention", "angle_unit", "gravity", "world_name", "tool_name", "tool_parent",
             "tool_joint_name", "left_out_links", "link", "tool", "base", "payload", "fixed_link")
_LINK_KEYS = ("alpha", "a", "d", "offset", "joint", "direction", "limits", "mass", "com", "inertia", "theta",
              "viscous", "coulomb", "motor_inertia", "gear_ratio", "velocity_limit", "effort_limit", "name",
              "joint_name", "frame", "parent")
_DH_KEYS = ("alpha", "a", "theta", "d")
_FRAME_KEYS = _DH_KEYS + ("convention", "xyz", "rpy", "matrix")
_PAYLOAD_KEYS = ("mass", "com", "inertia")
_FIXED_KEYS = ("name", "parent", "joint_name") + _FRAME_KEYS
_JOINTS = {"revolute": "revolute", "r": "revolute", "prismatic": "prismatic", "p": "prismatic"}
_INERTIA_HINT = '"isotropic", "rod", {cylinder = radius} or a 3x3 tensor'
_DEFAULT_GRAVITY = (0.0, 0.0, -9.81)


# ------------------------------------------------------------------------------------------------
# reading
# ------------------------------------------------------------------------------------------------
def load_robot(path, tip: str | None = None) -> Robot:
    """Read a robot description from a TOML file, or the serial chain of a URDF file.

    Parameters
    ----------
    path : str or os.PathLike
        The file. Without a ``name`` key the robot is named after the file (its stem). A file
        ending in ``.urdf`` is read by :func:`kinedyn.io.urdf_read.read_urdf` (modified DH with
        a base and a tool transform; q is the URDF's own joint positions). A name that is not a
        file but a built-in arm's (``"ur5e"``, ``"kr6_r900"``: :data:`kinedyn.model.presets.BUILTIN`)
        gives that arm, as ``--robot NAME`` does on the command line.
    tip : str, optional
        URDF only: the chain's last link (default: the only leaf reached through a moving joint).

    Returns
    -------
    Robot
        With ``.source`` (:class:`kinedyn.model.RobotSource`) saying where it came from: the file, or
        the built-in arm; for a URDF the chain, the tip, the joint names and the import's notes.

    Raises
    ------
    ConfigError
        Malformed TOML or an invalid description: one line naming the file, table and key.
    OSError
        The file cannot be read.
    """
    name = os.fspath(path)
    path = Path(name)
    if isinstance(name, str) and not path.exists():
        from ..model.presets import builtin_robot

        builtin = builtin_robot(name)
        if builtin is not None:
            if tip is not None:
                raise ConfigError(f"{name}: tip is for URDF files (a built-in arm is one chain already)")
            return builtin
    if path.suffix.lower() == ".urdf":
        from .urdf_read import read_urdf

        return read_urdf(path, tip=tip).robot
    if tip is not None:
        raise ConfigError(f"{path}: tip is for URDF files (a TOML robot file is one chain already)")
    robot = robot_from_toml(read_text_file(path), source=str(path), default_name=printable(path.stem))
    left_out = robot.source.left_out if robot.source is not None else ()   # (left_out_links)
    return robot.replace(source=RobotSource("toml", file=str(path), left_out=left_out))



def file_angle_unit(path) -> str:
    """The ``angle_unit`` a TOML robot file is written in, ``"rad"`` or ``"deg"``: the unit the command line
    types and prints that robot's angles in by default. ``"rad"`` for a URDF file, a built-in arm's name and
    ``None`` (no file). A file that is not a robot file with a valid ``angle_unit`` gives ``"rad"`` here; reading
    it as a robot says what is wrong."""
    if path is None:
        return "rad"
    path = Path(os.fspath(path))
    if path.suffix.lower() == ".urdf" or not path.is_file():
        return "rad"
    try:
        data = parse_toml(read_text_file(path), str(path))
    except (ConfigError, OSError, ValueError):
        return "rad"
    unit = data.get("angle_unit", "rad") if isinstance(data, dict) else "rad"
    return unit if unit in ("rad", "deg") else "rad"

#: The largest robot or study file read (a 200-joint robot takes some 50 kB).
MAX_FILE_BYTES = 16_000_000


def read_file_bytes(path, what: str = "a robot or study file is a few kB") -> bytes:
    """The bytes of an input file (robot, study, URDF), refused with one ConfigError line naming it
    beyond :data:`MAX_FILE_BYTES`: a regular file by its size before anything is read, anything else
    (a device, a pipe) after at most that many bytes; ``OSError`` when it cannot be read.
    ``what`` ends the message (what such a file usually weighs)."""
    def refuse():
        return ConfigError(f"{path}: larger than {MAX_FILE_BYTES / 1e6:g} MB; {what}")

    with open(path, "rb") as fh:
        st = os.fstat(fh.fileno())
        if stat.S_ISREG(st.st_mode) and st.st_size > MAX_FILE_BYTES:
            raise refuse()
        raw = fh.read(MAX_FILE_BYTES + 1)  # never more, whatever the file (or device) holds
    if len(raw) > MAX_FILE_BYTES:
        raise refuse()
    return raw


def read_text_file(path) -> str:
    """The UTF-8 text of a robot or study file, refused (ConfigError naming it) beyond
    :data:`MAX_FILE_BYTES` or when not UTF-8; ``OSError`` when it cannot be read."""
    raw = read_file_bytes(path)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (bad byte at offset {exc.start})") from None


_TOML_WHERE = re.compile(r"\s*\((?:at line (\d+), column (\d+)|at end of document)\)\s*$")


def robot_from_toml(text: str, source: str = "<string>", default_name: str = "robot") -> Robot:
    """Parse TOML text into a Robot; ``source`` names it in error messages."""
    return robot_from_dict(parse_toml(text, source), source=source, default_name=default_name)


def parse_toml(text: str, source: str) -> dict:
    """``tomllib.loads(text)`` with every failure one ConfigError naming ``source``: syntax errors with
    their line and column, integers of thousands of digits, nesting too deep for the parser."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = " ".join(str(exc).split())
        m = _TOML_WHERE.search(msg)
        if m is None:
            raise ConfigError(f"{source}: TOML syntax error: {msg}") from None
        where = f"line {m[1]}, column {m[2]}" if m[1] else "end of file"
        raise ConfigError(f"{source}: {where}: TOML syntax error: {msg[:m.start()]}") from None
    except ValueError as exc:  # an integer of more than 4300 digits
        raise ConfigError(f"{source}: unreadable value: {' '.join(str(exc).split()[:12])}") from None
    except RecursionError:  # arrays or inline tables nested hundreds deep
        raise ConfigError(f"{source}: arrays or inline tables nested too deep to read") from None


def robot_from_dict(data: dict, source: str = "<dict>", default_name: str = "robot", link_table: str = "link") -> Robot:
    """Build a Robot from a parsed description (the dict ``tomllib`` returns for the schema).

    ``source`` prefixes every error message (the file name when called by :func:`load_robot`).
    Warnings from the model (an inertia that breaks the triangle inequality) are re-issued with
    the same prefix.
    """
    ctx = _Context(source)
    ctx.link_table = link_table  # how the link tables are spelled in the file: [[link]] or [[robot.link]]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            robot = _robot(ctx, data, default_name)
        except ModelError as exc:
            raise ConfigError(f"{source}: {exc}") from None
    for w in caught:
        warnings.warn(f"{source}: {w.message}", w.category, stacklevel=2)
    return robot


class _Context:
    def __init__(self, source: str):
        self.source = source
        self.scale = None  # radians per angle unit, set once angle_unit is read
        self.link_table = "link"

    def fail(self, where: str | None, message: str):
        raise ConfigError(f"{self.source}: {where}: {message}" if where else f"{self.source}: {message}")


def _show(v, budget: int = 120) -> str:
    """A value as it is spelled in TOML (for error messages), cut to about ``budget`` characters:
    a long list shows its first items and its length, a long string or integer its ends."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        text = _toml_str(v)
    elif isinstance(v, int) and abs(v) > 10 ** 40:
        digits = len(str(abs(v))) if abs(v) < 10 ** 4000 else "thousands of"
        return f"{'-' if v < 0 else ''}{str(abs(v))[:6] if digits != 'thousands of' else ''}... ({digits} digits)"
    elif isinstance(v, list):
        items = []
        for x in v:
            items.append(_show(x, budget // 2))
            if sum(map(len, items)) > budget and len(items) < len(v):
                return "[" + ", ".join(items) + f", ... ({len(v)} items)]"
        return "[" + ", ".join(items) + "]"
    elif isinstance(v, dict):
        items = []
        for k, x in v.items():
            items.append(f"{k} = {_show(x, budget // 2)}")
            if sum(map(len, items)) > budget and len(items) < len(v):
                return "{" + ", ".join(items) + f", ... ({len(v)} keys)}}"
        return "{" + ", ".join(items) + "}"
    else:
        text = str(v)
    return text if len(text) <= budget else f"{text[:budget - 30]}...{text[-10:]} ({len(text)} characters)"


def _finite(x) -> bool:
    """math.isfinite without the OverflowError of an integer beyond the float range (which is not finite)."""
    try:
        return math.isfinite(x)
    except OverflowError:
        return False


def _check_keys(ctx, table: dict, allowed, where: str | None) -> None:
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
            hint = f"did you mean '{close[0]}'?" if close else "allowed: " + ", ".join(allowed)
            label = "unknown key" if where else "unknown top-level key"
            ctx.fail(where, f"{label} '{key}' ({hint})")


def _is_number(v) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _number(ctx, table, key, where, default=None, angle=False, label=None) -> float:
    label = label or key
    if key not in table:
        if default is None:
            ctx.fail(where, f"missing required key '{label}'")
        return float(default)
    v = table[key]
    if not _is_number(v):
        ctx.fail(where, f"{label} must be a number, got {_show(v)}")
    if not _finite(v):
        ctx.fail(where, f"{label} must be finite, got {_show(v)}"
                 + (" (beyond the range of a float, about 1.8e308)" if isinstance(v, int) else ""))
    x = float(v)
    if angle and ctx.scale == "deg":
        _warn_radians(where, label, x)
        return math.radians(x)
    return x


def _warn_radians(where, label, x: float) -> None:
    """With angle_unit = "deg", a value such as 1.5707963 is almost surely pi/2 left in radians."""
    for k, name in ((1, "pi/4"), (2, "pi/2"), (4, "pi")):
        if x != 0 and abs(abs(x) - k * math.pi / 4) < 1e-6:
            sign = "-" if x < 0 else ""
            warnings.warn(f"{where}: {label} = {x:g} deg with angle_unit = \"deg\" looks like {sign}{name} "
                          f"written in radians (did you mean {sign}{45 * k}?)", UserWarning, stacklevel=2)


def _vector(ctx, table, key, where, n, angle=False) -> list[float]:
    v = table[key]
    if not isinstance(v, list) or len(v) != n or not all(_is_number(x) for x in v):
        ctx.fail(where, f"{key} must be a list of {n} numbers, got {_show(v)}")
    if not all(_finite(x) for x in v):
        ctx.fail(where, f"{key} must be finite numbers within the float range, got {_show(v)}")
    out = [float(x) for x in v]
    return [math.radians(x) for x in out] if angle and ctx.scale == "deg" else out


def _matrix(ctx, v, key, where, n) -> list[list[float]]:
    ok = (isinstance(v, list) and len(v) == n
          and all(isinstance(r, list) and len(r) == n and all(_is_number(x) for x in r) for r in v))
    if not ok:
        ctx.fail(where, f"{key} must be a {n}x{n} list of lists of numbers, got {_show(v)}")
    if not all(_finite(x) for r in v for x in r):
        ctx.fail(where, f"{key} must be finite numbers within the float range, got {_show(v)}")
    return [[float(x) for x in r] for r in v]


def _choice(ctx, table, key, where, choices, default):
    v = table.get(key, default)
    if not isinstance(v, str) or v not in choices:
        close = difflib.get_close_matches(v, choices, n=1, cutoff=0.5) if isinstance(v, str) else []
        hint = f" (did you mean {_toml_str(close[0])}?)" if close else ""
        ctx.fail(where, f"{key} must be one of {', '.join(_toml_str(c) for c in choices)}, "
                        f"got {_show(v)}{hint}")
    return v


def _robot(ctx, data, default_name) -> Robot:
    if not isinstance(data, dict):
        ctx.fail(None, f"a robot description must be a table, got {type(data).__name__}")
    if ("motion" in data or "title" in data) and "link" not in data:
        ctx.fail(None, "this is a study file (it has a title or motions), not a robot description: "
                 "`kinedyn analyze FILE` runs it; a robot file has [[link]] tables (`kinedyn init FILE` writes one)")
    _check_keys(ctx, data, _TOP_KEYS, None)
    ctx.scale = _choice(ctx, data, "angle_unit", None, ("rad", "deg"), "rad")
    convention = _choice(ctx, data, "convention", None, CONVENTIONS, "mdh")
    name = data.get("name", default_name)
    if not isinstance(name, str):
        ctx.fail(None, f"name must be a string, got {_show(name)}")
    gravity = _vector(ctx, data, "gravity", None, 3) if "gravity" in data else list(_DEFAULT_GRAVITY)
    tables = data.get("link")
    if tables is None:
        ctx.fail(None, f"no [[{ctx.link_table}]] tables: describe at least one joint")
    if isinstance(tables, dict):
        ctx.fail(None, f"link must be an array of tables: write [[{ctx.link_table}]] (double brackets), one per joint")
    if not isinstance(tables, list) or not tables:
        ctx.fail(None, f"link must be [[{ctx.link_table}]] tables, one per joint, got {_show(tables)}")
    if len(tables) > MAX_JOINTS:
        ctx.fail(None, f"{len(tables)} [[{ctx.link_table}]] tables: a robot may have at most {MAX_JOINTS} joints")
    links = [_link(ctx, i, t) for i, t in enumerate(tables, 1)]
    tool = _frame(ctx, data["tool"], "tool") if "tool" in data else None
    base = _frame(ctx, data["base"], "base") if "base" in data else None
    payload = _payload(ctx, data["payload"]) if "payload" in data else None
    names = {}
    for key in ("world_name", "tool_name", "tool_parent", "tool_joint_name"):
        if key in data:
            if not isinstance(data[key], str):
                ctx.fail(None, f"{key} must be a string, got {_show(data[key])}")
            names[key] = data[key]
    fixed = _fixed_links(ctx, data["fixed_link"]) if "fixed_link" in data else ()
    left_out = _left_out_links(ctx, data["left_out_links"]) if "left_out_links" in data else ()
    source = RobotSource("toml", file=ctx.source, left_out=left_out) if left_out else None
    return Robot(links, convention=convention, tool=tool, base=base, gravity=gravity, name=name,
                 payload=payload, fixed_links=fixed, source=source, **names)


def _left_out_links(ctx, v) -> tuple:
    """``left_out_links``: the names of the links of the URDF file the arm was read from that it does not keep
    (``RobotSource.left_out``), a list of distinct non-empty strings."""
    if not isinstance(v, list) or not all(isinstance(x, str) and x.strip() for x in v):
        ctx.fail(None, f"left_out_links must be a list of link names (non-empty strings), got {_show(v)}")
    twice = sorted({x for x in v if v.count(x) > 1})
    if twice:
        ctx.fail(None, f"left_out_links names {_toml_str(twice[0])} twice")
    return tuple(v)


def _fixed_links(ctx, tables) -> list:
    """``[[fixed_link]]`` tables: name, parent, optional joint_name, and the pose in the parent (the forms
    of ``[tool]``; none: the parent's frame itself)."""
    if not isinstance(tables, list):
        ctx.fail(None, f"fixed_link must be [[fixed_link]] tables, got {_show(tables)}")
    out = []
    for i, t in enumerate(tables, 1):
        where = f"fixed_link {i}"
        if not isinstance(t, dict):
            ctx.fail(where, f"must be a table of keys, got {_show(t)}")
        _check_keys(ctx, t, _FIXED_KEYS, where)
        text = {}
        for key in ("name", "parent", "joint_name"):
            if key not in t and key != "joint_name":
                ctx.fail(where, f"missing required key '{key}'")
            if key in t and not isinstance(t[key], str):
                ctx.fail(where, f"{key} must be a string, got {_show(t[key])}")
            text[key] = t.get(key, "")
        pose = {k: v for k, v in t.items() if k in _FRAME_KEYS}
        frame = _frame(ctx, pose, where) if pose else Frame.identity()
        out.append(FixedLink(text["name"], text["parent"], frame, joint_name=text["joint_name"]))
    return out


def _link(ctx, i, t) -> Link:
    where = f"link {i}"
    if not isinstance(t, dict):
        ctx.fail(where, f"must be a table of keys, got {_show(t)}")
    _check_keys(ctx, t, _LINK_KEYS, where)
    for key in ("alpha", "a", "d"):
        if key not in t:
            ctx.fail(where, f"missing required key '{key}' (every DH row needs alpha, a and d)")
    joint = t.get("joint", "revolute")
    if not isinstance(joint, str) or joint.lower() not in _JOINTS:
        close = difflib.get_close_matches(joint, ("revolute", "prismatic"), n=1, cutoff=0.5) \
            if isinstance(joint, str) else []
        hint = f" (did you mean {_toml_str(close[0])}?)" if close else ""
        ctx.fail(where, f'joint must be "revolute" or "prismatic", got {_show(joint)}{hint}')
    joint = _JOINTS[joint.lower()]
    revolute = joint == "revolute"
    kw = dict(
        alpha=_number(ctx, t, "alpha", where, angle=True),
        a=_number(ctx, t, "a", where),
        d=_number(ctx, t, "d", where),
        offset=_number(ctx, t, "offset", where, default=0.0, angle=revolute),
        theta=_number(ctx, t, "theta", where, default=0.0, angle=True),
        joint=joint,
        viscous=_number(ctx, t, "viscous", where, default=0.0),
        **_coulomb(ctx, t, where),
        motor_inertia=_number(ctx, t, "motor_inertia", where, default=0.0),
        gear_ratio=_number(ctx, t, "gear_ratio", where, default=1.0),
    )
    if "direction" in t:
        v = t["direction"]
        if not (_is_number(v) and v in (1, -1)):
            ctx.fail(where, f"direction must be 1 or -1 (-1: the joint turns the other way, about -z), "
                     f"got {_show(v)}")
        kw["direction"] = int(v)
    for key in ("velocity_limit", "effort_limit"):
        if key in t:
            kw[key] = _number(ctx, t, key, where, angle=revolute and key == "velocity_limit")
            if not kw[key] > 0:
                ctx.fail(where, f"{key} must be > 0, got {_show(t[key])}")
    if "limits" in t:
        raw = t["limits"]
        lo, hi = _vector(ctx, t, "limits", where, 2)
        if lo > hi:
            ctx.fail(where, f"limits must be ordered [lower, upper], got {_show(raw)}")
        kw["limits"] = tuple(_vector(ctx, t, "limits", where, 2, angle=revolute))
    kw["inertial"] = _inertial(ctx, t, where, "mass is given but {key} is not")
    name = t.get("name", where)
    if not isinstance(name, str):
        ctx.fail(where, f"name must be a string, got {_show(name)}")
    for key in ("joint_name", "parent"):
        if key in t:
            if not isinstance(t[key], str):
                ctx.fail(where, f"{key} must be a string, got {_show(t[key])}")
            kw[key] = t[key]
    if "frame" in t:  # the link's own frame (a URDF link's) in its joint frame: the forms of [tool]
        if not isinstance(t["frame"], dict):
            ctx.fail(where, f"frame must be a table (frame = {{xyz = [x, y, z], rpy = [r, p, y]}}), "
                     f"got {_show(t['frame'])}")
        kw["frame"] = _frame(ctx, t["frame"], f"{where}: frame")
    link = Link(**kw, name=where)  # ModelError messages then start with "link i:"
    return link if name == where else link.replace(name=name)


def _coulomb(ctx, t, where) -> dict:
    """``coulomb = 0.3`` (both directions) or ``coulomb = [negative, positive]`` (N m, N)."""
    v = t.get("coulomb", 0.0)
    if isinstance(v, list):
        neg, pos = _vector(ctx, t, "coulomb", where, 2)
        return {"coulomb": pos, "coulomb_negative": neg}
    if not _is_number(v):
        ctx.fail(where, f"coulomb must be a number or [negative, positive], got {_show(v)}")
    return {"coulomb": _number(ctx, t, "coulomb", where, default=0.0)}


def _inertial(ctx, t, where, missing) -> Inertial | None:
    if "mass" not in t:
        for key in ("com", "inertia"):
            if key in t:
                ctx.fail(where, f"{key} is given but mass is not (add mass = <kg>)")
        return None
    mass = _number(ctx, t, "mass", where)
    if "com" not in t:
        ctx.fail(where, missing.format(key="com") + " (com = [x, y, z] in this link's frame, m)")
    com = _vector(ctx, t, "com", where, 3)
    if "inertia" not in t:
        ctx.fail(where, missing.format(key="inertia") + f" (inertia = {_INERTIA_HINT})")
    return Inertial.from_spec(mass, com, _inertia_spec(ctx, t["inertia"], where), where=where)


def _inertia_spec(ctx, v, where):
    if isinstance(v, str):
        if v in ("isotropic", "rod"):
            return v
        if v == "cylinder":
            ctx.fail(where, 'inertia "cylinder" needs a radius: write inertia = {cylinder = <radius in m>}')
        close = difflib.get_close_matches(v, ("isotropic", "rod", "cylinder"), n=1, cutoff=0.5)
        hint = f" (did you mean {_toml_str(close[0])}?)" if close else ""
        ctx.fail(where, f"inertia must be {_INERTIA_HINT}, got {_show(v)}{hint}")
    if isinstance(v, dict):
        if list(v) != ["cylinder"]:
            ctx.fail(where, f"inertia table must be {{cylinder = radius}}, got {_show(v)}")
        r = _number(ctx, v, "cylinder", where, label="inertia.cylinder")
        if r < 0:
            ctx.fail(where, f"inertia.cylinder radius must be >= 0, got {_show(v['cylinder'])}")
        return {"cylinder": r}
    if isinstance(v, list):
        return _matrix(ctx, v, "inertia", where, 3)
    ctx.fail(where, f"inertia must be {_INERTIA_HINT}, got {_show(v)}")


def _frame(ctx, t, where) -> Frame:
    if not isinstance(t, dict):
        ctx.fail(None, f"{where} must be a table [{where}], got {_show(t)}")
    _check_keys(ctx, t, _FRAME_KEYS, where)
    forms = [name for name, keys in (("a DH row", _DH_KEYS + ("convention",)), ("xyz/rpy", ("xyz", "rpy")),
                                      ("matrix", ("matrix",))) if any(k in t for k in keys)]
    if not forms:
        ctx.fail(where, "empty table: give a DH row (alpha, a, theta, d), xyz = [x, y, z] with "
                        "optional rpy = [roll, pitch, yaw], or matrix = 4x4")
    if len(forms) > 1:
        ctx.fail(where, f"give one form only, got {' and '.join(forms)} (keys {', '.join(t)})")
    if forms[0] == "a DH row":
        conv = _choice(ctx, t, "convention", where, CONVENTIONS, "mdh")
        # alpha, a and d are required, as in a [[link]] row (a forgotten `a` would silently make a 0 m
        # tool); theta is optional.
        vals = [_number(ctx, t, k, where, default=0.0 if k == "theta" else None, angle=k in ("alpha", "theta"))
                for k in _DH_KEYS]
        return Frame.from_dh(*vals, convention=conv, where=where)
    if forms[0] == "xyz/rpy":
        xyz = _vector(ctx, t, "xyz", where, 3) if "xyz" in t else [0.0, 0.0, 0.0]
        rpy = _vector(ctx, t, "rpy", where, 3, angle=True) if "rpy" in t else [0.0, 0.0, 0.0]
        return Frame.from_xyz_rpy(xyz, rpy, where=where)
    return Frame.from_matrix(_matrix(ctx, t["matrix"], "matrix", where, 4), where=where)


def _payload(ctx, t) -> Inertial:
    where = "payload"
    if not isinstance(t, dict):
        ctx.fail(None, f"payload must be a table [payload], got {_show(t)}")
    _check_keys(ctx, t, _PAYLOAD_KEYS, where)
    if "mass" not in t:
        ctx.fail(where, "missing required key 'mass'")
    t = dict(t)
    t.setdefault("com", [0.0, 0.0, 0.0])
    t.setdefault("inertia", [[0.0] * 3 for _ in range(3)])
    return _inertial(ctx, t, where, "{key} missing")


def _toml_str(s: str) -> str:
    out = ['"']
    for ch in s:
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)
