"""The robot view: joint sliders, the joint screws S_i(θ), the tool frame, manipulability, and the
end-effector twist V_s = J_s θ̇ drawn as its instantaneous screw axis with its helicoidal field."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import screwcore as sc
from screwcore import geometry

from .. import viser_adapter
from ..page import Page, register_page
from ..primitives import ChainState, ChainView, MovingScrewAxisView, VelocityFieldView, formatting
from ..primitives.chain import chain_state, robot_size

DEFAULT_RANGE = {"revolute": math.pi, "prismatic": 1.0}  # slider half-range for an unlimited joint


def slider_limits(robot: sc.Robot, i: int) -> tuple[float, float]:
    lo, hi = (float(x) for x in robot.limits[i])
    r = DEFAULT_RANGE.get(robot.joint_types[i], math.pi)
    lo, hi = (lo if math.isfinite(lo) else -r), (hi if math.isfinite(hi) else r)
    return min(lo, hi), max(lo, hi)  # inverted limits (a lint error) still give a usable slider


class RobotState:
    """One θ, θ̇: the chain (ChainState) and the end-effector twist V_s = J_s θ̇ (None when zero)."""

    def __init__(self, chain: ChainState, V_s: np.ndarray | None, field=None):
        self.chain = chain
        self.V_s = V_s
        self.field = field  # VelocityFieldView.compute(...) when the field is shown; it has V_s's axis
        self.axis = field.axis if field is not None else (sc.screw_axis(V_s) if V_s is not None else None)


@register_page
class RobotView(Page):
    """Any Robot (n joints, revolute or prismatic). Extension points for later issues (meshes, lint panel,
    URDF overlays): build_gui / build_scene / compute / draw / show_readout, each a plain method."""

    key = "robot"
    title = "Robot view"
    menu = True
    order = 30
    description = "A product-of-exponentials robot: joint screws, Jacobian, manipulability, end-effector twist."

    def __init__(
        self,
        client,
        app=None,
        *,
        robot: sc.Robot | str = "ur5",
        rates=None,
        theta=None,
        field_density: int = 10,
        **params,
    ):
        super().__init__(client, app, **params)
        self.robot = robot if isinstance(robot, sc.Robot) else sc.load_robot(robot)
        n = self.robot.dof
        self.size = robot_size(self.robot)
        theta0 = np.zeros(n) if theta is None else np.asarray(theta, dtype=float)
        rates0 = np.full(n, 0.5) if rates is None else np.asarray(rates, dtype=float)
        self.build_gui(theta0, rates0, field_density)
        self.build_scene(field_density)
        self.put = viser_adapter.Assigner()
        self.connect()
        with self.lock:
            self.update_layers()

    def camera(self):
        centre = self.robot.link_frames[:, :3, 3].mean(axis=0)
        eye = centre + self.size * np.array([1.2, -1.9, 1.1])
        return tuple(eye), tuple(centre)

    # -- building --------------------------------------------------------------------------------------
    def build_gui(self, theta0, rates0, field_density: int) -> None:
        gui, robot = self.gui, self.robot
        with self.panel:
            self.robot_menu = gui.add_dropdown(
                "robot",
                list(sc.shipped_robots()) + ([] if self.shipped_key() else [robot.name]),
                initial_value=self.shipped_key() or robot.name,
            )
            self.readout = gui.add_markdown("")
            with gui.add_folder("Joints"):
                self.joint_sliders = []
                for i, name in enumerate(robot.joint_names):
                    lo, hi = slider_limits(robot, i)
                    step = 0.001 if robot.joint_types[i] == "prismatic" else 0.01
                    self.joint_sliders.append(
                        gui.add_slider(
                            name,
                            lo,
                            hi,
                            step,
                            float(np.clip(theta0[i], lo, hi)),
                            hint=f"{robot.joint_types[i]} joint, limits [{lo:.3g}, {hi:.3g}]",
                        )
                    )
                self.zero = gui.add_button("θ = 0 (home)")
            with gui.add_folder("Joint rates θ̇", expand_by_default=False):
                self.rate_sliders = [
                    gui.add_slider(
                        f"θ̇ {name}", -2.0, 2.0, 0.01, float(rates0[i]), hint="rad/s (m/s for a prismatic joint)"
                    )
                    for i, name in enumerate(robot.joint_names)
                ]
            with gui.add_folder("Show"):
                self.screw_frame = gui.add_dropdown("joint screws in", ("space", "body"), initial_value="space")
                self.show_screws = gui.add_checkbox("joint screws", True)
                self.show_ellipsoid = gui.add_checkbox("velocity ellipsoid", True)
                self.show_twist_axis = gui.add_checkbox("end-effector twist axis", True)
                self.show_field = gui.add_checkbox("velocity field of V_s", True)
                top = max(2.0, round(2 * self.size, 1))
                self.field_extent = gui.add_slider("field extent (m)", 0.1, top, 0.05, round(0.6 * self.size, 2))
                self.field_density = gui.add_slider("field points per side", 2, 16, 1, int(field_density))

    def shipped_key(self) -> str | None:
        """The shipped_robots() name of this robot's file, if it is one of them."""
        if not self.robot.path:
            return None
        mine = Path(self.robot.path).resolve()
        return next((k for k, p in sc.shipped_robots().items() if Path(p).resolve() == mine), None)

    def build_scene(self, field_density: int) -> None:
        self.chain = ChainView(self.scene, self.name("chain"), self.robot)
        self.twist_axis = MovingScrewAxisView(
            self.scene, self.name("twist_axis"), name="V_s", length=3 * self.size, arrow_length=0.3 * self.size
        )
        self.field = VelocityFieldView(
            self.scene, self.name("field"), extent=round(0.6 * self.size, 2), density=field_density
        )

    def connect(self) -> None:
        for s in self.joint_sliders + self.rate_sliders:
            self.on(s, lambda _: self.update(), on_loop=True)
        self.on(self.zero, lambda _: self.go_home())
        self.on(self.screw_frame, lambda _: self.set_screw_frame())
        for c in (self.show_screws, self.show_ellipsoid, self.show_twist_axis, self.show_field):
            self.on(c, lambda _: self.update_layers())
        self.on(self.field_extent, lambda _: self.update(), on_loop=True)
        self.on(self.field_density, lambda _: self.update(), on_loop=True)
        self.on(self.robot_menu, lambda _: self.switch_robot())

    # -- state -----------------------------------------------------------------------------------------
    @property
    def theta(self) -> np.ndarray:
        return np.array([s.value for s in self.joint_sliders], dtype=float)

    @property
    def rates(self) -> np.ndarray:
        return np.array([s.value for s in self.rate_sliders], dtype=float)

    def compute(self) -> RobotState:
        """Everything from screwcore for the sliders' current values (draws nothing)."""
        chain = chain_state(self.robot, self.theta, body=self.chain.mode == "body")
        V = geometry.twist_from_rates(chain.J_s, self.rates)
        if not np.any(np.abs(V) > 1e-12):
            return RobotState(chain, None)
        field = None
        if self.show_field.value:
            field = self.field.compute(
                V, near=chain.T[:3, 3], extent=self.field_extent.value, density=int(self.field_density.value)
            )
        return RobotState(chain, V, field)

    def update(self) -> None:
        state = self.compute()
        with viser_adapter.atomic(self.scene):
            self.draw(state)
        self.show_readout(state)

    def draw(self, state: RobotState) -> None:
        self.chain.draw(state.chain)
        moving = state.V_s is not None
        self.put(self.twist_axis.root, "visible", moving and self.show_twist_axis.value)
        self.put(self.field.root, "visible", moving and self.show_field.value)
        if moving and self.show_twist_axis.value:
            self.twist_axis.update(state.axis, anchor=state.chain.T[:3, 3])
        if moving and state.field is not None:
            self.field.draw(state.field)

    def set_screw_frame(self) -> None:
        self.chain.set_mode(self.screw_frame.value)

    def update_layers(self) -> None:
        self.chain.screws_visible = self.show_screws.value
        self.chain.ellipsoid_visible = self.show_ellipsoid.value
        self.update()  # the twist axis and the field: shown (and computed) only when switched on

    def go_home(self) -> None:
        for s in self.joint_sliders:
            lo, hi = s.min, s.max
            s.value = float(np.clip(0.0, lo, hi))

    def switch_robot(self) -> None:
        key = self.robot_menu.value
        if key == (self.shipped_key() or self.robot.name) or self.app is None:
            return
        robot = sc.load_robot(key)
        self.app.open(self.client, "robot", robot=robot)

    def show_readout(self, state: RobotState) -> None:
        c = state.chain
        p = c.T[:3, 3]
        lines = [
            f"**{self.robot.name}**: {self.robot.dof} joints ({', '.join(sorted(set(self.robot.joint_types)))})",
            f"**tool position** = {formatting.vec(p)} m",
            f"**σ_min(J_s)** = {formatting.num(c.sigma_min)} · **condition** = {formatting.num(c.condition)}"
            + (" · **singular**: the joint screws are dependent" if c.singular else ""),
        ]
        if state.V_s is None:
            lines.append("**V_s = J_s θ̇** = 0 (all joint rates are zero)")
        else:
            w, v = formatting.vec(state.V_s[:3]), formatting.vec(state.V_s[3:])
            lines.append(f"**V_s = J_s θ̇** = {w} rad/s, {v} m/s")
            lines.append(f"its pitch h = {formatting.pitch_text(float(state.axis.pitch))}")
        for w in self.robot.warnings[:3]:
            lines.append(f"⚠ {w}")
        self.put(self.readout, "content", "  \n".join(lines))
