"""The robot debug view (`screwlab robot PATH`): the robot view plus what the author of a robot file needs
to check it — link meshes, joint screws labelled with ω, a point q and the pitch, the POE end-effector over
the file's own forward kinematics with the error, the Jacobian's columns, σ_min and the condition number,
the dependent joint screws of a singular configuration and why, the screw lint, a screw editor, and
loading another robot (shipped, example-robot-data, or an uploaded file).

It replaces RobotView under the page key "robot" (registered after it)."""

from __future__ import annotations

import contextlib
import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots import RobotFileError, example_robots, lint, pose_error
from screwcore.robots.configuration import axis_points
from screwcore.robots.singularity import singularity_report_from_jacobian

from ..page import register_page
from ..panels import robot_readouts as text
from ..primitives.reference_frame import ReferenceFrameView
from ..primitives.robot_meshes import RobotMeshesView
from ..robot_upload import load_upload
from .robot import RobotView

DEPENDENT = (250, 200, 0)  # joint screws of a minimal dependent set at a singular configuration
LINT_ERROR = (230, 30, 30)  # joints with a lint error
MAX_SCREW = 1e6  # largest |entry| of an edited screw


@dataclass
class DebugState:
    """What the debug panels show for one θ (computed by screwcore, drawn by the page)."""

    J: np.ndarray  # (6, n) the drawn columns: J_s, or J_b in "body" mode
    omega: np.ndarray  # (n, 3) ω of each drawn column
    q: np.ndarray  # (n, 3) the labelled point on each drawn axis (in end-effector coordinates for J_b)
    report: object  # singularity_report(robot, θ), from the J_s already computed
    T_ref: np.ndarray | None = None  # robot.reference_fk(θ)
    dp: float | None = None  # position error (m) of the POE end-effector against T_ref
    dr: float | None = None  # orientation error (rad)
    reference_problem: str = ""


def example_names() -> list[str]:
    """["example:NAME", ...] when example-robot-data is installed, else []."""
    try:
        return [f"example:{k}" for k in example_robots()]
    except RobotFileError:
        return []


@register_page
class RobotDebugView(RobotView):
    key = "robot"
    title = "Robot view"
    menu = True
    order = 30
    description = (
        "A robot's joint screws drawn on it and checked: POE vs the file's own kinematics, Jacobian, "
        "singularities, screw lint; load shipped, example or uploaded robot files."
    )

    def __init__(self, client, app=None, *, robot="ur5", original: sc.Robot | None = None, **params):
        self.original = original  # the robot as loaded, when `robot` is an edited copy of it
        super().__init__(client, app, robot=robot, **params)
        if params.get("upload") and self.robot.warnings:
            self.notify(f"Loaded {params['upload']} with warnings", "  \n".join(self.robot.warnings[:4]), "yellow")

    # -- building --------------------------------------------------------------------------------------
    def build_gui(self, theta0, rates0, field_density: int) -> None:
        super().build_gui(theta0, rates0, field_density)
        gui, robot = self.gui, self.robot
        self.findings = lint(robot)
        self.error_joints = sorted(
            {robot.joint_names.index(f.joint) for f in self.findings if f.severity == "error" and f.joint}
        )
        self.robot_menu.options = self.menu_options()
        self.robot_menu.value = self.menu_key()
        with self.panel:
            self.upload = gui.add_upload_button(
                "Load a robot file…",
                icon="upload",
                hint="a screw list or DH table (.yaml, .yml, .json) or a URDF; a URDF's meshes cannot be "
                "uploaded with it, so its links are drawn as simple shapes",
                order=self.robot_menu.order + 0.01,
            )
            after_joints = self.zero.order  # the last control in the Joints folder: these folders come next
            with gui.add_folder("POE vs the file's kinematics", order=after_joints + 0.1):
                self.reference_readout = gui.add_markdown("")
            with gui.add_folder("Jacobian and singularity", order=after_joints + 0.2):
                self.jacobian_readout = gui.add_markdown("")  # the singularity verdict, then J's columns
            lint_open = bool(self.findings or robot.warnings)
            with gui.add_folder("Screw lint", expand_by_default=lint_open, order=after_joints + 0.3):
                self.lint_readout = gui.add_markdown(text.lint_text(self.findings, robot.warnings))
            with gui.add_folder("Edit a joint screw", expand_by_default=False):
                gui.add_markdown("Change one home screw S_i = (ω, v); the POE frame is then compared with the file.")
                self.edit_joint = gui.add_dropdown("joint", self.joint_labels())
                S = robot.screws[0] if robot.dof else np.zeros(6)
                self.edit_omega = gui.add_vector3("ω", tuple(float(x) for x in S[:3]), step=0.001)
                self.edit_v = gui.add_vector3("v", tuple(float(x) for x in S[3:]), step=0.001)
                self.edit_apply = gui.add_button("Apply to this joint")
                self.edit_revert = gui.add_button("Back to the file's screws", disabled=self.original is None)
            if robot.meshes:
                with gui.add_folder("Meshes"):
                    self.show_meshes = gui.add_checkbox("link meshes", True)
                    self.show_sticks = gui.add_checkbox("stick-figure links", False)
            else:
                self.show_meshes = self.show_sticks = None

    def build_scene(self, field_density: int) -> None:
        super().build_scene(field_density)
        robot = self.robot
        self.axis_points = axis_points(robot)  # joint axis points in link-frame coordinates: q of the labels
        self.meshes = (
            RobotMeshesView(self.scene, self.name("meshes"), robot, self.chain.bodies) if robot.meshes else None
        )
        if self.meshes is not None:
            self.chain.links.visible = False
        label = f"reference end-effector ({robot.reference or 'the file'})"
        self.reference_view = (
            ReferenceFrameView(self.scene, self.name("reference"), label, axes_length=0.3 * self.size)
            if robot.reference_fk is not None
            else None
        )

    def connect(self) -> None:
        super().connect()
        self.upload.on_upload(self.guard(lambda _: self.load_uploaded(), title="Could not load the uploaded file"))
        self.on(self.edit_joint, lambda _: self.show_edited_joint())
        self.on(self.edit_apply, lambda _: self.apply_edit())
        self.on(self.edit_revert, lambda _: self.revert_edit())
        if self.meshes is not None:
            self.on(self.show_meshes, lambda _: setattr(self.meshes, "visible", self.show_meshes.value))
            self.on(self.show_sticks, lambda _: setattr(self.chain.links, "visible", self.show_sticks.value))

    # -- the robot menu ----------------------------------------------------------------------------------
    def example_key(self) -> str | None:
        if not self.robot.path:
            return None
        mine = Path(self.robot.path).resolve()
        try:
            return next((f"example:{k}" for k, p in example_robots().items() if Path(p).resolve() == mine), None)
        except RobotFileError:
            return None

    def menu_key(self) -> str:
        """This robot's entry in the menu: its shipped or example name, else its own name (edited, uploaded)."""
        key = None if self.original is not None else (self.shipped_key() or self.example_key())
        return key or self.robot.name

    def menu_options(self) -> list[str]:
        options = list(sc.shipped_robots()) + example_names()
        return options if self.menu_key() in options else [*options, self.menu_key()]

    def switch_robot(self) -> None:
        key = self.robot_menu.value
        if key == self.menu_key() or self.app is None:
            return
        try:
            with self.loading(key):
                robot = sc.load_robot(key)
        except Exception:
            self.robot_menu.value = self.menu_key()  # the menu shows the robot still on screen
            raise
        self.reopen(robot)

    @contextlib.contextmanager
    def loading(self, what: str):
        """A 'Loading …' notification in this tab while the block runs (meshes can take seconds)."""
        note = self.client.add_notification(
            title=f"Loading {what}…", body="reading the file and its meshes", loading=True, with_close_button=False
        )
        try:
            yield
        finally:
            if note is not None:
                note.remove()

    def load_uploaded(self) -> None:
        f = self.upload.value
        if not f.name:
            return
        try:
            with self.loading(Path(f.name).name):
                robot = load_upload(f.name, f.content)
        except RobotFileError as exc:
            self.notify(f"Could not load {Path(f.name).name}", str(exc))
            return
        self.reopen(robot, upload=Path(f.name).name)

    def reopen(self, robot: sc.Robot, **params) -> None:
        """Open the robot view for `robot` in this tab; if that fails, this robot again (and say why)."""
        if self.app is None:
            raise RuntimeError("no app to open pages with")
        keep = {"theta": self.theta, "rates": self.rates, "original": self.original}  # read before closing
        try:
            self.app.open(self.client, "robot", robot=robot, **params)
        except Exception as exc:
            self.app.open(self.client, "robot", robot=self.robot, **keep)
            errors = [str(f) for f in lint(robot) if f.severity == "error"]
            why = f" (screw lint: {errors[0]})" if errors else ""
            raise ValueError(f"cannot draw {robot.name}: {exc}{why}; {self.robot.name} is shown again") from exc

    # -- editing a screw ---------------------------------------------------------------------------------
    def joint_labels(self) -> list[str]:
        return [f"{i + 1}: {n}" for i, n in enumerate(self.robot.joint_names)] or ["(no joints)"]

    def edited_index(self) -> int:
        labels = self.joint_labels()
        return labels.index(self.edit_joint.value) if self.edit_joint.value in labels else 0

    def show_edited_joint(self) -> None:
        S = self.robot.screws[self.edited_index()]
        self.edit_omega.value = tuple(float(x) for x in S[:3])
        self.edit_v.value = tuple(float(x) for x in S[3:])

    def apply_edit(self) -> None:
        if self.robot.dof == 0:
            return
        S = np.array([*self.edit_omega.value, *self.edit_v.value], dtype=float)
        if not np.all(np.isfinite(S)) or np.abs(S).max() > MAX_SCREW:
            raise ValueError(f"screw: ω and v must be finite numbers up to {MAX_SCREW:g}, got {S.tolist()}")
        if np.abs(S).max() < 1e-12:
            raise ValueError("screw: (ω, v) = 0 moves nothing; a joint needs ω ≠ 0 (revolute) or v ≠ 0 (prismatic)")
        original = self.original or self.robot
        screws = self.robot.screws.copy()
        screws[self.edited_index()] = S
        if original.reference_fk is not None:
            ref_fk, ref = original.reference_fk, original.reference
        else:
            ref_fk, ref = original.fk, "the file's screws"
        edited = dataclasses.replace(
            self.robot,
            name=f"{original.name} (edited)",
            screws=screws,
            reference_fk=ref_fk,
            reference=ref,
            warnings=list(original.warnings),
        )
        joint = self.edit_joint.value
        self.reopen(edited, original=original, theta=self.theta, rates=self.rates)
        page = self.app.page(self.client)
        if page is not None and page is not self:
            page.edit_joint.value = joint  # the editor stays on the joint just edited

    def revert_edit(self) -> None:
        if self.original is not None:
            self.reopen(self.original, theta=self.theta, rates=self.rates)

    def set_screw_frame(self) -> None:
        super().set_screw_frame()
        self.update()  # the labels' ω and q in the new frame

    # -- computing and drawing -------------------------------------------------------------------------
    def compute(self):
        state = super().compute()
        state.debug = self.compute_debug(state.chain)
        return state

    def compute_debug(self, c) -> DebugState:
        body = self.chain.mode == "body" and c.J_b is not None
        J = c.J_b if body else c.J_s
        n = self.robot.dof
        q = np.einsum("nij,nj->ni", c.frames[:n, :3, :3], self.axis_points) + c.frames[:n, :3, 3]
        if body:
            q = geometry.to_frame(c.T, q)
        state = DebugState(
            J=J,
            omega=J[:3].T.copy(),
            q=q,
            report=singularity_report_from_jacobian(self.robot, c.J_s, singular_values=c.singular_values),
        )
        if self.robot.reference_fk is not None:
            try:
                state.T_ref = np.asarray(self.robot.reference_fk(c.theta), dtype=float).reshape(4, 4)
                dp, dr = pose_error(self.robot.fk(c.theta), state.T_ref)  # = reference_error, one reference call
                state.dp, state.dr = float(dp), float(dr)
            except Exception as exc:  # a reference that cannot be evaluated is reported, not fatal
                state.reference_problem = f"the reference kinematics failed: {type(exc).__name__}: {exc}"
        return state

    def draw(self, state) -> None:
        d: DebugState = state.debug
        body = self.chain.mode == "body"
        dependent = set(d.report.dependent)
        labels = []
        for i, name in enumerate(self.robot.joint_names):
            mark = " ⚠ lint error" if i in self.error_joints else (" ⚠ dependent" if i in dependent else "")
            labels.append(text.screw_label(f"{name} (body)" if body else name, d.omega[i], d.q[i], mark))
        self.chain.set_labels(labels)
        self.chain.set_highlight({i: DEPENDENT for i in dependent} | {i: LINT_ERROR for i in self.error_joints})
        super().draw(state)  # the link meshes hang below the chain's bodies: they follow by themselves
        if self.reference_view is not None:
            self.put(self.reference_view.root, "visible", d.T_ref is not None)
            if d.T_ref is not None:
                self.reference_view.update(state.chain.T, d.T_ref)

    def show_readout(self, state) -> None:
        super().show_readout(state)
        d: DebugState = state.debug
        c = state.chain
        body = self.chain.mode == "body"
        verdict = text.singularity_text(d.report, c.sigma_min, c.condition)
        table = text.jacobian_table(self.robot.joint_names, d.J, d.report.dependent, body=body)
        self.put(self.jacobian_readout, "content", f"{verdict}\n\n{table}")
        if self.robot.reference_fk is None:
            note = (
                f"**{self.robot.name}** is a screw list: it has no forward kinematics of its own to compare "
                "the POE end-effector with (its screws are its definition). Edit a joint screw below to "
                "compare the edited robot with the file."
            )
        else:
            note = d.reference_problem
        self.put(self.reference_readout, "content", text.reference_text(self.robot.reference, d.dp, d.dr, note))
