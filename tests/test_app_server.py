"""The App and the CLI: per-tab pages, the home screen, navigation, failing callbacks, ports."""

from __future__ import annotations

import argparse
import re
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import screwcore as sc
from screwlab import cli, viser_adapter
from screwlab.page import PAGES, Page, register_page
from screwlab.testing import wait_for
from tests.conftest import UR5_M, UR5_S
from tests.scene_util import world_pose
from tests.test_app_scene import snapshot

ROOT = Path(__file__).resolve().parents[1]


def test_binds_localhost_by_default_and_serves_the_home_screen(make_app):
    app = make_app()
    assert app.host == "127.0.0.1"
    _, c = app.tab()
    home = app.page(c)
    assert home.key == "home"
    assert {"playground", "wrench", "robot"} <= set(home.buttons)
    assert [k for k in home.buttons][:3] == ["playground", "wrench", "robot"]


def test_home_buttons_and_home_button_navigate_and_clean_up(make_app):
    app = make_app()
    b, c = app.tab()
    home = app.page(c)
    b.set_gui(home.buttons["playground"], True)  # clicked in the browser
    page = wait_for(lambda: app.page(c) if app.page(c).key == "playground" else None)
    assert page.key == "playground"
    assert any(n.startswith("/playground/") for n in snapshot(c))
    assert viser_adapter.is_removed(home.panel)
    b.set_gui(app._nav[c.client_id], True)  # the Home button
    wait_for(lambda: app.page(c).key == "home")
    assert not any(n.startswith("/playground") for n in snapshot(c))
    assert viser_adapter.is_removed(page.panel) and page.closed


def test_two_tabs_have_their_own_state(make_app):
    app = make_app("playground")
    b1, c1 = app.tab()
    b2, c2 = app.tab()
    p1, p2 = app.page(c1), app.page(c2)
    assert p1 is not p2 and p1.pitch is not p2.pitch
    before2 = snapshot(c2)
    label1 = c1.scene.get_handle_by_name(p1.name("axis", "label0"))
    b1.set_gui(p1.pitch, 0.75)  # moved in tab 1's browser
    wait_for(lambda: "0.75" in label1.text)
    assert p2.pitch.value == pytest.approx(0.1)
    assert snapshot(c2) == before2
    assert "0.1 m/rad" in c2.scene.get_handle_by_name(p2.name("axis", "label0")).text


def test_rapid_slider_updates_leave_the_latest_picture(make_app, monkeypatch):
    app = make_app("robot", robot="ur5")
    b, c = app.tab()
    p = app.page(c)
    calls = []
    real_update = p.update
    monkeypatch.setattr(p, "update", lambda: (real_update(), calls.append(1)))
    values = np.linspace(-1.0, 1.0, 40)
    for v in values:  # as fast as a browser can send them
        b.set_gui(p.joint_sliders[1], float(v))
    theta = np.zeros(6)
    theta[1] = values[-1]
    target = sc.fk_space(UR5_M, UR5_S, theta)[:3, 3]
    # the picture ends at the latest value; changes that piled up were drawn once (at most one redraw each)
    wait_for(lambda: np.allclose(world_pose(c, p.chain.ee.frame.name)[:3, 3], target, atol=1e-5), timeout=30)
    assert 1 <= len(calls) <= len(values)


@pytest.mark.skipif(not viser_adapter.FAST, reason="redraws coalesce on viser's event loop (the adapter's fast path)")
def test_changes_that_pile_up_are_drawn_once_with_the_latest_value(make_app, monkeypatch):
    """While the event loop is busy, 40 moves of one slider arrive; afterwards the page redraws a few times at
    most (not 40), and the last picture is the latest value's."""
    app = make_app("robot", robot="ur5")
    b, c = app.tab()
    p = app.page(c)
    calls = []
    real_update = p.update
    monkeypatch.setattr(p, "update", lambda: (real_update(), calls.append(p.joint_sliders[1].value)))
    busy, release = threading.Event(), threading.Event()

    def block():
        busy.set()
        release.wait(10)

    app.server.get_event_loop().call_soon_threadsafe(block)
    busy.wait(5)
    values = np.linspace(-1.0, 1.0, 40)
    for v in values:
        b.set_gui(p.joint_sliders[1], float(v))
    time.sleep(0.3)  # the 40 messages reach the server's socket while its loop is blocked
    release.set()
    theta = np.zeros(6)
    theta[1] = values[-1]
    target = sc.fk_space(UR5_M, UR5_S, theta)[:3, 3]
    wait_for(lambda: calls and calls[-1] == values[-1], timeout=30)  # the redraw of the latest value finished
    assert np.allclose(world_pose(c, p.chain.ee.frame.name)[:3, 3], target, atol=1e-5)
    assert 1 <= len(calls) <= 5, calls


def event_loop_thread(app) -> threading.Thread:
    seen = []
    app.server.get_event_loop().call_soon_threadsafe(lambda: seen.append(threading.current_thread()))
    return wait_for(lambda: seen and seen[0])


@pytest.mark.skipif(not viser_adapter.FAST, reason="redraws run on viser's event loop through the adapter's fast path")
def test_browser_slider_moves_redraw_on_the_event_loop_and_never_wait_for_a_busy_page(make_app, monkeypatch):
    app = make_app("robot", robot="ur5")
    b, c = app.tab()
    p = app.page(c)
    loop_thread = event_loop_thread(app)
    threads = []
    real_update = p.update
    monkeypatch.setattr(p, "update", lambda: (threads.append(threading.current_thread()), real_update()))

    def drawn_at(t1: float) -> bool:
        theta = np.array([0.0, t1, 0, 0, 0, 0])
        return np.allclose(
            world_pose(c, p.chain.ee.frame.name)[:3, 3], sc.fk_space(UR5_M, UR5_S, theta)[:3, 3], atol=1e-5
        )

    b.set_gui(p.joint_sliders[1], 0.4)  # moved in the browser: redrawn on viser's event loop
    wait_for(lambda: drawn_at(0.4))
    assert threads == [loop_thread]
    p.joint_sliders[1].value = -0.3  # assigned on the server: redrawn at once, in the assigning thread
    assert threads[-1] is threading.current_thread() and drawn_at(-0.3)
    with p.lock:  # another thread inside the page: the browser's move is left to it (no thread waits) ...
        b.set_gui(p.joint_sliders[1], 0.9)
        _, c2 = app.tab()  # ... and the event loop goes on serving: a second tab opens meanwhile
        assert app.page(c2) is not None and drawn_at(-0.3)
        wait_for(lambda: p.joint_sliders[1].value == 0.9)
        assert not drawn_at(0.9)
    assert drawn_at(0.9)  # done by the thread inside as it left
    assert threads[-1] is threading.current_thread()


class _Boom(Page):
    key = "boom"
    title = "Boom"

    def __init__(self, client, app=None, **params):
        super().__init__(client, app, **params)
        with self.panel:
            self.button = self.gui.add_button("explode")
            self.count = self.gui.add_number("count", 0)
        self.on(self.button, lambda _: 1 / 0)
        self.on(self.count, lambda _: None)


def test_a_failing_callback_notifies_that_tab_and_the_server_keeps_serving(make_app, monkeypatch):
    monkeypatch.setitem(PAGES, "boom", _Boom)
    app = make_app("boom")
    b1, c1 = app.tab()
    b2, c2 = app.tab()
    notes = {1: [], 2: []}
    for k, c in ((1, c1), (2, c2)):
        real = c.add_notification
        monkeypatch.setattr(c, "add_notification", lambda k=k, real=real, **kw: (notes[k].append(kw), real(**kw)))
    b1.set_gui(app.page(c1).button, True)
    wait_for(lambda: notes[1])
    assert notes[1][0]["color"] == "red" and "ZeroDivisionError" in notes[1][0]["body"]
    assert notes[2] == []
    # the same tab still works, other tabs work, and a new tab is served
    app.open(c1, "playground")
    assert app.page(c1).key == "playground"
    b2.set_gui(app.page(c2).button, True)
    wait_for(lambda: notes[2])
    _, c3 = app.tab()
    assert app.page(c3).key == "boom"


def test_a_page_that_fails_to_open_falls_back_to_home(make_app):
    app = make_app("robot", robot="no-such-robot")
    _, c = app.tab()
    assert app.page(c).key == "home"


def test_cli_help_explains_every_subcommand(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for word in ("playground", "wrench", "robot", "--host", "--port", "127.0.0.1:8080"):
        assert word in out
    with pytest.raises(SystemExit):
        cli.main(["robot", "--help"])
    assert "NAME" in capsys.readouterr().out.upper()


def test_cli_robot_load_error_is_one_line_and_exit_2(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\njoints: 3\n")
    for arg in ("no-such-robot", str(bad)):
        assert cli.main(["robot", arg, "--port", "0"]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("screwlab: cannot load robot") and "\n" not in err


def test_busy_port_uses_the_next_one_and_says_so():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        busy = s.getsockname()[1]
        out = __import__("io").StringIO()
        app = cli.start(argparse.Namespace(host="127.0.0.1", port=busy), "home", out=out)
        try:
            assert app.port != busy
            text = out.getvalue()
            assert f"port {busy} is busy" in text and f"http://127.0.0.1:{app.port}" in text
        finally:
            app.stop()


def test_screwlab_robot_runs_as_a_command_and_prints_its_url(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "screwlab", "robot", "planar_3r", "--port", "0"],
        cwd=tmp_path,  # the installed package, not the checkout
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        url = None
        deadline = time.monotonic() + 60
        while url is None and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            m = re.search(r"serving robot on (http://127\.0\.0\.1:\d+)", line)
            url = m and m.group(1)
        assert url, "no URL printed"
        port = int(url.rsplit(":", 1)[1])
        with socket.create_connection(("127.0.0.1", port), timeout=5):
            pass
    finally:
        proc.terminate()
        proc.wait(10)


def test_one_page_class_per_key():
    from screwlab.pages.robot import RobotPage

    assert PAGES["robot"] is RobotPage

    class Other(Page):
        key = "robot"

    with pytest.raises(ValueError, match="taken"):
        register_page(Other)
    assert PAGES["robot"] is RobotPage
