"""The wrench playground: a force at a point plus a couple, the wrench's axis and pitch, and its power
against a twist."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc
from screwcore import geometry

from .. import viser_adapter
from ..page import Page, register_page
from ..primitives import ScrewAxisView, TwistView, WrenchView, formatting


@register_page
class WrenchPlayground(Page):
    """F = wrench_from_force(f, r, c) = (r × f + c, f)."""

    key = "wrench"
    title = "Wrench playground"
    menu = True
    order = 20
    description = "A force on its line of action plus a couple: the wrench's axis, its pitch, its power on a twist."

    def __init__(
        self,
        client,
        app=None,
        *,
        force=(0.0, 0.0, 1.0),
        point=(1.0, 0.0, 0.0),
        couple=(0.5, 0.0, 0.5),
        show_twist: bool = False,
        omega=(0.0, 0.0, 1.0),
        v=(0.0, 0.0, 0.0),
        **params,
    ):
        super().__init__(client, app, **params)
        gui = self.gui
        with self.panel:
            with gui.add_folder("Wrench"):
                self.force = gui.add_vector3("force f (N)", tuple(force), step=0.1)
                self.point = gui.add_vector3("point of application r", tuple(point), step=0.1)
                self.couple = gui.add_vector3("couple c (N·m)", tuple(couple), step=0.1)
            self.readout = gui.add_markdown("")
            with gui.add_folder("Twist (for the power V∘F)"):
                self.show_twist = gui.add_checkbox("show a twist", bool(show_twist))
                self.omega = gui.add_vector3("ω (rad/s)", tuple(omega), step=0.1)
                self.v = gui.add_vector3("v (m/s)", tuple(v), step=0.1)
        self.wrench_view = WrenchView(self.scene, self.name("wrench"))
        self.twist_axis = ScrewAxisView(self.scene, self.name("twist_axis"), name="V", length=6.0)
        self.twist_view = TwistView(self.scene, self.name("twist"))
        self.F: np.ndarray | None = None
        self.V: np.ndarray | None = None
        for h in (self.force, self.point, self.couple, self.show_twist, self.omega, self.v):
            self.on(h, lambda _: self.update())
        with self.lock:
            self.update()

    def camera(self):
        return (2.6, -3.0, 1.8), (0.5, 0.0, 0.4)

    def compute(self):
        F = sc.wrench_from_force(self.force.value, self.point.value, self.couple.value)
        self.wrench_view.compute(F, self.point.value, self.force.value, self.couple.value)
        V = None
        if self.show_twist.value:
            V = np.concatenate([np.asarray(self.omega.value, float), np.asarray(self.v.value, float)])
            sc.screw_axis(V)  # raises for the zero twist
        return F, V

    def update(self) -> None:
        F, V = self.compute()
        with viser_adapter.atomic(self.scene):
            self.wrench_view.update(F, self.point.value, self.force.value, self.couple.value)
            shown = V is not None
            self.twist_axis.visible = self.twist_view.visible = shown
            if shown:
                self.twist_axis.update(sc.screw_axis(V))
                self.twist_view.update(V)
        self.F, self.V = F, V
        self.show_readout()

    def show_readout(self) -> None:
        F, V = self.F, self.V
        axis = geometry.wrench_axis(F)
        lines = [
            f"**F = (m, f)** = {formatting.vec(F[:3])} N·m, {formatting.vec(F[3:])} N",
            f"**pitch** h = f·m / |f|² = {formatting.pitch_text(float(axis.pitch), 'm')}",
            f"**axis**: through {formatting.vec(axis.point)} along {formatting.vec(axis.direction)}",
        ]
        if math.isinf(float(axis.pitch)):
            about, size = formatting.vec(axis.direction), formatting.num(float(axis.magnitude))
            lines[-1] = f"**pure couple** about {about}, |m| = {size} N·m"
        if V is not None:
            lines.append(f"**power** V∘F = ω·m + v·f = {formatting.num(float(sc.reciprocal_product(V, F)))} W")
        self.readout.content = "  \n".join(lines)
