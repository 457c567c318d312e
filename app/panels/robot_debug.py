"""The robot page's parts for checking a robot file: each builds its own controls and scene nodes and takes
its share of every redraw. A part's hooks, all optional: build_gui() (inside the page's panel), build_scene(),
connect(), compute(state) -> its data for this θ (kept in state.parts[part]), draw(state) before the chain is
drawn (labels, highlights), draw_after(state), readout(state). Numbers come from screwcore; the text from
robot_readouts.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots import RobotFileError, example_robots, lint, pose_error
from screwcore.robots.compare import compare_robots
from screwcore.robots.configuration import axis_points, configuration

from ..markup import plain
from ..primitives import FrameView, ScrewAxesView, palette
from ..primitives.reference_frame import ReferenceFrameView
from ..primitives.robot_meshes import RobotMeshesView
from ..robot_upload import UPLOADS, upload_name
from . import robot_readouts as text

log = logging.getLogger("screwlab")

MAX_SCREW = 1e6  # largest |entry| of an edited screw


def example_names() -> list[str]:
    """["example:NAME", ...] when example-robot-data is installed, else []."""
    try:
        return [f"example:{k}" for k in example_robots()]
    except RobotFileError:
        return []


class Part:
    """A part of the robot page (see the module docstring); the default hooks do nothing."""

    def __init__(self, page):
        self.page = page

    @property
    def gui(self):
        return self.page.gui

    @property
    def robot(self) -> sc.Robot:
        return self.page.robot

    def build_gui(self) -> None: ...

    def build_scene(self) -> None: ...

    def connect(self) -> None: ...

    def compute(self, state):
        return None

    def draw(self, state) -> None: ...

    def draw_after(self, state) -> None: ...

    def readout(self, state) -> None: ...


class RobotMenuPart(Part):
    """Which robot: the shipped ones, example-robot-data's, or a file uploaded from the browser."""

    def build_gui(self) -> None:
        options = list(sc.shipped_robots()) + example_names()
        key = self.menu_key()
        self.menu = self.gui.add_dropdown("robot", options if key in options else [*options, key], initial_value=key)
        self.upload = self.gui.add_upload_button(
            "Load a robot file…",
            icon="upload",
            hint="a screw list or DH table (.yaml, .yml, .json) or a URDF; a URDF's meshes cannot be "
            "uploaded with it, so its links are drawn as simple shapes",
        )

    def connect(self) -> None:
        self.page.on(self.menu, lambda _: self.switch_robot())
        self.upload.on_upload(self.page.guard(lambda _: self.load_uploaded(), title="Could not load the uploaded file"))

    def _key_in(self, names: dict, prefix: str = "") -> str | None:
        if not self.robot.path:
            return None
        mine = Path(self.robot.path).resolve()
        return next((f"{prefix}{k}" for k, p in names.items() if Path(p).resolve() == mine), None)

    def shipped_key(self) -> str | None:
        """The shipped_robots() name of this robot's file, if it is one of them."""
        return self._key_in(sc.shipped_robots())

    def example_key(self) -> str | None:
        try:
            return self._key_in(example_robots(), "example:")
        except RobotFileError:
            return None

    def menu_key(self) -> str:
        """This robot's entry in the menu: its shipped or example name, else its own name (edited, uploaded).
        Found once per page (it looks through the shipped and example files)."""
        cached = getattr(self, "_menu_key", None)
        if cached is None or cached[0] is not self.robot:
            key = None if self.page.original is not None else (self.shipped_key() or self.example_key())
            cached = self._menu_key = (self.robot, key or self.robot.name)
        return cached[1]

    def switch_robot(self) -> None:
        key = self.menu.value
        if key == self.menu_key() or self.page.app is None:
            return
        if key not in self.menu.options:  # (the server refuses such a value before it gets here)
            raise ValueError("robot: not one of the menu's robots")
        try:
            with self.loading(key):
                robot = sc.load_robot(key)
        except Exception:
            self.menu.value = self.menu_key()  # the menu shows the robot still on screen
            raise
        self.page.reopen(robot)

    @contextlib.contextmanager
    def loading(self, what: str):
        """A 'Loading …' notification in this tab while the block runs (meshes can take seconds)."""
        note = self.page.client.add_notification(
            title=f"Loading {what}…", body="reading the file and its meshes", loading=True, with_close_button=False
        )
        try:
            yield
        finally:
            if note is not None:
                note.remove()

    def load_uploaded(self) -> None:
        load_in_background(self.page, self.upload, lambda robot, name: self.page.reopen(robot, upload=name))


def load_in_background(page, upload, loaded) -> None:
    """Start loading the file just sent to the upload button `upload` and return at once: robot_upload.UPLOADS
    loads it in a child process, on threads of its own (never viser's pool); loaded(robot, name) then runs
    inside the page. One upload per tab at a time; a refusal or a load error is a notification."""
    f = upload.value
    if not f.name:
        return
    name = upload_name(f.name)
    if getattr(page, "_upload", None) is not None and not page._upload.done():
        page.notify(f"Could not load {name}", "this tab is still loading the previous file")
        return
    try:
        future = UPLOADS.submit(f.name, f.content)
    except RobotFileError as exc:
        page.notify(f"Could not load {name}", str(exc))
        return
    note = page.client.add_notification(
        title=f"Loading {name}…", body="reading the file", loading=True, with_close_button=False
    )
    page._upload = future

    def done(fut) -> None:
        try:
            robot = fut.result()
        except RobotFileError as exc:
            page.notify(f"Could not load {name}", str(exc))
            return
        loaded(robot, name)

    inside = page.guard(done, title=f"Could not load {name}")

    def finished(fut) -> None:
        try:
            note.remove()
        except Exception:  # the tab has gone
            log.debug("could not remove the loading note", exc_info=True)
        inside(fut)

    future.add_done_callback(finished)


@dataclass
class ReferenceState:
    T_ref: np.ndarray | None = None  # robot.reference_fk(θ)
    dp: float | None = None  # position error (m) of the POE end-effector against T_ref
    dr: float | None = None  # orientation error (rad)
    problem: str = ""


class ReferencePart(Part):
    """The POE end-effector over the file's own forward kinematics (URDF, DH), with the error."""

    def build_gui(self) -> None:
        with self.gui.add_folder("POE vs the file's kinematics"):
            self.text = self.gui.add_markdown("")

    def build_scene(self) -> None:
        robot = self.robot
        label = f"reference end-effector ({robot.reference or 'the file'})"
        self.view = (
            ReferenceFrameView(self.page.scene, self.page.name("reference"), label, axes_length=0.3 * self.page.size)
            if robot.reference_fk is not None
            else None
        )

    def compute(self, state) -> ReferenceState:
        out = ReferenceState()
        if self.robot.reference_fk is not None:
            theta = state.chain.theta
            try:
                out.T_ref = np.asarray(self.robot.reference_fk(theta), dtype=float).reshape(4, 4)
                dp, dr = pose_error(state.chain.T, out.T_ref)  # = reference_error, one reference call
                out.dp, out.dr = float(dp), float(dr)
            except Exception as exc:  # a reference that cannot be evaluated is reported, not fatal
                out.problem = f"the reference kinematics failed: {type(exc).__name__}: {exc}"
        return out

    def draw_after(self, state) -> None:
        d: ReferenceState = state.parts[self]
        if self.view is not None:
            self.page.put(self.view.root, "visible", d.T_ref is not None)
            if d.T_ref is not None:
                self.view.update(state.chain.T, d.T_ref)

    def readout(self, state) -> None:
        d: ReferenceState = state.parts[self]
        if self.robot.reference_fk is None:
            note = (
                f"**{plain(self.robot.name)}** is a screw list: it has no forward kinematics of its own to compare "
                "the POE end-effector with (its screws are its definition). Edit a joint screw below to "
                "compare the edited robot with the file."
            )
        else:
            note = plain(d.problem)
        self.page.put(self.text, "content", text.reference_text(self.robot.reference, d.dp, d.dr, note))


@dataclass
class JacobianState:
    J: np.ndarray  # (6, n) the drawn columns: J_s, or J_b in "body" mode
    omega: np.ndarray  # (n, 3) ω of each drawn column
    q: np.ndarray  # (n, 3) the labelled point on each drawn axis (in end-effector coordinates for J_b)
    report: object  # singularity_report(robot, θ), from the J_s already computed


class JacobianPart(Part):
    """The Jacobian's columns and the singularity verdict; the dependent screws of a singular configuration
    drawn in yellow, joints with lint errors in red (and marked in their labels: marks)."""

    def build_gui(self) -> None:
        with self.gui.add_folder("Jacobian and singularity"):
            self.text = self.gui.add_markdown("")  # the singularity verdict, then J's columns

    def build_scene(self) -> None:
        self.axis_points = axis_points(self.robot)  # joint axis points in link-frame coordinates: q of the labels

    def compute(self, state) -> JacobianState:
        c = state.chain
        body = self.page.chain.mode == "body" and c.J_b is not None
        J = c.J_b if body else c.J_s
        n = self.robot.dof
        q = np.einsum("nij,nj->ni", c.frames[:n, :3, :3], self.axis_points) + c.frames[:n, :3, 3]
        if body:
            q = geometry.to_frame(c.T, q)
        report = state.report  # (computed with the configuration, once for the tabs that show the same θ)
        return JacobianState(J=J, omega=J[:3].T.copy(), q=q, report=report)

    def marks(self, state) -> list[str]:
        """What each joint's label adds to its name: a lint error, or a dependent screw at this θ."""
        dependent = set(state.parts[self].report.dependent)
        errors = self.page.lint_part.error_joints
        return [
            " ⚠ lint error" if i in errors else (" ⚠ dependent" if i in dependent else "")
            for i in range(self.robot.dof)
        ]

    def draw(self, state) -> None:
        d: JacobianState = state.parts[self]
        dependent = set(d.report.dependent)
        errors = self.page.lint_part.error_joints
        self.page.chain.set_highlight(
            {i: palette.DEPENDENT for i in dependent} | {i: palette.LINT_ERROR for i in errors}
        )

    def readout(self, state) -> None:
        d: JacobianState = state.parts[self]
        c = state.chain
        verdict = text.singularity_text(d.report, c.sigma_min, c.condition)
        table = text.jacobian_table(
            self.robot.joint_names, d.J, d.report.dependent, body=self.page.chain.mode == "body"
        )
        self.page.put(self.text, "content", f"{verdict}\n\n{table}")


class LintPart(Part):
    """The screw lint's findings and the loader's warnings."""

    def __init__(self, page):
        super().__init__(page)
        self.findings = lint(page.robot)
        names = page.robot.joint_names
        self.error_joints = sorted({names.index(f.joint) for f in self.findings if f.severity == "error" and f.joint})

    def build_gui(self) -> None:
        opened = bool(self.findings or self.robot.warnings)
        with self.gui.add_folder("Screw lint", expand_by_default=opened):
            self.text = self.gui.add_markdown(text.lint_text(self.findings, self.robot.warnings))


class ScrewEditorPart(Part):
    """Change one home screw S_i = (ω, v); the edited robot's POE frame is then compared with the file."""

    def build_gui(self) -> None:
        gui, robot = self.gui, self.robot
        with gui.add_folder("Edit a joint screw", expand_by_default=False):
            gui.add_markdown("Change one home screw S_i = (ω, v); the POE frame is then compared with the file.")
            self.joint = gui.add_dropdown("joint", self.joint_labels())
            S = robot.screws[0] if robot.dof else np.zeros(6)
            self.omega = gui.add_vector3("ω", tuple(float(x) for x in S[:3]), step=0.001)
            self.v = gui.add_vector3("v", tuple(float(x) for x in S[3:]), step=0.001)
            self.apply = gui.add_button("Apply to this joint")
            self.revert = gui.add_button("Back to the file's screws", disabled=self.page.original is None)

    def connect(self) -> None:
        on = self.page.on
        on(self.joint, lambda _: self.show_joint())
        on(self.apply, lambda _: self.apply_edit())
        on(self.revert, lambda _: self.revert_edit())

    def joint_labels(self) -> list[str]:
        return [f"{i + 1}: {n}" for i, n in enumerate(self.robot.joint_names)] or ["(no joints)"]

    def index(self) -> int:
        labels = self.joint_labels()
        return labels.index(self.joint.value) if self.joint.value in labels else 0

    def show_joint(self) -> None:
        S = self.robot.screws[self.index()]
        self.omega.value = tuple(float(x) for x in S[:3])
        self.v.value = tuple(float(x) for x in S[3:])

    def apply_edit(self) -> None:
        page = self.page
        if self.robot.dof == 0:
            return
        S = np.array([*self.omega.value, *self.v.value], dtype=float)
        if not np.all(np.isfinite(S)) or np.abs(S).max() > MAX_SCREW:
            raise ValueError(f"screw: ω and v must be finite numbers up to {MAX_SCREW:g}, got {S.tolist()}")
        if np.abs(S).max() < 1e-12:
            raise ValueError("screw: (ω, v) = 0 moves nothing; a joint needs ω ≠ 0 (revolute) or v ≠ 0 (prismatic)")
        original = page.original or self.robot
        screws = self.robot.screws.copy()
        screws[self.index()] = S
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
        joint = self.joint.value
        page.reopen(edited, original=original, theta=page.theta, rates=page.rates)
        new = page.app.page(page.client)
        if new is not None and new is not page:
            new.editor_part.joint.value = joint  # the editor stays on the joint just edited

    def revert_edit(self) -> None:
        page = self.page
        if page.original is not None:
            page.reopen(page.original, theta=page.theta, rates=page.rates)


class MeshesPart(Part):
    """A URDF's link meshes, hung below the chain's body nodes (they follow the sliders by themselves)."""

    def build_gui(self) -> None:
        self.show_meshes = self.show_sticks = None
        if self.robot.meshes:
            with self.gui.add_folder("Meshes"):
                self.show_meshes = self.gui.add_checkbox("link meshes", True)
                self.show_sticks = self.gui.add_checkbox("stick-figure links", False)

    def build_scene(self) -> None:
        page = self.page
        self.view = (
            RobotMeshesView(page.scene, page.name("meshes"), self.robot, page.chain.bodies)
            if self.robot.meshes
            else None
        )
        if self.view is not None:
            page.chain.links.visible = False

    def connect(self) -> None:
        if self.view is not None:
            self.page.on(self.show_meshes, lambda _: setattr(self.view, "visible", self.show_meshes.value))
            self.page.on(self.show_sticks, lambda _: setattr(self.page.chain.links, "visible", self.show_sticks.value))


class ChainPart(Part):
    """The chain of a file that is a tree of links (URDF, xacro, MJCF): base and tip chosen from its links, the
    new chain taken from the file already read (its meshes too: Robot.rechain)."""

    def build_gui(self) -> None:
        tree = self.robot.tree
        self.base = self.tip = None
        if tree is None:
            return
        links = list(tree.link_names)
        with self.gui.add_folder("Chain", expand_by_default=False):
            self.base = self.gui.add_dropdown("base link", links, initial_value=self.robot.base_link)
            self.tip = self.gui.add_dropdown("tip link", links, initial_value=self.robot.tip_link)
            self.default = self.gui.add_button("Default chain (the arm's flange)")

    def connect(self) -> None:
        if self.base is None:
            return
        self.page.on(self.base, lambda _: self.apply(tip=None))
        self.page.on(self.tip, lambda _: self.apply(tip=self.tip.value))
        self.page.on(self.default, lambda _: self.apply(base=self.robot.tree.default_base, tip=None))

    def apply(self, base: str | None = None, tip: str | None = None) -> None:
        """Open the chain base → tip (a new base takes its default tip); on an error the dropdowns go back."""
        base = self.base.value if base is None else base
        if (base, tip) == (self.robot.base_link, self.robot.tip_link):
            return
        try:
            robot = self.robot.rechain(base, tip)
        except Exception:
            self.base.value, self.tip.value = self.robot.base_link, self.robot.tip_link
            raise
        self.page.reopen(robot)


@dataclass
class CompareState:
    axes: object  # screw_axis of B's J_s(θ) columns
    anchors: np.ndarray  # (n_B, 3) B's joint frame origins at θ
    T: np.ndarray  # B's end-effector pose


class ComparePart(Part):
    """A second model of the same robot: its joint screws drawn beside this one's, a table of per-joint
    differences and the end-effector errors (screwcore.robots.compare), the joints that disagree in pink."""

    def __init__(self, page, other: sc.Robot | None = None):
        super().__init__(page)
        self.other = other
        self.result = None if other is None else compare_robots(page.robot, other)

    @property
    def disagreeing(self) -> list[int]:
        return [] if self.result is None else self.result.disagreeing

    def build_gui(self) -> None:
        gui = self.gui
        with gui.add_folder("Compare with another model", expand_by_default=self.other is not None):
            options = ["(none)", *sc.shipped_robots(), *example_names()]
            shown = "(none)" if self.other is None else f"B: {self.other.name}"
            self.menu = gui.add_dropdown("model B", [*([shown] if self.other else []), *options], initial_value=shown)
            self.upload = gui.add_upload_button(
                "Load model B…", icon="upload", hint="a screw list, DH table or URDF of the same robot"
            )
            self.text = gui.add_markdown(self.table())

    def table(self) -> str:
        if self.result is None:
            return "Load a second model of this robot (e.g. its DH table against the vendor's URDF) to compare them."
        return text.comparison_markdown(self.result, self.robot.name, self.other.name)

    def build_scene(self) -> None:
        self.view = self.ee = None
        if self.other is None:
            return
        page, n = self.page, self.other.dof
        size = page.size
        self.view = ScrewAxesView(
            page.scene,
            page.name("compare", "screws"),
            n,
            length=0.6 * size,
            arrow_length=0.2 * size,
            thickness=0.008 * size,
            labels=False,
        )
        self.view.highlight = {i: palette.COMPARED for i in range(n)}
        self.ee = FrameView(page.scene, page.name("compare", "ee"), "B: end-effector", axes_length=0.15 * size)
        self.ee.label.position = (0.0, 0.0, 0.15 * size)  # at its z axis' tip, off A's end-effector label

    def connect(self) -> None:
        self.page.on(self.menu, lambda _: self.choose())
        self.upload.on_upload(self.page.guard(lambda _: self.load_uploaded(), title="Could not load model B"))

    def choose(self) -> None:
        if self.menu.value == "(none)":
            return self.open(None)
        if self.other is not None and self.menu.value == f"B: {self.other.name}":
            return None
        self.open(sc.load_robot(self.menu.value))

    def load_uploaded(self) -> None:
        load_in_background(self.page, self.upload, lambda other, _: self.open(other))

    def open(self, other) -> None:
        page = self.page
        page.reopen(page.robot, theta=page.theta, rates=page.rates, original=page.original, compare=other)

    def compute(self, state):
        if self.other is None:
            return None
        n, theta = self.other.dof, state.chain.theta
        t = np.zeros(n)
        t[: min(n, len(theta))] = theta[:n]
        c = configuration(self.other, t)
        return CompareState(sc.screw_axis(c.J_s.T), c.frames[:n, :3, 3], c.T)

    def draw(self, state) -> None:
        if self.disagreeing:
            mark = {i: palette.DISAGREE for i in self.disagreeing if i < self.robot.dof}
            self.page.chain.set_highlight({**self.page.chain.highlight, **mark})

    def draw_after(self, state) -> None:
        d: CompareState | None = state.parts[self]
        if d is None:
            return
        self.view.update(d.axes, anchors=d.anchors)
        self.ee.update(d.T)
