"""Shared test settings and fixtures.

The UR5 here is written from the published numbers of Modern Robotics Example 4.5 (Lynch & Park 2017),
independently of assets/robots/ur5.yaml.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile

import numpy as np
import pytest
import viser
from hypothesis import HealthCheck, settings

from screwlab.server import App
from screwlab.testing import open_tab, wait_for

settings.register_profile(
    "screwlab", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=False
)
# CI draws the same examples on every run (reproducible verdicts); local runs keep exploring new ones.
settings.register_profile("ci", parent=settings.get_profile("screwlab"), derandomize=True)
settings.load_profile("ci" if os.environ.get("CI") else "screwlab")


def pytest_configure(config):
    # the marker is also declared here so the suite runs the same from a copy outside the checkout
    config.addinivalue_line("markers", "browser: drives headless Chromium against the app (slow)")
    # the app started as a subprocess keeps its learner records here, never in the user's data directory
    os.environ["SCREWLAB_DATA_DIR"] = tempfile.mkdtemp(prefix="screwlab-test-records-")


def pytest_report_header(config):
    import screwcore
    import screwlab

    return f"screwcore from {screwcore.__file__}, screwlab from {screwlab.__file__}"


W1, W2, L1, L2, H1, H2 = 0.109, 0.082, 0.425, 0.392, 0.089, 0.095
UR5_M = np.array([[-1.0, 0, 0, L1 + L2], [0, 0, 1, W1 + W2], [0, 1, 0, H1 - H2], [0, 0, 0, 1]])
UR5_S = np.array(
    [
        [0, 0, 1, 0, 0, 0],
        [0, 1, 0, -H1, 0, 0],
        [0, 1, 0, -H1, 0, L1],
        [0, 1, 0, -H1, 0, L1 + L2],
        [0, 0, -1, -W1, L1 + L2, 0],
        [0, 1, 0, H2 - H1, 0, L1 + L2],
    ],
    dtype=float,
)


@pytest.fixture(scope="session")
def ur5():
    """(M, S) of the UR5, Modern Robotics Example 4.5."""
    return UR5_M.copy(), UR5_S.copy()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="module")
def server():
    """A bare ViserServer on a free port (its banner silenced), one per test module."""
    with contextlib.redirect_stdout(io.StringIO()):
        s = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield s
    with contextlib.redirect_stdout(io.StringIO()):
        s.stop()


@pytest.fixture
def make_app():
    """make_app(start="home", records=None, **start_params): a real App on a free port (stopped after the test);
    its app.tab(storage=..., **browser options) connects a stand-in browser (screwlab.testing.open_tab) and
    returns (browser, ClientHandle) once the tab's page is built."""
    apps, browsers = [], []

    def make(start="home", records=None, **params):
        with contextlib.redirect_stdout(io.StringIO()):
            a = App(port=0, start=start, start_params=params, records=records)
        apps.append(a)

        def tab(storage=..., **options):
            b, c = open_tab(a.server, storage=storage, **options)
            browsers.append(b)
            wait_for(lambda: a.page(c))
            return b, c

        a.tab = tab
        return a

    yield make
    for b in browsers:
        b.close()
    for a in apps:
        with contextlib.redirect_stdout(io.StringIO()):
            a.stop()


@pytest.fixture
def app():
    """A real App (ViserServer on a free port) opening the home screen."""
    a = App(port=0, start="home")
    yield a
    a.stop()


@pytest.fixture
def browser_tab(app):
    """(stand-in browser, its ClientHandle) connected to `app`, with its page built."""
    browser, client = open_tab(app.server)
    wait_for(lambda: app.page(client))
    yield browser, client
    browser.close()


@pytest.fixture
def tab(browser_tab):
    """The ClientHandle of browser_tab."""
    return browser_tab[1]


@pytest.fixture
def notes(tab, monkeypatch):
    """The tab's notifications, except the 'Loading …' ones shown while a file loads."""
    got = []
    monkeypatch.setattr(tab, "add_notification", lambda **kw: None if kw.get("loading") else got.append(kw))
    return got


@pytest.fixture(scope="module")
def browser():
    """Debian's headless Chromium driven by Playwright (one per test module); skips without them."""
    from browser_util import CHROMIUM, CHROMIUM_ARGS

    if not os.path.exists(CHROMIUM):
        pytest.skip(f"no Chromium at {CHROMIUM} (.ci/run installs Debian's chromium)")
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True, timeout=120_000)
        yield b
        b.close()
