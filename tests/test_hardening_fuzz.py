"""A hostile tab drives every control of every page (every lesson too) with values from outside the control's
bounds, options and type, as raw websocket messages; meanwhile a second tab's joint slider must keep answering
within 1 s. Every out-of-range value is refused (the control keeps its value) and the server keeps serving.
Answer fields are also given long numbers and deep brackets, then checked (the answer parser's worst cases)."""

from __future__ import annotations

import math
import time

import numpy as np

import screwcore as sc
from screwlab.lessons import catalog
from screwlab.page import PAGES
from screwlab.server import App
from screwlab.testing import open_tab, wait_for
from tests.conftest import UR5_M, UR5_S
from tests.scene_util import world_pose

ANSWER = 1.0  # s: the second tab's slider must be redrawn within this after each hostile control

CONTROLS = (
    "GuiSliderMessage",
    "GuiNumberMessage",
    "GuiVector2Message",
    "GuiVector3Message",
    "GuiCheckboxMessage",
    "GuiDropdownMessage",
    "GuiTextMessage",
    "GuiButtonMessage",
    "GuiButtonGroupMessage",
    "GuiMultiSliderMessage",
    "GuiRgbMessage",
    "GuiRgbaMessage",
    "GuiUploadButtonMessage",
)
WRONG_TYPES = (None, "text", [1], {"a": 1}, math.nan, math.inf)


def hostile(msg: dict) -> list:
    """Values from outside a control's bounds, options and type, from its creation message."""
    kind, props = msg["type"], msg["props"]
    if kind in ("GuiSliderMessage", "GuiNumberMessage"):
        lo, hi = props.get("min"), props.get("max")
        span = (hi - lo) if lo is not None and hi is not None else 1.0
        out = [-math.inf, "1", True, [0]]
        if hi is not None:
            out += [hi + span, hi + 1e300 if hi < 1e300 else math.inf]
        if lo is not None:
            out += [lo - span, -1e300]
        return out + [math.nan, None]
    if kind in ("GuiVector2Message", "GuiVector3Message"):
        n = 2 if kind == "GuiVector2Message" else 3
        return [[0.0] * (n - 1), [0.0] * (n + 1), [math.nan] * n, ["a"] * n, "1,2,3", None, [[0.0] * n]]
    if kind == "GuiCheckboxMessage":
        return [1, 0, "true", None, [True]]
    if kind in ("GuiDropdownMessage", "GuiButtonGroupMessage"):
        return ["/etc/passwd", "../../assets/robots/ur5.yaml", "example:../../etc", "", 5, None, "x" * 100_000]
    if kind == "GuiTextMessage":
        return ["x" * 100_000, 5, None, ["a"]]
    if kind == "GuiButtonMessage":
        return ["yes", 5, None, False, [True]]
    if kind in ("GuiRgbMessage", "GuiRgbaMessage"):
        n = 3 if kind == "GuiRgbMessage" else 4
        return [[256] * n, [-1] * n, [0.5] * n, [0] * (n + 1), "red"]
    if kind == "GuiMultiSliderMessage":
        return [[props["max"] + 1], [props["min"] - 1, props["max"]], "1", None]
    return list(WRONG_TYPES)  # an upload button never takes a value from a GuiUpdateMessage


ANSWERS = ["9" * 999, "(" * 400 + ")" * 400, "[" * 999, "1e99999", "٣", "1" + " 1" * 499]


class Prober:
    """The second tab: a robot view whose first joint slider is moved and whose drawing is awaited."""

    def __init__(self, app):
        self.browser, self.client = open_tab(app.server)
        wait_for(lambda: app.page(self.client))
        self.page = app.open(self.client, "robot", robot="ur5")
        self.value, self.worst, self.count = 0.0, 0.0, 0

    def drawn(self, t1: float) -> bool:
        theta = np.array([t1, 0, 0, 0, 0, 0])
        ee = world_pose(self.client, self.page.chain.ee.frame.name)
        return np.allclose(ee[:3, 3], sc.fk_space(UR5_M, UR5_S, theta)[:3, 3], atol=1e-5)

    def probe(self, what: str) -> None:
        self.value = 0.5 if self.value != 0.5 else -0.5
        t0 = time.monotonic()
        self.browser.set_gui(self.page.joint_sliders[0], self.value)
        wait_for(lambda: self.drawn(self.value), timeout=30)
        dt = time.monotonic() - t0
        self.worst, self.count = max(self.worst, dt), self.count + 1
        assert dt < ANSWER, f"the second tab's slider took {dt:.2f} s to answer after {what}"


def pages_to_visit():
    """Every page a student's tab can open (the teacher's console pages are not: PAGES[key].shared)."""
    for key in sorted(PAGES):
        if not PAGES[key].shared:
            continue
        if key == "lesson":
            for cls in catalog.lessons():
                yield key, {"id": cls.id}
        elif key == "robot":
            yield key, {"robot": "ur5"}
        else:
            yield key, {}


def handle_of(client, uuid):
    return client.gui._gui_input_handle_from_uuid.get(uuid)


def test_every_control_of_every_page_refuses_hostile_values_while_another_tab_answers():
    app = App(port=0, start="home")
    prober = Prober(app)
    attacker, client = open_tab(app.server, record=True)
    visited, driven, refused, skipped = 0, 0, 0, []
    try:
        wait_for(lambda: app.page(client))
        for key, params in pages_to_visit():
            start = len(attacker.messages)
            try:
                page = app.open(client, key, **params)
            except Exception:  # a page that needs what this app has not (e.g. a class to join)
                skipped.append(key)
                continue
            page.stop_clock()  # an animation moves its time slider by itself: hold it still

            def seen(start=start):
                return [m for m in attacker.messages[start:] if m.get("type") in CONTROLS]

            wait_for(seen, timeout=30)  # the page's creation messages reach the stand-in browser
            time.sleep(0.2)
            created = seen()
            visited += 1
            for msg in created:
                handle = handle_of(client, msg["uuid"])
                if handle is None or app.page(client) is not page:
                    continue  # removed meanwhile (e.g. a rebuilt panel)
                label = msg["props"].get("label", "")
                before = handle.value
                for value in hostile(msg):
                    n = len(attacker.notes())
                    attacker.set_gui(msg["uuid"], value)
                    wait_for(lambda n=n: len(attacker.notes()) > n, timeout=10)
                    refused += 1
                after = handle.value
                assert after == before or (after != after and before != before), (
                    f"{key} {params}: {msg['type']} {label!r} changed from {before!r} to {after!r}"
                )
                attacker.send(
                    {"type": "GuiUpdateMessage", "uuid": msg["uuid"], "updates": {"disabled": False, "max": 1e9}}
                )
                driven += 1
                if msg["type"] == "GuiTextMessage" and label == "answer":
                    check = next(
                        m
                        for m in created
                        if m["type"] == "GuiButtonMessage"
                        and m["props"].get("label") == "Check"
                        and m["container_uuid"] == msg["container_uuid"]
                    )
                    for text in ANSWERS:
                        attacker.set_gui(msg["uuid"], text)
                        attacker.set_gui(check["uuid"], True)
                        prober.probe(f"checking {text[:12]!r}… on {key} {params}")
                prober.probe(f"{msg['type']} {label!r} on {key} {params}")
            assert app.page(client) is page, f"a refused value changed the page {key} {params}"
        assert {"home", "playground", "wrench", "robot", "lessons", "lesson"}.isdisjoint(skipped)
        assert visited >= 5 + len(catalog.lessons()) and driven > 100 and refused > 500
        assert not any("Traceback" in body for _, body in attacker.notes())
    finally:
        print(
            f"\n{visited} pages ({', '.join(skipped) or 'none'} skipped), {driven} controls, {refused} refused values;"
            f" slowest answer {prober.worst:.3f} s"
        )
        attacker.close()
        prober.browser.close()
        app.stop()
