"""Scene-graph tests of the app's pages, headless: a real ViserServer on port 0, a raw-websocket tab,
controls driven by assigning .value, assertions on the scene nodes the page drew."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

import screwcore as sc
from screwlab import viser_adapter
from screwlab.primitives import palette
from screwlab.testing import wait_for
from tests.conftest import UR5_M, UR5_S
from tests.scene_util import drawn_screws, to_world, world_pose

TOL = 1e-5  # scene arrays are float32


def _bytes(x):
    if isinstance(x, str | bool | int | float) or x is None:
        return repr(x)
    try:
        return np.asarray(x).tobytes()
    except Exception:
        return repr(x)


def snapshot(client) -> dict[str, tuple]:
    """Every scene node of this tab: name -> (props, pose, visibility), comparable with ==."""
    out = {}
    for name, h in viser_adapter.scene_nodes(client.scene).items():
        impl = viser_adapter.node_state(h)
        props = tuple((k, _bytes(v)) for k, v in sorted(vars(impl.props).items()))
        out[name] = (props, _bytes(impl.wxyz), _bytes(impl.position), impl.visible)
    return out


def changed(before: dict, after: dict) -> set[str]:
    assert set(before) == set(after), f"nodes added {set(after) - set(before)}, removed {set(before) - set(after)}"
    return {k for k in before if before[k] != after[k]}


def line_distance(a, b, p) -> float:
    """Distance of p from the line through a and b."""
    d = (b - a) / np.linalg.norm(b - a)
    r = p - a
    return float(np.linalg.norm(r - np.dot(r, d) * d))


def node(client, page, *parts):
    h = client.scene.get_handle_by_name(page.name(*parts))
    assert h is not None, f"no node {page.name(*parts)}"
    return h


# -- twist playground -------------------------------------------------------------------------------------
def hinge(app, tab):
    """The hinge about z through (2, 0, 0) at 3 rad/s, on a grid with the origin on it."""
    p = app.open(tab, "playground")
    p.infinite.value = False
    p.direction.value = (0.0, 0.0, 1.0)
    p.point.value = (2.0, 0.0, 0.0)
    p.pitch.value = 0.0
    p.magnitude.value = 3.0
    p.extent.value = 2.0
    p.density.value = 5
    return p


def test_hinge_axis_passes_through_its_point_along_z(app, tab):
    p = hinge(app, tab)
    a, b = np.asarray(node(tab, p, "axis", "lines").points[0], dtype=float)
    assert line_distance(a, b, np.array([2.0, 0, 0])) < TOL
    d = (b - a) / np.linalg.norm(b - a)
    assert abs(abs(d[2]) - 1) < TOL
    label = node(tab, p, "axis", "label0").text
    assert "h = 0" in label and "3 rad/s" in label
    assert tuple(node(tab, p, "axis", "arrows").colors[0]) == palette.ROTATION


def test_hinge_field_arrow_at_origin_points_along_minus_y(app, tab):
    p = hinge(app, tab)
    pts = np.asarray(node(tab, p, "field", "arrows").points, dtype=float)
    assert len(pts) >= 5**3 - 5  # the 5 points on the axis don't move and get no arrow
    at_origin = np.flatnonzero(np.linalg.norm(pts[:, 0], axis=1) < TOL)
    assert len(at_origin) == 1
    v = pts[at_origin[0], 1] - pts[at_origin[0], 0]
    # ω × (p − q) = 3 ẑ × (−2, 0, 0) = (0, −6, 0)
    assert np.allclose(v / np.linalg.norm(v), [0, -1, 0], atol=TOL)
    assert np.allclose(p.field_view.velocities[p.field_view.grid.tolist().index([0.0, 0.0, 0.0])], [0, -6, 0])


def test_field_has_thousands_of_arrows_and_is_symmetric_about_the_axis(app, tab):
    p = app.open(tab, "playground")
    p.direction.value = (1.0, 1.0, 0.5)
    p.point.value = (0.5, -0.2, 0.3)
    p.pitch.value = 0.3
    pts = np.asarray(node(tab, p, "field", "arrows").points, dtype=float)
    assert len(pts) >= 2000
    axis = sc.screw_axis(p.V)
    # a quarter turn about the axis maps the grid's points onto grid points
    R = sc.exp_so3(axis.direction * math.pi / 2)
    starts = pts[:, 0]
    turned = (starts - axis.point) @ R.T + axis.point
    dist = np.linalg.norm(turned[:, None, :] - starts[None, :, :], axis=-1).min(axis=1)
    assert dist.max() < 1e-4
    # colour by speed: the fastest arrow has the top colour, the slowest the bottom one
    speed = np.linalg.norm(pts[:, 1] - pts[:, 0], axis=1)
    colors = np.asarray(node(tab, p, "field", "arrows").colors)
    assert not np.array_equal(colors[np.argmax(speed)], colors[np.argmin(speed)])


def test_pure_translation_is_a_free_arrow_not_a_line(app, tab):
    p = app.open(tab, "playground")
    p.direction.value = (1.0, 0.0, 0.0)
    p.point.value = (0.0, 2.0, 0.0)
    p.magnitude.value = 2.0
    p.infinite.value = True
    lines = np.asarray(node(tab, p, "axis", "lines").points, dtype=float)
    assert np.allclose(lines[0, 0], lines[0, 1])  # no line drawn
    arrow = np.asarray(node(tab, p, "axis", "arrows").points, dtype=float)[0]
    assert np.allclose(arrow[0], [0, 2, 0], atol=TOL)  # starts at q, where the user put it
    d = arrow[1] - arrow[0]
    assert np.allclose(d / np.linalg.norm(d), [1, 0, 0], atol=TOL)
    assert tuple(node(tab, p, "axis", "arrows").colors[0]) == palette.TRANSLATION
    assert "h = ∞" in node(tab, p, "axis", "label0").text
    # every field arrow is the same velocity v = 2 x̂
    f = np.asarray(node(tab, p, "field", "arrows").points, dtype=float)
    v = f[:, 1] - f[:, 0]
    assert np.allclose(v / np.linalg.norm(v, axis=1, keepdims=True), [1, 0, 0], atol=TOL)


def test_screw_motion_follows_the_helix(app, tab):
    p = app.open(tab, "playground")
    h, r = 0.2, 0.3
    p.direction.value = (0.0, 0.0, 1.0)
    p.point.value = (0.0, 0.0, 0.0)
    p.pitch.value = h
    p.magnitude.value = 1.0
    p.body_point.value = (r, 0.0, 0.0)
    for theta in (0.5, -1.2, 2.0):
        p.theta.value = theta
        marker = np.asarray(node(tab, p, "motion", "path", "marker").position, dtype=float)
        assert np.allclose(marker, [r * math.cos(theta), r * math.sin(theta), h * theta], atol=TOL)
        body = node(tab, p, "motion", "motion", "body")
        assert np.allclose(body.position, [0, 0, h * theta], atol=TOL)
        # the body is turned by θ about z: its quaternion is (cos θ/2, 0, 0, sin θ/2) up to sign
        q = np.asarray(body.wxyz, dtype=float)
        assert abs(abs(np.dot(q, [math.cos(theta / 2), 0, 0, math.sin(theta / 2)])) - 1) < 1e-5
    path = np.asarray(node(tab, p, "motion", "path", "line").points, dtype=float).reshape(-1, 3)
    assert np.allclose(np.hypot(path[:, 0], path[:, 1]), r, atol=TOL)
    assert np.allclose(
        path[:, 2],
        h * np.arctan2(path[:, 1], path[:, 0])
        + 2 * math.pi * h * np.round((path[:, 2] - h * np.arctan2(path[:, 1], path[:, 0])) / (2 * math.pi * h)),
        atol=1e-4,
    )


def test_theta_slider_moves_only_the_body_and_marker(app, tab):
    p = app.open(tab, "playground")
    before = snapshot(tab)
    p.theta.value = 1.0
    assert changed(before, snapshot(tab)) == {p.name("motion", "motion", "body"), p.name("motion", "path", "marker")}


def test_body_point_changes_only_its_velocity_and_path(app, tab):
    p = app.open(tab, "playground")
    before = snapshot(tab)
    p.body_point.value = (0.5, 0.5, 0.0)
    got = changed(before, snapshot(tab))
    expected = {
        p.name("twist", "v_point"),
        p.name("twist", "v_point_label"),
        p.name("twist", "point"),
        p.name("motion", "path", "line"),
        p.name("motion", "path", "marker"),
    }
    assert got == expected


def test_pitch_changes_axis_field_and_motion_but_adds_nothing(app, tab):
    p = app.open(tab, "playground")
    before = snapshot(tab)
    p.pitch.value = 0.5
    got = changed(before, snapshot(tab))
    assert p.name("axis", "label0") in got and p.name("field", "arrows") in got
    assert p.name("axis", "lines") not in got  # same line, only the label (pitch) and colour class
    assert p.name("motion", "path", "line") in got


def test_layer_switches_hide_and_show(app, tab):
    p = app.open(tab, "playground")
    for box, part in ((p.show_field, ("field",)), (p.show_axis, ("axis",)), (p.show_path, ("motion", "path"))):
        box.value = False
        assert node(tab, p, *part).visible is False
        box.value = True
        assert node(tab, p, *part).visible is True


def test_invalid_input_notifies_and_leaves_the_picture(app, tab, monkeypatch):
    p = app.open(tab, "playground")
    notes = []
    monkeypatch.setattr(tab, "add_notification", lambda **kw: notes.append(kw))
    before = snapshot(tab)
    p.direction.value = (0.0, 0.0, 0.0)
    assert notes and notes[0]["color"] == "red" and "direction" in notes[0]["body"]
    assert changed(before, snapshot(tab)) == set()


# -- wrench playground ------------------------------------------------------------------------------------
def test_wrench_axis_pitch_and_power(app, tab):
    p = app.open(tab, "wrench")
    p.force.value = (0.0, 0.0, 2.0)
    p.point.value = (1.0, 0.0, 0.0)
    p.couple.value = (0.0, 0.0, 1.0)
    # m = r × f + c = (0, −2, 1); the axis is the force's line through (1, 0, 0); h = f·m/|f|² = 2/4
    a, b = np.asarray(node(tab, p, "wrench", "axis", "lines").points[0], dtype=float)
    assert line_distance(a, b, np.array([1.0, 0, 0])) < TOL
    assert "h = 0.5 m" in node(tab, p, "wrench", "axis", "label0").text
    f = np.asarray(node(tab, p, "wrench", "force").points[0], dtype=float)
    assert np.allclose(f[0], [1, 0, 0], atol=TOL) and np.allclose(np.cross(f[1] - f[0], [0, 0, 1]), 0, atol=TOL)
    assert node(tab, p, "wrench", "couple").visible
    p.omega.value = (0.0, 0.0, 1.0)
    p.v.value = (0.0, 0.0, 0.0)
    p.show_twist.value = True
    assert "= 1 W" in p.readout.content  # ω·m = 1


# -- robot view -------------------------------------------------------------------------------------------
def set_theta(page, theta):
    for s, t in zip(page.joint_sliders, theta):
        s.value = float(t)
    return np.array([s.value for s in page.joint_sliders])


def ur5_joint_axis(theta, i):
    """Joint i's axis at θ, derived from the home axis: exp([S_1]θ_1)⋯exp([S_{i−1}]θ_{i−1}) moves it."""
    T = np.eye(4)
    for k in range(i):
        T = T @ sc.exp_se3(UR5_S[k] * theta[k])
    w, v = UR5_S[i, :3], UR5_S[i, 3:]
    q = np.cross(w, v)  # |w| = 1: a point on the home axis
    return T[:3, :3] @ q + T[:3, 3], T[:3, :3] @ w


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ur5_end_effector_frame_and_joint_axes(app, tab, seed):
    p = app.open(tab, "robot", robot="ur5")
    assert [s.label for s in p.joint_sliders] == [
        "shoulder_pan",
        "shoulder_lift",
        "elbow",
        "wrist_1",
        "wrist_2",
        "wrist_3",
    ]
    p.joint_table_part.labels.value = "full"
    theta = set_theta(p, np.random.default_rng(seed).uniform(-2.5, 2.5, 6))
    T = sc.fk_space(UR5_M, UR5_S, theta)
    ee = world_pose(tab, p.chain.ee.frame.name)  # the end-effector frame as the browser composes it
    assert np.allclose(ee[:3, 3], T[:3, 3], atol=TOL)
    assert np.allclose(ee[:3, :3], T[:3, :3], atol=1e-5)
    drawn = drawn_screws(tab, p.chain)
    J = sc.jacobian_space(UR5_S, theta)
    for i in range(6):
        a, b = drawn.lines[i]
        d = (b - a) / np.linalg.norm(b - a)
        ax = sc.screw_axis(J[:, i])
        assert line_distance(a, b, ax.point) < 1e-5 and abs(abs(d @ ax.direction) - 1) < 1e-6
        q_i, w_i = ur5_joint_axis(theta, i)
        assert line_distance(a, b, q_i) < 1e-5 and abs(abs(d @ w_i) - 1) < 1e-6
        assert "h = 0" in drawn.labels[i]


def test_body_mode_labels_the_same_lines_as_the_columns_of_J_b(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    theta = set_theta(p, [0.3, -0.7, 1.1, 0.2, -0.4, 0.9])
    space = drawn_screws(tab, p.chain)
    p.screw_frame.value = "body"
    body = drawn_screws(tab, p.chain)
    assert np.allclose(body.lines, space.lines) and all(body.visible)
    T = sc.fk_space(UR5_M, UR5_S, theta)
    J_b = sc.jacobian_body(sc.transform_twist(sc.inv_se3(UR5_M), UR5_S), theta)
    for i in range(6):
        assert "(body)" in body.labels[i] and "(body)" not in space.labels[i]
        ax = sc.screw_axis(J_b[:, i])  # in end-effector coordinates
        for point in (ax.point, ax.point + ax.direction):
            assert line_distance(*body.lines[i], T[:3, :3] @ point + T[:3, 3]) < 1e-5


def test_joint_slider_changes_exactly_the_dependent_nodes(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    p.joint_table_part.labels.value = "full"  # every label shows its screw's ω and q
    p.show_field.value = True
    set_theta(p, [0.3, -0.7, 1.1, 0.2, -0.4, 0.9])
    before = snapshot(tab)
    p.joint_sliders[2].value = 0.5  # the elbow: columns 4–6 of J_s move, columns 1–3 don't
    got = changed(before, snapshot(tab))
    c = p.chain
    expected = {
        c.bodies[3].name,  # moved by the elbow's exp([S_3]θ_3): everything below it follows
        c.links.name,  # links are drawn in space coordinates
        c.ellipsoid.name,
        *(v.labels[0].name for v in c.screw_views[3:]),  # S_4(θ)..S_6(θ) moved: their ω and q change
        p.name("twist_axis"),  # V_s's axis moves: its frame; its pitch and |ω| change: its label
        p.name("twist_axis", "label0"),
        p.name("field", "arrows"),
    }
    assert (
        got - {p.name("twist_axis", "lines")} == expected
    )  # the axis is cut to the robot's box: its length may change


def test_planar_3r_singular_at_home_and_ellipsoid(app, tab):
    p = app.open(tab, "robot", robot="planar_3r")
    assert "singular" in p.readout.content
    theta = set_theta(p, [0.4, 0.9, -0.6])
    assert "singular" not in p.readout.content
    # tool velocity by hand: joint i at (Σ_{k<i} cos φ_k, Σ sin φ_k), ṗ_i = ẑ × (p − q_i)
    phi = np.cumsum(theta)
    pts = np.vstack([[0, 0], np.cumsum(np.c_[np.cos(phi), np.sin(phi)], axis=0)])
    tool = pts[-1]
    Jv = np.zeros((3, 3))
    for i in range(3):
        r = tool - pts[i]
        Jv[:2, i] = [-r[1], r[0]]
    ell = tab.scene.get_handle_by_name(p.chain.ellipsoid.name)
    assert np.allclose(world_pose(tab, ell.name)[:3, 3], [*tool, 0], atol=TOL)
    radii = np.sort(np.asarray(ell.scale, dtype=float))[::-1] / p.chain.ellipsoid_scale
    sv = np.linalg.svd(Jv, compute_uv=False)
    assert np.allclose(radii[:2], sv[:2], atol=1e-4)


def test_zero_rates_hide_the_twist_and_field(app, tab):
    p = app.open(tab, "robot", robot="planar_3r")
    p.show_field.value = True
    for s in p.rate_sliders:
        s.value = 0.0
    assert not node(tab, p, "field").visible and not node(tab, p, "twist_axis").visible
    assert "= 0" in p.readout.content
    p.rate_sliders[0].value = 1.0
    assert node(tab, p, "field").visible
    # joint 1 at 1 rad/s about z through the origin: V_s = (0, 0, 1, 0, 0, 0), an axis through 0
    lines = node(tab, p, "twist_axis", "lines")
    a, b = to_world(tab, lines.name, np.asarray(lines.points[0], dtype=float))
    assert line_distance(a, b, np.zeros(3)) < TOL


def test_prismatic_joint_robot(app, tab, tmp_path):
    f = tmp_path / "rp.yaml"
    f.write_text(
        "name: RP\nframe: space\nhome: [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\njoints:\n"
        "  - {name: turn, type: revolute, screw: [0,0,1,0,0,0], limits: [-3, 3]}\n"
        "  - {name: slide, type: prismatic, screw: [0,0,0,1,0,0], limits: [0, 0.5]}\n"
    )
    p = app.open(tab, "robot", robot=sc.load_robot(str(f)))
    assert p.joint_sliders[1].min == 0 and p.joint_sliders[1].max == 0.5
    kinds = [tab.scene.get_handle_by_name(m.name) for m in p.chain.joint_meshes]
    assert [type(h).__name__ for h in kinds] == ["CylinderHandle", "BoxHandle"]  # revolute disc, prismatic box
    p.joint_sliders[1].value = 0.4
    assert np.allclose(world_pose(tab, p.chain.ee.frame.name)[:3, 3], [1.4, 0, 0], atol=TOL)
    p.joint_table_part.rows[1].value = True  # the slide's row: its label in full
    drawn = drawn_screws(tab, p.chain)
    assert "h = ∞" in drawn.labels[1] and drawn.labels[0] == "turn"
    d = drawn.arrows[1, 1] - drawn.arrows[1, 0]
    assert np.allclose(d / np.linalg.norm(d), [1, 0, 0], atol=TOL)
    # the box rides on the slide: it sits at the origin of the slide's link frame at θ
    frame = p.robot.joint_frames_at(p.theta)[1]
    assert np.allclose(to_world(tab, kinds[1].name, np.zeros(3)), frame[:3, 3], atol=TOL)


def test_robot_menu_opens_another_robot(app, tab):
    p = app.open(tab, "robot", robot="ur5")
    assert p.menu_part.menu.value == "ur5"
    p.menu_part.menu.value = "planar_3r"
    q = app.page(tab)
    assert q is not p and q.robot.dof == 3 and p.closed
    gone = [v.labels[0].name for v in p.chain.screw_views[3:]]  # joints 4–6: the planar 3R has no such nodes
    assert all(tab.scene.get_handle_by_name(name) is None for name in gone)


def test_play_advances_theta_and_pause_stops_it(app, tab):
    p = app.open(tab, "playground")
    start = p.theta.value
    p.toggle_play()
    wait_for(lambda: p.theta.value > start + 0.1)
    p.toggle_play()
    time.sleep(0.2)
    held = p.theta.value
    time.sleep(0.3)
    assert p.theta.value == held
    body = node(tab, p, "motion", "motion", "body")
    assert np.allclose(body.position, [0, 0, 0.1 * held], atol=TOL)  # default pitch 0.1 about z through 0


def test_inverted_or_missing_limits_still_give_usable_sliders(app, tab, tmp_path):
    f = tmp_path / "odd.yaml"
    f.write_text(
        "name: odd\nframe: space\nhome: [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\njoints:\n"
        "  - {name: a, type: revolute, screw: [0,0,1,0,0,0], limits: [2, -2]}\n"
        "  - {name: b, type: revolute, screw: [0,0,1,0,-0.5,0]}\n"
    )
    robot = sc.load_robot(str(f))
    p = app.open(tab, "robot", robot=robot)
    lo, hi = sorted(float(x) for x in robot.limits[0])
    assert (p.joint_sliders[0].min, p.joint_sliders[0].max) == (lo, hi)
    assert p.joint_sliders[1].min < 0 < p.joint_sliders[1].max
