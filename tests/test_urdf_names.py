"""URDF round trip of names and frames: a URDF read by kinedyn and exported again keeps its root link
(``robot.world_name``), its tip link (``robot.tool_name``), every moving joint's name and every one of their
child links' names *and poses* (``Link.frame``, the URDF link's own frame in its DH frame), and nothing of
kinedyn's own (no ``world``, ``base_link`` or ``tool`` beside them). Oracles: Pinocchio's reader on the
original file against Pinocchio's reader on the export (every kept link frame, rnea, 1e-10), and kinedyn's
reader on both; the TOML robot file carries the same names and frames."""

import re
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from robots import pin_q, random_robot
from scipy.spatial.transform import Rotation
from test_urdf_import import TOL, assert_matches_pinocchio, pin_model, random_states

import kinedyn
from kinedyn.dynamics import rnea
from kinedyn.io.config import ConfigError, robot_from_toml
from kinedyn.io.robot_write import robot_to_toml
from kinedyn.io.urdf import to_urdf
from kinedyn.io.urdf_read import read_urdf, robot_from_urdf
from kinedyn.model import Frame, ModelError
from kinedyn.transforms import dh_matrix

DATA = Path(__file__).parent / "data"



def assert_export_equals_file(original, exported, kept, q, qd, qdd, dynamics):
    """Pinocchio on the export against Pinocchio on the original file: every kept link's frame (and rnea,
    with ``dynamics``) at each of the states q, qd, qdd (k, n), to TOL."""
    d0, d1 = original.createData(), exported.createData()
    for s in range(len(q)):
        q0, q1 = pin_q(original, q[s]), pin_q(exported, q[s])
        pin.framesForwardKinematics(original, d0, q0)
        pin.framesForwardKinematics(exported, d1, q1)
        for link in kept:
            np.testing.assert_allclose(d1.oMf[exported.getFrameId(link, pin.FrameType.BODY)].homogeneous,
                                       d0.oMf[original.getFrameId(link, pin.FrameType.BODY)].homogeneous,
                                       rtol=0, atol=TOL, err_msg=link)
        if dynamics:
            np.testing.assert_allclose(pin.rnea(exported, d1, q1, qd[s], qdd[s]),
                                       pin.rnea(original, d0, q0, qd[s], qdd[s]), rtol=0, atol=TOL)


def renamed(name, **names):
    """The text of tests/data/NAME.urdf with links renamed (old="new"), every quoted use of the name."""
    text = (DATA / f"{name}.urdf").read_text()
    for old, new in names.items():
        text = re.sub(f'"{old}"', f'"{new}"', text)
    return text


# (file, renames applied in order, tip, expected root, expected tip)
CASES = [
    ("ur5e_ros2", {}, None, "world", "tool0"),
    ("ur5e", {}, None, "base_link", "tool0"),
    ("ur5e_ros2", {}, "flange", "world", "flange"),
    ("kuka_kr6_like", {"base": "base_frame", "base_link": "base", "tool0": "ee_link"}, "ee_link", "base", "ee_link"),
    ("abb_irb6700_like", {}, "flange", "base_link", "flange"),
    ("panda", {}, "panda_hand", "panda_link0", "panda_hand"),
    ("panda", {}, "panda_link7", "panda_link0", "panda_link7"),  # the tip is the last moving link
    ("fr3_ros2", {}, "fr3_hand_tcp", "world", "fr3_hand_tcp"),
    ("kinova_gen3_like", {}, "tool_frame", "base_link", "tool_frame"),
    ("fanuc_m900ib_like", {}, None, "base_link", "tool0"),
    ("scara_cobra_like", {}, None, "base_link", "tool0"),
    ("gantry_xyz", {}, None, None, None),
    ("fanuc_lrmate200id_like", {}, "flange", "base_link", "flange"),
    ("staubli_tx2_60_like", {"tool0": "ee_link"}, "ee_link", "base_link", "ee_link"),
    ("motoman_gp8_cad_export", {}, None, "base", "tool0"),
]


def body_frames(model):
    return {f.name for f in model.frames if f.type == pin.FrameType.BODY}


def fixed_joint_names(model):
    return {f.name for f in model.frames if f.type == pin.FrameType.FIXED_JOINT} - {"universe"}


def kept_by_the_file(text, arm):
    """The links the export must keep, read from the file's XML (not by kinedyn): every link whose path
    from the root crosses no moving joint but the chain's; and the fixed joints into them but the tip's
    (the tool's joint is the export's ``tool_joint``)."""
    root_el = ET.fromstring(text)
    parent_of = {j.find("child").get("link"): j for j in root_el.findall("joint")}
    links, joints = [], set()
    for el in root_el.findall("link"):
        name, ok = el.get("name"), True
        link = name
        while link in parent_of:
            j = parent_of[link]
            ok &= j.get("type") == "fixed" or j.get("name") in arm.joints
            link = j.find("parent").get("link")
        if ok:
            links.append(name)
            if name in parent_of and parent_of[name].get("type") == "fixed":
                joints.add(parent_of[name].get("name"))
    return links, joints


def tree(text, kept):
    """Each kept link's URDF parent link and the name of the joint between, and whether it is fixed, read
    from the XML: a file's tree as the export must write it again."""
    out = {}
    for j in ET.fromstring(text).findall("joint"):
        child = j.find("child").get("link")
        if child in kept:
            out[child] = (j.find("parent").get("link"), j.get("name"), j.get("type") == "fixed")
    return out


@pytest.mark.parametrize("name, names, tip, root_name, tip_name", CASES)
def test_export_keeps_root_tip_link_and_joint_names_and_their_frames(rng, name, names, tip, root_name, tip_name):
    text = renamed(name, **names)
    arm = robot_from_urdf(text, tip=tip)
    robot = arm.robot
    if root_name is not None:
        assert (arm.root, arm.tip) == (root_name, tip_name)
    assert (robot.world_name, robot.tool_name) == (arm.root, arm.tip)
    kept, fixed = kept_by_the_file(text, arm)
    assert {arm.root, arm.tip} | {lk.name for lk in robot.links} <= set(kept)
    assert sorted(fl.name for fl in robot.fixed_links) == sorted(set(kept) - {arm.root, arm.tip} -
                                                              {lk.name for lk in robot.links})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = to_urdf(robot)
    # the links behind moving joints off the chain: said once, on export as on import
    assert [str(w.message).split(" of ")[0] for w in caught] == (
        [f"not exported: the link{'s' if len(robot.source.left_out) > 1 else ''} {', '.join(robot.source.left_out)}"]
        if robot.source.left_out else [])
    assert set(robot.source.left_out) == {el.get("name") for el in ET.fromstring(text).findall("link")} - set(kept)
    # Pinocchio reads the export with the same joints, exactly the kept links, their fixed joints' names
    exported = pin.buildModelFromXML(out)
    assert list(exported.names[1:]) == list(arm.joints)
    assert body_frames(exported) == set(kept)
    assert fixed_joint_names(exported) == fixed
    # the file's tree: every kept link under its own parent, on its own joint (fixed links between chain
    # links, base_link_inertia and flange, are not flattened into the joint origins)
    assert tree(out, kept) == tree(text, kept)
    # kinedyn reads it back with the same root, tip, links and joints
    back = robot_from_urdf(out, tip=tip)
    assert (back.root, back.tip) == (arm.root, arm.tip) and back.joints == arm.joints
    assert [lk.name for lk in back.robot.links] == [lk.name for lk in robot.links]
    assert (back.robot.world_name, back.robot.tool_name) == (robot.world_name, robot.tool_name)
    # every kept link where the original file has it: Pinocchio on the file against Pinocchio on the export
    dynamics = robot.has_inertia
    q, qd, qdd = random_states(rng, robot, 10)
    assert_export_equals_file(pin_model(text, arm), exported, kept, q, qd, qdd, dynamics)
    # kinedyn on the export: every link frame and rnea as kinedyn on the file, and as Pinocchio on the export
    poses, again = arm.link_poses(q), back.link_poses(q)
    for link in kept:
        np.testing.assert_allclose(again[link], poses[link], rtol=0, atol=TOL, err_msg=link)
    if dynamics:
        np.testing.assert_allclose(rnea(back.robot, q, qd, qdd), rnea(robot, q, qd, qdd), rtol=0, atol=TOL)
    assert_matches_pinocchio(back, out, rng, count=5, dynamics=dynamics)
    # the TOML robot file keeps the names and frames: the same export, bit for bit
    toml = robot_to_toml(robot)
    assert (f'world_name = "{arm.root}"' in toml) and (f'tool_name = "{arm.tip}"' in toml)
    from_toml = robot_from_toml(toml)
    assert from_toml == robot and to_urdf(from_toml) == out
    # exported again from what was read back: the same names
    assert body_frames(pin.buildModelFromXML(to_urdf(back.robot))) == set(kept)


def test_ros_industrial_ur_frames_are_the_files_own_not_the_dh_frames(rng):
    """UR's URDF frames are not its DH frames (base_link_inertia is turned by pi; the wrist frames by
    rpy): the links carry their own frames, and the export writes UR's rpy back, not a DH layout."""
    arm = read_urdf(DATA / "ur5e_ros2.urdf")
    frames = [lk.frame for lk in arm.robot.links]
    assert sum(f is not None for f in frames) >= 3
    for f in frames:
        if f is not None:
            np.testing.assert_allclose(f.matrix[:2, 3], 0.0, atol=0)  # origin on the joint axis
    out = to_urdf(arm.robot)
    assert '<link name="world"/>' in out and '<link name="tool"' not in out and '<child link="tool0"/>' in out
    # base_link is the file's own, fixed to the world by the file's base_joint, not kinedyn's DH frame 0
    assert re.search(r'<joint name="base_joint" type="fixed">\s*<parent link="world"/>\s*<child link="base_link"/>\s*'
                     r'<origin xyz="0 0 0" rpy="0 0 0"/>', out)
    # the first joint hangs from base_link_inertia at the file's own origin (xyz="0 0 0.1625" rpy="0 0 0"),
    # and base_link_inertia from base_link on the file's joint, turned by pi; so does tool0 from flange
    for joint, parent, xyz, rpy in [("shoulder_pan_joint", "base_link_inertia", [0, 0, 0.1625], [0, 0, 0]),
                                    ("base_link-base_link_inertia", "base_link", [0, 0, 0], [0, 0, np.pi]),
                                    ("flange-tool0", "flange", [0, 0, 0], [np.pi / 2, 0, np.pi / 2])]:
        found = re.search(f'<joint name="{joint}".*?<parent link="([^"]*)"/>.*?<origin xyz="([^"]*)" rpy="([^"]*)"/>',
                          out, re.S)
        assert found.group(1) == parent
        np.testing.assert_allclose([float(v) for v in found.group(2).split()], xyz, rtol=0, atol=1e-15)
        np.testing.assert_allclose(np.abs([float(v) for v in found.group(3).split()]), rpy, rtol=0, atol=1e-15)


def test_a_robot_without_names_is_written_as_before(rng):
    robot = random_robot(rng, n=4)
    assert robot.world_name == robot.tool_name == "" and all(lk.frame is None for lk in robot.links)
    out = to_urdf(robot)
    model = pin.buildModelFromXML(out)
    assert body_frames(model) == {"world", "base_link", "link_1", "link_2", "link_3", "link_4", "tool"}
    named = robot.replace(world_name="floor", tool_name="gripper")
    model = pin.buildModelFromXML(to_urdf(named))
    assert body_frames(model) == {"floor", "link_1", "link_2", "link_3", "link_4", "gripper"}
    back = robot_from_urdf(to_urdf(named))
    q = rng.uniform(-2, 2, (6, 4))
    np.testing.assert_allclose(kinedyn.fk(back.robot, q), kinedyn.fk(robot, q), rtol=0, atol=TOL)


def test_names_that_clash_fall_back():
    """A world named like a link, a tool named like a link that cannot be it (a payload on the tool):
    the links keep their names, the root and tool take ``world`` and ``tool``."""
    robot = kinedyn.rrr()
    robot = robot.replace(links=[lk.replace(name=n) for lk, n in zip(robot.links, ["a", "b", "c"], strict=True)],
                          world_name="a", tool_name="c").with_payload(1.0)
    model = pin.buildModelFromXML(to_urdf(robot))
    assert body_frames(model) == {"world", "a", "b", "c", "tool"}
    # the tool 3 m beyond c's frame is not c, and the world took "tool"
    robot = robot.replace(world_name="tool", tool_name="c", payload=None)
    assert body_frames(pin.buildModelFromXML(to_urdf(robot))) == {"tool", "a", "b", "c", "tool_2"}
    # a tool at c's own frame under c's name is c: no tool link (a new tool drops the name unless given)
    robot = robot.replace(tool=None, tool_name="c")
    assert body_frames(pin.buildModelFromXML(to_urdf(robot))) == {"tool", "a", "b", "c"}


def test_link_frame_is_checked_and_read_from_toml():
    base = 'name = "a"\n[[link]]\nalpha = 0.0\na = 0.0\nd = 1.0\n'
    robot = robot_from_toml(base + 'frame = {xyz = [0.0, 0.0, 0.25], rpy = [1.5707963267948966, 0.0, 0.0]}\n')
    assert robot.links[0].frame == Frame.from_xyz_rpy([0, 0, 0.25], [np.pi / 2, 0, 0])
    deg = robot_from_toml('angle_unit = "deg"\n' + base + 'frame = {xyz = [0.0, 0.0, 0.25], rpy = [90.0, 0.0, 0.0]}\n')
    np.testing.assert_allclose(deg.links[0].frame.matrix, robot.links[0].frame.matrix, atol=1e-15)
    assert robot_from_toml('world_name = "base"\ntool_name = "tool0"\n' + base).world_name == "base"
    assert robot_from_toml(base + "frame = {xyz = [0.0, 0.0, 0.0]}\n").links[0].frame is None  # the joint frame
    with pytest.raises(ConfigError, match=r"^<string>: link 1: frame must be a table \(frame = \{xyz = "):
        robot_from_toml(base + "frame = 3\n")
    with pytest.raises(ConfigError, match=r"^<string>: link 1: frame: unknown key 'xzy' \(did you mean 'xyz'\?\)"):
        robot_from_toml(base + "frame = {xzy = [0.0, 0.0, 0.0]}\n")
    with pytest.raises(ConfigError, match=r"^<string>: world_name must be a string, got 3$"):
        robot_from_toml("world_name = 3\n" + base)
    with pytest.raises(ConfigError, match=r"link 1: frame: its origin must lie on the joint axis \(x = y = 0 in "
                                          r"the joint frame\), got x = 0\.1, y = 0 m"):
        robot_from_toml(base + "frame = {xyz = [0.1, 0.0, 0.0]}\n")
    # a prismatic joint's link may sit anywhere
    assert robot_from_toml(base + 'joint = "prismatic"\nframe = {xyz = [0.1, 0.0, 0.0]}\n').links[0].frame
    with pytest.raises(ModelError, match=r"frame must be a Frame, got ndarray"):
        kinedyn.Link(frame=np.eye(4))
    with pytest.raises(ModelError, match=r"tool_name must be a string"):
        kinedyn.rrr().replace(tool_name=None)


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_links_with_their_own_frames_export_where_the_frames_are(rng, convention):
    """Random arms (either convention, prismatic joints among them) whose links carry their own frames
    (turned, moved along the joint axis; a prismatic link anywhere) and a base: Pinocchio's reader on the
    export puts each link at the joint frame times its frame, and its rnea and tool equal kinedyn's."""
    for _ in range(3):
        robot = random_robot(rng, n=5, convention=convention, base=True)
        frames = []
        for lk in robot.links:
            xyz = (0.0, 0.0, rng.uniform(-0.3, 0.3)) if lk.is_revolute else tuple(rng.uniform(-0.3, 0.3, 3))
            frames.append(Frame.from_xyz_rpy(xyz, rng.uniform(-np.pi, np.pi, 3), where="frame"))
        robot = robot.replace(links=[lk.replace(frame=f) for lk, f in zip(robot.links, frames, strict=True)],
                              world_name="floor", tool_name="tcp")
        out = to_urdf(robot)
        model = pin.buildModelFromXML(out)
        data = model.createData()
        q, qd, qdd = random_states(rng, robot, 5)
        joint_frames = kinedyn.fk_frames(robot, q)  # DH frames; joint frame i is link i's for MDH
        tool, tau = kinedyn.fk(robot, q), rnea(robot, q, qd, qdd)
        friction = np.array([lk.viscous for lk in robot.links]) * qd + \
            np.array([lk.coulomb for lk in robot.links]) * np.sign(qd)
        for s in range(len(q)):
            qp = pin_q(model, q[s])
            pin.framesForwardKinematics(model, data, qp)
            for i, (lk, f) in enumerate(zip(robot.links, frames, strict=True)):
                J = joint_frames[s, i + 1]
                if convention == "dh":  # joint frame i: link i's DH frame moved back by Rx(alpha_i) Tx(a_i)
                    J = J @ np.linalg.inv(dh_matrix(lk.alpha, lk.a, 0.0, 0.0, "dh"))
                got = data.oMf[model.getFrameId(lk.name.replace(" ", "_"), pin.FrameType.BODY)].homogeneous
                np.testing.assert_allclose(got, J @ f.matrix, rtol=0, atol=TOL, err_msg=lk.name)
            np.testing.assert_allclose(data.oMf[model.getFrameId("tcp", pin.FrameType.BODY)].homogeneous, tool[s],
                                       rtol=0, atol=TOL)
            np.testing.assert_allclose(pin.rnea(model, data, qp, qd[s], qdd[s]), tau[s] - friction[s], rtol=0,
                                       atol=TOL)


def _random_urdf(rng, root, tip):
    """A random serial URDF: 3-7 moving joints (revolute, continuous, prismatic) with fixed joints between
    them, every origin with a random xyz and rpy, every axis a random direction, inertials on most links
    (fixed ones too), the root and tip named as given."""
    def vec(v):
        return " ".join(repr(float(x)) for x in v)

    def inertial():
        if rng.uniform() < 0.2:
            return ""
        m, (a, b, c) = rng.uniform(0.2, 3), rng.uniform(0.02, 0.3, 3)  # a box turned at random
        R = Rotation.random(random_state=int(rng.integers(1 << 30))).as_matrix()
        I = R @ np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * (m / 12) @ R.T
        return (f'<inertial><origin xyz="{vec(rng.uniform(-0.1, 0.1, 3))}" rpy="{vec(rng.uniform(-3, 3, 3))}"/>'
                f'<mass value="{float(m)!r}"/><inertia ixx="{float(I[0, 0])!r}" '
                f'ixy="{float(I[0, 1])!r}" ixz="{float(I[0, 2])!r}" iyy="{float(I[1, 1])!r}" iyz="{float(I[1, 2])!r}" '
                f'izz="{float(I[2, 2])!r}"/></inertial>')

    links, joints, parent, k = [f'<link name="{root}"/>'], [], root, 0
    n = int(rng.integers(3, 8))
    for i in range(1, n + 1):
        for _ in range(int(rng.integers(0, 3))):  # fixed links before the joint
            k += 1
            links.append(f'<link name="fixed_{k}">{inertial()}</link>')
            joints.append(f'<joint name="fixed_{k}_joint" type="fixed"><parent link="{parent}"/>'
                          f'<child link="fixed_{k}"/><origin xyz="{vec(rng.uniform(-0.2, 0.2, 3))}" '
                          f'rpy="{vec(rng.uniform(-3, 3, 3))}"/></joint>')
            parent = f"fixed_{k}"
        kind = rng.choice(["revolute", "continuous", "prismatic"], p=[0.6, 0.2, 0.2])
        limit = "" if kind == "continuous" else '<limit lower="-2" upper="2" effort="10" velocity="2"/>'
        links.append(f'<link name="part_{i}">{inertial()}</link>')
        joints.append(f'<joint name="axis_{i}" type="{kind}"><parent link="{parent}"/><child link="part_{i}"/>'
                      f'<origin xyz="{vec(rng.uniform(-0.3, 0.3, 3))}" rpy="{vec(rng.uniform(-3, 3, 3))}"/>'
                      f'<axis xyz="{vec(rng.normal(size=3))}"/>{limit}</joint>')
        parent = f"part_{i}"
    links.append(f'<link name="{tip}"/>')
    joints.append(f'<joint name="tip_joint" type="fixed"><parent link="{parent}"/><child link="{tip}"/>'
                  f'<origin xyz="{vec(rng.uniform(-0.2, 0.2, 3))}" rpy="{vec(rng.uniform(-3, 3, 3))}"/></joint>')
    return '<robot name="random">' + "".join(links + joints) + "</robot>"


@pytest.mark.parametrize("root, tip", [("base_link", "tool0"), ("base", "flange"), ("world", "ee_link")])
def test_random_urdf_round_trip_keeps_names_frames_and_dynamics(rng, root, tip):
    checked = 0
    for _ in range(6):
        text = _random_urdf(rng, root, tip)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # random axes may lie nearly parallel
            arm = robot_from_urdf(text)
        if arm.robot.source.warnings:  # nearly parallel axes: the arm is not the file's exactly
            continue
        checked += 1
        robot = arm.robot
        assert (arm.root, arm.tip) == (root, tip)
        out = to_urdf(robot)
        back = robot_from_urdf(out)
        kept, fixed = kept_by_the_file(text, arm)
        assert (back.root, back.tip, back.joints) == (root, tip, arm.joints)
        assert body_frames(pin.buildModelFromXML(out)) == set(kept)
        assert tree(out, kept) == tree(text, kept)  # the fixed links between the joints where they were
        q, qd, qdd = random_states(rng, robot, 5)
        assert_export_equals_file(pin_model(text, arm), pin.buildModelFromXML(out), kept, q, qd, qdd,
                                  robot.has_inertia)
        assert_matches_pinocchio(back, out, rng, count=3, dynamics=robot.has_inertia)
    assert checked >= 4


def test_fixed_links_are_checked_and_read_from_toml():
    base = 'name = "a"\ntool_name = "tcp"\n[[link]]\nalpha = 0.0\na = 0.0\nd = 1.0\nname = "arm"\n'
    robot = robot_from_toml(base + '[[fixed_link]]\nname = "flange"\nparent = "arm"\njoint_name = "arm-flange"\n'
                            'xyz = [0.0, 0.0, 0.1]\n[[fixed_link]]\nname = "cam"\nparent = "flange"\n'
                            '[[fixed_link]]\nname = "base"\nparent = "world"\nrpy = [0.0, 0.0, 3.0]\n')
    assert [(f.name, f.parent, f.joint_name) for f in robot.fixed_links] == [
        ("flange", "arm", "arm-flange"), ("cam", "flange", ""), ("base", "world", "")]
    assert robot.fixed_links[1].frame.is_identity
    assert robot_from_toml(robot_to_toml(robot)) == robot
    model = pin.buildModelFromXML(to_urdf(robot))
    assert body_frames(model) == {"world", "base_link", "arm", "tcp", "flange", "cam", "base"}
    # "base_joint" is the export's own here (world -> base_link): the fixed link's joint falls back
    assert fixed_joint_names(model) == {"base_joint", "tool_joint", "arm-flange", "cam_joint", "fixed_3_joint"}
    for text, message in [
        ('[[fixed_link]]\nparent = "arm"\n', r"fixed_link 1: missing required key 'name'"),
        ('[[fixed_link]]\nname = "f"\nparent = "hand"\n', r"fixed link 'f': parent 'hand' is not the world, a link, "
                                                          r"the tool or a fixed link before it"),
        ('[[fixed_link]]\nname = "arm"\nparent = "world"\n', r"fixed link 'arm': the name is taken"),
        ('[[fixed_link]]\nname = "f"\nparent = "arm"\nxzy = [0.0, 0.0, 0.0]\n', r"fixed_link 1: unknown key 'xzy'"),
        ("[fixed_link]\nname = 3\n", r"fixed_link must be \[\[fixed_link\]\] tables"),
    ]:
        with pytest.raises(ConfigError, match=message):
            robot_from_toml(base + text)
