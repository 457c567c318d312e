"""screwlab.Viewer from Python: each method's drawing read back from the scene and checked against the
theory (an axis is where v + ω × p ∥ ω; the robot's joint screws are Modern Robotics' JacobianSpace columns),
assignment redraws the same nodes, remove/clear leave nothing, bad input is refused by name, controls call
back, and the viewer starts and stops cleanly (two at once, no thread left)."""

from __future__ import annotations

import base64
import re
import subprocess
import sys
import threading
import time
import urllib.request

import modern_robotics as mr
import msgspec
import numpy as np
import pytest
import zstandard
from hypothesis import given, settings
from hypothesis import strategies as st

import screwcore as sc
import screwlab
from screwlab import viser_adapter
from screwlab.primitives import formatting
from screwlab.testing import open_tab, wait_for
from tests.conftest import UR5_M, UR5_S
from tests.scene_util import drawn_screws, world_pose
from tests.screw_strategies import quat_matrix, transforms, twists, unit3, vec

ATOL = 2e-5  # scene arrays are float32


@pytest.fixture(scope="module")
def v():
    viewer = screwlab.Viewer(quiet=True)
    yield viewer
    viewer.close()


@pytest.fixture(autouse=True)
def _cleared(request):
    yield
    if "v" in request.fixturenames:
        request.getfixturevalue("v").clear()


def nodes(viewer) -> dict:
    return viser_adapter.scene_nodes(viewer.scene)


def below(viewer, name: str) -> list[str]:
    return [k for k in nodes(viewer) if k == name or k.startswith(name + "/")]


def node(viewer, name: str):
    h = viewer.scene.get_handle_by_name(name)
    assert h is not None, f"no node {name}"
    return h


def on_axis(V, p) -> float:
    """|(v + ω × p) × ω̂|: zero exactly when p is on the axis of V (ω ≠ 0), where the velocity is along ω."""
    w, v = V[:3], V[3:]
    return float(np.linalg.norm(np.cross(v + np.cross(w, p), w / np.linalg.norm(w))))


def same_nodes(before: dict, after: dict) -> bool:
    """The same node names, each still the same handle (nothing re-added)."""
    return before.keys() == after.keys() and all(after[k] is before[k] for k in before)


# ---- the package and the server ------------------------------------------------------------------------


def test_import_screwlab_is_light_and_starts_nothing():
    code = (
        "import sys, threading, screwlab\n"
        "assert 'viser' not in sys.modules and 'screwlab.viewer' not in sys.modules, sorted(sys.modules)\n"
        "assert threading.active_count() == 1\n"
        "assert screwlab.Viewer.__module__ == 'screwlab.viewer'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_viewer_serves_localhost_on_a_free_port_prints_its_url_and_stops_cleanly(capsys):
    before = set(threading.enumerate())
    viewer = screwlab.Viewer()
    out = capsys.readouterr().out
    assert viewer.host == "127.0.0.1" and viewer.port > 0
    assert out.strip() == f"screwlab viewer: http://127.0.0.1:{viewer.port}"
    with urllib.request.urlopen(viewer.url, timeout=10) as r:
        assert r.status == 200
    browser, _ = open_tab(viewer.server)  # a connected tab does not keep it alive
    viewer.screw([0, 0, 1, 0, 0, 0])
    viewer.close()
    viewer.close()  # idempotent
    browser.close()
    assert set(threading.enumerate()) - before == set()
    with pytest.raises(OSError):
        urllib.request.urlopen(viewer.url, timeout=2)
    with pytest.raises(RuntimeError, match="closed"):
        viewer.screw([0, 0, 1, 0, 0, 0])
    assert capsys.readouterr().out == ""  # nothing of viser's on the way out either


def test_context_manager_stops_the_server_and_its_playback_thread():
    before = set(threading.enumerate())
    with screwlab.Viewer(quiet=True) as viewer:
        viewer.robot((UR5_S, UR5_M), layout="rows")
        play = viewer.play(np.zeros((5, 6)), dt=0.01, loop=True)
        assert play._thread.is_alive()
    assert viewer.closed and not play._thread.is_alive()
    assert set(threading.enumerate()) - before == set()


def test_two_viewers_in_one_process_have_their_own_port_and_scene():
    with screwlab.Viewer(quiet=True) as a, screwlab.Viewer(quiet=True) as b:
        assert a.port != b.port
        s = a.screw([0, 0, 1, 0, 0, 0], name="only_in_a")
        assert below(a, s.name) and not below(b, s.name)
        for viewer in (a, b):
            with urllib.request.urlopen(viewer.url, timeout=10) as r:
                assert r.status == 200
        b.close()
        with urllib.request.urlopen(a.url, timeout=10) as r:  # a outlives b
            assert r.status == 200


def test_show_prints_the_url_in_a_script(v, capsys):
    v.show()
    assert capsys.readouterr().out.strip() == f"screwlab viewer: {v.url}"


def test_wait_returns_at_once_when_headless_and_on_close_otherwise(monkeypatch):
    viewer = screwlab.Viewer(quiet=True)
    monkeypatch.setenv("SCREWLAB_HEADLESS", "1")
    viewer.wait()
    assert not viewer.closed
    monkeypatch.setenv("SCREWLAB_HEADLESS", "0")
    threading.Timer(0.3, viewer.close).start()
    t0 = time.monotonic()
    viewer.wait()
    assert viewer.closed and time.monotonic() - t0 < 10


# ---- screws --------------------------------------------------------------------------------------------


@settings(max_examples=40)
@given(unit3(), vec(3, 2.0), st.sampled_from([0.0, 0.2, -0.5]), st.floats(0.2, 3.0))
def test_the_drawn_axis_is_screw_axis_of_the_input(v, s, q, h, magnitude):
    V = magnitude * np.concatenate([s, -np.cross(s, q) + h * s])
    handle = v.handles.get("/one") or v.screw(V, label="S", name="one")
    before = nodes(v)
    handle.S = V
    assert same_nodes(before, nodes(v))  # assignment redraws in place
    axis = sc.screw_axis(V)
    a, b = np.asarray(node(v, "/one/lines").points, dtype=float)[0]
    tail, tip = np.asarray(node(v, "/one/arrows").points, dtype=float)[0]
    for p in (a, b, (a + b) / 2, tail):  # every drawn point is on the axis: v + ω × p ∥ ω
        assert on_axis(V, p) < ATOL * (1 + np.abs(V).max() * 3)
    np.testing.assert_allclose((tip - tail) / np.linalg.norm(tip - tail), s, atol=ATOL)  # along +ω
    np.testing.assert_allclose(np.cross(b - a, axis.direction), 0, atol=ATOL)
    np.testing.assert_allclose((a + b) / 2, axis.point, atol=ATOL * 3)  # centred on the point nearest the origin
    pitch = V[:3] @ V[3:] / (V[:3] @ V[:3])
    text = node(v, "/one/label0").text
    assert text.startswith("S  h = ") and formatting.pitch_text(pitch) in text
    assert f"|ω| = {formatting.num(magnitude)} rad/s" in text


def test_a_pure_translation_is_a_free_arrow_at_its_anchor(v):
    handle = v.screw([0, 0, 0, 0, 3.0, 0], at=(1, 2, 3))
    tail, tip = np.asarray(node(v, f"{handle.name}/arrows").points, dtype=float)[0]
    np.testing.assert_allclose(tail, (1, 2, 3), atol=ATOL)
    np.testing.assert_allclose((tip - tail) / np.linalg.norm(tip - tail), (0, 1, 0), atol=ATOL)
    assert "h = ∞" in node(v, f"{handle.name}/label0").text and np.isinf(handle.axis.pitch)


def test_a_screw_axis_draws_as_the_twist_it_came_from(v):
    V = np.array([0, 1.0, 0, 0.3, 0, 0.7])
    from_twist, from_axis = v.screw(V), v.screw(sc.screw_axis(V))
    for name in ("lines", "arrows"):
        np.testing.assert_array_equal(
            node(v, f"{from_twist.name}/{name}").points, node(v, f"{from_axis.name}/{name}").points
        )
    assert from_axis.S is None and from_axis.axis.pitch == pytest.approx(0.0)


def test_a_batch_of_screws_is_one_node_of_lines_however_many(v):
    rng = np.random.default_rng(3)
    counts = {}
    for n in (5, 40, 400):
        S = rng.normal(size=(n, 6))
        handle = v.screw(S)
        lines = np.asarray(node(v, f"{handle.name}/lines").points, dtype=float)
        assert lines.shape == (n, 2, 3)
        for V, (a, b) in zip(S, lines):
            assert max(on_axis(V, a), on_axis(V, b)) < 1e-4 * (1 + np.linalg.norm(sc.screw_axis(V).point))
        counts[n] = len(below(v, handle.name))
        v.remove(handle)
    assert counts[5] == 3 + 5  # root, lines, arrows and a label each
    assert counts[40] == counts[400] == 3  # more than 12: no labels


def test_a_modern_robotics_slist_needs_layout_mr_and_draws_its_columns(v):
    Slist = UR5_S.T  # (6, 6): ambiguous without layout
    with pytest.raises(ValueError, match=r"6×6.*layout='rows'.*layout='mr'"):
        v.screw(Slist)
    mr_handle, rows_handle = v.screw(Slist, layout="mr"), v.screw(UR5_S, layout="rows")
    np.testing.assert_array_equal(mr_handle.S, UR5_S)
    np.testing.assert_array_equal(
        node(v, f"{mr_handle.name}/lines").points, node(v, f"{rows_handle.name}/lines").points
    )
    with pytest.raises(ValueError, match=r"\(6, 3\).*layout='mr'"):
        v.screw(UR5_S[:3].T)
    np.testing.assert_array_equal(v.screw(UR5_S[:3].T, layout="mr").S, UR5_S[:3])
    with pytest.raises(ValueError, match=r"layout='mr' must have shape \(6, n\)"):
        v.screw(UR5_S[:3], layout="mr")


def test_changing_the_number_of_screws_redraws_under_the_same_name(v):
    handle = v.screw(np.eye(6)[:2], label="e")
    handle.S = np.eye(6)[:3]
    assert np.asarray(node(v, f"{handle.name}/lines").points).shape == (3, 2, 3)
    assert [node(v, f"{handle.name}/label{i}").text.split()[0] for i in range(3)] == ["e1", "e2", "e3"]
    handle.label = ["a", "b", "c"]
    assert node(v, f"{handle.name}/label2").text.startswith("c  h")


# ---- twists, fields, wrenches, frames, points ---------------------------------------------------------


@settings(max_examples=30)
@given(twists(), vec(3, 2.0), vec(3, 2.0))
def test_the_twist_arrows_are_omega_and_the_point_velocities(v, V, at, point):
    handle = v.handles.get("/tw") or v.twist(V, at=at, point=point, scale=0.5, name="tw")
    before = nodes(v)
    handle.V, handle.at, handle.point = V, at, point
    assert same_nodes(before, nodes(v))
    w, lin = V[:3], V[3:]
    expected = {"omega": (at, w), "v": (at, lin + np.cross(w, at)), "v_point": (point, lin + np.cross(w, point))}
    for part, (start, vector) in expected.items():
        arrow = node(v, f"/tw/{part}")
        assert arrow.visible == (np.linalg.norm(vector) > 1e-12)
        if arrow.visible:
            tail, tip = np.asarray(arrow.points, dtype=float)[0]
            np.testing.assert_allclose(tail, start, atol=ATOL * 3)
            np.testing.assert_allclose(tip - tail, 0.5 * vector, atol=ATOL * 20)


def test_a_batch_of_twists_is_two_arrow_nodes(v):
    rng = np.random.default_rng(5)
    V, at = rng.normal(size=(50, 6)), rng.normal(size=(50, 3))
    handle = v.twist(V, at=at, scale=1.0)
    assert len(below(v, handle.name)) == 3
    omega = np.asarray(node(v, f"{handle.name}/omega").points, dtype=float)
    vel = np.asarray(node(v, f"{handle.name}/v").points, dtype=float)
    np.testing.assert_allclose(omega[:, 0], at, atol=ATOL * 3)
    np.testing.assert_allclose(omega[:, 1] - omega[:, 0], V[:, :3], atol=ATOL * 10)
    np.testing.assert_allclose(vel[:, 1] - vel[:, 0], V[:, 3:] + np.cross(V[:, :3], at), atol=ATOL * 30)


@pytest.mark.parametrize("V", [[0, 0, 1.0, 0, -1.0, 0.2], [0.3, -0.2, 0.5, 1.0, 0.4, -0.1], [0, 0, 0, 1.0, 2.0, 0]])
def test_the_field_arrows_are_v_plus_omega_cross_p(v, V):
    V = np.asarray(V)
    handle = v.field(V, extent=0.8, density=5)
    arrows = np.asarray(node(v, f"{handle.name}/arrows").points, dtype=float)
    starts, vectors = arrows[:, 0], arrows[:, 1] - arrows[:, 0]
    expected = V[3:] + np.cross(V[:3], starts)
    assert len(arrows) == handle.count and len(arrows) >= 5**3 - 5  # a pitch-0 axis point has no velocity
    cos = np.einsum("ij,ij->i", vectors, expected) / (
        np.linalg.norm(vectors, axis=1) * np.linalg.norm(expected, axis=1)
    )
    np.testing.assert_allclose(cos, 1.0, atol=1e-5)
    before = nodes(v)
    handle.density = 4
    handle.extent = 1.2
    assert same_nodes(before, nodes(v)) and handle.count <= 4**3
    starts = np.asarray(node(v, f"{handle.name}/arrows").points, dtype=float)[:, 0]
    assert (
        np.abs(starts - sc.screw_axis(V).point).max() <= 1.2 * np.sqrt(3) + 1e-4 + np.abs(sc.screw_axis(V).point).max()
    )


@settings(max_examples=30)
@given(twists(), st.one_of(st.none(), vec(3, 2.0)))
def test_the_wrench_force_couple_and_axis_make_up_f(v, F, at):
    if np.linalg.norm(F[3:]) < 0.1:
        F = F + np.array([0, 0, 0, 1.0, 0, 0])
    handle = v.handles.get("/wr") or v.wrench(F, name="wr", scale=0.5)
    before = nodes(v)
    handle.F, handle.at = F, at
    assert same_nodes(before, nodes(v))
    m, f = F[:3], F[3:]
    tail, tip = np.asarray(node(v, "/wr/force").points, dtype=float)[0]
    np.testing.assert_allclose(tip - tail, 0.5 * f, atol=ATOL * 20)
    r = tail
    if at is None:  # the force sits on the wrench axis: the moment about it is parallel to f
        assert np.linalg.norm(np.cross(m - np.cross(r, f), f)) < 1e-4 * (1 + np.abs(F).max() ** 2)
    else:
        np.testing.assert_allclose(r, at, atol=ATOL * 3)
    q = np.cross(f, m) / (f @ f) if at is None else np.asarray(at)  # the wrench axis point nearest the origin
    c = m - np.cross(q, f)  # the couple that makes F with the force through q
    couple = node(v, "/wr/couple")
    if np.linalg.norm(c) < 1e-9:
        assert not couple.visible
    elif np.linalg.norm(c) > 1e-3:
        assert couple.visible
        np.testing.assert_allclose(quat_matrix(couple.wxyz)[:, 2], c / np.linalg.norm(c), atol=1e-4)
        np.testing.assert_allclose(couple.position, r, atol=ATOL * 3)
    a, b = np.asarray(node(v, "/wr/axis/lines").points, dtype=float)[0]
    for p in (a, b):  # the drawn wrench axis: where the moment of F is parallel to f
        assert np.linalg.norm(np.cross(m - np.cross(p, f), f)) < 1e-4 * (1 + np.abs(F).max() ** 2)
    pitch = f @ m / (f @ f)
    assert formatting.pitch_text(pitch, "m") in node(v, "/wr/axis/label0").text


def test_a_batch_of_wrenches_puts_each_force_on_its_axis(v):
    rng = np.random.default_rng(8)
    F = rng.normal(size=(20, 6))
    handle = v.wrench(F, scale=1.0)
    arrows = np.asarray(node(v, f"{handle.name}/force").points, dtype=float)
    lines = np.asarray(node(v, f"{handle.name}/axes/lines").points, dtype=float)
    assert arrows.shape == lines.shape == (20, 2, 3)
    m, f = F[:, :3], F[:, 3:]
    r = arrows[:, 0]
    np.testing.assert_allclose(arrows[:, 1] - r, f, atol=ATOL * 10)
    moment = m - np.cross(r, f)
    assert np.abs(np.cross(moment, f)).max() < 1e-3
    assert not any(k.rsplit("/", 1)[-1].startswith("label") for k in below(v, handle.name))


@given(transforms())
@settings(max_examples=20)
def test_a_frame_is_posed_at_t(v, T):
    handle = v.handles.get("/fr") or v.frame(T, "tool", name="fr")
    before = nodes(v)
    handle.T = T
    assert same_nodes(before, nodes(v))
    np.testing.assert_allclose(world_pose(v, "/fr"), T, atol=1e-6)  # viser skips rotations under 1e-8
    assert node(v, "/fr/label").text == "tool"


def test_a_batch_of_frames_is_one_batched_axes_node(v):
    rng = np.random.default_rng(2)
    Ts = sc.exp_se3(rng.normal(size=(30, 6)))
    handle = v.frame(Ts)
    h = node(v, handle.name)
    assert below(v, handle.name) == [handle.name]
    R = np.array([quat_matrix(q) for q in np.asarray(h.batched_wxyzs, dtype=float)])
    np.testing.assert_allclose(R, Ts[:, :3, :3], atol=1e-5)
    np.testing.assert_allclose(h.batched_positions, Ts[:, :3, 3], atol=ATOL * 3)
    handle.T = Ts[::-1]
    assert node(v, handle.name) is h


def test_points_are_drawn_where_they_are(v):
    P = np.random.default_rng(1).normal(size=(25, 3))
    handle = v.points(P, color=(1.0, 0.0, 0.0), size=0.05)
    h = node(v, handle.name)
    np.testing.assert_allclose(h.points, P, atol=ATOL * 3)
    assert tuple(np.asarray(h.colors).reshape(-1, 3)[0]) == (255, 0, 0)
    handle.points = P + 1
    assert node(v, handle.name) is h
    np.testing.assert_allclose(h.points, P + 1, atol=ATOL * 3)


# ---- robots ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "given_as", ["rows", "mr", "robot", "path"], ids=["(S, M)", "(Slist, M) layout=mr", "Robot", "shipped name"]
)
def test_a_robot_from_any_input_draws_the_same_joint_screws(v, given_as):
    arg, kwargs = {
        "rows": ((UR5_S, UR5_M), {"layout": "rows"}),
        "mr": ((UR5_S.T, UR5_M), {"layout": "mr"}),
        "robot": (sc.robots.robot_from_screws(UR5_S, UR5_M), {}),
        "path": ("ur5", {}),
    }[given_as]
    handle = v.robot(arg, **kwargs)
    np.testing.assert_allclose(handle.robot.screws, UR5_S, atol=1e-12)
    np.testing.assert_allclose(handle.robot.home, UR5_M, atol=1e-12)


@settings(max_examples=15)
@given(vec(6, np.pi))
def test_the_robots_joint_axes_are_the_columns_of_the_space_jacobian(v, theta):
    handle = v.handles.get("/ur5") or v.robot((UR5_S.T, UR5_M), layout="mr", name="ur5")
    before = nodes(v)
    handle.theta = theta
    assert same_nodes(before, nodes(v))  # joint screws, ellipsoid and readout move in place
    J = mr.JacobianSpace(UR5_S.T, theta)  # Modern Robotics' own code, not screwcore's
    drawn = drawn_screws(v, handle.view)
    for i in range(6):
        a, b = drawn.lines[i]
        for p in (a, b):
            assert on_axis(J[:, i], p) < 1e-4
        tail, tip = drawn.arrows[i]
        np.testing.assert_allclose((tip - tail) / np.linalg.norm(tip - tail), J[:3, i], atol=1e-4)
        assert "h = 0" in drawn.labels[i]
    T = mr.FKinSpace(UR5_M, UR5_S.T, theta)
    np.testing.assert_allclose(world_pose(v, handle.view.ee.frame.name), T, atol=1e-6)
    # the tool's linear-velocity ellipsoid: radii √eig(J_v J_vᵀ), J_v = v-rows of the Jacobian moved to the tool
    p = T[:3, 3]
    J_v = J[3:] - np.cross(p, J[:3].T).T
    radii = np.sqrt(np.maximum(np.linalg.eigvalsh(J_v @ J_v.T), 0))
    scale = np.asarray(node(v, handle.view.ellipsoid.name).scale, dtype=float)
    np.testing.assert_allclose(
        np.sort(scale), np.maximum(np.sort(radii) * handle.view.ellipsoid_scale, 1e-4), atol=1e-5
    )
    text = handle.readout.content.replace("−", "-")
    shown = re.search(r"\*\*tool position\*\* = \(([^)]*)\) m", text).group(1)
    np.testing.assert_allclose([float(x) for x in shown.split(",")], p, rtol=1e-3, atol=1e-9)
    sv = np.linalg.svd(J, compute_uv=False)
    sigma_min = float(re.search(r"\*\*σ_min\(J_s\)\*\* = (\S+)", text).group(1))
    assert sigma_min == pytest.approx(sv[-1], rel=1e-3, abs=1e-7)


def test_a_prismatic_joint_from_s_and_m_is_a_box_and_a_translation(v):
    S = np.array([[0, 0, 1.0, 0, 0, 0], [0, 0, 0, 0, 0, 1.0]])
    M = np.eye(4)
    M[:3, 3] = (0.5, 0, 0.2)
    handle = v.robot((S, M), theta=[0.3, 0.1])
    assert handle.robot.joint_types == ["revolute", "prismatic"]
    assert "h = ∞" in drawn_screws(v, handle.view).labels[1]
    np.testing.assert_allclose(world_pose(v, handle.view.ee.frame.name), sc.fk_space(M, S, [0.3, 0.1]), atol=1e-9)


# ---- play, controls ----------------------------------------------------------------------------------------


def test_play_shows_every_configuration_in_order_and_ends_at_the_last(v):
    arm = v.robot((UR5_S, UR5_M), layout="rows")
    path = np.linspace(0, 1, 12)[:, None] * np.array([1.0, -0.5, 0.3, 0.2, 0.1, 0.0])
    seen = []
    real = arm.view.update
    arm.view.update = lambda theta: (seen.append(np.array(theta)), real(theta))[1]
    before = nodes(v)
    play = v.play(path, dt=0.01, loop=False)
    assert play.wait(30)
    np.testing.assert_array_equal(arm.theta, path[-1])
    assert not play.playing.value and play.step.value == 11
    np.testing.assert_array_equal(np.unique(np.array(seen), axis=0), np.unique(path, axis=0))
    order = [int(np.argmin(np.abs(path - s).sum(axis=1))) for s in seen]
    assert order == sorted(order)
    assert same_nodes(before, {k: h for k, h in nodes(v).items()})
    v.remove(play)
    play._thread.join(5)
    assert not play._thread.is_alive()


def test_a_looping_playback_wraps_around_and_stops_when_removed(v):
    arm = v.robot((UR5_S, UR5_M), layout="rows")
    path = np.linspace(0, 1, 4)[:, None] * np.ones(6)
    steps = []
    play = v.play(path, dt=0.005, robot=arm, loop=True)
    play.step.on_change(steps.append)
    wait_for(lambda: steps.count(0) >= 2, timeout=30)
    v.remove(play)
    play._thread.join(5)
    assert not play._thread.is_alive()
    with pytest.raises(ValueError, match="robot"):
        v.play(path, robot=play)


def test_removing_a_robot_removes_its_playback(v):
    arm = v.robot((UR5_S, UR5_M), layout="rows")
    play = v.play(np.linspace(0, 1, 50)[:, None] * np.ones(6), dt=0.005, robot=arm)
    wait_for(lambda: play.step.value > 0, timeout=30)
    v.remove(arm)
    play._thread.join(5)
    assert play.removed and not play._thread.is_alive() and v.handles == {}
    assert all(viser_adapter.is_removed(g) for g in (play.step.gui_handle, play.playing))


def test_play_needs_a_robot_of_this_viewer(v):
    with pytest.raises(ValueError, match="0 robots"):
        v.play(np.zeros((3, 6)))
    v.robot((UR5_S, UR5_M), layout="rows")
    v.robot((UR5_S, UR5_M), layout="rows")
    with pytest.raises(ValueError, match="2 robots"):
        v.play(np.zeros((3, 6)))


def test_slider_and_number_call_back_with_the_value(v):
    got = []
    s = v.slider("q", -1.0, 1.0, 0.0, on_change=lambda x: got.append(("s", x)))
    n = v.number("k", 2, lo=0, hi=10, step=1)
    n.on_change(lambda x: got.append(("n", x)))
    s.value = 0.5
    n.value = 7
    assert got == [("s", 0.5), ("n", 7)]
    browser, client = open_tab(v.server)
    try:
        browser.set_gui(s.gui_handle, -0.25)
        wait_for(lambda: ("s", -0.25) in got)
    finally:
        browser.close()


def test_a_failing_callback_notifies_that_tab_and_the_viewer_keeps_serving(v, monkeypatch):
    calls = []

    def explode(x):
        calls.append(x)
        if x > 0:
            raise ZeroDivisionError("boom")

    s = v.slider("boom", -1.0, 1.0, 0.0, on_change=explode)
    browser, client = open_tab(v.server)
    notes = []
    real = client.add_notification
    monkeypatch.setattr(client, "add_notification", lambda **kw: (notes.append(kw), real(**kw)))
    try:
        browser.set_gui(s.gui_handle, 0.5)
        wait_for(lambda: notes)
        assert notes[0]["color"] == "red" and "ZeroDivisionError: boom" in notes[0]["body"]
        assert "boom" in notes[0]["title"]
        browser.set_gui(s.gui_handle, -0.5)  # still served
        wait_for(lambda: -0.5 in calls)
    finally:
        browser.close()
    with pytest.raises(ZeroDivisionError):  # from the script: it raises there
        s.value = 0.75


# ---- remove, clear, save ------------------------------------------------------------------------------------


def draw_one_of_each(viewer) -> list:
    V = np.array([0, 0, 1.0, 0, -1.0, 0.1])
    arm = viewer.robot((UR5_S, UR5_M), layout="rows")
    return [
        viewer.screw(V),
        viewer.screw(np.eye(6), layout="rows"),
        viewer.twist(V, point=(1, 0, 0)),
        viewer.twist(np.eye(6)[:3]),
        viewer.field(V, density=3),
        viewer.wrench(V),
        viewer.wrench(np.eye(6)[3:]),
        viewer.frame(np.eye(4), "a"),
        viewer.frame(np.tile(np.eye(4), (2, 1, 1))),
        viewer.points(np.zeros((3, 3))),
        arm,
        viewer.play(np.zeros((2, 6)), dt=0.01),
        viewer.slider("x", 0.0, 1.0),
        viewer.number("y", 1.0),
    ]


def test_remove_leaves_nothing_of_a_handle_and_clear_leaves_nothing_at_all(v):
    empty = set(nodes(v))
    handles = draw_one_of_each(v)
    for h in handles:
        if h._roots():
            assert below(v, h.name), h
    gui = [g for h in handles for g in h._gui] + [handles[-4].readout]
    for h in handles[:6]:
        h.remove()
        assert not below(v, h.name) and h.removed and h.name not in v.handles
    with pytest.raises(RuntimeError, match="removed"):
        handles[0].S = [1, 0, 0, 0, 0, 0]
    v.clear()
    assert set(nodes(v)) == empty and v.handles == {}
    assert all(viser_adapter.is_removed(g) for g in gui)
    v.clear()  # nothing to do


def test_the_same_name_again_replaces_the_old_drawing(v):
    a = v.screw([0, 0, 1, 0, 0, 0], name="axes/z")
    b = v.screw([1, 0, 0, 0, 0, 0], name="axes/z")
    assert a.removed and v.handles["/axes/z"] is b
    tail, tip = np.asarray(node(v, "/axes/z/arrows").points, dtype=float)[0]
    np.testing.assert_allclose((tip - tail) / np.linalg.norm(tip - tail), (1, 0, 0), atol=ATOL)
    with pytest.raises(ValueError, match="name"):
        v.screw([1, 0, 0, 0, 0, 0], name="a//b")


def saved_node_names(path) -> set[str]:
    """The scene nodes a save_html file holds: its embedded recording, unpacked as viser packs it."""
    text = path.read_text(encoding="utf-8")
    data = base64.b64decode(re.search(r'__VISER_EMBED_DATA__="([^"]+)"', text).group(1))
    inner = zstandard.ZstdDecompressor().decompress(data[8:], max_output_size=int.from_bytes(data[:8], "little"))
    payload = msgspec.msgpack.decode(inner[8 : 8 + int.from_bytes(inner[:8], "little")])
    names = set()
    for _, message in payload["messages"]:
        if "name" in message and "props" in message:
            names.add(message["name"])
        elif message.get("type") == "RemoveSceneNodeMessage":
            names.discard(message["name"])
    return names


def test_save_html_writes_the_current_scene_in_one_self_contained_file(v, tmp_path):
    draw_one_of_each(v)
    path = v.save_html(tmp_path / "scene.html")
    text = path.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html") and text.rstrip().endswith("</html>")
    assert not re.search(r"""(src|href)=["']?https?://""", text)  # nothing fetched from elsewhere
    assert saved_node_names(path) == set(nodes(v))
    v.clear()
    assert saved_node_names(v.save_html(tmp_path / "empty.html")) == set(nodes(v))


# ---- bad input ------------------------------------------------------------------------------------------


NAN6 = [0, 0, np.nan, 0, 0, 0]
ROT_X = sc.exp_se3([1.0, 0, 0, 0, 0, 0])


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda v: v.screw(np.zeros(5)), r"S must have shape"),
        (lambda v: v.screw(NAN6), r"S contains non-finite"),
        (lambda v: v.screw(np.zeros(6)), r"S is zero"),
        (lambda v: v.screw([[0, 0, 1, 0, 0, 0], [0] * 6]), r"S\[1\] is zero"),
        (lambda v: v.screw("z axis"), r"S must be numeric"),
        (lambda v: v.screw(np.ones((2, 3, 6))), r"S must have shape"),
        (lambda v: v.screw(np.eye(6)[:1], layout="columns"), r"layout must be 'rows' or 'mr'"),
        (lambda v: v.screw([0, 0, 1, 0, 0, 0], at=(1, 2)), r"at must have shape"),
        (lambda v: v.screw([0, 0, 1, 0, 0, 0], length=0), r"length must be positive"),
        (lambda v: v.twist([0, 0, 1, 0, np.inf, 0]), r"V contains non-finite"),
        (lambda v: v.twist([0, 0, 1, 0, 0, 0], at=[0, np.nan, 0]), r"at contains non-finite"),
        (lambda v: v.twist(np.eye(6)[:2], point=(0, 0, 0)), r"point:"),
        (lambda v: v.field(np.eye(6)[:2]), r"V must be one twist"),
        (lambda v: v.field(np.zeros(6)), r"V is zero"),
        (lambda v: v.field([0, 0, 1, 0, 0, 0], density=1), r"density must be an integer ≥ 2"),
        (lambda v: v.field([0, 0, 1, 0, 0, 0], density=2.5), r"density must be an integer"),
        (lambda v: v.field([0, 0, 1, 0, 0, 0], extent=-1.0), r"extent must be positive"),
        (lambda v: v.field([0, 0, 1, 0, 0, 0], extent=np.nan), r"extent must be a positive finite"),
        (lambda v: v.wrench(np.zeros(6)), r"F is zero"),
        (lambda v: v.wrench([1, 2, 3]), r"F must have shape"),
        (lambda v: v.frame(np.eye(3)), r"T must have shape"),
        (lambda v: v.frame(np.diag([1.0, 1, -1, 1])), r"T\[:3, :3\] is not a rotation"),
        (lambda v: v.frame(np.full((4, 4), np.nan)), r"T contains non-finite"),
        (lambda v: v.points(np.zeros((4, 2))), r"points must have shape"),
        (lambda v: v.points(np.zeros((4, 3)), color=(300, 0, 0)), r"color must be RGB"),
        (lambda v: v.robot((UR5_S.T[:, :5], UR5_M)), r"S must have shape \(n, 6\).*got \(6, 5\).*layout='mr'"),
        (lambda v: v.robot((UR5_S.T, UR5_M)), r"S is 6×6.*layout"),
        (lambda v: v.robot((UR5_S, UR5_M @ np.diag([1, 1, 2.0, 1])), layout="rows"), r"M\[:3, :3\] is not a rotation"),
        (lambda v: v.robot((UR5_S, ROT_X[:3]), layout="rows"), r"M must have shape"),
        (lambda v: v.robot((UR5_S, UR5_M), layout="rows", theta=[0, 0, 0]), r"theta must have shape \(6,\)"),
        (lambda v: v.robot(42), r"robot must be a screwcore Robot"),
        (lambda v: v.robot("/no/such/robot.urdf"), r"/no/such/robot.urdf: no such file"),
        (lambda v: v.slider("x", 1.0, 0.0), r"lo must be less than hi"),
        (lambda v: v.slider("x", 0.0, 1.0, 2.0), r"value must lie in"),
        (lambda v: v.slider("x", 0.0, np.inf), r"hi must be a finite number"),
        (lambda v: v.number("x", 5.0, hi=1.0), r"value 5 lies outside"),
    ],
)
def test_bad_input_raises_a_value_error_naming_the_argument_and_draws_nothing(v, call, message):
    before = set(nodes(v))
    with pytest.raises(ValueError, match=message):
        call(v)
    assert set(nodes(v)) == before and v.handles == {}


def test_bad_assignments_and_play_inputs_leave_the_drawing_as_it_was(v):
    arm = v.robot((UR5_S, UR5_M), layout="rows", theta=np.full(6, 0.2))
    screw = v.screw([0, 0, 1, 0, 0, 0])
    before, points = nodes(v), np.array(node(v, f"{screw.name}/lines").points)
    for bad, message in (([np.nan] * 6, "theta contains non-finite"), ([0.0] * 5, r"theta must have shape \(6,\)")):
        with pytest.raises(ValueError, match=message):
            arm.theta = bad
    with pytest.raises(ValueError, match="S contains non-finite"):
        screw.S = NAN6
    np.testing.assert_array_equal(arm.theta, np.full(6, 0.2))
    np.testing.assert_array_equal(node(v, f"{screw.name}/lines").points, points)
    assert same_nodes(before, nodes(v))
    with pytest.raises(ValueError, match=r"thetas must have shape \(m, 6\)"):
        v.play(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"thetas must have shape"):
        v.play(np.zeros((0, 6)))
    with pytest.raises(ValueError, match="dt must be positive"):
        v.play(np.zeros((3, 6)), dt=0)
    with pytest.raises(ValueError, match="handle must be one this viewer returned"):
        v.remove("screw1")
