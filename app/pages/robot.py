"""The robot page (`screwlab robot [NAME|PATH]`): one page for seeing and for checking a robot.

Its core: joint sliders, the joint screws S_i(θ) on the chain, the tool frame, manipulability, and the
end-effector twist V_s = J_s θ̇ drawn as its instantaneous screw axis with its helicoidal field. Its parts
(app/panels/robot_debug.py) add what the author of a robot file needs to check it: choosing or uploading a
robot, the POE end-effector over the file's own forward kinematics, the Jacobian's columns and the
dependent joint screws of a singular configuration, the screw lint, a screw editor and the link meshes.
Each part builds its controls and nodes once and takes its share of every redraw (compute, draw, readout).
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots.configuration import Configuration, configuration
from screwcore.robots.extent import bounds
from screwcore.robots.singularity import singularity_report_from_jacobian

from .. import viser_adapter
from ..markup import plain
from ..page import Page, register_page
from ..panels.robot_debug import (
    ChainPart,
    ComparePart,
    JacobianPart,
    LintPart,
    MeshesPart,
    ReferencePart,
    RobotMenuPart,
    ScrewEditorPart,
)
from ..panels.robot_view import JointTablePart, ViewPart
from ..primitives import ChainView, MovingScrewAxisView, VelocityFieldView, formatting
from ..primitives.chain import robot_size

DEFAULT_RANGE = {"revolute": math.pi, "prismatic": 1.0}  # slider half-range for an unlimited joint
AXIS_MARGIN = 0.3  # V_s's axis is drawn inside the robot's box grown by this fraction of robot_size


def slider_limits(robot: sc.Robot, i: int) -> tuple[float, float]:
    lo, hi = (float(x) for x in robot.limits[i])
    r = DEFAULT_RANGE.get(robot.joint_types[i], math.pi)
    lo, hi = (lo if math.isfinite(lo) else -r), (hi if math.isfinite(hi) else r)
    return min(lo, hi), max(lo, hi)  # inverted limits (a lint error) still give a usable slider


class RobotState:
    """One θ, θ̇: the robot there (screwcore's Configuration), the end-effector twist V_s = J_s θ̇ (None when
    zero), and what the parts computed (`parts[part] = ...`)."""

    def __init__(self, chain: Configuration, V_s: np.ndarray | None, field=None, box=None):
        self.chain = chain
        self.V_s = V_s
        self.field = field  # VelocityFieldView.compute(...) when the field is shown; it has V_s's axis
        self.axis = field.axis if field is not None else (sc.screw_axis(V_s) if V_s is not None else None)
        self.segment = None  # the part of V_s's axis inside the robot's box (a, b), for a finite pitch
        if self.axis is not None and box is not None and not math.isinf(float(self.axis.pitch)):
            lo, hi, shortest = box
            self.segment = geometry.clip_line(self.axis.point, self.axis.direction, lo, hi, min_length=shortest)
        self.parts: dict = {}
        self.report = None  # singularity_report of J_s at this θ


_SHARED: OrderedDict = OrderedDict()  # (the robot's screws, home, joints; θ; body) -> (configuration, report)
_SHARED_MAX = 64
_SHARED_LOCK = threading.Lock()


def shared_configuration(robot: sc.Robot, theta: np.ndarray, body: bool):
    """configuration(robot, θ) and its singularity report, computed once for every tab of this process that
    shows the same robot at the same θ (the students following a teacher all do); the arrays are read-only."""
    key = (
        robot.screws.tobytes(),
        robot.home.tobytes(),
        tuple(robot.joint_names),  # (the report names the joints)
        tuple(robot.joint_types),
        np.asarray(theta, float).tobytes(),
        bool(body),
    )
    with _SHARED_LOCK:
        hit = _SHARED.get(key)
        if hit is not None:
            _SHARED.move_to_end(key)
            return hit
    chain = configuration(robot, theta, body=body)
    report = singularity_report_from_jacobian(robot, chain.J_s, singular_values=chain.singular_values, rank=chain.rank)
    for a in vars(chain).values():
        if isinstance(a, np.ndarray):
            a.flags.writeable = False
    with _SHARED_LOCK:
        _SHARED[key] = (chain, report)
        while len(_SHARED) > _SHARED_MAX:
            _SHARED.popitem(last=False)
    return chain, report


@register_page
class RobotPage(Page):
    """Any Robot (n joints, revolute or prismatic), with the parts that check it."""

    key = "robot"
    title = "Robot view"
    menu = True
    order = 30
    description = (
        "A robot's joint screws drawn on it and checked: POE vs the file's own kinematics, Jacobian, "
        "singularities, screw lint; load shipped, example or uploaded robot files."
    )

    def __init__(
        self,
        client,
        app=None,
        *,
        robot: sc.Robot | str = "ur5",
        rates=None,
        theta=None,
        field_density: int = 10,
        original: sc.Robot | None = None,
        compare: sc.Robot | None = None,
        base: str | None = None,
        tip: str | None = None,
        **params,
    ):
        super().__init__(client, app, **params)
        if isinstance(robot, sc.Robot):
            self.robot = robot if base is None and tip is None else robot.rechain(base, tip)
        else:
            self.robot = sc.load_robot(robot, base_link=base, tip_link=tip)
        self.original = original  # the robot as loaded, when `robot` is an edited copy of it
        n = self.robot.dof
        self.size = robot_size(self.robot)
        home = self.robot.home_theta if self.robot.home_theta is not None else np.zeros(n)
        theta0 = home if theta is None else np.asarray(theta, dtype=float)
        rates0 = np.full(n, 0.5) if rates is None else np.asarray(rates, dtype=float)
        self.menu_part = RobotMenuPart(self)
        self.chain_part = ChainPart(self)
        self.lint_part = LintPart(self)  # first: the Jacobian part marks the joints with lint errors
        self.reference_part = ReferencePart(self)
        self.jacobian_part = JacobianPart(self)
        self.joint_table_part = JointTablePart(self)  # after the Jacobian part: it labels from its columns
        self.editor_part = ScrewEditorPart(self)
        self.meshes_part = MeshesPart(self)
        self.compare_part = ComparePart(self, compare)  # after the Jacobian part: it adds to its highlights
        self.view_part = ViewPart(self)
        self.parts = [
            self.menu_part,
            self.chain_part,
            self.joint_table_part,
            self.reference_part,
            self.jacobian_part,
            self.lint_part,
            self.editor_part,
            self.meshes_part,
            self.compare_part,
            self.view_part,
        ]
        self.put = viser_adapter.Assigner()
        self.build_gui(theta0, rates0, field_density)
        self.build_scene(field_density)
        self.connect()
        with self.lock:
            self.update_layers()
        if params.get("upload") and self.robot.warnings:
            self.notify(f"Loaded {params['upload']} with warnings", "  \n".join(self.robot.warnings[:4]), "yellow")

    def camera(self):
        """The whole robot (its link frames and meshes) from the standard three-quarter view (ViewPart)."""
        return self.view_part.camera()

    def follow_params(self) -> dict:
        """A student's tab opens the same robot by its menu name (a shipped or example robot), and its chain."""
        params = {"robot": self.menu_part.menu_key()}
        if self.robot.tree is not None:
            params.update(base=self.robot.base_link, tip=self.robot.tip_link)
        return params

    # -- building --------------------------------------------------------------------------------------
    def build_gui(self, theta0, rates0, field_density: int) -> None:
        gui, robot = self.gui, self.robot
        with self.panel:
            self.menu_part.build_gui()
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
            for part in self.parts[1:]:
                part.build_gui()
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
                self.show_field = gui.add_checkbox("velocity field of V_s", False)
                top = max(2.0, round(2 * self.size, 1))
                self.field_extent = gui.add_slider("field extent (m)", 0.05, top, 0.05, self.field_size())
                self.field_density = gui.add_slider("field points per side", 2, 16, 1, int(field_density))

    def field_size(self) -> float:
        """Half the largest side of the robot's box at home (its link frames and meshes), to 0.05 m."""
        lo, hi = bounds(self.robot)
        return float(max(0.05, round(0.55 * float(np.max(hi - lo)) / 0.05) * 0.05))

    def box(self, state_frames) -> tuple[np.ndarray, np.ndarray, float]:
        """(lo, hi, shortest): the box around the base and the link frames at θ grown by AXIS_MARGIN · size,
        inside which an infinite line is drawn, and the shortest length it is drawn with."""
        lo, hi = geometry.bounding_box(np.concatenate([np.zeros((1, 3)), state_frames[:, :3, 3]]))
        grow = AXIS_MARGIN * self.size
        return lo - grow, hi + grow, 0.5 * self.size

    def build_scene(self, field_density: int) -> None:
        self.chain = ChainView(self.scene, self.name("chain"), self.robot, labels="names")
        self.twist_axis = MovingScrewAxisView(
            self.scene, self.name("twist_axis"), name="V_s", length=3 * self.size, arrow_length=0.3 * self.size
        )
        self.field = VelocityFieldView(self.scene, self.name("field"), extent=self.field_size(), density=field_density)
        for part in self.parts:
            part.build_scene()

    def connect(self) -> None:
        for s in self.joint_sliders + self.rate_sliders:
            self.on(s, lambda _: self.update(), on_loop=True)
        self.on(self.zero, lambda _: self.go_home())
        self.on(self.screw_frame, lambda _: self.set_screw_frame())
        for c in (self.show_screws, self.show_ellipsoid, self.show_twist_axis, self.show_field):
            self.on(c, lambda _: self.update_layers())
        self.on(self.field_extent, lambda _: self.update(), on_loop=True)
        self.on(self.field_density, lambda _: self.update(), on_loop=True)
        for part in self.parts:
            part.connect()

    # -- state -----------------------------------------------------------------------------------------
    @property
    def theta(self) -> np.ndarray:
        return np.array([s.value for s in self.joint_sliders], dtype=float)

    @property
    def rates(self) -> np.ndarray:
        return np.array([s.value for s in self.rate_sliders], dtype=float)

    def compute(self) -> RobotState:
        """Everything from screwcore for the sliders' current values (draws nothing)."""
        chain, report = shared_configuration(self.robot, self.theta, self.chain.mode == "body")
        V = geometry.twist_from_rates(chain.J_s, self.rates)
        if not np.any(np.abs(V) > 1e-12):
            state = RobotState(chain, None)
        else:
            field = None
            box = self.box(chain.frames)
            if self.show_field.value:  # centred on V_s's axis where it passes nearest the robot's middle
                field = self.field.compute(
                    V, near=(box[0] + box[1]) / 2, extent=self.field_extent.value, density=int(self.field_density.value)
                )
            state = RobotState(chain, V, field, box)
        state.report = report
        for part in self.parts:
            state.parts[part] = part.compute(state)
        return state

    def update(self) -> None:
        state = self.compute()
        with viser_adapter.atomic(self.scene):
            self.draw(state)
        self.show_readout(state)

    def draw(self, state: RobotState) -> None:
        for part in self.parts:  # labels and highlights go on the chain before it is drawn
            part.draw(state)
        moving = state.V_s is not None
        shown = moving and self.show_twist_axis.value and state.segment is not None
        self.chain.draw(state.chain, taken=[state.segment[1]] if shown else ())  # V_s's label is at its end
        self.put(self.twist_axis.root, "visible", moving and self.show_twist_axis.value)
        self.put(self.field.root, "visible", moving and self.show_field.value)
        if moving and self.show_twist_axis.value:
            if state.segment is None:  # a pure translation: a free arrow at the tool
                self.twist_axis.update(state.axis, anchor=state.chain.T[:3, 3])
            else:  # the part of the axis inside the robot's box
                a, b = state.segment
                self.twist_axis.update(state.axis, anchor=(a + b) / 2, length=float(np.linalg.norm(b - a)))
        if moving and state.field is not None:
            self.field.draw(state.field)
        for part in self.parts:
            part.draw_after(state)

    def set_screw_frame(self) -> None:
        self.chain.set_mode(self.screw_frame.value)
        self.update()  # the labels' ω and q in the new frame

    def update_layers(self) -> None:
        self.chain.screws_visible = self.show_screws.value
        self.chain.ellipsoid_visible = self.show_ellipsoid.value
        self.update()  # the twist axis and the field: shown (and computed) only when switched on

    def go_home(self) -> None:
        for s in self.joint_sliders:
            lo, hi = s.min, s.max
            s.value = float(np.clip(0.0, lo, hi))

    def reopen(self, robot: sc.Robot, **params) -> None:
        """Open the robot page for `robot` in this tab; if that fails, this robot again (and say why)."""
        if self.app is None:
            raise RuntimeError("no app to open pages with")
        keep = {"theta": self.theta, "rates": self.rates, "original": self.original, "compare": self.compare_part.other}
        try:
            self.app.open(self.client, "robot", robot=robot, **params)
        except Exception as exc:
            self.app.open(self.client, "robot", robot=self.robot, **keep)
            errors = [str(f) for f in sc.robots.lint(robot) if f.severity == "error"]
            why = f" (screw lint: {errors[0]})" if errors else ""
            raise ValueError(f"cannot draw {robot.name}: {exc}{why}; {self.robot.name} is shown again") from exc

    def show_readout(self, state: RobotState) -> None:
        c = state.chain
        p = c.T[:3, 3]
        lines = [
            f"**{plain(self.robot.name)}**: {self.robot.dof} joints ({', '.join(sorted(set(self.robot.joint_types)))})",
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
            lines.append(f"⚠ {plain(w)}")
        self.put(self.readout, "content", "  \n".join(lines))
        for part in self.parts:
            part.readout(state)
