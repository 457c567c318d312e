"""Every control's value is checked on the server against the control's own bounds, options and type,
whatever the browser sent: a value from outside is refused with a notification to that tab, changes nothing
(the page's state, the scene, the control's bounds), and the tab's control is set back to the server's value.
A browser may only send a control's value, never its bounds, options or anything else."""

from __future__ import annotations

import math
import time

import pytest

from screwlab import viser_adapter
from screwlab.server import App
from screwlab.testing import open_tab, wait_for
from tests.test_app_scene import snapshot


@pytest.fixture
def tab():
    apps, browsers = [], []

    def make(start, **params):
        app = App(port=0, start=start, start_params=params)
        apps.append(app)
        b, c = open_tab(app.server, record=True)
        browsers.append(b)
        page = wait_for(lambda: app.page(c))
        return app, b, c, page

    yield make
    for b in browsers:
        b.close()
    for a in apps:
        a.stop()


def refusals(browser) -> list[tuple[str, str]]:
    return [n for n in browser.notes() if "refused" in n[0].lower()]


def refuse(browser, handle, value, *words, updates=None):
    """Send `value` (or raw `updates`) for `handle` and wait for the refusal notification naming `words`."""
    before = len(refusals(browser))
    if updates is None:
        browser.set_gui(handle, value)
    else:
        browser.send({"type": "GuiUpdateMessage", "uuid": viser_adapter.gui_uuid(handle), "updates": updates})
    note = wait_for(lambda: refusals(browser)[before:], timeout=10)[0]
    text = " ".join(note)
    for w in words:
        assert w in text, text
    return text


def test_a_slider_value_outside_its_bounds_is_refused_and_changes_nothing(tab):
    app, b, c, p = tab("robot", robot="ur5")
    scene = snapshot(c)
    arrows = p.field.count
    text = refuse(b, p.field_density, 40, "field points per side", "16")
    assert p.field_density.value == 10 and p.field.count == arrows
    assert snapshot(c) == scene
    # the browser's slider is set back to the server's value
    uuid = viser_adapter.gui_uuid(p.field_density)
    wait_for(lambda: any(m.get("uuid") == uuid and m.get("updates") == {"value": 10} for m in b.messages))
    assert len(text) < 300


def test_the_playground_field_refuses_a_density_past_its_slider(tab):
    app, b, c, p = tab("playground")
    count = p.field_view.count
    refuse(b, p.density, 100, "points per side")
    assert p.density.value == 13 and p.field_view.count == count


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, "0.5", None, [0.5], True, 1e300])
def test_a_slider_refuses_values_of_the_wrong_kind(tab, value):
    app, b, c, p = tab("robot", robot="ur5")
    slider = p.joint_sliders[1]
    refuse(b, slider, value, slider.label)
    assert slider.value == 0.0


def test_the_robot_dropdown_loads_only_its_options(tab, tmp_path):
    secret = tmp_path / "secret.yaml"
    secret.write_text(
        "name: hunter2\nhome: [[1,0,0,1],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\njoints: [{name: j, screw: [0,0,1,0,0,0]}]\n"
    )
    app, b, c, p = tab("robot", robot="ur5")
    for value in (str(secret), str(tmp_path / "missing.yaml"), "../assets/robots/ur5.yaml", "example:../../x"):
        text = refuse(b, p.menu_part.menu, value, "robot")
        assert "hunter2" not in text and str(tmp_path) not in text
    assert app.page(c) is p and p.robot.name.startswith("UR5")
    assert all("hunter2" not in " ".join(n) for n in b.notes())


def test_a_browser_cannot_change_bounds_options_or_callbacks(tab):
    app, b, c, p = tab("robot", robot="ur5")
    refuse(b, p.field_density, None, "field points per side", updates={"max": 1000, "value": 12})
    assert p.field_density.max == 16 and p.field_density.value == 10
    refuse(b, p.menu_part.menu, None, "robot", updates={"options": ["/etc/passwd"]})
    assert "/etc/passwd" not in p.menu_part.menu.options
    refuse(b, p.show_field, None, "velocity field", updates={"update_cb": []})
    b.set_gui(p.show_field, False)  # its callback still runs
    wait_for(lambda: not p.field.root.visible)


def test_vector_number_checkbox_and_text_inputs_check_their_type(tab):
    app, b, c, p = tab("playground")
    for value in ([1.0, 2.0], [1.0, 2.0, 3.0, 4.0], ["a", 0, 0], [math.nan, 0, 0], "1,2,3", None):
        refuse(b, p.direction, value, p.direction.label)
    assert p.direction.value == (0.0, 0.0, 1.0)
    for value in (math.nan, math.inf, "0.2", None, [0.2]):
        refuse(b, p.pitch, value, p.pitch.label)
    assert p.pitch.value == pytest.approx(0.1)
    for value in (1, 0, "yes", None):
        refuse(b, p.infinite, value, p.infinite.label)
    assert p.infinite.value is False
    for value in ("yes", 5, None, False):
        refuse(b, p.play, value, p.play.label)
    assert not p.playing
    app2, b2, c2, lesson = tab("lesson", id="twists")
    answer = lesson.exercises[0].answer
    for value in ("1" * 100_000, 5, None, ["1"]):
        refuse(b2, answer, value, "answer")
    assert answer.value == ""


def test_a_refusal_goes_to_the_tab_that_sent_it_only(tab):
    app, b, c, p = tab("robot", robot="ur5")
    b2, c2 = open_tab(app.server, record=True)
    try:
        p2 = wait_for(lambda: app.page(c2))
        refuse(b, p.field_density, 99, "field points per side")
        assert refusals(b2) == [] and p2.field_density.value == 10
    finally:
        b2.close()


def test_a_flood_of_slow_callbacks_from_one_tab_leaves_the_pool_to_the_others(tab, monkeypatch):
    """One tab sends 60 changes to a control whose callback takes 0.3 s. Its page runs them one at a time
    without holding a pool thread per change (Serial), so another tab's control (a plain callback, run on
    viser's 32-thread pool) still answers within a second."""
    app, a, ca, pa = tab("playground")
    real = pa.update_layers
    monkeypatch.setattr(pa, "update_layers", lambda: (time.sleep(0.3), real()))
    b, cb = open_tab(app.server)
    try:
        pb = wait_for(lambda: app.page(cb))
        for i in range(60):
            a.set_gui(pa.show_axis, i % 2 == 0)
        time.sleep(0.5)  # the flood is being worked through
        t0 = time.monotonic()
        b.set_gui(pb.show_twist, False)
        wait_for(lambda: not pb.twist_view.visible, timeout=60)
        waited = time.monotonic() - t0
        assert waited < 1.0, f"the other tab's checkbox waited {waited:.1f} s for the pool"
    finally:
        b.close()
