"""The robot view one can read (issue 16), headless: labels (names by default; the selected joint in full,
chosen by a click on its axis, sent as the browser sends it, or on its row; none / names / full; placed
apart), the camera that frames the robot, the floor grid, Frame robot, infinite lines cut to the robot, the
field off and sized to the robot, the screenshot, base and tip chosen in the panel, a second model compared.
The scene is read as the browser composes it (tests/scene_util.py); expected numbers come from screwcore's
functions called here, or from Modern Robotics' UR5 (tests/conftest.py)."""

from __future__ import annotations

import re
import struct
import zlib

import numpy as np
import pytest

import screwcore as sc
from screwcore.robots.extent import bounds
from screwlab.primitives import palette
from screwlab.testing import open_tab, wait_for
from tests.conftest import UR5_M, UR5_S
from tests.scene_util import drawn_screws, to_world, world_pose
from tests.test_app_robot_debug import ARM3, label_vector, line_distance, set_theta
from tests.test_robots_loading import DATA

TOL = 1e-5


def shown(client, name: str) -> bool:
    """A node is drawn when it and every node above it are visible."""
    parts = name.strip("/").split("/")
    for i in range(1, len(parts) + 1):
        h = client.scene.get_handle_by_name("/" + "/".join(parts[:i]))
        if h is not None and not h.visible:
            return False
    return True


def click(browser, client, name: str) -> None:
    """A click on a scene node, as the browser sends it."""
    browser.send(
        {
            "type": "SceneNodeClickMessage",
            "name": name,
            "instance_index": None,
            "ray_origin": (0.0, 0.0, 0.0),
            "ray_direction": (1.0, 0.0, 0.0),
            "screen_pos": (0.5, 0.5),
            "modifier": None,
            "owner": str(client.client_id),
        }
    )


def labels_shown(client, page) -> list[bool]:
    return [shown(client, v.labels[0].name) for v in page.chain.screw_views]


# -- labels ---------------------------------------------------------------------------------------------------
def test_labels_are_names_by_default_and_the_clicked_axis_shows_its_screw(app, browser_tab):
    browser, tab = browser_tab
    p = app.open(tab, "robot", robot="ur5")
    theta = set_theta(p, [0.3, -0.7, 1.1, 0.2, -0.4, 0.9])
    names = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]
    assert drawn_screws(tab, p.chain).labels == names
    click(browser, tab, p.chain.picks[2].name)  # the elbow's axis
    wait_for(lambda: p.chain.selected == 2)
    J = sc.jacobian_space(UR5_S, theta)
    label = wait_for(lambda: drawn_screws(tab, p.chain).labels[2] if "ω" in drawn_screws(tab, p.chain).labels[2] else 0)
    assert label.startswith("elbow") and "h = 0" in label
    assert np.allclose(label_vector(label, "ω"), J[:3, 2], atol=1e-3)
    assert np.allclose(label_vector(label, "v"), J[3:, 2], atol=1e-3)  # the full screw: column 3 of J_s
    others = drawn_screws(tab, p.chain).labels
    assert [others[i] for i in (0, 1, 3, 4, 5)] == [names[i] for i in (0, 1, 3, 4, 5)]
    assert "elbow" in p.joint_table_part.detail.content and "column 3 of J_s" in p.joint_table_part.detail.content
    assert p.joint_table_part.rows[2].color == "blue"
    click(browser, tab, p.chain.joint_meshes[2].name)  # its disc: the same joint, so the selection clears
    wait_for(lambda: p.chain.selected is None)
    assert drawn_screws(tab, p.chain).labels[2] == "elbow" and "No joint" in p.joint_table_part.detail.content


def test_a_row_of_the_joint_table_selects_and_the_switch_shows_none_or_all(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    p.joint_table_part.rows[4].value = True  # a click on wrist_2's row
    assert p.chain.selected == 4 and "ω =" in drawn_screws(tab, p.chain).labels[4]
    p.joint_table_part.labels.value = "none"
    assert not any(labels_shown(tab, p))
    p.joint_table_part.labels.value = "full"
    assert all("ω =" in t and "h = " in t for t in drawn_screws(tab, p.chain).labels)
    p.joint_table_part.labels.value = "names"
    assert sum("ω =" in t for t in drawn_screws(tab, p.chain).labels) == 1


def test_the_clickable_cylinder_lies_along_the_drawn_axis(app, tab):
    p = app.open(tab, "robot", robot="panda")
    set_theta(p, [0.3, -0.5, 0.4, -1.2, 0.7, 1.5, -0.6])
    drawn = drawn_screws(tab, p.chain)
    for k, pick in enumerate(p.chain.picks):
        T = world_pose(tab, pick.name)
        a, b = drawn.lines[k]
        assert line_distance(a, b, T[:3, 3]) < TOL and line_distance(a, b, T[:3, 3] + T[:3, 2]) < TOL
        assert abs(pick.height - np.linalg.norm(b - a)) < TOL  # as long as the drawn line


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_shown_labels_are_apart_on_their_axes_and_the_selected_one_always_shows(app, tab, seed):
    p = app.open(tab, "robot", robot="panda")  # seven joints, their axes crossing in two places
    rng = np.random.default_rng(seed)
    theta = set_theta(p, rng.uniform(-1, 1, 7))
    for selected in (None, 5):
        if selected is not None:
            p.joint_table_part.rows[selected].value = True
        drawn = drawn_screws(tab, p.chain)
        visible = labels_shown(tab, p)
        at = [drawn.label_positions[k] for k in range(7) if visible[k]]
        gaps = [np.linalg.norm(a - b) for i, a in enumerate(at) for b in at[i + 1 :]]
        assert min(gaps, default=np.inf) >= p.chain.label_gap - 1e-9
        for k in range(7):  # a label sits on its own axis line
            if visible[k]:
                assert line_distance(*drawn.lines[k], drawn.label_positions[k]) < TOL
        assert sum(visible) >= 3, (theta, visible)
        if selected is not None:
            assert visible[selected]


def test_at_home_the_panda_hides_the_labels_that_would_overlap(app, tab):
    """At θ = 0 joints 1, 3, 5 and 7 of the Panda share one vertical line: their labels cannot all be on it."""
    p = app.open(tab, "robot", robot="panda")
    visible = labels_shown(tab, p)
    drawn = drawn_screws(tab, p.chain)
    at = np.array([drawn.label_positions[k] for k in range(7) if visible[k]])
    assert len(at) < 7 or min(np.linalg.norm(a - b) for i, a in enumerate(at) for b in at[i + 1 :]) >= p.chain.label_gap


# -- the view -------------------------------------------------------------------------------------------------
def corners(lo, hi) -> np.ndarray:
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


def in_view(client, points) -> np.ndarray:
    """Which points the tab's camera sees: projected with its pose, vertical field of view and picture size."""
    cam = client.camera
    eye, target = np.asarray(cam.position, dtype=float), np.asarray(cam.look_at, dtype=float)
    f = (target - eye) / np.linalg.norm(target - eye)
    r = np.cross(f, [0, 0, 1.0])
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    rel = np.asarray(points, dtype=float) - eye
    depth = rel @ f
    tv = np.tan(cam.fov / 2)
    th = tv * cam.image_width / cam.image_height
    return (depth > 0) & (np.abs(rel @ r) <= depth * th * (1 + 1e-9)) & (np.abs(rel @ u) <= depth * tv * (1 + 1e-9))


def test_on_load_the_camera_frames_the_whole_robot_from_a_three_quarter_view(app, tab):
    robot = sc.load_robot(ARM3)
    p = app.open(tab, "robot", robot=robot)
    lo, hi = bounds(robot, p.theta)
    mesh_points = []  # every mesh vertex, where the browser puts it
    for key in sorted(robot.meshes):
        for j, (mesh, _) in enumerate(robot.meshes[key]):
            node = f"{p.meshes_part.view.links[key].name}/mesh{j}"
            mesh_points.append(to_world(tab, node, np.asarray(mesh.vertices, dtype=float)))
    mesh_points = np.concatenate(mesh_points)
    assert np.all(mesh_points >= lo - 1e-6) and np.all(mesh_points <= hi + 1e-6)  # the box holds the meshes
    assert in_view(tab, corners(lo, hi)).all()
    look = np.asarray(tab.camera.look_at) - np.asarray(tab.camera.position)
    elevation = np.degrees(np.arcsin(-look[2] / np.linalg.norm(look)))
    azimuth = np.degrees(np.arctan2(-look[1], -look[0]))
    assert 15 < elevation < 45 and -80 < azimuth < -10  # from the front right, above: a three-quarter view
    np.testing.assert_allclose(tab.camera.look_at, p.view_part.camera()[1], atol=1e-6)


def test_frame_robot_frames_the_moved_robot_and_the_floor_is_at_its_base(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    theta = set_theta(p, [1.2, -1.5, 0.4, 0.9, 1.1, 0.0])
    frames = sc.fk_space(UR5_M, UR5_S, theta)  # the tool, from the book's screws
    p.view_part.frame_button.value = True
    points = np.vstack([np.zeros(3), frames[:3, 3], p.robot.joint_frames_at(theta)[:, :3, 3]])
    assert in_view(tab, points).all()
    floor = tab.scene.get_handle_by_name(p.name("floor"))
    assert floor is not None and floor.visible and floor.plane == "xy"
    assert floor.position[2] <= 1e-9 and floor.width >= 2 * np.abs(p.robot.joint_frames_at(np.zeros(6))[:, :2, 3]).max()
    p.view_part.show_floor.value = False
    assert not tab.scene.get_handle_by_name(p.name("floor")).visible


def test_the_field_is_off_by_default_and_sized_to_the_robot(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    assert not p.show_field.value and not shown(tab, p.name("field", "arrows"))
    p.show_field.value = True
    assert shown(tab, p.name("field", "arrows"))
    grid = p.field.data.grid
    lo, hi = bounds(p.robot)
    side = grid.max(axis=0) - grid.min(axis=0)
    assert 0.5 * np.max(hi - lo) <= np.max(side) <= 1.5 * np.max(hi - lo)  # about the robot's size


def test_v_s_axis_is_drawn_inside_the_robots_box_on_the_twist_axis(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    theta = set_theta(p, [0.3, -0.7, 1.1, 0.2, -0.4, 0.9])
    V = sc.jacobian_space(UR5_S, theta) @ p.rates
    axis = sc.screw_axis(V)
    lines = tab.scene.get_handle_by_name(p.name("twist_axis", "lines"))
    a, b = to_world(tab, lines.name, np.asarray(lines.points, dtype=float)[0])
    for x in (a, b):
        assert np.linalg.norm(np.cross(x - axis.point, axis.direction)) < TOL  # on V_s's axis
    frames = p.robot.joint_frames_at(theta)[:, :3, 3]
    lo, hi = np.minimum(frames.min(axis=0), 0), np.maximum(frames.max(axis=0), 0)
    grow = 0.3 * p.size + TOL
    assert np.all(a >= lo - grow) and np.all(a <= hi + grow) and np.all(b >= lo - grow) and np.all(b <= hi + grow)
    assert np.linalg.norm(b - a) <= np.linalg.norm(hi - lo + 2 * grow) + TOL  # not across the scene


def decode_png(data: bytes) -> np.ndarray:
    """An 8-bit RGB(A) PNG without filtering decoded by hand (its chunks, zlib, the filter byte per row)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks = 8, {}
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        assert struct.unpack(">I", data[pos + 8 + n : pos + 12 + n])[0] == zlib.crc32(kind + body) & 0xFFFFFFFF
        chunks.setdefault(kind, b"")
        chunks[kind] += body
        pos += 12 + n
    w, h, depth, color = struct.unpack(">IIBB", chunks[b"IHDR"][:10])
    c = {6: 4, 2: 3}[color]
    raw = np.frombuffer(zlib.decompress(chunks[b"IDAT"]), dtype=np.uint8).reshape(h, 1 + w * c)
    assert depth == 8 and not raw[:, 0].any()
    return raw[:, 1:].reshape(h, w, c)


def test_screenshot_sends_the_tabs_render_as_a_png(app, tab, notes, monkeypatch):
    p = app.open(tab, "robot", robot="ur5")
    image = np.random.default_rng(0).integers(0, 256, (tab.camera.image_height, tab.camera.image_width, 4), np.uint8)
    asked, sent = [], []
    monkeypatch.setattr(tab, "get_render", lambda h, w, **kw: asked.append((h, w, kw)) or image)
    monkeypatch.setattr(tab, "send_file_download", lambda name, content, **kw: sent.append((name, content)))
    p.view_part.screenshot.value = True
    wait_for(lambda: sent)
    assert asked[0][:2] == (720, 1280) and asked[0][2]["transport_format"] == "png"
    name, content = sent[0]
    assert re.fullmatch(r"[\w-]+\.png", name) and np.array_equal(decode_png(content), image)
    # a tab that never answers: a notification, and the page goes on
    monkeypatch.setattr(tab, "get_render", lambda h, w, **kw: (_ for _ in ()).throw(TimeoutError("no frame")))
    p.view_part.screenshot.value = True
    wait_for(lambda: notes)
    assert notes[0]["color"] == "red" and "screenshot" in notes[0]["title"].lower()
    p.joint_sliders[0].value = 0.4
    assert "σ_min" in p.jacobian_part.text.content


# -- which chain ----------------------------------------------------------------------------------------------
def test_base_and_tip_from_the_panel_take_another_chain_without_reading_the_meshes(app, tab, notes, monkeypatch):
    import trimesh

    p = app.open(tab, "robot", robot=sc.load_robot(ARM3))
    assert p.chain_part.tip.value == "tool" and "link1" in p.chain_part.tip.options
    monkeypatch.setattr(trimesh, "load", lambda *a, **k: (_ for _ in ()).throw(AssertionError("a mesh was read")))
    p.chain_part.tip.value = "link3"
    q = wait_for(lambda: app.page(tab) if app.page(tab) is not p else None)
    assert q.robot.joint_names == ["shoulder", "elbow", "wrist"] and q.robot.tip_link == "link3"
    assert q.meshes_part.view is not None and q.meshes_part.view.mesh_handles
    q.chain_part.base.value = "link1"  # a new base takes its default tip
    r = wait_for(lambda: app.page(tab) if app.page(tab) is not q else None)
    assert r.robot.base_link == "link1" and r.robot.joint_names == ["elbow", "wrist"]
    r.chain_part.tip.value = "base"  # not below link1: refused, and the dropdowns show the chain on screen
    wait_for(lambda: notes)
    assert "not below" in notes[0]["body"] and app.page(tab) is r and r.chain_part.tip.value == r.robot.tip_link
    assert not notes[1:]


def test_follow_params_open_the_same_chain(app, tab):
    p = app.open(
        tab, "robot", robot="example:ur5" if _examples() else str(ARM3), tip="wrist_3_link" if _examples() else "link2"
    )
    params = p.follow_params()
    q = app.open(tab, "robot", **params)
    assert q.robot.tip_link == p.robot.tip_link and q.robot.joint_names == p.robot.joint_names


def _examples() -> bool:
    try:
        return "ur5" in sc.robots.example_robots()
    except sc.RobotFileError:
        return False


def test_an_mjcf_robot_opens_at_its_home_keyframe(app, tab):
    pytest.importorskip("mujoco")
    p = app.open(tab, "robot", robot=str(DATA / "mjcf" / "arm6.xml"))
    np.testing.assert_allclose(p.theta, [0, -1.2, 1.5, -0.3, -1.5708, 0], atol=1e-9)
    assert "MuJoCo" in p.reference_part.text.content and "**match**" in p.reference_part.text.content
    assert p.meshes_part.view is not None


# -- compare --------------------------------------------------------------------------------------------------
def moved_elbow() -> sc.Robot:
    S = UR5_S.copy()
    S[2, 3:] -= np.cross(S[2, :3], [0.0, 0.0, 0.03])  # the elbow's axis 3 cm higher
    return sc.Robot(
        "UR5 (elbow moved)",
        S,
        UR5_M,
        [f"j{i + 1}" for i in range(6)],
        ["revolute"] * 6,
        np.tile([-3.0, 3.0], (6, 1)),
        np.tile(np.eye(4), (7, 1, 1)),
    )


def test_compare_draws_both_chains_tables_the_differences_and_marks_the_joint(app, tab):
    p = app.open(tab, "robot", robot="ur5", compare=moved_elbow())
    text = p.compare_part.text.content
    rows = [line for line in text.splitlines() if line.startswith("| ")]
    assert len(rows) == 7 and "DISAGREE" in rows[3] and "0.03" in rows[3]  # header, then joint 3
    assert all("agree" in r and "DISAGREE" not in r for i, r in enumerate(rows[1:]) if i != 2)
    assert "joint 3 (elbow) disagrees" in text and "end-effector over 200 random configurations" in text
    assert tuple(drawn_screws(tab, p.chain).colors[2]) == palette.DISAGREE
    theta = set_theta(p, [0.3, -0.7, 1.1, 0.2, -0.4, 0.9])
    B = sc.jacobian_space(moved_elbow().screws, theta)
    lines = tab.scene.get_handle_by_name(p.name("compare", "screws", "lines"))
    drawn = to_world(tab, lines.name, np.asarray(lines.points, dtype=float))
    for i in range(6):  # B's joint screws at the same θ, from screwcore's Jacobian of B
        ax = sc.screw_axis(B[:, i])
        a, b = drawn[i]
        assert line_distance(a, b, ax.point) < TOL and line_distance(a, b, ax.point + ax.direction) < TOL
    ee = world_pose(tab, p.name("compare", "ee"))
    np.testing.assert_allclose(ee, sc.fk_space(UR5_M, moved_elbow().screws, theta), atol=TOL)
    p.compare_part.menu.value = "(none)"
    q = wait_for(lambda: app.page(tab) if app.page(tab) is not p else None)
    assert q.compare_part.other is None and tab.scene.get_handle_by_name(q.name("compare", "screws")) is None
    np.testing.assert_allclose(q.theta, theta)


def test_compare_from_the_menu_and_an_upload(app, browser_tab, notes):
    from tests.test_app_robot_debug import upload

    browser, tab = browser_tab
    p = app.open(tab, "robot", robot="ur5")
    p.compare_part.menu.value = "ur5"
    q = wait_for(lambda: app.page(tab) if app.page(tab) is not p else None)
    assert q.compare_part.result.agree and "agree to 1e-06" in q.compare_part.text.content
    upload(
        browser,
        q.compare_part.upload,
        "two.yaml",
        b"home: [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n"
        b"joints: [{name: a, screw: [0,0,1,0,0,0]}, {name: b, screw: [0,0,1,0,-1,0]}]\n",
    )
    r = wait_for(lambda: app.page(tab) if app.page(tab) is not q else None)
    assert "6 joints" in r.compare_part.text.content and "2 joints" in r.compare_part.text.content
    assert not notes


# -- the command line -----------------------------------------------------------------------------------------
def test_cli_compare_check_prints_the_table_and_exits_1_beyond_the_tolerance(tmp_path, capsys):
    from screwcore.robots.export import export_screws
    from screwlab.cli import main

    b = tmp_path / "b.yaml"
    export_screws(moved_elbow(), b)
    assert main(["robot", "ur5", "--compare", str(b), "--check"]) == 1
    out = capsys.readouterr().out
    assert re.search(r"^3\s+elbow\s+j3\s+R/R\s+0\s+0\.03\b.*DISAGREE", out, re.M) and "joint 3 (elbow) disagrees" in out
    assert main(["robot", "ur5", "--compare", str(b), "--check", "--tol", "0.2"]) == 0
    assert main(["robot", "ur5", "--compare", "ur5", "--check"]) == 0
    assert main(["robot", "ur5", "--compare", str(tmp_path / "none.yaml"), "--check"]) == 2
    assert "none.yaml" in capsys.readouterr().err


def test_cli_export_screws_writes_a_file_that_loads_back_to_the_same_fk(tmp_path, capsys):
    from screwlab.cli import main

    for suffix in (".yaml", ".json"):
        out = tmp_path / f"arm{suffix}"
        assert main(["robot", str(ARM3), "--tip", "link3", "--export-screws", str(out)]) == 0
        back, robot = sc.load_robot(out), sc.load_robot(ARM3, tip_link="link3", meshes=False)
        theta = np.random.default_rng(2).uniform(-2, 2, (50, 3))
        np.testing.assert_array_equal(back.fk(theta), robot.fk(theta))
    assert main(["robot", "ur5", "--export-screws", str(tmp_path / "x.txt")]) == 2


def test_cli_base_tip_and_their_old_names_are_one_option(capsys):
    from screwlab.cli import build_parser

    for argv in (["--base", "a", "--tip", "b"], ["--base-link", "a", "--tip-link", "b"]):
        args = build_parser().parse_args(["robot", "x.urdf", *argv])
        assert (args.base, args.tip) == ("a", "b")
    from screwlab.cli import main

    assert main(["robot", str(ARM3), "--check", "--base-link", "link1", "--tip", "link3"]) == 0
    assert "(link1 → link3): 2 joints" in capsys.readouterr().out


def test_chain_view_alone_labels_in_full_by_default_and_switches(server):
    """ChainView alone (as screwlab's Python viewer uses it): "name  h = …" labels as before, names on request."""
    from screwcore.robots.configuration import configuration
    from screwlab.primitives import ChainView

    browser, client = open_tab(server)
    try:
        robot = sc.load_robot("ur5")
        view = ChainView(client.scene, "/v", robot)
        view.draw(configuration(robot, np.zeros(6)))
        assert [v.labels[0].text for v in view.screw_views] == [f"{n}  h = 0" for n in robot.joint_names]
        view.set_label_mode("names")
        assert [v.labels[0].text for v in view.screw_views] == robot.joint_names
        with pytest.raises(ValueError, match="label mode"):
            view.set_label_mode("some")
    finally:
        browser.close()
