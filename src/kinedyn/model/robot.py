"""The robot description: an ordered chain of links plus base, tool and gravity. Frozen."""

from __future__ import annotations

import dataclasses
import functools
import html
import math
from dataclasses import dataclass

import numpy as np

from .._checks import MAX_JOINTS
from ._keyed import Keyed
from ._validate import ModelError, finite_array, name_text, readonly
from .chain import joint_frames
from .frame import FixedLink, Frame, _as_frame
from .link import Inertial, Link
from .source import RobotSource

CONVENTIONS = ("mdh", "dh")

#: A Robotics Toolbox robot's method or attribute -> the kinedyn call that does its job.
_TOOLBOX_NAMES = {
    "fkine": "kd.fk(robot, q)", "fkine_all": "kd.fk_frames(robot, q)", "jacob0": "kd.jacobian(robot, q)",
    "ikine_a": "kd.ik(robot, T)", "ikine_LM": "kd.ik(robot, T, method='numeric', q0=q0)",
    "rne": "kd.rnea(robot, q, qd, qdd)", "inertia": "kd.mass_matrix(robot, q)",
    "coriolis": "kd.coriolis_matrix(robot, q, qd)", "gravload": "kd.gravity_torque(robot, q)",
    "accel": "kd.forward_dynamics(robot, q, qd, tau)", "fdyn": "kd.simulate(robot, q0, duration=T_end)",
    "manipulability": "kd.manipulability(robot, q)", "plot": "kd.viz.plot_arm(robot, q)",
    "n": "robot.dof", "qlim": "robot.joint_limits",
}


@dataclass(frozen=True, eq=False)
class Robot(Keyed):
    """A serial arm: links base to tip, a tool frame, a base frame and gravity.

    Parameters
    ----------
    links : sequence of Link
        One per joint, base to tip.
    convention : {"mdh", "dh"}
        Modified (Craig) or standard DH, for every row.
    tool : Frame or array_like (4, 4), optional
        Pose of the tool point in the last link's frame (identity by default).
    base : Frame or array_like (4, 4), optional
        Pose of the arm's base frame in the world (identity by default).
    gravity : array_like (3,)
        Gravity acceleration in the world frame, m/s^2; default (0, 0, -9.81).
    name : str
    payload : Inertial or None
        A rigid payload fixed to the tool frame (expressed in the tool frame).
    source : RobotSource or None
        Where the robot came from (a URDF file with its chain, tip and import notes; a TOML file; a
        built-in arm), set by :func:`kinedyn.load_robot`; None for a robot built in code. Not part of
        equality.
    world_name, tool_name : str
        The names of the world frame and the tool frame, where they have their own (a URDF's root
        link and tip link, ``base_link`` and ``tool0``: kept by the import, written back by the URDF
        export and the TOML writer); "" (default): none, the export calls them ``world`` and ``tool``.
        Part of equality, as the links' names are.
    fixed_links : sequence of FixedLink
        Named frames fixed to the arm (a URDF's ``flange``, ``base_link_inertia``, ``ft_frame``): kept by the
        URDF import, written back by the URDF export and the TOML writer; not used by the kinematics or
        dynamics. Default: none.
    tool_parent, tool_joint_name : str
        Where the tool frame hangs, where it is not the last link itself (a URDF's ``tool0`` under its
        ``flange``): a fixed link on the last link (through fixed links only); and the name of the fixed
        joint that holds the tool (UR's ``flange-tool0``). Kept by the URDF import and written back by the
        URDF export and the TOML writer; "" (default): the tool hangs from the last link on a joint the
        export calls ``tool_joint``.

    :meth:`replace` keeps these names true: a new tool drops ``tool_name``, ``tool_parent`` and
    ``tool_joint_name`` (they named the file's tip link) unless given again, and the fixed links on the old
    tool stay where they were on the arm; a new base moves the fixed links the arm stands on with it; new
    links, as many as before, take the fixed links, the link parents and a tool named after the last link
    with them by position.

    Attributes ``alpha, a, d, theta, offset`` are (n,) arrays of the DH columns, ``direction`` an
    (n,) float array of +1 and -1 (the DH joint variable is ``offset + direction * q``, see
    :meth:`dh_joint_values`) and ``revolute`` an (n,) bool mask, all read-only; ``joint_frames`` is
    the chain in the joint-frame form the kinematics and dynamics walk
    (:class:`kinedyn.model.chain.JointFrames`). A Robot never changes; methods such as
    :meth:`with_payload` return a new one.
    """

    links: tuple
    convention: str = "mdh"
    tool: Frame | np.ndarray | None = None
    base: Frame | np.ndarray | None = None
    gravity: np.ndarray = (0.0, 0.0, -9.81)
    name: str = "robot"
    payload: Inertial | None = None
    source: RobotSource | None = None
    world_name: str = ""
    tool_name: str = ""
    fixed_links: tuple = ()
    tool_parent: str = ""
    tool_joint_name: str = ""

    def __post_init__(self):
        if self.convention not in CONVENTIONS:
            raise ModelError(f"convention must be 'mdh' or 'dh', got {self.convention!r}")
        links = tuple(self.links)
        if not links:
            raise ModelError("a robot needs at least one link")
        if len(links) > MAX_JOINTS:
            raise ModelError(f"a robot may have at most {MAX_JOINTS} joints, got {len(links)}")
        named = []
        for i, link in enumerate(links, 1):
            if not isinstance(link, Link):
                raise ModelError(f"link {i}: expected a Link, got {type(link).__name__}")
            named.append(link if link.name else dataclasses.replace(link, name=f"link {i}"))
        object.__setattr__(self, "links", tuple(named))
        object.__setattr__(self, "tool", _as_frame(self.tool, "tool"))
        object.__setattr__(self, "base", _as_frame(self.base, "base"))
        object.__setattr__(self, "gravity", finite_array(self.gravity, (3,), "gravity"))
        object.__setattr__(self, "name", name_text(str(self.name), "name"))
        for key in ("world_name", "tool_name", "tool_parent", "tool_joint_name"):
            if not isinstance(getattr(self, key), str):
                raise ModelError(f"{key} must be a string, got {getattr(self, key)!r}")
            name_text(getattr(self, key), key)
        if self.payload is not None and not isinstance(self.payload, Inertial):
            raise ModelError("payload must be an Inertial")
        if self.source is not None and not isinstance(self.source, RobotSource):
            raise ModelError(f"source must be a RobotSource, got {type(self.source).__name__}")
        object.__setattr__(self, "fixed_links", _fixed_links(self.fixed_links, named, self.world_name,
                                                           self.tool_name))
        _check_mounts(named, self.fixed_links, self.world_name, self.tool_name, self.tool_parent)
        for key in ("alpha", "a", "d", "theta", "offset", "direction"):
            object.__setattr__(self, key, readonly([float(getattr(lk, key)) for lk in named]))
        mask = np.array([lk.is_revolute for lk in named])
        mask.setflags(write=False)
        object.__setattr__(self, "revolute", mask)
        object.__setattr__(self, "joint_frames", joint_frames(named, self.convention, self.tool.matrix))

    # -- shape -----------------------------------------------------------------------------------
    @property
    def dof(self) -> int:
        """Number of joints n."""
        return len(self.links)

    @property
    def T_tool(self) -> np.ndarray:
        """Pose (4, 4) of the tool in the last link's frame."""
        return self.tool.matrix

    @property
    def T_world_base(self) -> np.ndarray:
        """Pose (4, 4) of the arm's base frame in the world."""
        return self.base.matrix

    @functools.cached_property
    def has_reversed_joints(self) -> bool:
        """True when some joint turns the other way (``direction = -1``); kept with this robot (the
        single-pose IK asks on every call)."""
        return bool(np.any(self.direction < 0))

    def dh_joint_values(self, q) -> np.ndarray:
        """The DH joint variables (..., n) at joint positions q (..., n): theta_i (revolute) or
        d_i (prismatic) less the fixed part, ``offset + direction * q``."""
        return self.offset + self.direction * np.asarray(q, dtype=float)

    def joint_values_from_dh(self, x) -> np.ndarray:
        """Joint positions q (..., n) at DH joint variables x (..., n), ``direction * (x - offset)``:
        the inverse of :meth:`dh_joint_values` (used where a closed form solves for theta)."""
        return self.direction * (np.asarray(x, dtype=float) - self.offset)

    @functools.cached_property
    def joint_limits(self) -> np.ndarray:
        """(n, 2) lower and upper limits; -inf/inf where a joint has none (read-only, made once: every
        IK result asks for it)."""
        out = np.array([lk.limits if lk.limits is not None else (-math.inf, math.inf)
                        for lk in self.links], dtype=float)
        out.setflags(write=False)
        return out

    @functools.cached_property
    def ik_geometry(self):
        """The arm's closed-form IK geometry (which closed forms it has, and why not the others),
        worked out on first use and kept with this robot; see :func:`kinedyn.kinematics.ik_geometry`."""
        from ..kinematics.inverse_geometry import ik_geometry

        return ik_geometry(self)

    @property
    def has_inertia(self) -> bool:
        """True when every link has mass properties (needed for dynamics)."""
        return all(lk.inertial is not None for lk in self.links)

    @property
    def reach(self) -> float:
        """An upper bound on the distance from the base origin to the tool point (m), revolute part."""
        total = sum(abs(lk.a) + abs(lk.d) for lk in self.links)
        return float(total + np.linalg.norm(self.T_tool[:3, 3]))

    @property
    def T_world_upright(self) -> np.ndarray:
        """The base frame ``T_world_base`` (4, 4), turned half a turn about its x axis when its z axis
        points down (against gravity's "up", or the world's z without gravity): the frame in which the
        default IK points are placed "above" the base and the workspace is drawn. A URDF arm whose first
        joint frame is written upside down (``rpy="3.1416 0 0"``) gets such a DH base frame."""
        T = np.asarray(self.T_world_base, dtype=float)
        up = -self.gravity if np.linalg.norm(self.gravity) > 0 else np.array([0.0, 0.0, 1.0])
        return T @ np.diag([1.0, -1.0, -1.0, 1.0]) if T[:3, 2] @ up < 0 else T

    # -- new robots from this one ------------------------------------------------------------------
    def replace(self, **changes) -> Robot:
        """A new robot with some fields changed (``dataclasses.replace``), the names and frames that
        describe what changed kept true (see the class docstring):

        - a new ``tool`` (another pose) drops ``tool_name``, ``tool_parent`` and ``tool_joint_name`` unless
          they are given too: the tool is no longer the file's tip link. Fixed links hung on the old tool
          are hung on the last link where they were (a camera on the old ``tool0`` stays on the arm);
        - a new ``base`` moves the fixed links the arm stands on (``links[0].parent`` and the fixed links
          it hangs from) with the arm; the world keeps its name (the root link is the world) and what else
          is fixed to it;
        - new ``links``, as many as before: fixed links on a link and a ``tool_name`` that named the last
          link follow the renamed links by position (not when ``fixed_links`` or ``tool_name`` are given);
          each new link brings its own ``frame`` and ``parent``. With another number of links, a
          ``tool_name`` that named the last link is dropped.

        ``robot.source`` then says what was changed since the file was read (:class:`RobotSource`).
        """
        return dataclasses.replace(self, **_kept_true(self, changes))

    def named_anchor(self, name: str) -> tuple[str, np.ndarray]:
        """Where a named frame is fixed: ``(anchor, T)``, ``anchor`` the world's, a link's or the tool's
        name (as :attr:`world_name`, ``Link.name``, :attr:`tool_name`, with "world" and "tool" where those
        are ""), and T (4, 4) the frame's pose in the anchor's frame (the world frame; a link's own frame,
        ``Link.frame``; the tool frame), through the fixed links it hangs from. ``name`` is an anchor
        itself or a fixed link's name."""
        fixed = {fl.name: fl for fl in self.fixed_links}
        T = np.eye(4)
        while name in fixed:
            fl = fixed[name]
            T = np.asarray(fl.frame.matrix, dtype=float) @ T
            name = fl.parent
        return name, T

    def with_payload(self, mass, com=(0.0, 0.0, 0.0), inertia=None) -> Robot:
        """A new robot carrying a payload fixed to the tool frame.

        ``com`` is in the tool frame; ``inertia`` (3, 3) about the com (a point mass by default).
        """
        inertia = np.zeros((3, 3)) if inertia is None else inertia
        return self.replace(payload=Inertial(mass, com, inertia, where="payload"))

    # -- display ---------------------------------------------------------------------------------
    def dh_rows(self) -> list[dict]:
        """The DH table as a list of dicts (one per joint, then the tool row when it is DH)."""
        rows = []
        for i, lk in enumerate(self.links, 1):
            rows.append(dict(i=i, alpha=lk.alpha, a=lk.a, d=lk.d, theta=lk.theta, offset=lk.offset,
                             joint=lk.joint, direction=lk.direction))
        return rows

    def dh_table(self, deg: bool = False) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
        """The DH table as printed, as text cells: ``(header, rows)``, one row per joint and one for a
        DH tool (angles as pi fractions where exact, or in degrees with ``deg``; the joint variable written
        into theta or d, as ``-q2`` for a joint that turns the other way)."""

        def num(x):  # a length, m
            return f"{x:.6g}"

        def ang(x):  # an angle: degrees, or a multiple of pi where it is one (pi/2, -2 pi, 3 pi/4)
            return f"{math.degrees(x):.6g}" if deg else pi_multiple(x)

        def plus(x, f):  # " + 0.5", " - pi/2", or "" for 0
            return "" if not x else (f" - {f(-x)}" if x < 0 else f" + {f(x)}")

        mdh = self.convention == "mdh"
        head = ("i", "alpha_{i-1}", "a_{i-1}", "d_i", "theta_i", "type", "limits", "mass",
                "inertia") if mdh else ("i", "theta_i", "d_i", "a_i", "alpha_i", "type", "limits",
                                        "mass", "inertia")
        # the revolute limits in one form for the whole table: multiples of pi only where every one is
        revolute = [lk.limits if lk.is_revolute and lk.limits is not None else (0.0, 0.0) for lk in self.links]
        flat = [f"{math.degrees(x):.6g}" for r in revolute for x in r] if deg else \
            pi_multiples([x for r in revolute for x in r])
        limit_text = list(zip(flat[::2], flat[1::2], strict=True))
        body = []
        for i, lk in enumerate(self.links, 1):
            var = f"q{i}" if lk.direction > 0 else f"-q{i}"  # the joint turns the other way
            if lk.is_revolute:
                th = var + plus(lk.offset + lk.theta, ang)
                d = num(lk.d)
            else:
                th = ang(lk.theta)
                d = var + plus(lk.offset + lk.d, num)
            if lk.limits is None:
                lim = "-"
            else:
                lo, hi = (limit_text[i - 1] if lk.is_revolute else (num(lk.limits[0]), num(lk.limits[1])))
                lim = f"[{lo}, {hi}]"
            mass = "-" if lk.inertial is None else f"{lk.inertial.mass:g}"
            inert = "-" if lk.inertial is None else (
                lk.inertial.model if lk.inertial.model != "cylinder"
                else f"cylinder r={lk.inertial.radius:g}")
            if mdh:
                row = (str(i), ang(lk.alpha), num(lk.a), d, th)
            else:
                row = (str(i), th, d, num(lk.a), ang(lk.alpha))
            body.append(row + ("R" if lk.is_revolute else "P", lim, mass, inert))
        if self.tool.kind == "dh" and self.tool.values[4] == self.convention:
            al, a, th, d = self.tool.values[:4]
            tool_row = (("tool", ang(al), num(a), num(d), ang(th)) if mdh
                        else ("tool", ang(th), num(d), num(a), ang(al)))
            body.append(tool_row + ("fixed", "-", "-", "-"))
        return head, body

    def summary_lines(self, deg: bool = False) -> list[str]:
        """What ``str(robot)`` shows under its heading, line by line: the DH table (:meth:`dh_table`,
        set by :func:`kinedyn._text.text_table`), then the tool and base frames when not in the table or
        not the identity, gravity, and the payload when there is one. Angles in rad (pi fractions where
        exact), or in degrees with ``deg``."""
        from .._text import text_table

        out = text_table(*self.dh_table(deg=deg), left=(), rule=True)
        tool_in_table = self.tool.kind == "dh" and self.tool.values[4] == self.convention
        unit = "deg" if deg else "rad"
        for label, frame in (("tool", self.tool), ("base", self.base)):
            if frame.is_identity or (label == "tool" and tool_in_table):
                continue
            xyz, rpy = frame.as_xyz_rpy()
            out.append(f"{label}: xyz = {_fmt_vec(xyz)} m, rpy = {_fmt_vec(np.degrees(rpy) if deg else rpy)} {unit}")
        out.append(f"gravity: {_fmt_vec(self.gravity)} m/s^2")
        if self.payload is not None:
            out.append(f"payload: {self.payload.mass:g} kg at {_fmt_vec(self.payload.com)} (tool frame)")
        return out + self.frame_name_lines()

    def frame_name_lines(self) -> list[str]:
        """The world's, the tool's and the fixed links' own names (a URDF's root, tip, ``flange``...), as
        :meth:`summary_lines` ends with them, wrapped at 106 characters; none for a robot without them."""
        if not (self.world_name or self.tool_name or self.fixed_links):
            return []
        import textwrap

        tool = self.tool_name or "tool"
        if self.tool_parent or self.tool_joint_name:
            tool += " (" + ", ".join(([f"on {self.tool_parent}"] if self.tool_parent else []) +
                                     ([f"joint {self.tool_joint_name}"] if self.tool_joint_name else [])) + ")"
        text = f"named frames: world = {self.world_name or 'world'}, tool = {tool}"
        if self.fixed_links:
            text += f"; fixed links: {', '.join(f'{fl.name} (on {fl.parent})' for fl in self.fixed_links)}"
        return textwrap.wrap(text, width=106, subsequent_indent="  ", break_on_hyphens=False, break_long_words=False)

    def __str__(self) -> str:
        conv = "modified DH (Craig)" if self.convention == "mdh" else "standard DH"
        return "\n".join([f"{self.name}: {self.dof} joints, {conv}"] + ["  " + line for line in self.summary_lines()])

    def __repr__(self) -> str:
        return f"Robot(name={self.name!r}, dof={self.dof}, convention={self.convention!r})"

    def _repr_html_(self) -> str:
        head, rows = self.dh_table()
        th = "".join(f"<th>{html.escape(h)}</th>" for h in head)
        trs = "".join("<tr>" + "".join(f"<td>{html.escape(c.strip())}</td>" for c in r) + "</tr>"
                      for r in rows)
        conv = "modified DH (Craig)" if self.convention == "mdh" else "standard DH"
        return (f"<div><b>{html.escape(self.name)}</b>: {self.dof} joints, {conv}"
                f"<table><thead><tr>{th}</tr></thead><tbody>{trs}</tbody></table></div>")

    def __getattr__(self, name):
        """Only for a missing attribute: a Robotics Toolbox method name gets the kinedyn call that does
        its job (docs/tutorial.md, "Coming from the Robotics Toolbox / MATLAB")."""
        call = _TOOLBOX_NAMES.get(name)
        where = f": kinedyn calls functions, {call} (docs/tutorial.md)" if call else ""
        raise AttributeError(f"'Robot' object has no attribute {name!r}{where}")

    # -- equality (Keyed: == and hash by this key) -------------------------------------------------
    def _key(self):  # source (where it came from) is not part of what the robot is
        return (self.links, self.convention, self.tool, self.base, self.gravity.tobytes(), self.name,
                self.payload, self.world_name, self.tool_name, self.fixed_links, self.tool_parent,
                self.tool_joint_name)


def _fixed_links(fixed, links, world_name, tool_name) -> tuple:
    """The robot's fixed links as a tuple, checked: FixedLink each, names unique and not a link's, the world's
    or the tool's, each parent known (the world, a link, the tool, or a fixed link before it)."""
    if isinstance(fixed, FixedLink) or not hasattr(fixed, "__iter__"):
        raise ModelError(f"fixed_links must be a sequence of FixedLink, got {type(fixed).__name__}")
    fixed = tuple(fixed)
    names = {lk.name for lk in links}
    ends = {world_name or "world", tool_name or "tool"}
    known = names | ends
    for fl in fixed:
        if not isinstance(fl, FixedLink):
            raise ModelError(f"fixed_links: expected a FixedLink, got {type(fl).__name__}")
        if fl.name in known:
            raise ModelError(f"fixed link {fl.name!r}: the name is taken (by a link, the world, the tool or another "
                             "fixed link)")
        if fl.parent not in known:
            raise ModelError(f"fixed link {fl.name!r}: parent {fl.parent!r} is not the world, a link, the tool or a "
                             "fixed link before it")
        known.add(fl.name)
    return fixed


def _check_mounts(links, fixed, world_name, tool_name, tool_parent) -> None:
    """Each link's ``parent`` a fixed link hanging from the link before it (the world for link 1), the
    ``tool_parent`` one hanging from the last link, or ModelError."""
    by_name = {fl.name: fl for fl in fixed}

    def anchor(name):
        while name in by_name:
            name = by_name[name].parent
        return name

    world, tool = world_name or "world", tool_name or "tool"
    for i, lk in enumerate(links):
        if not lk.parent:
            continue
        before = world if i == 0 else links[i - 1].name
        what = "the world" if i == 0 else f"link {before!r}"
        if lk.parent not in by_name or anchor(lk.parent) != before:
            raise ModelError(f"link {i + 1} ({lk.name}): parent {lk.parent!r} must be a fixed link on {what} "
                             "(the joint is mounted on it)")
    if tool_parent:
        last = links[-1].name
        if tool_parent not in by_name or anchor(tool_parent) != last or last == tool:
            raise ModelError(f"tool_parent {tool_parent!r} must be a fixed link on the last link {last!r} (the tool "
                             "hangs from it), and the tool not the last link itself")


def _kept_true(robot, changes) -> dict:
    """``changes`` to ``robot`` (:meth:`Robot.replace`) with the names and frames that described what they
    change brought along: see :meth:`Robot.replace`."""
    changes = dict(changes)
    fixed = list(changes.get("fixed_links", robot.fixed_links))
    replaced = []
    if "tool" in changes and not np.array_equal(_as_frame(changes["tool"], "tool").matrix, robot.T_tool):
        replaced.append("tool")
        for key in ("tool_name", "tool_parent", "tool_joint_name"):
            changes.setdefault(key, "")
        old = robot.tool_name or "tool"
        if "fixed_links" not in changes and old not in {lk.name for lk in robot.links}:
            last = robot.links[-1]
            on_tool = _tool_in_own_frame(robot)  # the old tool in the last link's own frame
            fixed = [FixedLink(fl.name, last.name, _pose(on_tool @ fl.frame.matrix), fl.joint_name)
                     if fl.parent == old else fl for fl in fixed]
    if "base" in changes and not np.array_equal(_as_frame(changes["base"], "base").matrix, robot.T_world_base):
        replaced.append("base")
        if "fixed_links" not in changes:
            move = _as_frame(changes["base"], "base").matrix @ np.linalg.inv(robot.T_world_base)
            carried = set()
            name = robot.links[0].parent
            by_name = {fl.name: fl for fl in fixed}
            while name in by_name:
                carried.add(name)
                name = by_name[name].parent
            fixed = [FixedLink(fl.name, fl.parent, _pose(move @ fl.frame.matrix), fl.joint_name)
                     if fl.name in carried and fl.parent == name else fl for fl in fixed]
    if "links" in changes:
        new = list(changes["links"])
        if len(new) == robot.dof and all(isinstance(lk, Link) for lk in new):
            renamed = {old.name: (lk.name or f"link {i}")
                       for i, (old, lk) in enumerate(zip(robot.links, new, strict=True), 1)
                       if old.name != (lk.name or f"link {i}")}
            if renamed:
                replaced.append("links")
                if "fixed_links" not in changes:
                    fixed = [dataclasses.replace(fl, parent=renamed.get(fl.parent, fl.parent)) for fl in fixed]
                if "tool_name" not in changes and robot.tool_name == robot.links[-1].name:
                    changes["tool_name"] = renamed.get(robot.tool_name, robot.tool_name)
        elif len(new) != robot.dof:
            replaced.append("links")
            if "tool_name" not in changes and robot.tool_name == robot.links[-1].name:
                changes["tool_name"] = ""  # it named the last link, which is another one now
    if fixed != list(robot.fixed_links) and "fixed_links" not in changes:
        changes["fixed_links"] = tuple(fixed)
    source = changes.get("source", robot.source)
    if replaced and source is not None and "source" not in changes and source.kind == "urdf":
        changes["source"] = dataclasses.replace(source, changed=tuple(dict.fromkeys(source.changed + tuple(replaced))))
    return changes


def _pose(T) -> Frame:
    """A fixed link's new pose (4, 4) as a Frame written as xyz and rpy, as the URDF import writes them."""
    from ..transforms import matrix_to_rpy

    T = np.where(np.abs(T) < 1e-15, 0.0, T)
    return Frame.from_xyz_rpy(T[:3, 3] + 0.0, matrix_to_rpy(T[:3, :3]) + 0.0, where="fixed link")


def _tool_in_own_frame(robot) -> np.ndarray:
    """The tool (4, 4) in the last link's own frame (``Link.frame``, or its joint frame: the frame a fixed link
    on the last link is given in)."""
    from ..transforms import dh_matrix, invert

    lk = robot.links[-1]
    own = np.eye(4) if lk.frame is None else np.asarray(lk.frame.matrix, dtype=float)
    dh = np.eye(4) if robot.convention == "mdh" else dh_matrix(lk.alpha, lk.a, 0.0, 0.0, "dh")
    return invert(own) @ dh @ robot.T_tool


def pi_multiple(x: float) -> str:
    """An angle ``x`` (rad) as text: ``pi/2``, ``-pi``, ``-2 pi``, ``3 pi/4`` where it is k pi/n (n = 1, 2,
    3, 4, 6) to 1e-9 in k, else to 6 digits (a full turn either way, the UR arms' limits, is
    ``[-2 pi, 2 pi]``, not ``[-6.28319, 6.28319]``)."""
    for den in (1, 2, 3, 4, 6):
        k = x * den / math.pi
        if abs(k - round(k)) < 1e-9 and round(k) != 0:
            k = round(k)
            text = ("-" if k < 0 else "") + ("" if abs(k) == 1 else f"{abs(k)} ") + "pi"
            return text if den == 1 else f"{text}/{den}"
    return f"{x:.6g}"


def pi_multiples(xs) -> list[str]:
    """Angles ``xs`` (rad) written in one form, for a column that shows them together (the DH table's
    limits): each as :func:`pi_multiple` where every one is a multiple of pi there (or 0), else each to 6
    digits (the KR 6's ``[-1.74533, 2.35619]``, not ``[-1.74533, 3 pi/4]``)."""
    forms = [pi_multiple(float(x)) for x in xs]
    if all("pi" in f or float(x) == 0.0 for f, x in zip(forms, xs, strict=True)):
        return forms
    return [f"{float(x):.6g}" for x in xs]


def _fmt_vec(v) -> str:
    return "(" + ", ".join(f"{float(x):.6g}" for x in v) + ")"
