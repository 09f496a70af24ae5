"""Robot.replace keeps the names and frames that describe what it changes true, and the URDF export writes a
replaced arm as it now is: a new tool is no longer the file's tip link (``tool_name``, ``tool_parent``,
``tool_joint_name`` dropped unless given; fixed links on the old tool stay on the arm); a new base moves the
fixed links the arm stands on with it (``links[0].parent`` and above), not the world or what else is fixed
to it; new links take the fixed links and a tool named after the last link with them. Oracle: Pinocchio's
reader on the original file against Pinocchio's reader on the export, every link frame at random q (1e-10);
``kinedyn robot`` on the saved robot. Also the joints' own mounts (``Link.parent``, ``tool_parent``) on
random arms of both conventions: Pinocchio on the export puts every link, fixed link and the tool where
kinedyn does."""

import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from robots import pin_q, random_robot
from test_urdf_import import TOL, pin_model, random_states

import kinedyn as kd
from kinedyn.dynamics import rnea
from kinedyn.io.config import robot_from_toml
from kinedyn.io.robot_write import robot_to_toml
from kinedyn.io.urdf import to_urdf
from kinedyn.io.urdf_read import robot_from_urdf
from kinedyn.model import FixedLink, Frame, ModelError
from kinedyn.transforms import dh_matrix

DATA = Path(__file__).parent / "data"
SRC = Path(__file__).parents[1] / "src"


def ur_with_extras():
    """UR5e (ROS 2 description: world -> base_link -> base_link_inertia -> shoulder_link ... flange -> tool0)
    with a camera fixed on tool0 and a table fixed to the world beside the arm."""
    text = (DATA / "ur5e_ros2.urdf").read_text()
    extra = ('<link name="camera"/><joint name="tool0-camera" type="fixed"><parent link="tool0"/>'
             '<child link="camera"/><origin xyz="0.03 -0.02 0.05" rpy="0.3 -0.2 1.1"/></joint>'
             '<link name="table"/><joint name="world-table" type="fixed"><parent link="world"/>'
             '<child link="table"/><origin xyz="0.6 0.1 -0.02" rpy="0 0 0.4"/></joint></robot>')
    text = text.replace("</robot>", extra)
    return text, robot_from_urdf(text, tip="tool0")


def frames_of(model, q, names):
    """Pinocchio's pose (k, 4, 4) of each named body frame at kinedyn's q (k, n)."""
    data = model.createData()
    out = {name: [] for name in names}
    for s in range(len(q)):
        pin.framesForwardKinematics(model, data, pin_q(model, q[s]))
        for name in names:
            out[name].append(data.oMf[model.getFrameId(name, pin.FrameType.BODY)].homogeneous.copy())
    return {name: np.array(v) for name, v in out.items()}


def bodies(model):
    return {f.name for f in model.frames if f.type == pin.FrameType.BODY}


def test_a_new_tool_is_no_longer_the_tip_link(rng, tmp_path):
    text, arm = ur_with_extras()
    robot = arm.robot
    assert (robot.tool_name, robot.tool_parent, robot.tool_joint_name) == ("tool0", "flange", "flange-tool0")
    assert [fl.parent for fl in robot.fixed_links if fl.name == "camera"] == ["tool0"]
    tcp = Frame.from_xyz_rpy([0.0, 0.0, 0.15], [0.0, 0.2, 0.0], where="tool")
    new = robot.replace(tool=tcp)
    assert (new.tool_name, new.tool_parent, new.tool_joint_name) == ("", "", "")
    # the camera stays where it was on the arm: now on the last link, at the old tool0 times its pose there
    (camera,) = [fl for fl in new.fixed_links if fl.name == "camera"]
    assert camera.parent == "wrist_3_link" and camera.joint_name == "tool0-camera"
    assert {fl.name: fl for fl in new.fixed_links if fl.name != "camera"} == \
        {fl.name: fl for fl in robot.fixed_links if fl.name != "camera"}
    # the export: no tool0, a "tool" at the new tool; every other link where the original file has it
    out = to_urdf(new)
    exported = pin.buildModelFromXML(out)
    kept = bodies(pin_model(text, arm)) - {"tool0"}
    assert bodies(exported) == kept | {"tool"}
    assert '"tool0"' not in out and '<joint name="tool_joint" type="fixed">' in out
    q = random_states(rng, robot, 8)[0]
    got, want = frames_of(exported, q, kept | {"tool"}), frames_of(pin_model(text, arm), q, kept)
    for name in kept:
        np.testing.assert_allclose(got[name], want[name], rtol=0, atol=TOL, err_msg=name)
    np.testing.assert_allclose(got["tool"], kd.fk(new, q), rtol=0, atol=TOL)
    np.testing.assert_allclose(kd.fk(new, q), kd.fk(robot, q) @ tcp.matrix, rtol=0, atol=1e-12)
    # given a name, the new tool takes it (and hangs from the last link, on the export's tool joint)
    named = robot.replace(tool=tcp, tool_name="gripper_tcp")
    out = to_urdf(named)
    assert bodies(pin.buildModelFromXML(out)) == kept | {"gripper_tcp"}
    assert re.search(r'<joint name="tool_joint" type="fixed">\s*<parent link="wrist_3_link"/>\s*'
                     r'<child link="gripper_tcp"/>', out)
    # the same pose again changes nothing
    assert robot.replace(tool=robot.tool) == robot
    assert robot.replace(tool=robot.tool).source.changed == ()
    # what the saved robot says: its source comment and kinedyn robot on it
    assert "tip link tool0 was the tool frame" in "\n".join(new.source.lines())
    kd.save_robot(new, tmp_path / "ur.toml")
    saved = (tmp_path / "ur.toml").read_text()
    assert "tool_name" not in saved and "tool_parent" not in saved and "was the tool frame" in saved
    assert robot_from_toml(saved) == new
    shown = subprocess.run([sys.executable, "-m", "kinedyn", "robot", str(tmp_path / "ur.toml")], capture_output=True,
                           text=True, env={"PYTHONPATH": str(SRC), "PATH": "/usr/bin:/bin"}, check=True).stdout
    assert "tool = tool;" in shown and "tool0" not in shown.split("named frames:")[1].split("\n\n")[0]
    before = subprocess.run([sys.executable, "-m", "kinedyn", "robot", str(DATA / "ur5e_ros2.urdf")],
                            capture_output=True, text=True, env={"PYTHONPATH": str(SRC), "PATH": "/usr/bin:/bin"},
                            check=True).stdout
    assert "tool = tool0 (on flange, joint flange-tool0)" in before and "tip link tool0 is the tool frame" in before


def test_a_new_base_moves_the_links_the_arm_stands_on(rng):
    text, arm = ur_with_extras()
    robot = arm.robot
    assert robot.links[0].parent == "base_link_inertia"
    ceiling = Frame.from_xyz_rpy([0.2, -0.1, 2.5], [np.pi, 0.0, 0.3], where="base")
    new = robot.replace(base=ceiling)
    assert new.world_name == "world" and new.source.changed == ("base",)
    assert "the arm has been moved in it since" in "\n".join(new.source.lines())
    M = ceiling.matrix @ np.linalg.inv(robot.T_world_base)  # the arm's move in the world
    out = to_urdf(new)
    exported = pin.buildModelFromXML(out)
    names = bodies(pin_model(text, arm))
    assert bodies(exported) == names
    q = random_states(rng, robot, 8)[0]
    got, want = frames_of(exported, q, names), frames_of(pin_model(text, arm), q, names)
    for name in names - {"world", "table"}:  # base_link, base_link_inertia, base and the arm: moved with it
        np.testing.assert_allclose(got[name], M @ want[name], rtol=0, atol=TOL, err_msg=name)
    for name in ("world", "table"):  # the world, and what is fixed to it off the arm's way, stay
        np.testing.assert_allclose(got[name], want[name], rtol=0, atol=TOL, err_msg=name)
    np.testing.assert_allclose(got["tool0"], kd.fk(new, q), rtol=0, atol=TOL)
    # each link keeps its own frame (Link.frame is in its joint frame)
    assert [lk.frame for lk in new.links] == [lk.frame for lk in robot.links]
    # the file's tree is kept: the shoulder joint on base_link_inertia, at the file's own origin
    assert re.search(r'<joint name="shoulder_pan_joint" type="revolute">\s*<parent link="base_link_inertia"/>', out)
    assert to_urdf(robot_from_toml(robot_to_toml(new))) == out


def test_new_links_take_the_fixed_links_and_the_tool_name_with_them(rng):
    text = (DATA / "panda.urdf").read_text()
    arm = robot_from_urdf(text, tip="panda_link7")  # the tip is the last moving link: tool_name names it
    robot = arm.robot
    assert robot.tool_name == "panda_link7" == robot.links[-1].name
    renamed = robot.replace(links=[lk.replace(name=f"seg{i}", a=lk.a + 0.01 * (i == 3))
                                   for i, lk in enumerate(robot.links, 1)])
    assert renamed.tool_name == "seg7"
    old_parents = {fl.name: fl.parent for fl in robot.fixed_links}
    back = {f"seg{i}": lk.name for i, lk in enumerate(robot.links, 1)}
    assert {fl.name: back.get(fl.parent, fl.parent) for fl in renamed.fixed_links} == old_parents
    assert [lk.frame for lk in renamed.links] == [lk.frame for lk in robot.links]
    assert renamed.source.changed == ("links",)
    with pytest.warns(UserWarning, match=r"^not exported: the links panda_leftfinger, panda_rightfinger of"):
        exported = pin.buildModelFromXML(to_urdf(renamed))
    assert bodies(exported) == {robot.world_name} | set(back) | {fl.name for fl in renamed.fixed_links}
    q = random_states(rng, robot, 5)[0]
    fk = kd.fk_frames(renamed, q)
    got = frames_of(exported, q, [f"seg{i}" for i in range(1, 8)] + [fl.name for fl in renamed.fixed_links])
    for i, lk in enumerate(renamed.links, 1):  # each link at its joint frame times its own frame
        own = np.eye(4) if lk.frame is None else lk.frame.matrix
        np.testing.assert_allclose(got[lk.name], fk[:, i] @ own, rtol=0, atol=TOL, err_msg=lk.name)
    for fl in renamed.fixed_links:
        anchor, T = renamed.named_anchor(fl.name)
        k = [lk.name for lk in renamed.links].index(anchor) + 1 if anchor.startswith("seg") else 0
        own = np.eye(4) if k == 0 or renamed.links[k - 1].frame is None else renamed.links[k - 1].frame.matrix
        base = fk[:, k] @ own if k else np.broadcast_to(np.eye(4), fk[:, 0].shape)
        np.testing.assert_allclose(got[fl.name], base @ T, rtol=0, atol=TOL, err_msg=fl.name)
    # same names: nothing follows, nothing is said
    same = robot.replace(links=[lk.replace(viscous=0.1) for lk in robot.links])
    assert same.fixed_links == robot.fixed_links and same.source.changed == ()
    # fewer links: the tool is not panda_link7 any more, and a fixed link on it is an error naming it
    assert robot.replace(links=robot.links[:6], fixed_links=()).tool_name == ""
    with pytest.raises(ModelError, match=r"fixed link 'panda_link8': parent 'panda_link7' is not the world, a link"):
        robot.replace(links=robot.links[:6])


def _mounted(rng, convention):
    """A random arm whose every joint is mounted on a fixed link (a random pose on the link before, or the
    world), with a fixed link on top of some mounts, and the tool on a fixed link on the last link."""
    robot = random_robot(rng, n=5, convention=convention, base=True)
    links, fixed = [], []
    for i, lk in enumerate(robot.links):
        before = "floor" if i == 0 else f"part{i}"
        fixed.append(FixedLink(f"mount{i + 1}", before, Frame.from_xyz_rpy(rng.uniform(-0.3, 0.3, 3),
                                                                             rng.uniform(-3, 3, 3))))
        if rng.uniform() < 0.5:  # a second fixed link between
            fixed.append(FixedLink(f"spacer{i + 1}", f"mount{i + 1}", Frame.from_xyz_rpy(rng.uniform(-0.2, 0.2, 3),
                                                                                       rng.uniform(-3, 3, 3))))
        xyz = (0.0, 0.0, rng.uniform(-0.3, 0.3)) if lk.is_revolute else tuple(rng.uniform(-0.3, 0.3, 3))
        links.append(lk.replace(name=f"part{i + 1}", joint_name=f"axis{i + 1}", parent=fixed[-1].name,
                                frame=Frame.from_xyz_rpy(xyz, rng.uniform(-3, 3, 3))))
    fixed.append(FixedLink("flange", "part5", Frame.from_xyz_rpy(rng.uniform(-0.2, 0.2, 3), rng.uniform(-3, 3, 3))))
    return robot.replace(links=links, world_name="floor", tool_name="tcp", fixed_links=fixed, tool_parent="flange",
                         tool_joint_name="flange-tcp")


@pytest.mark.parametrize("convention", ["mdh", "dh"])
def test_joints_mounted_on_fixed_links_export_where_kinedyn_has_them(rng, convention):
    for _ in range(3):
        robot = _mounted(rng, convention)
        out = to_urdf(robot)
        model = pin.buildModelFromXML(out)
        for i, lk in enumerate(robot.links):  # each joint's parent is its mount
            assert re.search(f'<joint name="axis{i + 1}" type="[a-z]+">\\s*<parent link="{lk.parent}"/>', out)
        assert re.search(r'<joint name="flange-tcp" type="fixed">\s*<parent link="flange"/>\s*<child link="tcp"/>',
                         out)
        q, qd, qdd = random_states(rng, robot, 5)
        F = kd.fk_frames(robot, q)
        names = [lk.name for lk in robot.links] + [fl.name for fl in robot.fixed_links] + ["tcp"]
        got = frames_of(model, q, names)
        own = {}
        for i, lk in enumerate(robot.links):
            J = F[:, i + 1]
            if convention == "dh":  # joint frame i: link i's DH frame moved back by Rx(alpha_i) Tx(a_i)
                J = J @ np.linalg.inv(dh_matrix(lk.alpha, lk.a, 0.0, 0.0, "dh"))
            own[lk.name] = J @ (np.eye(4) if lk.frame is None else lk.frame.matrix)
            np.testing.assert_allclose(got[lk.name], own[lk.name], rtol=0, atol=TOL, err_msg=lk.name)
        own["floor"] = np.broadcast_to(np.eye(4), F[:, 0].shape)
        for fl in robot.fixed_links:
            anchor, T = robot.named_anchor(fl.name)
            np.testing.assert_allclose(got[fl.name], own[anchor] @ T, rtol=0, atol=TOL, err_msg=fl.name)
        np.testing.assert_allclose(got["tcp"], kd.fk(robot, q), rtol=0, atol=TOL)
        data = model.createData()
        friction = np.array([lk.viscous for lk in robot.links]) * qd + \
            np.array([lk.coulomb for lk in robot.links]) * np.sign(qd)
        tau = rnea(robot, q, qd, qdd) - friction
        for s in range(len(q)):
            np.testing.assert_allclose(pin.rnea(model, data, pin_q(model, q[s]), qd[s], qdd[s]), tau[s], rtol=0,
                                       atol=TOL)
        # the TOML file keeps the mounts: the same robot, the same export
        assert robot_from_toml(robot_to_toml(robot)) == robot and to_urdf(robot_from_toml(robot_to_toml(robot))) == out
        # kinedyn reads its export back with the same mounts (MDH: the links' own frames come back the same)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            back = robot_from_urdf(out, tip="tcp").robot
        assert [lk.parent for lk in back.links] == [lk.parent for lk in robot.links]
        assert (back.tool_parent, back.tool_joint_name) == ("flange", "flange-tcp")


def test_mounts_are_checked():
    robot = kd.rrr().replace(world_name="floor", fixed_links=[FixedLink("plate", "floor", Frame.identity()),
                                                              FixedLink("cap", "link 3", Frame.identity())])
    links = robot.links
    assert robot.replace(links=[links[0].replace(parent="plate"), *links[1:]]).links[0].parent == "plate"
    with pytest.raises(ModelError, match=r"^link 2 \(link 2\): parent 'plate' must be a fixed link on link 'link 1' "
                                         r"\(the joint is mounted on it\)$"):
        robot.replace(links=[links[0], links[1].replace(parent="plate"), links[2]])
    with pytest.raises(ModelError, match=r"^link 1 \(link 1\): parent 'nowhere' must be a fixed link on the world"):
        robot.replace(links=[links[0].replace(parent="nowhere"), *links[1:]])
    assert robot.replace(tool_parent="cap").tool_parent == "cap"
    with pytest.raises(ModelError, match=r"^tool_parent 'plate' must be a fixed link on the last link 'link 3'"):
        robot.replace(tool_parent="plate")
    with pytest.raises(ModelError, match=r"parent must be a string, got 3"):
        kd.Link(parent=3)
    with pytest.raises(kd.io.config.ConfigError, match=r"^<string>: link 1: parent must be a string, got 3$"):
        robot_from_toml('[[link]]\nalpha = 0.0\na = 0.0\nd = 1.0\nparent = 3\n')


def test_links_off_the_chain_are_said_to_be_left_out_when_read_and_when_exported():
    text = (DATA / "abb_irb6700_like.urdf").read_text()
    arm = robot_from_urdf(text, tip="flange")
    assert arm.robot.source.left_out == ("cylinder", "piston")
    (note,) = [n for n in arm.notes if n.startswith("not kept:")]
    assert note == ("not kept: the links cylinder, piston behind moving joints off the chain are not among the arm's "
                    "own links and fixed links (their mass is in the chain links, as the notes above say), so the URDF "
                    "export leaves them out")
    with pytest.warns(UserWarning, match=r"^not exported: the links cylinder, piston of <string>, behind moving joints "
                                         r"off the chain \(their mass is in the chain links"):
        out = to_urdf(arm.robot)
    assert "not exported" not in out  # said, not written: the export of the saved TOML file is the same
    # a robot read from the TOML file saved from it keeps them (left_out_links) and says the same
    with pytest.warns(UserWarning, match=r"^not exported: the links cylinder, piston of the URDF file the arm was "
                                         r"read from \(the left_out_links of <string>\), behind moving joints off"):
        assert to_urdf(robot_from_toml(robot_to_toml(arm.robot))) == out
    assert not {"cylinder", "piston"} & bodies(pin.buildModelFromXML(out))
    # an arm without such links says nothing
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plain = to_urdf(robot_from_urdf((DATA / "ur5e_ros2.urdf").read_text()).robot)
    assert "not exported" not in plain
