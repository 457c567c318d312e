"""Websocket connections whose Origin names another site are refused at the handshake (a web page the teacher
visits cannot drive the teacher's screwlab); the page's own origin, the configured host and clients that send
no Origin (not browsers) are served. A name that resolves to this machine is not enough (DNS rebinding): the
Origin's host must be this machine's address or name. Serving beyond this machine says who can now reach it."""

from __future__ import annotations

import argparse
import io

import pytest
import websockets

from screwlab import cli
from screwlab.server import App
from screwlab.testing import FakeBrowser, open_tab, wait_for


@pytest.fixture
def app():
    a = App(port=0, start="robot", start_params={"robot": "ur5"})
    yield a
    a.stop()


@pytest.mark.parametrize(
    "origin",
    [
        "http://evil.example",
        "https://evil.example:443",
        "http://evil.example:{port}",  # DNS rebinding: evil.example resolved to 127.0.0.1
        "http://127.0.0.1:1",  # another local server's page
        "http://127.0.0.1.evil.example:{port}",
        "null",  # a sandboxed iframe or a file:// page
    ],
)
def test_a_foreign_origin_is_refused_at_the_handshake(app, origin):
    origin = origin.format(port=app.port)
    rebound = origin.endswith(f"evil.example:{app.port}")  # the page's own name, resolved to this machine
    with pytest.raises(websockets.exceptions.InvalidStatus) as e:
        if rebound:
            FakeBrowser(app.port, host=origin.split("//")[1].rsplit(":", 1)[0], address="127.0.0.1", origin=origin)
        else:
            FakeBrowser(app.port, origin=origin)
    assert e.value.response.status_code == 403
    assert app.server.get_clients() == {} and app.pages == {}


@pytest.mark.parametrize("origin", [None, "http://127.0.0.1:{port}", "http://localhost:{port}"])
def test_the_apps_own_origin_is_served(app, origin):
    b, c = open_tab(app.server, origin=origin.format(port=app.port) if origin else None)
    try:
        assert wait_for(lambda: app.page(c)).key == "robot"
    finally:
        b.close()


def test_the_policy_for_a_server_on_every_interface():
    from screwlab.origins import origin_allowed

    names = {"teacher-laptop"}
    # the page the browser loaded from this machine's LAN address or name, on the server's port
    assert origin_allowed("http://192.168.1.20:8080", "192.168.1.20:8080", 8080, names)
    assert origin_allowed("http://teacher-laptop:8080", "teacher-laptop:8080", 8080, names)
    assert origin_allowed("http://[::1]:8080", "[::1]:8080", 8080, names)
    # another machine's page, another port, another name pointing here
    assert not origin_allowed("http://192.168.1.66:8080", "192.168.1.20:8080", 8080, names)
    assert not origin_allowed("http://192.168.1.20:9000", "192.168.1.20:9000", 8080, names)
    assert not origin_allowed("http://evil.example:8080", "evil.example:8080", 8080, names)
    assert not origin_allowed("ftp://192.168.1.20:8080", "192.168.1.20:8080", 8080, names)


class _FakeApp:
    def __init__(self, host, port, **_):
        self.host, self.port, self.url = host, port, f"http://{host}:{port}"


@pytest.mark.parametrize("host", ["0.0.0.0", "::", "192.168.1.20"])
def test_serving_beyond_this_machine_says_who_can_reach_it(monkeypatch, host):
    import screwlab.server

    monkeypatch.setattr(screwlab.server, "App", _FakeApp)
    out = io.StringIO()
    cli.start(argparse.Namespace(host=host, port=8080, no_records=True), "home", out=out)
    text = out.getvalue().lower()
    assert "warning" in text and "network" in text and "127.0.0.1" in text


def test_serving_this_machine_only_says_nothing_more(monkeypatch):
    import screwlab.server

    monkeypatch.setattr(screwlab.server, "App", _FakeApp)
    out = io.StringIO()
    cli.start(argparse.Namespace(host="127.0.0.1", port=8080, no_records=True), "home", out=out)
    assert "warning" not in out.getvalue().lower()
