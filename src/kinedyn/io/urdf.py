"""URDF export: the arm as links, joints (with limits and friction) and inertials, so that
Pinocchio, MuJoCo and ROS tools load the same arm.

URDF needs every joint axis to pass through its child link's origin, so each URDF link
``link_i`` is kinedyn's *joint frame* i (z along joint i's axis; see
:mod:`kinedyn.dynamics.rnea`): for modified DH that is link i's own frame; for standard DH link
i's frame is at its far end, exported as a massless child ``frame_i`` on a fixed joint, and
link i's inertia is moved into ``link_i`` through the inertial ``<origin>``.

A joint that turns the other way (``direction = -1``) has ``<axis xyz="0 0 -1"/>``; a link's
``velocity_limit`` and ``effort_limit`` go to ``<limit velocity= effort=>``.

Not representable in URDF, and said so in comments: gravity, rotor inertia (exported as a
``<transmission>`` with the gear ratio), and missing effort/velocity limits (written as 0).
"""

from __future__ import annotations

import re
import warnings
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from ..transforms import dh_matrix, invert, matrix_to_rpy


def _num(x) -> str:
    x = float(x)
    if x == 0.0:
        return "0"
    return repr(x)


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def _dust(v, tol=1e-15):
    """``v`` with rounding dust of frame changes (below ``tol``: 1e-17 m, 6e-17 rad) written as 0."""
    v = np.asarray(v, dtype=float)
    return np.where(np.abs(v) < tol, 0.0, v)


def _axis(v) -> str:
    """A unit axis; its whole components (0, 1, -1) written as such ("0 0 1")."""
    v = _dust(v)
    return " ".join(str(int(x)) if x in (0.0, 1.0, -1.0) else _num(x) for x in v)


def _origin(T) -> str:
    T = np.asarray(T, dtype=float)
    return f'<origin xyz="{_vec(_dust(T[:3, 3]))}" rpy="{_vec(_dust(matrix_to_rpy(T[:3, :3])))}"/>'


def _inertial(mass, com, inertia, R=None, indent="    ") -> list[str]:
    """An <inertial> block; ``R`` (3, 3) rotates the inertia's axes into the link's, so the tensor is
    written in the link's axes (``<origin rpy="0 0 0">``, as description packages write it)."""
    I = np.asarray(inertia, dtype=float)
    if R is not None:
        I = R @ I @ R.T
        I = _dust(0.5 * (I + I.T), 1e-14 * max(float(np.max(np.abs(I))), 1e-300))
    return [
        f"{indent}<inertial>",
        f'{indent}  <origin xyz="{_vec(_dust(com))}" rpy="0 0 0"/>',
        f'{indent}  <mass value="{_num(mass)}"/>',
        f'{indent}  <inertia ixx="{_num(I[0, 0])}" ixy="{_num(I[0, 1])}" ixz="{_num(I[0, 2])}" '
        f'iyy="{_num(I[1, 1])}" iyz="{_num(I[1, 2])}" izz="{_num(I[2, 2])}"/>',
        f"{indent}</inertial>",
    ]


_PLAIN = re.compile(r"[A-Za-z0-9_./-]+")


def _unique(wanted, fallback, taken) -> list[str]:
    """Names as wanted where they are plain URDF names (letters, digits, ``_ . / -``) and not taken,
    else the wanted one cleaned (other characters as ``_``), else ``fallback.format(i)``; each one added
    to ``taken``."""
    out = []
    for i, name in enumerate(wanted, 1):
        clean = name if _PLAIN.fullmatch(name) else re.sub(r"[^A-Za-z0-9_]+", "_", name).strip("_")
        if not clean or clean in taken:
            clean, k = fallback.format(i), 1
            while clean in taken:
                k += 1
                clean = f"{fallback.format(i)}_{k}"
        taken.add(clean)
        out.append(clean)
    return out


def _names(robot, merged_tool) -> dict:
    """The URDF names: ``world`` (the root link), ``tool`` (the tool link, None where the tool is the last
    link), ``links`` and ``joints`` (the arm's), ``fixed`` and ``fixed_joints`` (its fixed links and their
    joints), and ``of`` (a robot's name -> its URDF name, for the fixed links' parents). The robot's
    ``world_name``, ``tool_name``, each link's ``name`` and ``joint_name`` and each fixed link's are used as
    they are where they can be (a URDF read by kinedyn gets its own names back), else ``world``, ``tool``,
    ``link_i``, ``joint_i``, ``fixed_i``; never one of the names the export gives its own fixed frames; a
    link keeps its name before the world, the tool and the fixed links do."""
    n = robot.dof
    frames = {f"frame_{i}" for i in range(1, n + 1)}
    taken = set(frames) | ({"base_link"} if not robot.world_name else set())
    # kinedyn's own names are kept from the links; the robot's own world and tool names come after them
    world = _unique(["world"], "world", taken)[0] if not robot.world_name else None
    tool = _unique(["tool"], "tool", taken)[0] if not (merged_tool or robot.tool_name) else None
    links = _unique([lk.name for lk in robot.links], "link_{}", taken)
    if world is None:
        world = _unique([robot.world_name], "world", taken)[0]
    if tool is None and not merged_tool:
        tool = _unique([robot.tool_name], "tool", taken)[0]
    fixed = _unique([fl.name for fl in robot.fixed_links], "fixed_{}", taken)
    joint_taken = {f"{f}_joint" for f in frames}
    own_tool_joint = not merged_tool and not robot.tool_joint_name
    joint_taken |= ({"tool_joint"} if own_tool_joint else set()) | ({"base_joint"} if not robot.world_name else set())
    joints = _unique([lk.joint_name for lk in robot.links], "joint_{}", joint_taken)
    tool_joint = None if merged_tool else "tool_joint" if own_tool_joint else \
        _unique([robot.tool_joint_name], "tool_joint", joint_taken)[0]
    wanted = [fl.joint_name or f"{name}_joint" for fl, name in zip(robot.fixed_links, fixed, strict=True)]
    fixed_joints = _unique(wanted, "fixed_{}_joint", joint_taken)
    of = {robot.world_name or "world": world, robot.tool_name or "tool": tool or links[-1]}
    of.update({lk.name: name for lk, name in zip(robot.links, links, strict=True)})
    of.update({fl.name: name for fl, name in zip(robot.fixed_links, fixed, strict=True)})
    return dict(world=world, tool=tool, links=links, joints=joints, fixed=fixed, fixed_joints=fixed_joints, of=of,
                tool_joint=tool_joint)


def _own(lk) -> np.ndarray:
    """Link ``lk``'s own frame (4, 4) in its joint frame: ``lk.frame``, or the joint frame itself."""
    return np.eye(4) if lk.frame is None else np.asarray(lk.frame.matrix, dtype=float)


def _merges_tool(robot) -> bool:
    """True when the tool frame is the last link's own frame under the same name (a URDF whose tip is the
    last moving joint's child): the export then writes no separate tool link."""
    lk = robot.links[-1]
    if robot.convention != "mdh" or not robot.tool_name or robot.tool_name != lk.name or robot.payload or \
            robot.tool_parent:
        return False
    return bool(np.allclose(invert(_own(lk)) @ robot.T_tool, np.eye(4), rtol=0, atol=1e-12))


def to_urdf(robot) -> str:
    """The robot as a URDF document (a string).

    Links: ``world`` -> (fixed, the robot's base pose) ``base_link`` -> ``link_1`` ... ``link_n``
    -> (fixed) ``tool``, plus ``frame_i`` for standard DH link frames (the tool then hangs from
    ``frame_n``, the frame kinedyn's tool is given in). Names: the root link is the robot's
    ``world_name`` and the tool link its ``tool_name`` where it has them; with a ``world_name`` there is no
    ``base_link`` (the base pose is in the first joint's origin), so a URDF read by kinedyn gets its root,
    tip, link and joint names back and nothing else. The links are named after the robot's links where
    their names are plain URDF names, each at the link's own ``frame`` (a URDF link's own pose) where it
    has one, else at its joint frame. Joints are named after each link's ``joint_name`` in the same way,
    else ``joint_1`` ... ``joint_n``; they are "revolute" (with limits), "continuous" (revolute without
    limits) or "prismatic" (without limits written as +-1e3 m). Viscous and Coulomb friction go to
    ``<dynamics damping friction>``; a payload is the ``tool`` link's inertial. The robot's ``fixed_links``
    follow, each on a fixed joint (named after its ``joint_name``) from its parent as written here.
    Every number is written with full precision (``repr``), so a parser gets the same model.
    """
    mdh = robot.convention == "mdh"
    merged_tool = _merges_tool(robot)
    named = _names(robot, merged_tool)
    world, tool, names, joint_names = named["world"], named["tool"], named["links"], named["joints"]
    links = robot.links
    title = escape(robot.name).replace("--", "- -")  # "--" may not appear in an XML comment
    out = ['<?xml version="1.0"?>',
           f"<!-- generated by kinedyn from {title} "
           f"({'modified' if mdh else 'standard'} DH). URDF has no gravity: this arm was "
           f"modelled with gravity {_vec(robot.gravity)} m/s^2 in the world frame. -->"]
    left = _left_out(robot)
    if left:  # said, not written: the export of the TOML file saved from this robot is the same text
        warnings.warn(left, UserWarning, stacklevel=2)
    out += [f"<robot name={quoteattr(robot.name)}>",
           f"  <link name={quoteattr(world)}/>"]
    if robot.world_name:  # the root link is the world: the base pose goes into the first joint's origin
        parent, P = world, np.asarray(robot.T_world_base, dtype=float)
    else:
        out += ['  <joint name="base_joint" type="fixed">',
                f"    <parent link={quoteattr(world)}/>",
                '    <child link="base_link"/>',
                f"    {_origin(robot.T_world_base)}",
                "  </joint>",
                '  <link name="base_link"/>']
        parent, P = "base_link", np.eye(4)
    for i, lk in enumerate(links):
        name = names[i]
        rev = lk.is_revolute
        if mdh:
            alpha, a = lk.alpha, lk.a
        else:
            alpha, a = (links[i - 1].alpha, links[i - 1].a) if i > 0 else (0.0, 0.0)
        th0 = lk.theta + (lk.offset if rev else 0.0)
        d0 = lk.d + (0.0 if rev else lk.offset)
        # the parent link -> joint frame i -1 (P), then -> joint frame i at q = 0: Rx(alpha) Tx(a)
        # Rz(theta0) Tz(d0), then -> the link's own frame (F, on the joint axis)
        F = _own(lk)
        T = P @ dh_matrix(alpha, a, th0, d0, "mdh") @ F
        if lk.parent:  # mounted on a fixed link between (robot.named_anchor: its pose on the link before)
            if i == 0 and not robot.world_name:  # P is base_link's (DH frame 0), the fixed link the world's
                T = np.asarray(robot.T_world_base, dtype=float) @ T
            T = invert(robot.named_anchor(lk.parent)[1]) @ T
            parent = named["of"][lk.parent]
        axis = lk.direction * F[2, :3]  # the joint's z axis in the link's own frame
        if rev:
            kind = "revolute" if lk.limits is not None else "continuous"
        else:
            kind = "prismatic"
        out += [f"  <joint name={quoteattr(joint_names[i])} type=\"{kind}\">",
                f"    <parent link={quoteattr(parent)}/>",
                f"    <child link={quoteattr(name)}/>",
                f"    {_origin(T)}",
                f'    <axis xyz="{_axis(axis)}"/>' if lk.direction > 0 else
                f'    <axis xyz="{_axis(axis)}"/> <!-- direction = -1: the joint turns the other way -->']
        effort = 0.0 if lk.effort_limit is None else lk.effort_limit
        velocity = 0.0 if lk.velocity_limit is None else lk.velocity_limit
        unknown = [what for what, v in (("effort", lk.effort_limit), ("velocity", lk.velocity_limit))
                   if v is None]
        unknown_note = f" <!-- {' and '.join(unknown)} limit{'s' if len(unknown) > 1 else ''} unknown -->" \
            if unknown else ""
        if kind != "continuous":
            lo, hi = lk.limits if lk.limits is not None else (-1e3, 1e3)
            note = "" if lk.limits is not None else " <!-- no limits in kinedyn -->"
            out.append(f'    <limit lower="{_num(lo)}" upper="{_num(hi)}" effort="{_num(effort)}" '
                       f'velocity="{_num(velocity)}"/>' + note + unknown_note)
        elif not (lk.effort_limit is None and lk.velocity_limit is None):
            out.append(f'    <limit effort="{_num(effort)}" velocity="{_num(velocity)}"/>' + unknown_note)
        if lk.viscous or any(lk.coulomb_pair):
            neg, pos = lk.coulomb_pair
            note = "" if neg == pos else f" <!-- Coulomb friction {_num(neg)} (negative) / {_num(pos)} (positive): " \
                "URDF has one value, the larger is written -->"
            out.append(f'    <dynamics damping="{_num(lk.viscous)}" friction="{_num(max(neg, pos))}"/>' + note)
        out.append("  </joint>")
        out.append(f"  <link name={quoteattr(name)}>")
        # link i's DH frame in the link's own frame (joint frame -> DH frame: none for modified DH)
        L = invert(F) if mdh else invert(F) @ dh_matrix(lk.alpha, lk.a, 0.0, 0.0, "dh")
        if lk.inertial is not None:
            I = lk.inertial
            R = None if np.array_equal(L[:3, :3], np.eye(3)) else L[:3, :3]
            out += _inertial(I.mass, L[:3, :3] @ I.com + L[:3, 3], I.inertia, R=R)
        out.append("  </link>")
        if not mdh:
            out += [f'  <joint name="frame_{i + 1}_joint" type="fixed">',
                    f"    <parent link={quoteattr(name)}/>",
                    f'    <child link="frame_{i + 1}"/>',
                    f"    {_origin(L)}",
                    "  </joint>",
                    f'  <link name="frame_{i + 1}"/>']
        if lk.motor_inertia or lk.gear_ratio != 1.0:
            out += [f"  <transmission name={quoteattr(joint_names[i] + '_transmission')}>",
                    "    <type>transmission_interface/SimpleTransmission</type>",
                    f"    <joint name={quoteattr(joint_names[i])}/>",
                    f'    <actuator name="motor_{i + 1}">',
                    f"      <mechanicalReduction>{_num(lk.gear_ratio)}</mechanicalReduction>",
                    "    </actuator>",
                    f"    <!-- rotor inertia {_num(lk.motor_inertia)} kg m^2 (motor side): reflected "
                    f"{_num(lk.motor_inertia * lk.gear_ratio ** 2)} kg m^2 at the joint; URDF has no "
                    "field for it (Pinocchio: model.armature, MuJoCo: joint armature) -->",
                    "  </transmission>"]
        parent, P = name, invert(F)
    # tool: from the last link's frame (its own frame, or frame_n for standard DH)
    if merged_tool:
        out += _fixed(robot, named) + ["</robot>", ""]
        return "\n".join(out)
    T_tool = np.asarray(robot.T_tool, dtype=float)
    if robot.tool_parent:  # from a fixed link on the last link: L is frame n in the link's own frame
        T_tool = invert(robot.named_anchor(robot.tool_parent)[1]) @ L @ T_tool
        parent = named["of"][robot.tool_parent]
    elif mdh:
        T_tool = P @ T_tool
    else:
        parent = f"frame_{len(links)}"
    out += [f"  <joint name={quoteattr(named['tool_joint'])} type=\"fixed\">",
            f"    <parent link={quoteattr(parent)}/>",
            f"    <child link={quoteattr(tool)}/>",
            f"    {_origin(T_tool)}",
            "  </joint>",
            f"  <link name={quoteattr(tool)}>"]
    if robot.payload is not None:
        P = robot.payload
        out += _inertial(P.mass, P.com, P.inertia)
    out += ["  </link>"] + _fixed(robot, named) + ["</robot>", ""]
    return "\n".join(out)


def _left_out(robot) -> str:
    """The note on the links of the URDF file the arm was read from that the export leaves out (behind moving
    joints off the chain, ``robot.source.left_out``; a TOML file keeps them as ``left_out_links``), or ""."""
    src = robot.source
    if src is None or not src.left_out:
        return ""
    many = len(src.left_out) > 1
    links = f"the link{'s' if many else ''} {', '.join(src.left_out)}"
    if src.kind != "urdf":  # a TOML file saved from a URDF arm
        return (f"not exported: {links} of the URDF file the arm was read from (the left_out_links of {src.file}), "
                f"behind moving joints off the chain ({'their' if many else 'its'} mass is in the chain links)")
    return (f"not exported: {links} of {src.file}, behind moving "
            f"joints off the chain ({'their' if many else 'its'} mass is in the chain links, as the import's notes "
            "say)")


def _fixed(robot, named) -> list[str]:
    """The robot's fixed links, each on a fixed joint from its parent as the export writes that parent."""
    out = []
    for fl, name, joint in zip(robot.fixed_links, named["fixed"], named["fixed_joints"], strict=True):
        out += [f"  <joint name={quoteattr(joint)} type=\"fixed\">",
                f"    <parent link={quoteattr(named['of'][fl.parent])}/>",
                f"    <child link={quoteattr(name)}/>",
                f"    {_origin(fl.frame.matrix)}",
                "  </joint>",
                f"  <link name={quoteattr(name)}/>"]
    return out
