"""The robot debug view, headless: a real ViserServer on port 0, a raw-websocket tab (app/testing.py),
controls driven by assigning .value or by messages a browser would send, assertions on the scene nodes
and the panels. Joint axes are derived independently: from yourdfpy for a URDF, from the DH product
written out here for the Panda, from Modern Robotics' UR5 numbers (tests/conftest.py)."""

from __future__ import annotations

import html
import math
import re
import uuid
from pathlib import Path

import numpy as np
import pytest
import yaml

import screwcore as sc
from screwlab import viser_adapter
from screwlab.primitives import palette
from screwlab.testing import open_tab, wait_for
from tests.conftest import UR5_M, UR5_S
from tests.scene_util import drawn_screws, world_pose

ARM3 = Path(__file__).resolve().parent / "data" / "robots" / "arm_pkg" / "urdf" / "arm3.urdf"
PANDA = sc.shipped_robots()["panda"]
TOL = 1e-5  # scene arrays are float32


def node(client, page, *parts):
    h = client.scene.get_handle_by_name(page.name(*parts))
    assert h is not None, f"no node {page.name(*parts)}"
    return h


def set_theta(page, theta):
    for s, t in zip(page.joint_sliders, theta):
        s.value = float(t)
    return np.array([s.value for s in page.joint_sliders])


def line_distance(a, b, p) -> float:
    d = (b - a) / np.linalg.norm(b - a)
    r = p - a
    return float(np.linalg.norm(r - np.dot(r, d) * d))


def label_vector(label: str, key: str) -> np.ndarray:
    m = re.search(re.escape(key) + r" = \(([^)]*)\)", label)
    assert m, f"no {key} in {label!r}"
    return np.array([float(x.replace("−", "-")) for x in m.group(1).split(", ")])


def check_axes(client, page, points, directions, names) -> None:
    """Each drawn joint line passes through points[i] along ±directions[i]; its full label (labels: full)
    names the joint, and its ω and q: ω along the line, q on it."""
    page.joint_table_part.labels.value = "full"
    drawn = drawn_screws(client, page.chain)
    for i, (a, b) in enumerate(drawn.lines):
        d = (b - a) / np.linalg.norm(b - a)
        assert line_distance(a, b, points[i]) < 1e-5
        assert abs(abs(d @ directions[i]) - 1) < 1e-6
        label = drawn.labels[i]
        assert label.startswith(names[i]) and "h = 0" in label
        omega, q = label_vector(label, "ω"), label_vector(label, "q")
        assert np.allclose(omega, directions[i], atol=1e-3)
        assert line_distance(a, b, q) < 1e-3


def rot(axis: str, t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    T = np.eye(4)
    i, j = {"x": (1, 2), "z": (0, 1)}[axis]
    T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def shift(axis: str, x: float) -> np.ndarray:
    T = np.eye(4)
    T["xyz".index(axis), 3] = x
    return T


def upload(browser, handle, name: str, content: bytes) -> None:
    """Send a file to an upload button, as the browser does (start message, then its one part)."""
    tid, src = uuid.uuid4().hex, viser_adapter.gui_uuid(handle)
    start = {"source_component_uuid": src, "transfer_uuid": tid, "filename": name, "mime_type": "text/plain"}
    browser.send({"type": "FileTransferStartUpload", **start, "part_count": 1, "size_bytes": len(content)})
    part = {"source_component_uuid": src, "transfer_uuid": tid, "part_index": 0, "content": content}
    browser.send({"type": "FileTransferPart", **part})


# -- drawn axes against independent kinematics ----------------------------------------------------------------
def test_urdf_joint_axes_and_meshes_follow_yourdfpy(app, tab):
    import yourdfpy

    robot = sc.load_robot(str(ARM3))
    p = app.open(tab, "robot", robot=robot)
    theta = set_theta(p, [0.4, -0.9, 1.3])
    model = yourdfpy.URDF.load(str(ARM3), load_meshes=False)
    model.update_cfg(dict(zip(robot.joint_names, theta)))
    points, directions = [], []
    for name in robot.joint_names:
        joint = model.joint_map[name]
        T = model.get_transform(joint.child, "world")  # the joint frame: origin on the axis, axis in it
        points.append(T[:3, 3])
        directions.append(T[:3, :3] @ np.asarray(joint.axis, dtype=float) / np.linalg.norm(joint.axis))
    check_axes(tab, p, points, directions, robot.joint_names)
    # a mesh drawn at its link's pose, as the browser composes the nodes on its path = yourdfpy link pose ∘
    # visual origin
    for key, (link, visual) in {0: ("link1", 0), 1: ("link2", 0)}.items():
        mesh = f"{p.meshes_part.view.links[key].name}/mesh0"
        expected = model.get_transform(link, "world") @ model.link_map[link].visuals[visual].origin
        assert np.allclose(world_pose(tab, mesh), expected, atol=1e-5)
    p.meshes_part.show_meshes.value = False
    assert not node(tab, p, "meshes").visible  # the base's node hangs below it
    assert not any(tab.scene.get_handle_by_name(p.meshes_part.view.links[k].name).visible for k in (0, 1, 2))
    p.meshes_part.show_meshes.value = True
    assert all(tab.scene.get_handle_by_name(p.meshes_part.view.links[k].name).visible for k in (0, 1, 2))
    assert node(tab, p, "meshes", "base", "mesh0").visible and not node(tab, p, "chain", "links").visible


def test_dh_panda_joint_axes_are_the_z_axes_of_the_dh_frames(app, tab):
    p = app.open(tab, "robot", robot="panda")
    theta = set_theta(p, [0.3, -0.5, 0.4, -1.2, 0.7, 1.5, -0.6])
    rows = yaml.safe_load(PANDA.read_text())["dh"]["joints"]
    T, points, directions = np.eye(4), [], []
    for row, t in zip(rows, theta):  # modified DH: Rot_x(α_{i−1}) Trans_x(a_{i−1}) Rot_z(θ_i) Trans_z(d_i)
        T = T @ rot("x", row["alpha"]) @ shift("x", row["a"]) @ rot("z", t) @ shift("z", row["d"])
        points.append(T[:3, 3])
        directions.append(T[:3, 2])
    check_axes(tab, p, points, directions, [r["name"] for r in rows])
    assert "**match**" in p.reference_part.text.content and "DH" in p.reference_part.text.content


def test_body_labels_give_omega_in_the_end_effector_frame(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    theta = set_theta(p, [0.3, -0.7, 1.1, 0.2, -0.4, 0.9])
    p.screw_frame.value = "body"
    p.joint_table_part.labels.value = "full"
    T = sc.fk_space(UR5_M, UR5_S, theta)
    J = sc.jacobian_space(UR5_S, theta)
    labels = drawn_screws(tab, p.chain).labels
    for i in range(6):
        label = labels[i]
        assert "(body)" in label
        assert np.allclose(label_vector(label, "ω"), T[:3, :3].T @ J[:3, i], atol=1e-3)
    assert "J_b" in p.jacobian_part.text.content


# -- POE against the file's own forward kinematics ------------------------------------------------------------
def readout_errors(page) -> tuple[float, float]:
    m = re.search(r"\|Δp\| = (\S+) m .* = (\S+) rad", page.reference_part.text.content)
    assert m, page.reference_part.text.content
    return float(m.group(1)), float(m.group(2))


def test_reference_error_zero_for_a_urdf_and_large_for_an_edited_screw(app, browser_tab):
    browser, tab = browser_tab
    p = app.open(tab, "robot", robot=sc.load_robot(str(ARM3), meshes=False))
    set_theta(p, [0.4, -0.9, 1.3])
    dp, dr = readout_errors(p)
    assert dp < 1e-9 and dr < 1e-9 and "**match**" in p.reference_part.text.content
    ref = node(tab, p, "reference", "frame")
    assert np.allclose(ref.position, world_pose(tab, p.chain.ee.frame.name)[:3, 3], atol=TOL)
    # move the elbow's axis 5 cm: the POE end-effector leaves the yourdfpy one
    p.editor_part.joint.value = p.editor_part.joint.options[1]
    v = np.array(p.editor_part.v.value) + np.cross(np.array(p.editor_part.omega.value), [0.05, 0, 0])
    p.editor_part.v.value = tuple(v)
    browser.set_gui(p.editor_part.apply, True)
    q = wait_for(lambda: app.page(tab) if app.page(tab) is not p else None)
    assert q.robot.name.endswith("(edited)") and np.allclose(q.theta, [0.4, -0.9, 1.3])
    dp, dr = readout_errors(q)
    assert dp > 1e-3 and "MISMATCH" in q.reference_part.text.content
    gap = np.asarray(node(tab, q, "reference", "gap").points, dtype=float)[0]
    assert np.linalg.norm(gap[1] - gap[0]) > 1e-3


def test_screw_list_has_no_reference_until_a_screw_is_edited(app, browser_tab):
    browser, tab = browser_tab
    p = app.open(tab, "robot", robot="ur5")
    assert "no forward kinematics of its own" in p.reference_part.text.content
    assert tab.scene.get_handle_by_name(p.name("reference")) is None
    theta = set_theta(p, [0.3, -0.7, 1.1, 0.2, -0.4, 0.9])
    p.editor_part.joint.value = p.editor_part.joint.options[4]  # wrist_2: ω = (0, 0, −1), v = (−W1, L1 + L2, 0)
    p.editor_part.omega.value = (0.0, 0.0, -1.0)
    p.editor_part.v.value = (-0.109, 0.917, 0.0)  # the axis 10 cm away along x
    browser.set_gui(p.editor_part.apply, True)
    q = wait_for(lambda: app.page(tab) if app.page(tab) is not p else None)
    S = UR5_S.copy()
    S[4, 3:] = [-0.109, 0.917, 0.0]
    expected = np.linalg.norm(sc.fk_space(UR5_M, S, theta)[:3, 3] - sc.fk_space(UR5_M, UR5_S, theta)[:3, 3])
    dp, _ = readout_errors(q)
    assert expected > 1e-2 and dp == pytest.approx(expected, rel=0.02)
    assert "MISMATCH" in q.reference_part.text.content
    browser.set_gui(q.editor_part.revert, True)
    r = wait_for(lambda: app.page(tab) if app.page(tab) is not q else None)
    assert np.allclose(r.robot.screws, UR5_S, atol=1e-12) and "no forward kinematics" in r.reference_part.text.content


# -- singularities and lint ---------------------------------------------------------------------------------
def test_singular_ur5_wrist_highlights_the_dependent_joints(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    theta = set_theta(p, [0.3, -0.7, 1.1, 0.2, 0.0, 0.9])
    # θ5 = 0: the axes of joints 2, 3, 4 and 6 are parallel (they all turn about the rotated y axis)
    J = sc.jacobian_space(UR5_S, theta)
    assert all(np.linalg.norm(np.cross(J[:3, 1], J[:3, k])) < 1e-12 for k in (2, 3, 5))
    colors = drawn_screws(tab, p.chain).colors
    dependent = [i for i in range(6) if tuple(colors[i]) == palette.DEPENDENT]
    assert dependent == [1, 2, 3, 5]
    assert tuple(colors[0]) == palette.ROTATION and tuple(colors[4]) == palette.ROTATION
    text = html.unescape(p.jacobian_part.text.content)  # as shown
    assert "singular" in text and "parallel" in text and "2, 3, 4 and 6" in text
    assert "dependent" in drawn_screws(tab, p.chain).labels[5]
    assert float(re.search(r"σ_min\(J\)\*\* = (\S+)", text).group(1).replace("−", "-")) < 1e-9
    p.joint_sliders[4].value = 0.6
    colors = drawn_screws(tab, p.chain).colors
    assert not any(tuple(c) == palette.DEPENDENT for c in colors)
    assert "independent" in p.jacobian_part.text.content


BAD = """\
name: bad arm
home: [[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
joints:
  - {name: base, type: revolute, screw: [0, 0, 1, 0, 0, 0], limits: [-3, 3]}
  - {name: crooked, type: revolute, screw: [0, 0, 2, 0, 0.5, 0.3], limits: [-3, 3]}
  - {name: backwards, type: revolute, screw: [0, 1, 0, 0, 0, 0.5], limits: [2, -2]}
"""


def test_lint_findings_listed_and_offending_joints_red(app, tab, tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text(BAD)
    p = app.open(tab, "robot", robot=sc.load_robot(str(f)))
    text = html.unescape(p.lint_part.text.content)  # as shown: the names and messages are escaped Markdown
    assert "joint <code>crooked</code>" in text and "|ω| = 2" in text and "pitch" in text
    assert "joint <code>backwards</code>" in text and "inverted" in text
    assert "joint <code>base</code>" not in text
    drawn = drawn_screws(tab, p.chain)
    colors = drawn.colors
    assert (
        tuple(colors[1]) == palette.LINT_ERROR
        and tuple(colors[2]) == palette.LINT_ERROR
        and tuple(colors[0]) != palette.LINT_ERROR
    )
    assert "lint error" in drawn.labels[1]


# -- loading robots in the app ------------------------------------------------------------------------------
def test_malformed_upload_notifies_naming_the_file_and_the_server_keeps_serving(app, browser_tab, notes):
    browser, tab = browser_tab
    p = app.open(tab, "robot", robot="planar_3r")
    upload(browser, p.menu_part.upload, "broken.yaml", b"name: x\njoints: [{name: a, type: revolute, screw: [0, 0, 1\n")
    wait_for(lambda: notes)
    assert notes[0]["color"] == "red" and "broken.yaml" in notes[0]["title"] + notes[0]["body"]
    assert "line" in notes[0]["body"]  # where in the file
    upload(browser, p.menu_part.upload, "arm.urdf", b"<robot name='r'><link name='a'/><joint name='j' type='screwy'>")
    wait_for(lambda: len(notes) >= 2)
    assert "arm.urdf" in notes[1]["body"] and "screwy" not in notes[1]["title"]
    zero = BAD.replace("[0, 0, 2, 0, 0.5, 0.3]", "[0, 0, 0, 0, 0, 0]")  # loads, but its screw has no axis
    upload(browser, p.menu_part.upload, "zero.yaml", zero.encode())
    wait_for(lambda: len(notes) >= 3)
    assert "zero" in notes[2]["body"] and "crooked" in notes[2]["body"], notes[2]
    p = wait_for(lambda: app.page(tab))
    assert p.robot.name == "Planar 3R" and not p.closed  # the robot on screen before the upload
    p.joint_sliders[0].value = 0.5  # the page still works
    assert "σ_min" in p.jacobian_part.text.content
    other, client = open_tab(app.server)  # and the server still serves new tabs
    try:
        assert wait_for(lambda: app.page(client)) is not None
    finally:
        other.close()


def test_good_upload_switches_the_robot(app, browser_tab, notes):
    browser, tab = browser_tab
    p = app.open(tab, "robot", robot="ur5")
    two_r = (
        "name: uploaded 2R\nhome: [[1,0,0,2],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\njoints:\n"
        "  - {name: j1, type: revolute, screw: [0,0,1,0,0,0], limits: [-3, 3]}\n"
        "  - {name: j2, type: revolute, screw: [0,0,1,0,-1,0], limits: [-3, 3]}\n"
    )
    upload(browser, p.menu_part.upload, "two_r.yaml", two_r.encode())
    q = wait_for(lambda: app.page(tab) if app.page(tab) is not p else None)
    assert q.robot.name == "uploaded 2R" and q.robot.dof == 2 and q.menu_part.menu.value == "uploaded 2R"
    assert [s.label for s in q.joint_sliders] == ["j1", "j2"] and not notes
    # a URDF comes without its meshes: simple shapes, and a warning that says so
    upload(browser, q.menu_part.upload, "arm3.urdf", ARM3.read_bytes())
    r = wait_for(lambda: app.page(tab) if app.page(tab) is not q else None)
    assert r.robot.dof == 3 and r.meshes_part.view is not None
    wait_for(lambda: notes)
    assert notes[0]["color"] == "yellow" and "without its 3 mesh files" in notes[0]["body"]
    assert "**match**" in r.reference_part.text.content


def test_robot_menu_lists_shipped_and_example_robots(app, tab, notes):
    p = app.open(tab, "robot", robot="ur5")
    options = p.menu_part.menu.options
    assert {"ur5", "panda", "planar_3r", "scara_cobra600"} <= set(options)
    try:
        names = sc.robots.example_robots()
    except sc.RobotFileError:
        names = {}
    assert all(f"example:{k}" in options for k in names)
    p.menu_part.menu.value = "scara_cobra600"
    q = app.page(tab)
    assert q is not p and q.robot.joint_types.count("prismatic") == 1 and q.menu_part.menu.value == "scara_cobra600"
    assert not notes


def test_upload_names_keep_no_directory_and_stay_short():
    from screwlab.robot_upload import MAX_NAME, upload_name

    assert upload_name("../../etc/robot.yaml") == "robot.yaml"
    assert upload_name("C:\\Users\\me\\arm.urdf") == "arm.urdf"
    assert upload_name("..") == "upload"
    long = upload_name("x" * 300 + ".urdf")
    assert len(long) == MAX_NAME and long.endswith(".urdf")


def test_a_joint_slider_re_poses_one_body_node_and_never_resends_meshes(app, tab):
    from tests.test_app_scene import changed, snapshot

    p = app.open(tab, "robot", robot=sc.load_robot(str(ARM3)))
    set_theta(p, [0.4, -0.9, 1.3])
    before = snapshot(tab)
    p.joint_sliders[1].value = 0.2  # the elbow: its body node moves, carrying link frames 1 and 2 and their meshes
    got = changed(before, snapshot(tab))
    assert not {n for n in got if "mesh" in n}
    assert p.chain.bodies[2].name in got and p.chain.bodies[1].name not in got and p.chain.bodies[3].name not in got
    assert p.meshes_part.view.links[1].name.startswith(p.chain.bodies[2].name + "/")
    assert p.meshes_part.view.links[2].name.startswith(p.chain.bodies[3].name + "/")  # below the elbow's node too
