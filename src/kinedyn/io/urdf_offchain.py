"""URDF import, the joints off the chosen chain: ``<mimic>`` joints and the joints of other branches, held
where the chain's q = 0 puts them (:func:`held_values`), the links behind them that keep one pose on a chain
link and so move with it exactly (:func:`rigid_followers`), and the notes that say which joints are held,
at which values, and what that does to the dynamics. :mod:`kinedyn.io.urdf_read` builds the arm with them."""

from __future__ import annotations

import difflib
import math

import numpy as np

from ..transforms import invert

#: The URDF joint types that move (a chain joint each).
MOVING = ("revolute", "continuous", "prismatic")


def read_mimics(rd, joints) -> dict:
    """The moving joints with a ``<mimic>``: name -> (the joint it names, multiplier, offset)."""
    out = {}
    for j in joints.values():
        m = j.el.find("mimic")
        if m is None or j.kind not in MOVING:
            continue
        what = f"joint '{j.name}'"
        driver = m.get("joint")
        if driver is None:
            rd.fail(m, what, "<mimic> needs joint=\"...\" (the joint it follows)")
        if driver not in joints:
            close = difflib.get_close_matches(driver, joints, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            rd.fail(m, what, f"<mimic> names joint '{driver}', which is not defined{hint}")
        if joints[driver].kind not in MOVING:
            rd.fail(m, what, f"<mimic> names joint '{driver}', a {joints[driver].kind} joint (it must move)")
        out[j.name] = (driver, rd.number(m, "multiplier", what, 1.0), rd.number(m, "offset", what, 0.0))
    return out


def held_values(rd, joints, mimics, index, chain=None) -> dict:
    """The value (rad, m) every moving joint off the chain is held at: 0, or for a <mimic> joint
    ``multiplier * value + offset`` of the joint it names, which is ``chain.get(name, 0)`` for a joint of
    the chain (``index``) and its own held value off it."""
    chain = chain or {}
    out = {}

    def value(name, seen):
        if name in index:
            return chain.get(name, 0.0)
        if name not in out:
            if name in seen:
                rd.fail(joints[name].el.find("mimic"), f"joint '{name}'",
                        f"<mimic> joints follow each other in a loop: {' -> '.join(seen + (name,))}")
            driver, mult, off = mimics.get(name, (None, 0.0, 0.0))
            out[name] = off if driver is None else mult * value(driver, seen + (name,)) + off
        return out[name]

    for j in joints.values():
        if j.kind in MOVING and j.name not in index:
            value(j.name, ())
    return out


def _joint_motion(j, value) -> np.ndarray:
    """The (4, 4) motion of joint ``j`` at ``value``: a turn of ``value`` rad about its (unit) axis, or a
    slide of ``value`` m along it."""
    T = np.eye(4)
    if j.kind == "prismatic":
        T[:3, 3] = j.axis * value
    else:  # Rodrigues: I + sin K + (1 - cos) K^2
        K = np.array([[0.0, -j.axis[2], j.axis[1]], [j.axis[2], 0.0, -j.axis[0]], [-j.axis[1], j.axis[0], 0.0]])
        T[:3, :3] = np.eye(3) + math.sin(value) * K + (1.0 - math.cos(value)) * (K @ K)
    return T


def tree_poses(root, children, values) -> dict:
    """Every link's pose in the root's frame with the chain at q = 0 and the joints off it at ``values``."""
    pose = {root: np.eye(4)}
    stack = [root]
    while stack:
        parent = stack.pop()
        for j in children.get(parent, ()):
            T = pose[parent] @ j.origin
            v = values.get(j.name, 0.0)
            pose[j.child] = T @ _joint_motion(j, v) if v else T
            stack.append(j.child)
    return pose


def top_joints(root, children, values) -> dict:
    """For every link, the first joint off the chain (in ``values``) on its way from the root, or None."""
    top = {root: None}
    stack = [root]
    while stack:
        parent = stack.pop()
        for j in children.get(parent, ()):
            top[j.child] = top[parent] or (j.name if j.name in values else None)
            stack.append(j.child)
    return top


def _probes(n: int) -> np.ndarray:
    """The four configurations (a fixed draw in [-1.5, 1.5] per joint), shape (4, n), at which a link off
    the chain is tested to keep its pose on a chain link."""
    return np.random.default_rng(20261216).uniform(-1.5, 1.5, (4, n))


def rigid_followers(rd, root, children, joints, mimics, index, moving, tops) -> dict:
    """The first joints off the chain whose links (all of them) keep one pose on a chain link whatever q is:
    joint -> that link's index k (0: the base). Only ``<mimic>`` joints of chain joints can (a cover on
    the axis of joint 2 turning with it, multiplier 1; a part on that axis that joint 2's turn leaves
    still, multiplier -1); tested at the four :func:`_probes` configurations, every joint moved."""
    def moved(name):  # a run of <mimic> joints that ends on a chain joint, with a gain that is not 0
        gain = 1.0
        while name in mimics:
            name, gain = mimics[name][0], gain * mimics[name][1]
        return gain != 0 and name in index

    firsts = {t for t in tops.values() if t is not None
              and any(moved(j.name) for j in joints.values() if tops.get(j.child) == t)}
    if not firsts:
        return {}
    names = [j.name for j in moving]
    pose0 = tree_poses(root, children, held_values(rd, joints, mimics, index))
    probes = []
    for q in _probes(len(names)):
        chain = dict(zip(names, q.tolist(), strict=True))
        probes.append(tree_poses(root, children, chain | held_values(rd, joints, mimics, index, chain)))
    frames = [root] + [j.child for j in moving]
    out = {}
    for first in sorted(firsts, key=list(joints).index):
        behind = [name for name, t in tops.items() if t == first]
        for k, frame in enumerate(frames):
            rel = [invert(pose0[frame]) @ pose0[name] for name in behind]
            scale = 1.0 + max(float(np.abs(T[:3, 3]).max()) for T in rel)
            if all(np.allclose(invert(p[frame]) @ p[name], T, rtol=0, atol=1e-12 * scale)
                   for p in probes for name, T in zip(behind, rel, strict=True)):
                out[first] = k
                break
    return out


def _describe_held(name, joints, mimics, values, index) -> str:
    """``name = value unit``, with ``(<mimic>: m x joint + offset)`` for a <mimic> joint."""
    unit = "m" if joints[name].kind == "prismatic" else "rad"
    desc = f"{name} = {values[name]:.6g} {unit}"
    if name in mimics:
        driver, mult, off = mimics[name]
        follows = f"{mult:g} x {driver}" + (f" {'+' if off > 0 else '-'} {abs(off):g}" if off else "")
        desc += f" (<mimic>: {follows}{'' if driver in index else ', held'})"
    return desc


def follower_notes(links, joints, moving, mimics, values, tops, followers) -> list[str]:
    """One note per joint off the chain whose links move with a chain link exactly."""
    index = {j.name: k for k, j in enumerate(moving, 1)}
    notes = []
    for first, k in followers.items():
        names = [n for n in values if tops[joints[n].child] == first]
        carried = [lk for lk in links if tops.get(lk) == first]
        where = f"link '{moving[k - 1].child}'" if k else "the base"
        descs = ", ".join(_describe_held(n, joints, mimics, values, index) for n in names)
        notes.append(f"<mimic> off the chain, exact: {descs} at q = 0; the links behind "
                     f"{'it' if len(names) == 1 else 'them'} ({', '.join(carried)}) keep one pose on {where} "
                     "whatever q is, so they move with it (kinematics and dynamics exact)")
    return notes


def held_notes(rd, links, joints, children, root, moving, body, mimics, held, has_mass) -> list[str]:
    """One note per chain link that carries held joints (and per set of chain joints they follow): the
    joints and the values they are held at, the links behind them, and what that does to the dynamics
    (their mass is included, locked there; with a <mimic> of a chain joint, how far their centre of mass
    would move over that joint's range, and that the coupling's torque on it is not modelled)."""
    index = {j.name: k for k, j in enumerate(moving, 1)}
    # the top held joint each link hangs behind (None: on the chain)
    top = {root: None}
    stack = [root]
    while stack:
        parent = stack.pop()
        for j in children.get(parent, ()):
            top[j.child] = top[parent] or (j.name if j.name in held else None)
            stack.append(j.child)

    def leader(name):  # the chain joint a run of <mimic> joints follows in the end, if it moves them
        gain = 1.0
        while name in mimics:  # no loops: _held_values refused them
            name, gain = mimics[name][0], gain * mimics[name][1]
        return name if gain != 0 and name in index else None

    groups = {}  # (chain body, chain joints followed) -> the top held joints there
    for name in held:
        if top[joints[name].parent] is None:
            below = [n for n in held if top[joints[n].child] == name]
            drivers = tuple(sorted({leader(n) for n in below} - {None}, key=index.get))
            groups.setdefault((body[joints[name].child], drivers), []).append(name)
    # each group's links and their masses and centres of mass (link frame)
    parts = {}
    for name, el in links.items():
        ine = el.find("inertial")
        t = top.get(name)
        if t is None or ine is None or ine.find("mass") is None:
            continue
        parts[name] = (rd.number(ine.find("mass"), "value", f"link '{name}'"), rd.origin(ine, f"link '{name}'"))
    notes = []
    for (k, drivers), tops in groups.items():
        names = [n for n in held if top[joints[n].child] in tops]
        carried = [lk for lk in links if top.get(lk) in tops]
        where = f"link '{moving[k - 1].child}'" if k else f"the base (root link '{root}')"
        descs = [_describe_held(name, joints, mimics, held, index) for name in names]
        note = f"held off the chain: {', '.join(descs)}"
        if drivers:
            one = len(names) == 1
            note += f", where {' = '.join(drivers)} = 0 puts {'it' if one else 'them'}"
        note += f"; the links behind {'it' if len(names) == 1 else 'them'} ({', '.join(carried)}) ride fixed on {where}"
        mass = sum(parts[lk][0] for lk in carried if lk in parts)
        if has_mass and mass == 0:
            note += " (massless)"
        elif has_mass:
            note += f"; dynamics: their {mass:.6g} kg is included as a fixed mass there"
            for d in drivers:
                reach = _com_reach(rd, joints, mimics, index, root, children, carried, parts, d, mass)
                note += (f" (its centre of mass moves {reach} over {d}'s range)" if reach else "")
                note += f", without the torque the <mimic> coupling puts on {d}"
        notes.append(note)
    return notes


def _com_reach(rd, joints, mimics, index, root, children, carried, parts, driver, mass) -> str:
    """How far the centre of mass of the ``carried`` links moves from where q = 0 puts it while the chain
    joint ``driver`` goes over its limits (a turn for a continuous joint), the others at 0: "up to X m", or
    "" for a prismatic joint without limits. Sampled at 201 values (and the limits themselves)."""
    j = joints[driver]
    lim = j.el.find("limit")
    lo = hi = None
    if j.kind != "continuous" and lim is not None and lim.get("lower") is not None and lim.get("upper") is not None:
        lo, hi = rd.number(lim, "lower", driver), rd.number(lim, "upper", driver)
    elif j.kind != "prismatic":
        lo, hi = -math.pi, math.pi
    if lo is None:
        return ""

    def com(s):
        pose = tree_poses(root, children, held_values(rd, joints, mimics, index, {driver: s}))
        return sum(parts[lk][0] * (pose[lk] @ parts[lk][1])[:3, 3] for lk in carried if lk in parts) / mass

    c0 = com(0.0)
    reach = max(float(np.linalg.norm(com(s) - c0)) for s in np.linspace(lo, hi, 201))
    return f"up to {reach:.2g} m"
