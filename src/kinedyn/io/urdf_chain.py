"""Which chain of a URDF tree becomes the arm: the tip (given, or the only leaf, else an error that lists the
leaves grouped by the link they hang from) and the path of joints from the root to it.

:func:`choose_chain` is called by :mod:`kinedyn.io.urdf_read` with its reader ``rd`` (``rd.fail`` raises the
one-line error naming the file and field, ``rd.notes`` collects what the import tells the user).
"""

from __future__ import annotations

import difflib

from .urdf_offchain import MOVING as _MOVING


def choose_chain(rd, links, joints, tip):
    """The root link and the joints from it to the tip."""
    by_child = {}
    for j in joints.values():
        if j.child in by_child:
            rd.fail(j.el, f"joint '{j.name}'", f"link '{j.child}' is already the child of joint "
                    f"'{by_child[j.child].name}' (a closed loop; URDF describes trees)")
        by_child[j.child] = j
    roots = [name for name in links if name not in by_child]
    if len(roots) != 1:
        what = ("no root link (every link is a child: a loop)" if not roots
                else f"several root links: {', '.join(roots)} (one tree expected)")
        rd.fail(None, "links", what)
    root = roots[0]
    children = {name: [] for name in links}
    for j in joints.values():
        children[j.parent].append(j)

    def path_to(link):
        out, seen = [], set()
        while link != root:
            if link in seen:
                rd.fail(None, f"link '{link}'", "lies on a loop of joints")
            seen.add(link)
            j = by_child[link]
            out.append(j)
            link = j.parent
        return out[::-1]

    if tip is None:
        tip = _default_tip(rd, links, joints, children, path_to)
    elif tip not in links:
        close = difflib.get_close_matches(tip, links, n=3)
        hint = f" (did you mean {', '.join(repr(c) for c in close)}?)" if close else ""
        rd.fail(None, "tip", f"no link named {tip!r}{hint}")
    path = path_to(tip)
    moving = [j for j in path if j.kind in _MOVING]
    if not moving:
        rd.fail(None, "tip", f"no moving joint between the root '{root}' and the tip '{tip}'")
    for j in moving:
        if j.el.find("mimic") is not None:
            rd.fail(j.el.find("mimic"), f"joint '{j.name}'", "mimic joints on the chain are not "
                    "supported (each joint of a kinedyn arm moves on its own)")
    return root, path


_TIP_HINT = ("choose the tool frame with tip=LINK (load_robot(..., tip=LINK); --tip LINK on the command "
             "line; urdf = \"FILE\" and tip = \"LINK\" in a study's [robot] table)")


def _default_tip(rd, links, joints, children, path_to):
    """The tip when none is given (docs/conventions.md, "URDF import"):

    - a leaf behind a mimic joint is never the tip (a joint of the chain cannot follow another): the
      other finger of a gripper, a balancing cylinder or a parallelogram bar;
    - of the other leaves, the one whose moving joints include every other leaf's (a camera or a
      ``flange`` frame fixed on the arm steps aside);
    - several such leaves fixed to the same last link (``tool0`` and ``ft_frame`` on UR's wrist 3):
      ``tool0``, ROS-Industrial's tool frame (REP 199), if it is one of them;
    - a leaf whose last moving joint drives a mimic joint is a gripper's finger: the tool is asked for.
    Otherwise the error lists the leaves and says how to choose (``tip=``)."""
    leaves = [name for name in links if not children[name]]
    paths = {name: [j for j in path_to(name) if j.kind in _MOVING] for name in leaves}
    leaves = [name for name in leaves if paths[name]]
    if not leaves:
        rd.fail(None, "links", "no moving joint (revolute, continuous or prismatic) in the file")
    if len(leaves) == 1:
        return leaves[0]
    drivers = {j.el.find("mimic").get("joint") for j in joints.values() if j.el.find("mimic") is not None}
    followers = [name for name in leaves if any(j.el.find("mimic") is not None for j in paths[name])]
    arm = [name for name in leaves if name not in followers]
    if not arm:  # every leaf is behind a mimic joint
        arm, followers = leaves, []
    moves = {name: {j.name for j in paths[name]} for name in arm}
    top = [name for name in arm if all(moves[other] <= moves[name] for other in arm)]
    fingers = [name for name in top if paths[name][-1].name in drivers]
    if len(top) > 1 and "tool0" in top:  # equal sets of moving joints: fixed to the same link
        top = ["tool0"]
    if len(top) == 1 and not fingers:
        if len(leaves) > 1:
            rd.notes.append(f"tip: {top[0]} (of the leaves {', '.join(leaves)}; tip= chooses another)")
        return top[0]
    groups = []
    if len(top) > 1:
        groups.append(f"{', '.join(top)} (all fixed to link '{paths[top[0]][-1].child}')")
    elif fingers:
        groups.append(f"{', '.join(fingers)} (a gripper's finger: its joint drives a <mimic> joint)")
    plain = [name for name in arm if name not in top or (len(top) == 1 and not fingers)]
    if plain:
        groups.append(", ".join(plain))
    if followers:
        groups.append(f"{', '.join(followers)} (behind <mimic> joints)")
    rd.fail(None, "tip", f"the tree has several leaves: {'; '.join(groups)}: {_TIP_HINT}")
