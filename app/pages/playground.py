"""The twist playground: a screw axis, its twist, its helicoidal velocity field and the motion it generates."""

from __future__ import annotations

import math

import numpy as np

import screwcore as sc

from .. import viser_adapter
from ..page import Page, register_page
from ..primitives import ScrewAxisView, ScrewMotionView, TwistView, VelocityFieldView, formatting


@register_page
class TwistPlayground(Page):
    """V = twist_from_screw(q, ŝ, h, magnitude): the axis through q along ŝ with pitch h."""

    key = "playground"
    title = "Twist playground"
    menu = True
    order = 10
    description = "A screw axis with its pitch, the helicoidal velocity field around it, and a nut screwing along it."

    def __init__(
        self,
        client,
        app=None,
        *,
        direction=(0.0, 0.0, 1.0),
        point=(0.0, 0.0, 0.0),
        pitch: float = 0.1,
        infinite: bool = False,
        magnitude: float = 1.0,
        body_point=(0.3, 0.0, 0.0),
        extent: float = 1.5,
        density: int = 13,
        **params,
    ):
        super().__init__(client, app, **params)
        gui = self.gui
        with self.panel:
            with gui.add_folder("Screw"):
                self.direction = gui.add_vector3("axis ŝ (ω dir.)", tuple(direction), step=0.1)
                self.point = gui.add_vector3("point q on axis", tuple(point), step=0.1)
                self.pitch = gui.add_number("pitch h (m/rad)", float(pitch), step=0.01)
                self.infinite = gui.add_checkbox("h = ∞ (translation)", bool(infinite))
                self.magnitude = gui.add_number(
                    "magnitude", float(magnitude), step=0.1, hint="|ω| in rad/s, or |v| in m/s when h = ∞"
                )
                self.body_point = gui.add_vector3("body point P", tuple(body_point), step=0.1)
            self.readout = gui.add_markdown("")
            with gui.add_folder("Layers"):
                self.show_axis = gui.add_checkbox("axis", True)
                self.show_twist = gui.add_checkbox("twist arrows", True)
                self.show_field = gui.add_checkbox("velocity field", True)
                self.show_motion = gui.add_checkbox("screw motion", True)
                self.show_path = gui.add_checkbox("helix of P", True)
            with gui.add_folder("Field"):
                self.extent = gui.add_slider("extent (m)", 0.5, 4.0, 0.1, float(extent))
                self.density = gui.add_slider("points per side", 2, 20, 1, int(density))
            with gui.add_folder("Motion"):
                self.theta = gui.add_slider("θ", -2 * math.pi, 2 * math.pi, 0.01, 0.0)
                self.play = gui.add_button("Play", icon="player-play")

        self.axis_view = ScrewAxisView(self.scene, self.name("axis"), length=6.0, arrow_length=0.6)
        self.twist_view = TwistView(self.scene, self.name("twist"))
        self.field_view = VelocityFieldView(self.scene, self.name("field"), extent=extent, density=density)
        self.motion_view = ScrewMotionView(self.scene, self.name("motion"))
        self.V: np.ndarray | None = None

        for h in (self.direction, self.point, self.pitch, self.infinite, self.magnitude):
            self.on(h, lambda _: self.update_screw())
        self.on(self.body_point, lambda _: self.update_point())
        self.on(self.extent, lambda _: self.update_field())
        self.on(self.density, lambda _: self.update_field())
        self.on(self.theta, lambda _: self.motion_view.set_theta(self.theta.value))
        self.on(self.play, lambda _: self.toggle_play())
        for h in (self.show_axis, self.show_twist, self.show_field, self.show_motion, self.show_path):
            self.on(h, lambda _: self.update_layers())
        with self.lock:
            self.update_screw()
            self.update_layers()

    def camera(self):
        return (3.0, -3.4, 2.2), (0.0, 0.0, 0.0)

    # -- computing (raises ValueError on bad input, draws nothing) --------------------------------------
    def twist(self) -> np.ndarray:
        h = math.inf if self.infinite.value else float(self.pitch.value)
        return sc.twist_from_screw(self.point.value, self.direction.value, h, float(self.magnitude.value))

    # -- drawing ---------------------------------------------------------------------------------------
    def update_screw(self) -> None:
        V = self.twist()
        axis = sc.screw_axis(V)
        P = np.asarray(self.body_point.value, dtype=float)
        q = np.asarray(self.point.value, dtype=float)
        field = self.field_view.compute(V, extent=self.extent.value, density=int(self.density.value))
        self.motion_view.compute_shape(V, q, P)
        # nothing above drew; now draw (a bad input raised before any handle changed)
        self.V = V
        with viser_adapter.atomic(self.scene):
            self.axis_view.update(axis, anchor=q)
            self.twist_view.update(V, body_point=P)
            self.field_view.draw(field)
            self.motion_view.update(V, self.theta.value, q, P)
        self.show_readout()

    def update_point(self) -> None:
        if self.V is None:
            return self.update_screw()
        P = np.asarray(self.body_point.value, dtype=float)
        q = np.asarray(self.point.value, dtype=float)
        self.motion_view.compute_shape(self.V, q, P)
        self.twist_view.update(self.V, body_point=P)
        self.motion_view.update(self.V, self.theta.value, q, P)
        self.show_readout()

    def update_field(self) -> None:
        if self.V is None:
            return self.update_screw()
        self.field_view.update(self.V, extent=self.extent.value, density=int(self.density.value))
        self.show_readout()

    def update_layers(self) -> None:
        self.axis_view.visible = self.show_axis.value
        self.twist_view.visible = self.show_twist.value
        self.field_view.visible = self.show_field.value
        self.motion_view.motion_visible = self.show_motion.value
        self.motion_view.path_visible = self.show_path.value

    def show_readout(self) -> None:
        V = self.V
        axis = self.axis_view.axes
        P = np.asarray(self.body_point.value, dtype=float)
        vP = sc.point_velocity(V, P)
        lines = [
            f"**V = (ω, v)** = {formatting.vec(V[:3])} rad/s, {formatting.vec(V[3:])} m/s",
            f"**pitch h** = {formatting.pitch_text(float(axis.pitch))}",
            f"**axis**: through {formatting.vec(axis.point)} along {formatting.vec(axis.direction)}",
            f"**magnitude** = {formatting.num(float(axis.magnitude))}",
            f"**v_P** = v + ω × P = {formatting.vec(vP)} m/s",
            f"field: {self.field_view.count} arrows, fastest {formatting.num(self.field_view.max_speed)} m/s",
        ]
        self.readout.content = "  \n".join(lines)

    # -- play ------------------------------------------------------------------------------------------
    def toggle_play(self) -> None:
        if self.playing:
            self.stop_clock()
            self.play.label = "Play"
            return
        self.play.label = "Pause"
        self.start_clock(1 / 25, self.advance, on_idle=lambda: setattr(self.play, "label", "Play"))

    def advance(self) -> None:
        lo, hi = self.theta.min, self.theta.max
        t = self.theta.value + 0.04
        self.theta.value = lo if t > hi else t  # runs the θ callback (in this thread: it is inside the page)
