"""Memory and threads return to their idle level after tabs close, whatever the timing: a tab that closes while
its page is still being built leaves no page behind; an animated lesson's animation stops with its tab; a tab
nobody has touched for a while stops animating (and sends nothing), so idle tabs do not burn a core."""

from __future__ import annotations

import gc
import threading
import time
import weakref

import pytest

import screwlab.page
from screwlab.page import PAGES, Page
from screwlab.server import App
from screwlab.testing import FakeBrowser, open_tab, wait_for

CREATED: list = []


class _Slow(Page):
    key = "slow"
    title = "Slow"

    def __init__(self, client, app=None, **params):
        super().__init__(client, app, **params)
        CREATED.append(weakref.ref(self))
        with self.panel:
            self.gui.add_slider("x", 0, 1, 0.1, 0.5)
        time.sleep(0.3)  # the tab closes meanwhile


def settle(app, timeout=20):
    wait_for(lambda: not app.pages and not app.server.get_clients(), timeout=timeout)


def animation_threads() -> list[str]:
    return [t.name for t in threading.enumerate() if t.name.startswith(("lesson-", "screwlab-play", "screwlab-tick"))]


def press_play(tabs, pages) -> None:
    for (browser, _), page in zip(tabs, pages):
        browser.set_gui(page.lesson.playing, True)


def assert_plays(lesson) -> None:
    t = lesson.time_slider.value
    wait_for(lambda: lesson.time_slider.value != t, timeout=10)


def test_a_tab_that_closes_while_its_page_opens_leaves_nothing(monkeypatch):
    monkeypatch.setitem(PAGES, "slow", _Slow)
    CREATED.clear()
    app = App(port=0, start="slow")
    try:
        for _ in range(5):
            b = FakeBrowser(app.port)
            time.sleep(0.05)
            b.close()
        wait_for(lambda: len(CREATED) == 5, timeout=20)
        time.sleep(1.0)  # every page has finished opening
        settle(app)
        assert app.pages == {} and app._nav == {} and app._opening == {}
        freed = lambda: gc.collect() >= 0 and not [r for r in CREATED if r() is not None]  # noqa: E731
        wait_for(freed, timeout=20, interval=0.2)  # (a page being closed is referenced until close returns)
    finally:
        app.stop()


def test_fast_closing_tabs_of_an_animated_lesson_leave_no_page_and_no_animation():
    app = App(port=0, start="lesson", start_params={"id": "chasles"})
    try:
        for i in range(20):
            b = FakeBrowser(app.port)
            time.sleep(0.005 * i)
            b.close()
        time.sleep(2.0)
        settle(app)
        wait_for(lambda: not animation_threads(), timeout=10)
    finally:
        app.stop()


def test_an_animated_lesson_stops_animating_when_its_tab_closes():
    app = App(port=0, start="lesson", start_params={"id": "rigid-body-dynamics"})
    try:
        tabs = [open_tab(app.server) for _ in range(3)]
        pages = [wait_for(lambda c=c: app.page(c)) for _, c in tabs]
        press_play(tabs, pages)  # (a lesson opens paused)
        assert_plays(pages[0].lesson)
        refs = [weakref.ref(p) for p in pages]
        pages.clear()
        for b, _ in tabs:
            b.close()
        settle(app)
        wait_for(lambda: not animation_threads(), timeout=10)
        wait_for(lambda: gc.collect() >= 0 and all(r() is None for r in refs), timeout=20, interval=0.2)
    finally:
        app.stop()


def test_idle_animated_tabs_pause_and_send_nothing(monkeypatch):
    monkeypatch.setattr(screwlab.page, "IDLE_PAUSE", 1.5, raising=False)
    app = App(port=0, start="lesson", start_params={"id": "chasles"})
    tabs = [open_tab(app.server, record=True) for _ in range(3)]
    try:
        pages = [wait_for(lambda c=c: app.page(c)) for _, c in tabs]
        press_play(tabs, pages)  # the last thing anyone does in these tabs
        wait_for(lambda: all(p.playing for p in pages))
        time.sleep(3.0)  # nobody touches the tabs
        counts = [b.messages_received for b, _ in tabs]
        time.sleep(1.5)
        assert [b.messages_received for b, _ in tabs] == counts, "idle tabs are still sent frames"
        assert not any(p.lesson.playing.value for p in pages)
        assert all(any("paused" in (t + b).lower() for t, b in br.notes()) for br, _ in tabs)
        # pressing play again animates again
        b0, c0 = tabs[0]
        b0.set_gui(pages[0].lesson.playing, True)
        t = pages[0].lesson.time_slider.value
        wait_for(lambda: pages[0].lesson.time_slider.value != t, timeout=10)
    finally:
        for b, _ in tabs:
            b.close()
        app.stop()


@pytest.mark.parametrize("start", ["playground"])
def test_the_playgrounds_player_stops_with_its_tab(start):
    app = App(port=0, start=start)
    try:
        b, c = open_tab(app.server)
        page = wait_for(lambda: app.page(c))
        b.set_gui(page.play, True)
        t = page.theta.value
        wait_for(lambda: page.theta.value != t, timeout=10)
        b.close()
        settle(app)
        wait_for(lambda: not animation_threads(), timeout=10)
    finally:
        app.stop()
