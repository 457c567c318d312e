"""The home screen: what screwlab is, at a glance.

"Continue" first (the extensions' Resume for this tab's learner, the most recent one), then every area
with one line on what it is for, then "Who is learning?". The scene is still: a screw axis with its
helicoidal field beside the UR5 with its joint screws; nothing animates, so an idle tab costs nothing.
"""

from __future__ import annotations

import functools
import logging

import numpy as np

import screwcore as sc

from ..extensions import RESUMES, Resume
from ..learners import markdown_text, printable
from ..page import PAGES, Page, register_page
from ..primitives import ChainView, ScrewAxisView, VelocityFieldView
from ..records import RecordsError

log = logging.getLogger("screwlab")

SCREW_POINT = (-0.9, 0.0, 0.0)  # the still scene's screw axis: vertical through this point, pitch 0.1 m/rad
SCREW_PITCH = 0.1
UR5_AT = (0.3, 0.0, 0.0)
UR5_THETA = (0.5, -1.0, 0.7, -1.2, -1.6, 0.0)


@functools.cache
def _ur5() -> sc.Robot:
    return sc.load_robot("ur5")


def resume_for(app, learner) -> Resume | None:
    """The most recent place any extension offers this learner (a first start, at = 0, comes last)."""
    best = None
    for fn in RESUMES:
        try:
            r = fn(app, learner)
        except Exception:  # one extension's fault must not take the home screen down
            log.exception("resume hook %r failed", fn)
            continue
        if r is not None and r.page in PAGES and (best is None or r.at > best.at):
            best = r
    return best


@register_page
class HomePage(Page):
    """The start screen: Continue, a button and a line for every page registered with menu=True, who is
    learning, and the still scene."""

    key = "home"
    title = "screwlab"

    def __init__(self, client, app=None, **params):
        super().__init__(client, app, **params)
        entries = sorted((c for c in PAGES.values() if c.menu), key=lambda c: (c.order, c.title))
        self.learner = app.learner(client) if app is not None else None
        self.resume = resume_for(app, self.learner) if app is not None else None
        gui = self.gui
        with self.panel:
            gui.add_markdown("**screw theory you can see and move**: twists V = (ω, v), wrenches F = (m, f).")
            self.continue_button = None
            if self.resume is not None:
                self.continue_button = self.on(
                    gui.add_button(self.resume.label, icon="player-play", color="blue"), lambda _: self.go_on()
                )
                gui.add_markdown(self.resume.detail)
            self.buttons = {}
            for cls in entries:
                b = gui.add_button(cls.title)
                self.on(b, lambda _, k=cls.key: self._go(k))
                self.buttons[cls.key] = b
                if cls.description:
                    gui.add_markdown(cls.description)
            self.build_who()
        self.build_scene()

    def camera(self):
        return (-0.05, -2.3, 1.15), (-0.15, 0.0, 0.35)

    # -- the still scene -------------------------------------------------------------------------------
    def build_scene(self) -> None:
        V = sc.twist_from_screw(SCREW_POINT, (0.0, 0.0, 1.0), SCREW_PITCH, 1.0)
        centre = np.add(SCREW_POINT, (0.0, 0.0, 0.4))
        self.scene.add_grid(self.name("grid"), width=4.0, height=3.0, cell_size=0.25, section_size=1.0)
        self.axis = ScrewAxisView(self.scene, self.name("axis"), length=1.6, arrow_length=0.3, name="twist V")
        self.axis.update(sc.screw_axis(V), anchor=centre)
        self.field = VelocityFieldView(self.scene, self.name("field"), extent=0.35, density=5)
        self.field.update(V, near=centre)
        self.chain = ChainView(self.scene, self.name("ur5"), _ur5())
        self.chain.root.position = UR5_AT
        self.chain.ellipsoid_visible = False
        self.chain.update(np.array(UR5_THETA))

    # -- Continue and the areas ------------------------------------------------------------------------
    def go_on(self) -> None:
        self.app.open(self.client, self.resume.page, **self.resume.params)

    def _go(self, key: str) -> None:
        if self.app is None:
            raise RuntimeError("no app to open pages with")
        self.app.open(self.client, key)

    # -- who is learning -------------------------------------------------------------------------------
    def build_who(self) -> None:
        gui, learner = self.gui, self.learner
        records = self.app.records if self.app is not None else None
        named = learner is not None and learner.name is not None
        title = f"Learning: {printable(learner.name)}" if named else "Who is learning?"  # (a label is text)
        with gui.add_folder(title, expand_by_default=not named):
            if learner is None or learner.name is None:
                now = "Learning now: **this browser** (no name yet). A name lets you continue in another browser"
                now += " and share this one; a PIN keeps classmates out of your records."
            else:
                now = f"Learning now: **{markdown_text(learner.name)}**" + (" (with a PIN)" if learner.has_pin else "")
            self.who_text = gui.add_markdown(now)
            self.name_field = gui.add_text("name", "", hint="your name, or the name you learned with before")
            self.pin_field = gui.add_text("PIN (optional)", "", hint="4 to 12 digits; asked for when the name has one")
            self.sign_in_button = self.on(gui.add_button("Learn as this name"), lambda _: self.sign_in())
            self.leave_button = None
            if named:
                self.leave_button = self.on(gui.add_button("Someone else is learning"), lambda _: self.leave())
            self.who_feedback = gui.add_markdown("")
            if records is not None:
                if records.path is None:
                    where = "Progress is kept only while screwlab runs (started with --no-records)."
                elif records.in_memory:
                    where = "Progress is kept in memory for now: the records file cannot be written."
                else:
                    where = "Progress is saved on this computer."
                self.where = gui.add_markdown(where)

    def sign_in(self) -> None:
        name, pin = self.name_field.value, self.pin_field.value
        self.pin_field.value = ""  # the field shows what is typed: do not leave a PIN on the screen
        try:
            learner, said = self.app.learners.sign_in(self.client, name, pin)
        except RecordsError as exc:
            self.who_feedback.content = f"✗ {markdown_text(str(exc))}"
            return
        self.client.add_notification(
            title=f"Learning as {printable(learner.name)}", body=said, color="green", auto_close_seconds=5.0
        )
        self.app.open(self.client, "home")  # Continue and the panel are this learner's now

    def leave(self) -> None:
        self.app.learners.leave(self.client)
        self.app.open(self.client, "home")
