"""URDF import: a serial chain of a URDF file as a kinedyn arm (modified DH, base and tool).

:func:`read_urdf` reads the file with the standard library's expat parser, refusing document type
declarations and entities (so no entity expansion and no external files), and builds:

- the chain from the root link to ``tip`` (by default the only leaf, else as :func:`_default_tip`
  says: leaves behind mimic joints step aside, then the leaf whose chain of moving joints holds every
  other leaf's, e.g. the tool past a camera fixed on the wrist, with ``tool0`` taken among leaves fixed
  to the same last link; a gripper's finger or a tie is an error listing the leaves);
  revolute, continuous and prismatic joints move, fixed joints are merged into the link before;
- a modified-DH table for the chain's joint axes (:func:`kinedyn.kinematics.mdh_fit.mdh_from_axes`),
  each z axis along the URDF joint axis, so q is the file's own joint position (same zero, same
  direction, same limits): where the axis mostly points the negative way in its joint's frame
  (its largest component is negative, ``<axis xyz="0 0 -1"/>``), the DH z axis is its opposite and
  the link has ``direction = -1`` (the joint turns the other way), so frames are not flipped;
- velocity and effort limits (``<limit velocity= effort=>``; 0, URDF's "unknown", is none) as the
  links' ``velocity_limit`` and ``effort_limit``;
- the base transform (the URDF root link is the world) and the tool transform (the tip link);
- each link's inertial (mass, centre of mass, inertia tensor) merged over the URDF links it carries
  and re-expressed in its DH link frame; links off the chain behind a moving joint are carried
  with that joint held (``URDFArm.held``: at 0, a ``<mimic>`` joint where the chain's q = 0 puts it,
  ``multiplier * value + offset``), a note per chain link saying which joints, at which values, and what
  that does to the dynamics (the mass is included as fixed; a ``<mimic>`` of a chain joint does not move
  with it, and the coupling's torque on that joint is not modelled), but links that keep one pose on a
  chain link whatever q is move with it exactly (``URDFArm.followers``);
- names and frames: DH link i is named after the child link of the chain's joint i, its
  ``joint_name`` is joint i's name and its ``frame`` is that URDF link's frame in the DH frame; the
  robot's ``world_name`` and ``tool_name`` are the root and tip links, and its ``fixed_links`` the links
  on fixed joints that are not behind a moving joint off the chain; a joint whose parent is such a fixed
  link (UR's ``base_link_inertia``) has it as its ``Link.parent``, the tool's as ``tool_parent``, with the
  tool joint's name as ``tool_joint_name`` (the URDF export writes all of them back, each link at its own
  frame under its own parent: the same tree); the links that are not kept (behind moving joints off the
  chain) are named in one note and in ``robot.source.left_out``;
- ``robot.source`` (:class:`kinedyn.model.RobotSource`): the file, the chain root to tip, whether
  the tip was given, the joint names and the notes, so the arm says where it came from.

Refused with one line naming the file, the line, the joint or link and the problem: floating and
planar joints, mimic joints on the chain, closed loops, several roots, xacro macros and ${...} expressions. Visuals,
collisions (meshes; mesh files are never opened), materials, ``<gazebo>``, ``<ros2_control>`` and
``<safety_controller>`` are ignored with a note; of a ``<transmission>`` only the mechanicalReduction
is read. A file larger than 16 MB is
refused before it is read (:func:`kinedyn.io.config.read_file_bytes`). URDF has no gravity: the arm gets (0, 0, -9.81)
m/s^2 in the root link's frame.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree as ET
from xml.parsers import expat

import numpy as np

from ..errors import InputError
from ..kinematics.mdh_fit import mdh_from_axes
from ..model import FixedLink, Frame, Inertial, Link, ModelError, Robot, RobotSource
from ..transforms import invert, matrix_to_rpy, rpy_to_matrix
from .config import ConfigError, read_file_bytes
from .urdf_chain import choose_chain
from .urdf_offchain import MOVING as _MOVING
from .urdf_offchain import follower_notes, held_notes, held_values, read_mimics, rigid_followers, top_joints, tree_poses

__all__ = ["URDFArm", "read_urdf", "robot_from_urdf"]

_JOINT_TYPES = _MOVING + ("fixed", "floating", "planar")


@dataclass(frozen=True, eq=False)
class URDFArm:
    """A URDF chain read as a kinedyn arm.

    Attributes
    ----------
    robot : Robot
        The arm: modified DH, base (DH frame 0 in the root link's frame), tool (the tip link in DH
        frame n), limits, friction and inertials.
    joints : tuple of str
        The URDF names of the chain's moving joints, base to tip (joint i is q[i - 1]).
    root, tip : str
        The URDF root link (the world frame) and the chain's last link (the tool frame).
    link_frames : dict
        For every URDF link: ``(k, T)`` with k the index into :func:`kinedyn.fk_frames`'s frames
        (0 the base, i the DH frame of link i) and T (4, 4) the link's fixed pose in that frame.
    notes : tuple of str
        What was ignored or changed on the way (meshes, held joints, velocity limits, ...).
    source : str
        The file name (or "<string>").
    held : dict
        The moving joints off the chain and the value each is held at (rad, m): 0, or for a ``<mimic>``
        joint ``multiplier * value + offset`` of the joint it names (0 for a chain joint: where q = 0
        puts it; the held value for a joint off the chain). The links behind them ride fixed on the
        chain, as Pinocchio's model with those joints locked at these values has them.
    followers : dict
        The ``<mimic>`` joints off the chain whose links keep one pose on a chain link whatever q is
        (on the axis of the chain joint they follow, turning with it or against it): joint -> the URDF
        link they move with, exactly (not held).
    """

    robot: Robot
    joints: tuple
    root: str
    tip: str
    link_frames: dict
    notes: tuple
    source: str
    held: dict
    followers: dict

    def link_poses(self, q) -> dict:
        """Pose (..., 4, 4) of every URDF link in the root link's frame at joint positions q (..., n)."""
        from ..kinematics import fk_frames

        frames = fk_frames(self.robot, q)
        return {name: frames[..., k, :, :] @ T for name, (k, T) in self.link_frames.items()}


# ------------------------------------------------------------------------------------------------
# XML
# ------------------------------------------------------------------------------------------------
class _Refused(InputError):
    """Raised inside the expat handlers to stop at a DOCTYPE or entity (turned into a ConfigError)."""


def _parse_xml(data: bytes, source: str):
    """An ElementTree of ``data`` with the line of each element; DOCTYPE and entities refused."""
    builder = ET.TreeBuilder()
    parser = expat.ParserCreate()
    lines = {}

    def start(tag, attrs):
        el = builder.start(tag, attrs)
        lines[id(el)] = parser.CurrentLineNumber

    def refuse(what):
        def handler(*_args):
            raise _Refused(what)
        return handler

    parser.StartElementHandler = start
    parser.EndElementHandler = builder.end
    parser.CharacterDataHandler = builder.data
    parser.StartDoctypeDeclHandler = refuse("a DOCTYPE declaration")
    parser.EntityDeclHandler = refuse("an entity declaration")
    parser.UnparsedEntityDeclHandler = refuse("an entity declaration")
    parser.ExternalEntityRefHandler = refuse("an external entity")
    try:
        parser.Parse(data, True)
    except _Refused as exc:
        raise ConfigError(f"{source}: line {parser.CurrentLineNumber}: {exc} is not accepted in a URDF "
                          "file (kinedyn reads plain XML only)") from None
    except expat.ExpatError as exc:
        raise ConfigError(f"{source}: line {exc.lineno}, column {exc.offset + 1}: not well-formed XML: "
                          f"{expat.ErrorString(exc.code)}") from None
    return builder.close(), lines


class _Reader:
    def __init__(self, source, lines):
        self.source, self.lines = source, lines
        self.notes = []
        self.degrees = {}  # where an <origin rpy> is beyond a whole turn: (line, text)

    def fail(self, el, what, message):
        line = self.lines.get(id(el)) if el is not None else None
        where = f"line {line}: " if line else ""
        raise ConfigError(f"{self.source}: {where}{what}: {message}")

    def floats(self, el, attr, n, what, default=None):
        text = el.get(attr) if el is not None else None
        if text is None:
            if default is None:
                self.fail(el, what, f"<{el.tag}> needs {attr}=\"...\"")
            return np.array(default, dtype=float)
        parts = text.split()
        try:
            vals = [float(v) for v in parts]
        except ValueError:
            vals = None
        if vals is None or len(vals) != n:
            self.fail(el, what, f"<{el.tag} {attr}> must be {n} number{'s' if n > 1 else ''}, got {text!r}")
        if not all(math.isfinite(v) for v in vals):
            self.fail(el, what, f"<{el.tag} {attr}> must be finite, got {text!r}")
        return np.array(vals)

    def number(self, el, attr, what, default=None):
        return float(self.floats(el, attr, 1, what, None if default is None else [default])[0])

    def origin(self, parent, what):
        o = parent.find("origin")
        if o is None:
            return np.eye(4)
        T = np.eye(4)
        rpy = self.floats(o, "rpy", 3, what, [0.0, 0.0, 0.0])
        if np.any(np.abs(rpy) > 2 * math.pi + 1e-9) and what not in self.degrees:
            self.degrees[what] = (self.lines.get(id(o)), o.get("rpy"))
        T[:3, :3] = rpy_to_matrix(rpy)
        T[:3, 3] = self.floats(o, "xyz", 3, what, [0.0, 0.0, 0.0])
        return T

    def warn_units(self):
        """A warning for angles that look like degrees (URDF angles are radians)."""
        if self.degrees:
            shown = ", ".join(f"{what} (line {line}: rpy=\"{rpy}\")" for what, (line, rpy) in self.degrees.items())
            warnings.warn(f"<origin rpy> beyond 2 pi (a whole turn) in {shown}: degrees? URDF angles are "
                          "radians", UserWarning, stacklevel=3)


@dataclass
class _Joint:
    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    el: object


# ------------------------------------------------------------------------------------------------
# reading
# ------------------------------------------------------------------------------------------------
def read_urdf(path, tip: str | None = None) -> URDFArm:
    """Read the serial chain of a URDF file as a kinedyn arm.

    Parameters
    ----------
    path : str or os.PathLike
        The URDF file (plain XML; run xacro first on a .xacro file).
    tip : str, optional
        The chain's last link (its frame is the tool). Default: the only leaf link, or the one
        whose moving joints include every other leaf's; otherwise the error lists the leaves.

    Returns
    -------
    URDFArm
        ``.robot`` is the arm; ``.link_frames`` places every URDF link on it.

    Raises
    ------
    ConfigError
        One line naming the file, the line, the joint or link, and the problem.
    """
    path = Path(os.fspath(path))
    data = read_file_bytes(path, "a URDF file of a serial arm is some 10-100 kB (meshes are separate files)")
    return robot_from_urdf(data, source=str(path), tip=tip)


def robot_from_urdf(text, source: str = "<string>", tip: str | None = None) -> URDFArm:
    """As :func:`read_urdf`, from the document's text (str or bytes); ``source`` names it in errors."""
    data = text.encode("utf-8") if isinstance(text, str) else bytes(text)
    root_el, lines = _parse_xml(data, source)
    rd = _Reader(source, lines)
    if root_el.tag != "robot":
        rd.fail(root_el, f"<{root_el.tag}>", "a URDF document's top element must be <robot>")
    for el in root_el.iter():
        expr = next((v for v in el.attrib.values() if "${" in v or "$(" in v), None)
        if el.tag.startswith("xacro:") or expr is not None:
            what = "xacro macros" if expr is None else f"xacro expressions ({expr!r})"
            rd.fail(el, f"<{el.tag}>", f"{what} are not URDF: expand the file first "
                    "(xacro arm.urdf.xacro > arm.urdf)")
    links, joints = _elements(rd, root_el)
    root, path = choose_chain(rd, links, joints, tip)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            arm = _build(rd, root_el, links, joints, root, path, tip is not None)
        except ModelError as exc:
            raise ConfigError(f"{source}: {exc}") from None
    for w in caught:
        warnings.warn(f"{source}: {w.message}", w.category, stacklevel=3)
    if caught:  # kept on the robot too, so that what reads it later (the report) can say them
        said = tuple(" ".join(str(w.message).split()) for w in caught)
        robot = arm.robot.replace(source=dataclasses.replace(arm.robot.source, warnings=said))
        arm = dataclasses.replace(arm, robot=robot)
    return arm


def _elements(rd, root_el):
    links = {}
    for el in root_el.findall("link"):
        name = el.get("name")
        if not name:
            rd.fail(el, "<link>", "a link needs a name")
        if name in links:
            rd.fail(el, f"link '{name}'", "defined twice")
        links[name] = el
    if not links:
        rd.fail(root_el, "<robot>", "no <link> elements")
    joints = {}
    for el in root_el.findall("joint"):
        name = el.get("name")
        if not name:
            rd.fail(el, "<joint>", "a joint needs a name")
        what = f"joint '{name}'"
        if name in joints:
            rd.fail(el, what, "defined twice")
        kind = el.get("type")
        if kind not in _JOINT_TYPES:
            close = difflib.get_close_matches(str(kind), _JOINT_TYPES, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            rd.fail(el, what, f"type must be one of {', '.join(_JOINT_TYPES)}, got {kind!r}{hint}")
        if kind in ("floating", "planar"):
            rd.fail(el, what, f"{kind} joints are not supported: kinedyn reads fixed-base serial arms "
                    "(revolute, continuous, prismatic and fixed joints)")
        ends = []
        for tag in ("parent", "child"):
            e = el.find(tag)
            lk = e.get("link") if e is not None else None
            if lk is None:
                rd.fail(el, what, f"needs <{tag} link=\"...\"/>")
            if lk not in links:
                close = difflib.get_close_matches(lk, links, n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                rd.fail(e, what, f"{tag} link '{lk}' is not defined{hint}")
            ends.append(lk)
        axis = np.array([1.0, 0.0, 0.0])
        if kind in _MOVING:
            ax = el.find("axis")
            if ax is not None:
                axis = rd.floats(ax, "xyz", 3, what, [1.0, 0.0, 0.0])
            norm = float(np.linalg.norm(axis))
            if norm < 1e-9:
                rd.fail(ax, what, "the joint axis must not be zero")
            if abs(norm - 1.0) > 1e-9:
                rd.notes.append(f"joint '{name}': axis {axis.tolist()} normalised")
            axis = axis / norm
        joints[name] = _Joint(name, kind, ends[0], ends[1], rd.origin(el, what), axis, el)
    return links, joints


def _build(rd, root_el, links, joints, root, path, tip_given) -> URDFArm:
    moving = [j for j in path if j.kind in _MOVING]
    index = {j.name: k for k, j in enumerate(moving, 1)}
    children = {}
    for j in joints.values():
        children.setdefault(j.parent, []).append(j)
    # the joints off the chain are held: at 0, a <mimic> joint where q = 0 puts it (docs/conventions.md)
    mimics = read_mimics(rd, joints)
    values = held_values(rd, joints, mimics, index)
    # every link's pose at q = 0 and the chain body it rides on (0: the base)
    pose = tree_poses(root, children, values)
    body = {root: 0}
    stack = [root]
    while stack:
        parent = stack.pop()
        for j in children.get(parent, ()):
            body[j.child] = index.get(j.name, body[parent])
            stack.append(j.child)
    # links behind a <mimic> joint that keep their pose on another chain link whatever q is move with it
    tops = top_joints(root, children, values)
    followers = rigid_followers(rd, root, children, joints, mimics, index, moving, tops)
    for name, k in tops.items():
        if name in links and k in followers:
            body[name] = followers[k]
    held = {name: v for name, v in values.items() if tops[joints[name].child] not in followers}
    tip = path[-1].child
    P = np.array([pose[j.child][:3, 3] for j in moving])
    # each DH z axis along the joint axis, turned to the side the file's axis mostly points to in the
    # joint's own frame; a joint whose axis points the other way (0 0 -1) gets direction -1
    directions = [_direction(j.axis) for j in moving]
    Z = np.array([s * (pose[j.child][:3, :3] @ j.axis) for s, j in zip(directions, moving, strict=True)])
    fit = mdh_from_axes(P, Z, pose[tip])
    for i, angle in fit.rounded:
        warnings.warn(f"joints '{moving[i - 1].name}' and '{moving[i].name}': their axes are {angle:.1e} rad "
                      "from parallel and are taken as parallel, so the arm differs from the file by about "
                      "that angle (angles written short, such as 1.5708 for 1.5707963267948966, do this)",
                      UserWarning, stacklevel=2)
    for i, angle, distance in fit.far:
        warnings.warn(f"joints '{moving[i - 1].name}' and '{moving[i].name}': their axes are {angle:.1e} rad "
                      f"from parallel, so their common normal is {distance:.3g} m away, and so are DH lengths "
                      "(exact kinematics; the dynamics lose digits to lengths that large)",
                      UserWarning, stacklevel=2)
    if fit.short:
        said = ", ".join(f"{name} = {value:.1e} m" for name, value in fit.short)
        warnings.warn(f"DH length{'s' if len(fit.short) > 1 else ''} {said} (below a micrometre) "
                      f"{'are' if len(fit.short) > 1 else 'is'} taken as 0, so the arm differs from the file by "
                      "about that (numbers written short, to 6 digits, leave such lengths where axes meet)",
                      UserWarning, stacklevel=2)
    if fit.residual > 1e-9 and not fit.rounded and not fit.short:
        warnings.warn(f"the DH table reproduces the joint axes only to {fit.residual:.1e} m (nearly "
                      "parallel axes)", UserWarning, stacklevel=2)
    length = sum(float(np.linalg.norm(j.origin[:3, 3])) for j in path)
    if length > 50.0:
        warnings.warn(f"the chain from '{root}' to '{tip}' is {length:.4g} m long (its joint origins): lengths in "
                      "millimetres? URDF lengths are metres", UserWarning, stacklevel=2)
    rd.warn_units()
    frames = fit.frames
    link_frames = {}
    for name in links:
        k = body[name]
        link_frames[name] = (k, invert(frames[k]) @ pose[name])
    link_frames = dict(sorted(link_frames.items(), key=lambda kv: (kv[1][0], list(links).index(kv[0]))))

    inertials = _inertials(rd, links, pose, body, frames, [j.child for j in moving])
    out = []
    for k, j in enumerate(moving, 1):
        alpha, a, theta, d = fit.rows[k - 1]
        what = f"joint '{j.name}'"
        lim = j.el.find("limit")
        limits = None
        if j.kind != "continuous" and lim is not None:
            lo_t, hi_t = lim.get("lower"), lim.get("upper")
            if (lo_t is None) != (hi_t is None):
                rd.fail(lim, what, "<limit> gives only one of lower and upper")
            if lo_t is not None:
                lo, hi = rd.number(lim, "lower", what), rd.number(lim, "upper", what)
                if lo > hi:
                    rd.fail(lim, what, f"<limit> lower {lo:g} is above upper {hi:g}")
                limits = (lo, hi)
                if j.kind == "revolute" and max(abs(lo), abs(hi)) > 4 * math.pi + 1e-9:
                    warnings.warn(f"{what}: <limit lower=\"{lim.get('lower')}\" upper=\"{lim.get('upper')}\"> is more "
                                  "than two turns: degrees? URDF limits of a revolute joint are radians",
                                  UserWarning, stacklevel=2)
        rated = {}
        for key in ("velocity", "effort"):
            v = rd.number(lim, key, what, 0.0) if lim is not None else 0.0
            if v < 0:
                rd.fail(lim, what, f"<limit {key}> must be >= 0, got {v:g}")
            rated[key] = v if v > 0 else None  # 0: unknown (URDF requires the attribute)
        if j.kind != "continuous" and limits is None:
            rd.notes.append(f"{what}: {j.kind} without lower/upper limits: read as unlimited")
        if j.kind == "continuous" and lim is not None and (lim.get("lower") or lim.get("upper")):
            rd.notes.append(f"{what}: continuous, so its <limit> lower/upper are ignored (as URDF says)")
        dyn = j.el.find("dynamics")
        viscous = coulomb = 0.0
        if dyn is not None:
            viscous = rd.number(dyn, "damping", what, 0.0)
            coulomb = rd.number(dyn, "friction", what, 0.0)
            for key, v in (("damping", viscous), ("friction", coulomb)):
                if v < 0:
                    rd.fail(dyn, what, f"<dynamics {key}> must be >= 0, got {v:g}")
        rev = j.kind != "prismatic"
        own = _own_frame(link_frames[j.child][1], rev)
        before = root if k == 1 else moving[k - 2].child  # the joint's parent, when not a fixed link between
        out.append(Link(alpha=alpha, a=a, d=d, offset=theta if rev else 0.0, theta=0.0 if rev else theta,
                        joint="revolute" if rev else "prismatic", direction=directions[k - 1], limits=limits,
                        inertial=inertials[k - 1], viscous=viscous, coulomb=coulomb,
                        gear_ratio=_reduction(rd, root_el, j.name), name=j.child, joint_name=j.name,
                        velocity_limit=rated["velocity"], effort_limit=rated["effort"], frame=own,
                        parent="" if j.parent == before else j.parent))
    turned = [lk.name for lk in out if lk.frame is not None]
    if turned:
        many = len(turned) > 1
        which = "the URDF link frames are not the DH frames" if len(turned) == len(out) else (
            f"the URDF frame{'s' if many else ''} of {', '.join(turned)} {'are' if many else 'is'} "
            f"not {'their' if many else 'its'} DH frame{'s' if many else ''}")
        rd.notes.append(f"{which}: the DH table, com and inertia are in the DH frames; each link "
                        "keeps its URDF frame (Link.frame), and the URDF export writes it there")
    has_mass = any(inertial is not None for inertial in inertials)
    rd.notes += follower_notes(links, joints, moving, mimics, values, tops, followers)
    rd.notes += held_notes(rd, links, joints, children, root, moving, body, mimics, held, has_mass)
    shapes = sum(len(el.findall("visual")) + len(el.findall("collision")) for el in links.values())
    if shapes:
        rd.notes.append(f"visual and collision shapes (meshes) ignored: {shapes} element"
                        f"{'s' if shapes != 1 else ''} (mesh files are not opened)")
    other = {}
    for el in root_el:
        if el.tag not in ("link", "joint", "material", "transmission"):
            other[el.tag] = other.get(el.tag, 0) + 1
    if other:
        rd.notes.append("ignored: " + ", ".join(f"<{tag}>" + (f" x{k}" if k > 1 else "") for tag, k in other.items()))
    soft = [j.name for j in moving if j.el.find("safety_controller") is not None]
    if soft:
        rd.notes.append(f"<safety_controller> soft limits ignored (the <limit> is read): {', '.join(soft)}")
    fixed_links = _fixed_links(root, tip, children, link_frames, out)
    kept = {root, tip} | {lk.name for lk in out} | {fl.name for fl in fixed_links}
    left_out = tuple(name for name in links if name not in kept)
    if left_out:
        many = len(left_out) > 1
        are, their, them = ("are", "their", "them") if many else ("is", "its", "it")
        rd.notes.append(f"not kept: the link{'s' if many else ''} {', '.join(left_out)} behind moving joints off the "
                        f"chain {are} not among the arm's own links and fixed links ({their} mass is in the chain "
                        f"links, as the notes above say), so the URDF export leaves {them} out")
    name = root_el.get("name") or Path(rd.source).stem
    chain = (root,) + tuple(j.child for j in path)
    source = RobotSource("urdf", file=rd.source, chain=chain, tip_given=tip_given,
                         joints=tuple(j.name for j in moving), notes=tuple(rd.notes), left_out=left_out)
    # the tip on a fixed joint: the joint's name, and its parent where that is a fixed link after the last link
    on_fixed = path[-1].kind == "fixed"
    robot = Robot(out, convention="mdh", tool=_xyz_rpy(fit.tool), base=_xyz_rpy(fit.base), name=name,
                  source=source, world_name=root, tool_name=tip,
                  fixed_links=fixed_links,
                  tool_parent=path[-1].parent if on_fixed and path[-1].parent != moving[-1].child else "",
                  tool_joint_name=path[-1].name if on_fixed else "")
    return URDFArm(robot=robot, joints=tuple(j.name for j in moving), root=root, tip=tip,
                   link_frames=link_frames, notes=tuple(rd.notes), source=rd.source, held=held,
                   followers={name: (moving[k - 1].child if k else root) for name, k in followers.items()})


def _fixed_links(root, tip, children, link_frames, links) -> list:
    """The links on fixed joints (``flange``, ``base_link_inertia``, ``ft_frame``, camera frames) as the robot's
    FixedLinks: each hangs from its URDF parent (the root, a chain link, the tip or a fixed link before it),
    at its pose in the parent's frame as the export writes that parent (a chain link at its own frame, the
    tip at the tool). Links behind a moving joint off the chain (held, or following a <mimic> joint) are
    not kept."""
    kept = {root, tip} | {lk.name for lk in links}
    out, queue = [], [root]
    while queue:
        parent = queue.pop(0)
        for j in children.get(parent, ()):
            k, T = link_frames[j.child]
            if j.child in kept:
                queue.append(j.child)  # the chain goes on (through a moving joint, or a fixed one to the tip)
            elif j.kind == "fixed" and link_frames[parent][0] == k:
                rel = invert(link_frames[parent][1]) @ T
                rel = np.where(np.abs(rel) < 1e-14, 0.0, rel)
                out.append(FixedLink(j.child, parent, _xyz_rpy(rel), joint_name=j.name))
                queue.append(j.child)
    return out


def _direction(axis) -> int:
    """+1, or -1 when the joint axis (unit, in the joint's frame) points the other way: its largest
    component (the first of equal ones) is negative, as in ``<axis xyz="0 0 -1"/>``."""
    big = float(np.max(np.abs(axis)))
    first = next(x for x in axis if abs(x) >= big - 1e-12)
    return 1 if first > 0 else -1


def _xyz_rpy(T):
    """A Frame written as xyz and rpy (identity when T is), so the table prints as a person writes it."""
    if np.array_equal(T, np.eye(4)):
        return Frame.identity()
    frame = Frame.from_xyz_rpy(T[:3, 3] + 0.0, matrix_to_rpy(T[:3, :3]) + 0.0)  # + 0.0: no -0
    return frame if np.allclose(frame.matrix, T, rtol=0, atol=1e-15) else Frame.from_matrix(T)


def _own_frame(T, revolute):
    """The URDF link's frame in its DH joint frame as a Frame (``Link.frame``), rounding dust (1e-17)
    set to zero; None where it is the DH frame itself. A revolute joint's child link has its origin on
    the joint axis (x = y = 0): set so, where axes taken as parallel moved the DH axis (by the angle the
    warning gives)."""
    T = np.where(np.abs(T) < 1e-14, 0.0, T)
    if revolute:
        T[:2, 3] = 0.0
    return None if np.array_equal(T, np.eye(4)) else _xyz_rpy(T)


def _reduction(rd, root_el, joint) -> float:
    """A SimpleTransmission's mechanicalReduction for this joint (1 when there is none)."""
    for tr in root_el.findall("transmission"):
        if [e.get("name") for e in tr.findall("joint")] != [joint]:
            continue
        red = tr.findall(".//mechanicalReduction")
        if len(red) == 1:
            try:
                value = float((red[0].text or "").strip())
            except ValueError:
                value = math.nan
            if not math.isfinite(value) or value == 0:
                rd.fail(red[0], f"transmission of joint '{joint}'", f"mechanicalReduction must be a "
                        f"non-zero number, got {red[0].text!r}")
            return value
    return 1.0


def _inertials(rd, links, pose, body, frames, names):
    """Mass, com and inertia of each chain body in its DH frame (None everywhere if the file has none)."""
    n = len(names)
    parts = [[] for _ in range(n + 1)]
    for name, el in links.items():
        ine = el.find("inertial")
        if ine is None:
            continue
        what = f"link '{name}'"
        m_el = ine.find("mass")
        if m_el is None:
            rd.fail(ine, what, "<inertial> needs <mass value=\"...\"/>")
        mass = rd.number(m_el, "value", what)
        if mass < 0:
            rd.fail(m_el, what, f"mass must be >= 0, got {mass:g}")
        i_el = ine.find("inertia")
        I = np.zeros((3, 3))
        if i_el is not None:
            v = {k: rd.number(i_el, k, what, 0.0) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
            I = np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]],
                          [v["ixz"], v["iyz"], v["izz"]]])
            eig = np.linalg.eigvalsh(I)
            if eig[0] < -1e-12 * max(1e-300, float(np.max(np.abs(eig)))):
                rd.fail(i_el, what, f"inertia must be positive semi-definite, smallest eigenvalue {eig[0]:.6g}")
        k = body[name]
        T = invert(frames[k]) @ pose[name] @ rd.origin(ine, what)
        parts[k].append((mass, T[:3, 3], T[:3, :3] @ I @ T[:3, :3].T))
    if not any(parts[1:]):
        rd.notes.append("no inertials on the moving links: kinematics only")
        return [None] * n
    out = []
    massless = [names[k - 1] for k in range(1, n + 1) if not parts[k]]
    if massless:
        rd.notes.append(f"no <inertial> on {', '.join(massless)} (nor on links fixed to it): zero mass")
    for k in range(1, n + 1):
        mass = sum(m for m, _, _ in parts[k])
        if mass == 0:
            out.append(Inertial(0.0, np.zeros(3), sum((I for _, _, I in parts[k]), np.zeros((3, 3))),
                                where=f"link '{names[k - 1]}'"))
            continue
        com = sum(m * c for m, c, _ in parts[k]) / mass
        I = np.zeros((3, 3))
        for m, c, Ic in parts[k]:
            r = c - com
            I += Ic + m * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
        # rounding dust of the frame changes (1e-17 m, 1e-20 kg m^2) set to zero
        com = np.where(np.abs(com) < 1e-14, 0.0, com)
        I = np.where(np.abs(I) < 1e-14 * max(float(np.max(np.abs(I))), 1e-300), 0.0, 0.5 * (I + I.T))
        out.append(Inertial(mass, com, I, where=f"link '{names[k - 1]}'"))
    return out
