"""Robot loading: URDF → POE against yourdfpy, DH → POE against the DH product and closed forms,
screw lists, shipped robots, meshes, and the optional example-robot-data package."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import screwcore as sc
from screwcore.robots import example_data, example_robots
from screwcore.robots.dh import dh_matrix
from tests.conftest import UR5_M, UR5_S

DATA = Path(__file__).parent / "data" / "robots"
ARM3 = DATA / "arm_pkg" / "urdf" / "arm3.urdf"
HAVE_EXAMPLES = example_data.example_data_dir() is not None
needs_examples = pytest.mark.skipif(
    not HAVE_EXAMPLES, reason="optional package example-robot-data not installed (pip install example-robot-data)"
)
EXAMPLES = ["ur5", "ur10", "panda", "kinova", "xarm7", "z1", "so101", "tiago_no_hand", "double_pendulum"]
EXAMPLES += ["talos_left_arm", "baxter", "icub"]


def random_configs(robot, k=50, seed=0):
    """Configurations within the limits (±π where unlimited)."""
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(robot.limits[:, 0]), robot.limits[:, 0], -np.pi)
    hi = np.where(np.isfinite(robot.limits[:, 1]), robot.limits[:, 1], np.pi)
    return rng.uniform(lo, hi, (k, robot.dof))


def assert_fk_matches_reference(robot, k=50):
    theta = random_configs(robot, k)
    np.testing.assert_allclose(robot.fk(theta), robot.reference_fk(theta), atol=1e-9, rtol=0)


# ---- shipped robots ----------------------------------------------------------------------------------


def test_shipped_robots_present():
    assert {"ur5", "planar_3r", "panda", "scara_cobra600"} <= set(sc.shipped_robots())


@pytest.mark.parametrize("name", sorted(sc.shipped_robots()))
def test_shipped_robot_loads_cites_source_and_has_no_lint_errors(name):
    robot = sc.load_robot(name)
    assert robot.source
    assert "source" in sc.shipped_robots()[name].read_text().lower()
    assert not [f for f in sc.robots.lint(robot) if f.severity == "error"]
    assert robot.warnings == []
    if robot.reference_fk is not None:
        assert_fk_matches_reference(robot, 200)


def test_shipped_ur5_equals_modern_robotics_example_4_5():
    robot = sc.load_robot("ur5")
    np.testing.assert_allclose(robot.home, UR5_M, atol=1e-12)
    np.testing.assert_allclose(robot.screws, UR5_S, atol=1e-12)


@needs_examples
def test_shipped_panda_dh_equals_example_robot_data_urdf():
    """Franka's DH table (assets) and the franka_description URDF (example-robot-data) are independent."""
    dh = sc.load_robot("panda")
    urdf = sc.load_robot("example:panda", tip_link="panda_link8", meshes=False)
    assert urdf.joint_names == dh.joint_names
    np.testing.assert_allclose(dh.limits, urdf.limits, atol=1e-4)
    theta = random_configs(dh, 100)
    np.testing.assert_allclose(dh.fk(theta), urdf.fk(theta), atol=1e-9)


@given(st.lists(st.floats(-3, 3), min_size=4, max_size=4))
def test_scara_closed_form(q):
    """Cobra 600: p = (a1 c1 + a2 c12, a1 s1 + a2 s12, d1 − q3), R = Rot_z(q1 + q2 − q4) Rot_x(π) (by hand)."""
    robot = sc.load_robot("scara_cobra600")
    q1, q2, q3, q4 = q
    a1, a2, d1 = 0.325, 0.275, 0.387
    T = robot.fk(np.array(q))
    p = [a1 * np.cos(q1) + a2 * np.cos(q1 + q2), a1 * np.sin(q1) + a2 * np.sin(q1 + q2), d1 - q3]
    R = Rotation.from_euler("ZX", [q1 + q2 - q4, np.pi]).as_matrix()  # intrinsic: Rot_z(·) Rot_x(π)
    np.testing.assert_allclose(T[:3, 3], p, atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], R, atol=1e-12)
    assert robot.joint_types == ["revolute", "revolute", "prismatic", "revolute"]


# ---- DH -------------------------------------------------------------------------------------------------


def write(tmp_path, name, data) -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data) if name.endswith((".yaml", ".yml")) else data)
    return p


def planar_dh(convention):
    """A planar RR arm, links 1 and 0.7, in either convention (the modified one needs the tool row)."""
    if convention == "standard":
        joints = [{"a": 1.0}, {"a": 0.7}]
        return {"dh": {"convention": "standard", "joints": joints}}
    joints = [{"a": 0.0}, {"a": 1.0}]
    return {"dh": {"convention": "modified", "joints": joints, "tool": {"a": 0.7}}}


@pytest.mark.parametrize("convention", ["standard", "modified"])
@given(q=st.lists(st.floats(-3, 3), min_size=2, max_size=2))
def test_dh_planar_rr_closed_form(tmp_path_factory, convention, q):
    path = write(tmp_path_factory.mktemp("dh"), "rr.yaml", planar_dh(convention))
    robot = sc.load_robot(path)
    T = robot.fk(np.array(q))
    q1, q2 = q
    p = [np.cos(q1) + 0.7 * np.cos(q1 + q2), np.sin(q1) + 0.7 * np.sin(q1 + q2), 0]
    np.testing.assert_allclose(T[:3, 3], p, atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], Rotation.from_euler("z", q1 + q2).as_matrix(), atol=1e-12)


def test_dh_matrix_conventions_by_hand():
    a, alpha, d, theta = 0.3, 0.4, 0.5, 0.6

    def rz(t):
        return np.block([[Rotation.from_euler("z", t).as_matrix(), np.zeros((3, 1))], [np.zeros((1, 3)), 1]])

    def rx(t):
        return np.block([[Rotation.from_euler("x", t).as_matrix(), np.zeros((3, 1))], [np.zeros((1, 3)), 1]])

    def tr(x, y, z):
        T = np.eye(4)
        T[:3, 3] = x, y, z
        return T

    std = rz(theta) @ tr(0, 0, d) @ tr(a, 0, 0) @ rx(alpha)
    mod = rx(alpha) @ tr(a, 0, 0) @ rz(theta) @ tr(0, 0, d)
    np.testing.assert_allclose(dh_matrix(a, alpha, d, theta, "standard"), std, atol=1e-15)
    np.testing.assert_allclose(dh_matrix(a, alpha, d, theta, "modified"), mod, atol=1e-15)


dh_row = st.fixed_dictionaries(
    {
        "a": st.floats(-1, 1),
        "alpha": st.floats(-np.pi, np.pi),
        "d": st.floats(-1, 1),
        "theta_offset": st.floats(-np.pi, np.pi),
        "type": st.sampled_from(["revolute", "prismatic"]),
    }
)


@given(
    convention=st.sampled_from(["standard", "modified"]),
    rows=st.lists(dh_row, min_size=1, max_size=7),
    seed=st.integers(0, 2**31),
)
def test_random_dh_tables_poe_equals_dh_product(tmp_path_factory, convention, rows, seed):
    tool = {"a": 0.1, "alpha": 0.2, "d": 0.3, "theta": 0.4}
    data = {"dh": {"convention": convention, "joints": rows, "tool": tool}}
    path = write(tmp_path_factory.mktemp("dh"), "r.yaml", data)
    robot = sc.load_robot(path)
    theta = np.random.default_rng(seed).uniform(-2, 2, (20, robot.dof))
    np.testing.assert_allclose(robot.fk(theta), robot.reference_fk(theta), atol=1e-9)
    np.testing.assert_allclose(robot.home, robot.reference_fk(np.zeros(robot.dof)), atol=1e-12)
    # link frame i moves with joint i and sits on its axis: frames(θ)[i] origin stays on the moved axis
    F = robot.joint_frames_at(theta[0])
    J = robot.jacobian(theta[0])
    for i, jt in enumerate(robot.joint_types):
        if jt == "revolute":
            w, v = J[:3, i], J[3:, i]
            np.testing.assert_allclose(np.cross(F[i, :3, 3], w), v, atol=1e-9)  # v = -ω × q = q × ω


def test_dh_json_and_base(tmp_path):
    import json

    base = [[0, -1, 0, 0.5], [1, 0, 0, 0], [0, 0, 1, 0.2], [0, 0, 0, 1]]
    data = planar_dh("standard")
    data["dh"]["base"] = base
    p = tmp_path / "rr.json"
    p.write_text(json.dumps(data))
    robot = sc.load_robot(p)
    q = np.array([0.3, -0.4])
    plain = sc.load_robot(write(tmp_path, "plain.yaml", planar_dh("standard")))
    np.testing.assert_allclose(robot.fk(q), np.array(base, dtype=float) @ plain.fk(q), atol=1e-12)


# ---- screw lists ------------------------------------------------------------------------------------


def test_screw_list_body_frame_and_arrays_match_space(tmp_path):
    B = sc.transform_twist(sc.inv_se3(UR5_M), UR5_S)
    names = [f"j{i}" for i in range(6)]
    joints = [{"name": n, "screw": b.tolist()} for n, b in zip(names, B)]
    body = {"home": UR5_M.tolist(), "frame": "body", "joints": joints}
    arrays = {"M": UR5_M.tolist(), "B": B.tolist(), "joint_names": names, "limits": [[-1, 1]] * 6}
    s_arrays = {"M": UR5_M.tolist(), "S": UR5_S.tolist(), "joint_types": ["revolute"] * 6}
    for data in (body, arrays, s_arrays):
        robot = sc.load_robot(write(tmp_path, "r.yaml", data))
        np.testing.assert_allclose(robot.screws, UR5_S, atol=1e-12)
    assert robot.joint_names == [f"joint{i + 1}" for i in range(6)]
    assert np.isinf(robot.limits).all()


def test_screw_list_continuous_joint(tmp_path):
    data = {"home": np.eye(4).tolist(), "joints": [{"type": "continuous", "screw": [0, 0, 1, 0, 0, 0]}]}
    robot = sc.load_robot(write(tmp_path, "r.yaml", data))
    assert robot.joint_types == ["revolute"] and robot.continuous == [True]


def test_robot_from_screws_is_the_screw_list_a_file_would_give(tmp_path):
    # an RRP arm: the prismatic joint is the one whose ω is zero
    S = np.array([[0, 0, 1.0, 0, 0, 0], [0, 1.0, 0, -0.5, 0, 0], [0, 0, 0, 0, 0, 1.0]])
    M = np.eye(4)
    M[:3, 3] = (0.3, 0, 0.5)
    robot = sc.robots.robot_from_screws(S, M)
    data = {"M": M.tolist(), "S": S.tolist(), "joint_types": ["revolute", "revolute", "prismatic"]}
    from_file = sc.load_robot(write(tmp_path, "r.yaml", data))
    assert robot.joint_types == from_file.joint_types == ["revolute", "revolute", "prismatic"]
    assert robot.joint_names == from_file.joint_names and np.isinf(robot.limits).all()
    np.testing.assert_array_equal(robot.joint_frames, from_file.joint_frames)
    theta = random_configs(robot, 5)
    np.testing.assert_allclose(robot.fk(theta), sc.fk_space(M, S, theta), atol=1e-12)


# ---- URDF fixtures against yourdfpy ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "file, kwargs, joints",
    [
        (ARM3, {}, ["shoulder", "elbow", "wrist"]),
        (ARM3, {"base_link": "link1", "tip_link": "link3"}, ["elbow", "wrist"]),
        (ARM3, {"tip_link": "spacer1"}, ["shoulder"]),
        (DATA / "prismatic.urdf", {}, ["turn", "slide", "twist"]),
        (DATA / "prismatic.urdf", {"tip_link": "finger"}, ["turn", "slide"]),
        (DATA / "mimic.urdf", {}, ["arm_joint"]),  # the default chain stops before the gripper (chains.py)
        (DATA / "mimic.urdf", {"tip_link": "finger1"}, ["arm_joint", "finger1_joint"]),
        (DATA / "floating.urdf", {"base_link": "body"}, ["arm_joint"]),
    ],
)
def test_urdf_fixture_poe_equals_yourdfpy(file, kwargs, joints):
    robot = sc.load_robot(file, **kwargs)
    assert robot.joint_names == joints
    assert robot.reference == "yourdfpy"
    assert_fk_matches_reference(robot, 100)


def urdf_fk_by_hand(theta):
    """arm3.urdf's chain world → tool written out from the file: Π origin_j · motion_j(θ_j)."""

    def T(xyz=(0, 0, 0), rpy=(0, 0, 0)):
        M = np.eye(4)
        M[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()  # extrinsic x, y, z = Rz Ry Rx
        M[:3, 3] = xyz
        return M

    def rot(axis, t):
        M = np.eye(4)
        M[:3, :3] = Rotation.from_rotvec(np.asarray(axis, float) * t).as_matrix()
        return M

    return (
        T((0.1, -0.2, 0.05), (0, 0, 0.5))
        @ T((0, 0, 0.1))
        @ rot((0, 0, 1), theta[0])
        @ T((0, 0.02, 0.2), (0.2, -0.1, 0.4))
        @ T((0.01, 0, 0.05), (1.5707963, 0, 0))
        @ rot((0, 0, 1), theta[1])
        @ T((0.3, 0, 0), (0, 0, -0.3))
        @ T((0.02, 0.01, 0), (0, -0.7, 0))
        @ rot((0.6, 0, 0.8), theta[2])
        @ T((0.1, 0, 0), (3.14159, 0, 0))
    )


@given(st.lists(st.floats(-2.5, 2.5), min_size=3, max_size=3))
def test_arm3_fk_equals_hand_product(theta):
    robot = sc.load_robot(ARM3, meshes=False)
    np.testing.assert_allclose(robot.fk(np.array(theta)), urdf_fk_by_hand(theta), atol=1e-12)


def test_arm3_joint_data():
    robot = sc.load_robot(ARM3)
    assert robot.joint_types == ["revolute"] * 3
    assert robot.continuous == [False, False, True]
    np.testing.assert_array_equal(robot.limits[:2], [[-2.5, 2.5], [-2, 2]])
    assert np.isinf(robot.limits[2]).all()
    assert robot.link_names == ["link1", "link2", "link3", "tool"]
    assert all(f.rule != "limits-missing" for f in sc.robots.lint(robot))  # the continuous joint is exempt


def test_prismatic_screw_is_the_rotated_axis():
    robot = sc.load_robot(DATA / "prismatic.urdf")
    assert robot.joint_types == ["revolute", "prismatic", "revolute"]
    S = robot.screws[1]
    np.testing.assert_allclose(S[:3], 0)
    np.testing.assert_allclose(S[3:], Rotation.from_euler("y", 0.4).apply([1, 0, 0]), atol=1e-12)
    np.testing.assert_array_equal(robot.limits[1], [0, 0.5])


# ---- meshes ---------------------------------------------------------------------------------------------


def test_arm3_meshes_package_paths_primitives_and_a_missing_mesh():
    robot = sc.load_robot(ARM3)
    by_link = {m.metadata["link"]: (k, m, T) for k, items in robot.meshes.items() for m, T in items}
    assert set(by_link) == {"base", "link1", "spacer1", "link2", "link3"}
    assert by_link["base"][0] == -1 and by_link["link1"][0] == 0 and by_link["spacer1"][0] == 0
    assert by_link["link2"][0] == 1 and by_link["link3"][0] == 2
    np.testing.assert_allclose(by_link["link1"][1].extents, [0.04, 0.04, 0.2], atol=1e-9)  # package:// STL
    np.testing.assert_allclose(by_link["link2"][1].extents, [0.04, 0.04, 0.3], atol=1e-9)  # scale 1 1 1.5
    np.testing.assert_allclose(by_link["link3"][1].extents, [0.1, 0.03, 0.03], atol=1e-9)  # collision box
    np.testing.assert_allclose(by_link["base"][1].visual.face_colors[0], [26, 51, 204, 255], atol=1)  # "blue"
    assert len(robot.warnings) == 1 and "link3" in robot.warnings[0] and "missing.stl" in robot.warnings[0]


def test_mesh_poses_follow_yourdfpy_link_poses():
    """frames(θ)[k] · T_frame_mesh = yourdfpy's pose of the link · the visual (or collision) origin."""
    import yourdfpy

    robot = sc.load_robot(ARM3)
    model = yourdfpy.URDF.load(str(ARM3), build_scene_graph=True, load_meshes=False)
    for theta in random_configs(robot, 10):
        F = robot.joint_frames_at(theta)
        model.update_cfg(dict(zip(robot.joint_names, theta)))
        for k, items in robot.meshes.items():
            for mesh, T in items:
                link = model.link_map[mesh.metadata["link"]]
                geom = link.collisions[0] if link.name == "link3" else link.visuals[0]  # link3's mesh is missing
                origin = np.eye(4) if geom.origin is None else geom.origin
                want = model.get_transform(link.name, "world") @ origin
                got = T if k < 0 else F[k] @ T
                np.testing.assert_allclose(got, want, atol=1e-9)


# ---- example-robot-data -----------------------------------------------------------------------------------


@needs_examples
def test_example_robots_lists_urdfs_with_meshes():
    robots = example_robots()
    assert {"ur5", "panda", "ur5_robot"} <= set(robots)
    assert all(p.suffix == ".urdf" and p.is_file() for p in robots.values())
    robot = sc.load_robot("example:ur5")
    assert len(robot.meshes) == 7  # the base and the six moving links
    try:
        import collada  # noqa: F401  (trimesh reads the UR5's .dae visuals through pycollada)
    except ImportError:
        assert all("drawn as its collision mesh" in w for w in robot.warnings)
    else:
        assert robot.warnings == []


@needs_examples
@pytest.mark.parametrize("name", EXAMPLES)
def test_example_robot_poe_equals_yourdfpy(name):
    robot = sc.load_robot(f"example:{name}", meshes=False)
    assert robot.dof >= 2 and robot.reference_fk is not None
    assert_fk_matches_reference(robot, 50)


@needs_examples
def test_example_ur5_matches_shipped_ur5_up_to_base_and_tool():
    """The ROS UR5 and Lynch & Park's differ in frames and zero pose but not in joint-axis geometry:
    both have joints 2, 3, 4 parallel, with link lengths 0.425 and 0.392 between them (the ROS file
    has 0.39225, the book rounds to 0.392)."""
    robot = sc.load_robot("example:ur5", meshes=False)
    S = robot.screws
    assert np.abs(np.cross(S[1, :3], S[2, :3])).max() < 1e-9 and np.abs(np.cross(S[1, :3], S[3, :3])).max() < 1e-9
    q = [np.cross(s[:3], s[3:]) for s in S[1:4]]  # points on the axes
    gaps = [np.linalg.norm(np.cross(q[i + 1] - q[i], S[1, :3])) for i in range(2)]
    np.testing.assert_allclose(gaps, [0.425, 0.39225], atol=1e-9)


def test_example_robots_not_installed_says_how_to_install(monkeypatch):
    monkeypatch.setattr(example_data, "example_data_dir", lambda: None)
    for call in (example_robots, lambda: sc.load_robot("example:ur5")):
        with pytest.raises(sc.RobotFileError, match="pip install example-robot-data"):
            call()


@needs_examples
def test_unknown_example_name_suggests_close_names():
    with pytest.raises(sc.RobotFileError, match="did you mean .*ur5"):
        sc.load_robot("example:ur55")


# ---- random URDF chains against yourdfpy ------------------------------------------------------------------

coord = st.floats(-1, 1).map(lambda x: round(x, 4))
joint_spec = st.tuples(
    st.sampled_from(["revolute", "continuous", "prismatic", "fixed"]),
    st.tuples(coord, coord, coord),  # origin xyz
    st.tuples(coord, coord, coord).map(lambda r: tuple(3 * x for x in r)),  # origin rpy
    st.tuples(coord, coord, coord).filter(lambda a: np.linalg.norm(a) > 0.1),  # axis (normalized below)
)


def random_urdf(specs) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(len(specs) + 1))
    joints = []
    for i, (jt, xyz, rpy, axis) in enumerate(specs):
        a = np.array(axis) / np.linalg.norm(axis)
        limit = '<limit lower="-2" upper="2" effort="1" velocity="1"/>' if jt in ("revolute", "prismatic") else ""
        joints.append(
            f'<joint name="j{i}" type="{jt}"><parent link="l{i}"/><child link="l{i + 1}"/>'
            f'<origin xyz="{" ".join(map(repr, xyz))}" rpy="{" ".join(map(repr, rpy))}"/>'
            f'<axis xyz="{" ".join(repr(float(x)) for x in a)}"/>{limit}</joint>'
        )
    return f'<?xml version="1.0"?><robot name="random">{links}{"".join(joints)}</robot>'


@given(specs=st.lists(joint_spec, min_size=1, max_size=8), seed=st.integers(0, 2**31))
def test_random_urdf_chains_poe_equals_yourdfpy(tmp_path_factory, specs, seed):
    path = tmp_path_factory.mktemp("urdf") / "random.urdf"
    path.write_text(random_urdf(specs))
    if all(jt == "fixed" for jt, *_ in specs):
        with pytest.raises(sc.RobotFileError, match="no revolute, continuous or prismatic joint"):
            sc.load_robot(path)
        return
    robot = sc.load_robot(path, meshes=False)
    assert robot.joint_types == ["prismatic" if jt == "prismatic" else "revolute" for jt, *_ in specs if jt != "fixed"]
    theta = np.random.default_rng(seed).uniform(-2, 2, (10, robot.dof))
    np.testing.assert_allclose(robot.fk(theta), robot.reference_fk(theta), atol=1e-9)
    np.testing.assert_allclose(robot.joint_frames_at(theta)[:, -1], robot.fk(theta), atol=1e-12)
    assert [f for f in sc.robots.lint(robot) if f.severity == "error"] == []
