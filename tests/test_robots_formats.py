"""MJCF (through mujoco) and xacro (through xacro), both optional: fixtures written for these tests
(tests/data/robots/mjcf, tests/data/robots/xacro). The 6R arm has the UR5's dimensions of Modern Robotics
Example 4.5, so its screws and M are checked against the book's numbers (tests/conftest.py); its POE fk is
checked against MuJoCo's own kinematics, against yourdfpy on the xacro expansion of the same arm, and
across the two files. Malformed files give one-line errors naming the file and the line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import screwcore as sc
from tests.conftest import UR5_M, UR5_S
from tests.test_robots_errors import assert_one_line_error
from tests.test_robots_loading import assert_fk_matches_reference, random_configs

DATA = Path(__file__).parent / "data" / "robots"
ARM6_MJCF = DATA / "mjcf" / "arm6.xml"
SLIDER = DATA / "mjcf" / "slider.xml"
ARM6_XACRO = DATA / "xacro" / "arm6.urdf.xacro"
W1, W2 = 0.109, 0.082
UR5_NAMES = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]


@pytest.fixture(scope="module")
def mujoco():
    return pytest.importorskip("mujoco", reason="optional package mujoco not installed (pip install mujoco)")


@pytest.fixture(scope="module")
def xacro():
    return pytest.importorskip("xacro", reason="optional package xacro not installed (pip install xacro)")


def mujoco_pose(mujoco, model, data, body: str) -> np.ndarray:
    b = model.body(body).id
    T = np.eye(4)
    T[:3, :3] = data.xmat[b].reshape(3, 3)
    T[:3, 3] = data.xpos[b]
    return T


# -- MJCF -----------------------------------------------------------------------------------------------------
def test_mjcf_6r_arm_is_modern_robotics_ur5(mujoco):
    robot = sc.load_robot(ARM6_MJCF)
    assert robot.joint_names == UR5_NAMES and robot.joint_types == ["revolute"] * 6
    np.testing.assert_allclose(robot.screws, UR5_S, atol=1e-12)
    np.testing.assert_allclose(robot.home, UR5_M, atol=1e-12)  # the tool body's quaternion is M's rotation
    np.testing.assert_allclose(robot.limits, [[-3.1, 3.1]] * 6)  # from the joint class of the included file
    np.testing.assert_allclose(robot.home_theta, [0, -1.2, 1.5, -0.3, -1.5708, 0])  # its keyframe "home"
    assert robot.reference == "MuJoCo" and robot.source == "MJCF arm6.xml"
    assert_fk_matches_reference(robot, 200)


def test_mjcf_reference_is_mujocos_own_kinematics(mujoco):
    """reference_fk against mj_kinematics run here, and the POE fk against both, to 1e-9."""
    robot = sc.load_robot(SLIDER)
    model = mujoco.MjModel.from_xml_path(str(SLIDER))
    data = mujoco.MjData(model)
    theta = random_configs(robot, 100, seed=3)
    for t in theta:
        data.qpos[:] = t  # the chain is the whole model: qpos = θ
        mujoco.mj_kinematics(model, data)
        expected = mujoco_pose(mujoco, model, data, "tip")
        np.testing.assert_allclose(robot.reference_fk(t), expected, atol=1e-12)
        np.testing.assert_allclose(robot.fk(t), expected, atol=1e-9)


def test_mjcf_slide_joint_two_joints_in_one_body_limits_and_home(mujoco):
    robot = sc.load_robot(SLIDER)
    assert robot.joint_names == ["turn", "lift", "spin", "bend"]
    assert robot.joint_types == ["revolute", "prismatic", "revolute", "revolute"]
    assert robot.link_names == ["column", "carriage", "carriage", "hand", "tip"]
    S = robot.screws
    assert np.allclose(S[1, :3], 0) and np.isclose(np.linalg.norm(S[1, 3:]), 1)  # slide: (0, v̂)
    assert np.isclose(np.linalg.norm(S[0, :3]), 1) and abs(S[0, :3] @ S[0, 3:]) < 1e-12  # axis "0.3 0.4 0.5" made unit
    np.testing.assert_allclose(robot.limits[[0, 1, 3]], [[-2, 2], [0, 0.4], [-1, 1]])
    assert np.isinf(robot.limits[2]).all() and robot.continuous == [False, False, True, False]
    np.testing.assert_allclose(robot.home_theta, [0.2, 0.1, 0.0, -0.3])
    # joint 1's axis passes through its anchor: the body frame at pos, turned by quat, then the joint's pos
    w, x, y, z = np.array([0.8, 0.2, -0.4, 0.4]) / np.linalg.norm([0.8, 0.2, -0.4, 0.4])
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    anchor = np.array([0.1, -0.2, 0.3]) + R @ [0.05, 0, 0.1]
    axis = R @ (np.array([0.3, 0.4, 0.5]) / np.linalg.norm([0.3, 0.4, 0.5]))
    np.testing.assert_allclose(S[0], np.concatenate([axis, -np.cross(axis, anchor)]), atol=1e-12)


def test_mjcf_and_xacro_of_one_arm_give_one_fk(mujoco, xacro):
    a, b = sc.load_robot(ARM6_MJCF), sc.load_robot(ARM6_XACRO)
    theta = random_configs(a, 200, seed=5)
    np.testing.assert_allclose(a.fk(theta), b.fk(theta), atol=1e-9, rtol=0)
    np.testing.assert_allclose(a.reference_fk(theta), b.reference_fk(theta), atol=1e-9, rtol=0)  # MuJoCo, yourdfpy


def test_mjcf_geoms_are_the_link_meshes_at_mujocos_geom_poses(mujoco):
    robot = sc.load_robot(ARM6_MJCF)
    model = mujoco.MjModel.from_xml_path(str(ARM6_MJCF))
    data = mujoco.MjData(model)
    visual = [g for g in range(model.ngeom) if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE]
    placed = [(k, T) for k, items in robot.meshes.items() for _, T in items]
    assert len(placed) == len(visual)  # the floor plane is not drawn
    theta = random_configs(robot, 5, seed=1)
    for t in theta:
        data.qpos[:] = t
        mujoco.mj_kinematics(model, data)
        F = robot.joint_frames_at(t)
        drawn = sorted(
            (tuple(np.round(((np.eye(4) if k < 0 else F[k]) @ T)[:3, 3], 9)) for k, T in placed),
        )
        expected = sorted(tuple(np.round(data.geom_xpos[g], 9)) for g in visual)
        np.testing.assert_allclose(drawn, expected, atol=1e-8)


BALL = SLIDER.read_text().replace('name="spin" type="hinge" axis="1 0 0"', 'name="spin" type="ball"')


def test_mjcf_ball_joint_refused_with_a_sub_chain_suggested(mujoco, tmp_path):
    path = tmp_path / "ball.xml"
    path.write_text(BALL)
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path, tip_link="tip")
    assert_one_line_error(exc, path, ["joint 'spin'", "ball joint", "sub-chain", "'column'", "'carriage'"])
    assert sc.load_robot(path, tip_link="column").joint_names == ["turn"]  # the sub-chain above it loads
    assert sc.load_robot(path, base_link="carriage").joint_names == ["bend"]  # and the one below it
    assert sc.load_robot(path).joint_names == ["turn"]  # the default chain stops before the ball joint


FREE = """<mujoco><worldbody><body name="torso"><freejoint name="float"/><geom size="0.1"/>
<body name="arm" pos="0 0 0.2"><joint name="lift" axis="0 1 0"/><geom size="0.05"/>
<body name="hand" pos="0.3 0 0"/></body></body></worldbody></mujoco>"""


def test_mjcf_floating_base_defaults_to_the_floating_body_and_a_free_joint_is_refused(mujoco, tmp_path):
    path = tmp_path / "free.xml"
    path.write_text(FREE)
    robot = sc.load_robot(path)
    assert robot.base_link == "torso" and robot.joint_names == ["lift"] and robot.tip_link == "hand"
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path, base_link="world", tip_link="hand")
    assert_one_line_error(exc, path, ["joint 'float'", "free joint", "sub-chain"])


BAD_MJCF = {
    "attribute": (
        '<mujoco><worldbody>\n<body name="a" pos="0 0 x"><joint/></body>\n</worldbody></mujoco>',
        ["line 2:"],
    ),
    "mismatched": ('<mujoco><worldbody>\n<body name="a">\n</worldbody></mujoco>', ["line 2:"]),
    "element": ("<mujoco><worldbody>\n<bodie/>\n</worldbody></mujoco>", ["bodie", "line 2"]),
    "include": ('<mujoco>\n<include file="nowhere.xml"/>\n</mujoco>', ["nowhere.xml"]),
    "no joint": (
        '<mujoco><worldbody><body name="a"><geom size="1"/></body></worldbody></mujoco>',
        ["no hinge or slide"],
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_MJCF))
def test_malformed_mjcf_gives_one_line(mujoco, tmp_path, case):
    text, parts = BAD_MJCF[case]
    path = tmp_path / f"{case.replace(' ', '_')}.xml"
    path.write_text(text)
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path)
    assert_one_line_error(exc, path, parts)


def test_an_xml_file_that_is_not_mjcf_is_refused(tmp_path):
    path = tmp_path / "robot.xml"
    path.write_text("<robot name='r'><link name='a'/></robot>")
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path)
    assert_one_line_error(exc, path, ["MJCF", "<mujoco>"])


# -- xacro ----------------------------------------------------------------------------------------------------
def test_xacro_6r_arm_is_modern_robotics_ur5_and_its_argument_moves_the_tool(xacro):
    robot = sc.load_robot(ARM6_XACRO)
    assert robot.joint_names == UR5_NAMES and robot.source == "xacro arm6.urdf.xacro"
    np.testing.assert_allclose(robot.screws, UR5_S, atol=1e-12)
    np.testing.assert_allclose(robot.home, UR5_M, atol=1e-12)
    assert robot.reference == "yourdfpy"
    assert_fk_matches_reference(robot, 200)  # POE against yourdfpy on the expanded URDF
    longer = sc.load_robot(ARM6_XACRO, xacro_args={"tool_offset": "0.2"})
    np.testing.assert_allclose(longer.home[:3, 3], UR5_M[:3, 3] + [0, 0.2 - W2, 0], atol=1e-12)
    np.testing.assert_allclose(longer.screws, UR5_S, atol=1e-12)
    assert longer.rechain(tip_link="wrist_2_link").joint_names == UR5_NAMES[:5]


XACRO_HEAD = '<?xml version="1.0"?>\n<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
LINKS = '<link name="a"/><link name="b"/>\n'
JOINT = '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>{}</joint>\n'
BAD_XACRO = {
    "undefined name": (XACRO_HEAD + LINKS + JOINT.format('<origin xyz="${nothing} 0 0"/>') + "</robot>", ["line 4"]),
    "malformed": (XACRO_HEAD + '<link name="a">\n</robot>', ["line 4", "malformed XML"]),
    "unknown macro": (XACRO_HEAD + LINKS + "<xacro:nomacro/>\n</robot>", ["line 4", "xacro:nomacro"]),
    "missing include": (XACRO_HEAD + '<xacro:include filename="gone.xacro"/>\n</robot>', ["line 3", "gone.xacro"]),
    "missing argument": (XACRO_HEAD + LINKS + JOINT.format('<origin xyz="$(arg reach) 0 0"/>') + "</robot>", ["reach"]),
    "urdf after expansion": (XACRO_HEAD + '<link name="a"/>\n<joint name="j" type="bent"/>\n</robot>', ["bent"]),
}


@pytest.mark.parametrize("case", sorted(BAD_XACRO))
def test_malformed_xacro_gives_one_line_naming_file_and_line(xacro, tmp_path, case):
    text, parts = BAD_XACRO[case]
    path = tmp_path / f"{case.replace(' ', '_')}.urdf.xacro"
    path.write_text(text)
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(path)
    assert_one_line_error(exc, path, parts)


def test_a_xacro_error_inside_an_included_file_names_that_file(xacro, tmp_path):
    (tmp_path / "parts.xacro").write_text(
        XACRO_HEAD + '<xacro:macro name="m">\n<link name="${undefined_length}"/>\n</xacro:macro>\n</robot>'
    )
    main = tmp_path / "main.urdf.xacro"
    main.write_text(XACRO_HEAD + '<xacro:include filename="parts.xacro"/>\n<xacro:m/>\n</robot>')
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(main)
    msg = str(exc.value)
    assert "\n" not in msg and "undefined_length" in msg and "macro 'm'" in msg


def test_xacro_arguments_only_for_xacro_files_and_parsed_as_name_value():
    from screwcore.robots.xacro_files import parse_arg

    assert parse_arg("reach:=0.5") == ("reach", "0.5") and parse_arg("name:=a:=b") == ("name", "a:=b")
    for bad in ("reach=0.5", ":=1", "2x:=1", "a b:=1"):
        with pytest.raises(ValueError, match="name:=value"):
            parse_arg(bad)
    with pytest.raises(sc.RobotFileError, match="xacro arguments apply to .xacro files only"):
        sc.load_robot("ur5", xacro_args={"a": "1"})


def test_an_mjcf_error_inside_an_included_file_names_that_file(mujoco, tmp_path):
    (tmp_path / "part.xml").write_text('<mujoco><worldbody>\n<body name="a" pos="0 x 0"/>\n</worldbody></mujoco>')
    main = tmp_path / "main.xml"
    main.write_text('<mujoco>\n<include file="part.xml"/>\n</mujoco>')
    with pytest.raises(sc.RobotFileError) as exc:
        sc.load_robot(main)
    assert_one_line_error(exc, main, ["part.xml", "'pos'"])
