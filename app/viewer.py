"""screwlab.Viewer: screwlab's scene primitives from a script or a notebook.

    v = screwlab.Viewer()              # serves one scene on http://127.0.0.1:<free port>, prints the URL
    axis = v.screw(S, label="S")       # S (6,) or (n, 6); a handle, updated by assignment: axis.S = ...
    arm = v.robot((Slist, M), layout="mr")
    arm.theta = [0.1, -0.5, 0.3, 0, 0.2, 0]
    v.show()                           # in Jupyter the live view inline, in a script the URL

Every method draws with the app's primitives (screwlab.primitives) in the server's one scene (every tab
sees it) and returns a handle: assigning its inputs redraws the same nodes; `v.remove(handle)` and
`v.clear()` take them away. Input is checked at the boundary (screwlab.viewer_input): a wrong shape or a
non-finite number raises ValueError naming the argument, before anything is drawn.

Scripts end with `v.wait()` (serve until Ctrl-C); with SCREWLAB_HEADLESS=1 in the environment it returns at
once, so that a script builds its scene and exits (the tests run the examples so).
"""

from __future__ import annotations

import atexit
import contextlib
import itertools
import logging
import os
import threading
import time
from pathlib import Path

import numpy as np
import viser

import screwcore as sc
from screwcore import geometry

from . import viewer_input as check
from . import viser_adapter
from .page import notify_error
from .panels.robot_readouts import chain_text
from .primitives import (
    ChainView,
    FramesView,
    FrameView,
    PointsView,
    ScrewAxesView,
    TwistsView,
    TwistView,
    VelocityFieldView,
    WrenchesView,
    WrenchView,
    palette,
)
from .primitives.chain import robot_size

log = logging.getLogger("screwlab")

HEADLESS_ENV = "SCREWLAB_HEADLESS"
MAX_LABELS = 12  # a batch of more axes than this is drawn without labels unless labels=True


def headless() -> bool:
    """SCREWLAB_HEADLESS is set (and not 0/false/no/off): Viewer.wait() returns at once."""
    return os.environ.get(HEADLESS_ENV, "").strip().lower() not in ("", "0", "false", "no", "off")


def _in_notebook() -> bool:
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = get_ipython()
    return shell is not None and "IPKernelApp" in getattr(shell, "config", {})


class Handle:
    """Something a Viewer drew or added: `name` is its scene node (or GUI folder), `visible` shows or hides
    it, `remove()` takes it away (as `viewer.remove(handle)`)."""

    def __init__(self, viewer: Viewer, name: str):
        self.viewer = viewer
        self.name = name
        self.removed = False
        self._gui: list = []  # GUI handles to remove with it

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name}{' (removed)' if self.removed else ''}>"

    def _roots(self) -> list:
        """The scene nodes whose removal removes everything this handle drew."""
        view = getattr(self, "view", None)
        return [view.root] if view is not None else []

    @property
    def visible(self) -> bool:
        roots = self._roots()
        return bool(roots) and roots[0].visible

    @visible.setter
    def visible(self, value: bool) -> None:
        with self.viewer._drawing():
            for root in self._roots():
                root.visible = bool(value)

    def remove(self) -> None:
        self.viewer.remove(self)

    def _remove(self) -> None:
        for h in [*self._roots(), *reversed(self._gui)]:
            if not viser_adapter.is_removed(h):
                h.remove()
        self._gui.clear()
        self.removed = True

    def _live(self) -> None:
        if self.removed:
            raise RuntimeError(f"{self!r} was removed; draw it again")


def _input(name: str, doc: str = "") -> property:
    """A handle's input: reading gives it as drawn, assigning redraws the handle's nodes with it."""

    def get(self):
        return self._inputs[name]

    def put(self, value):
        self._live()
        self._draw(**{**self._inputs, name: value})

    return property(get, put, doc=doc)


class ScrewHandle(Handle):
    """Screw axes with their pitch (ScrewAxesView). Inputs (assign to redraw): `S` rows (N, 6), or (6,) for
    one (None when drawn from a ScrewAxis); `axis` the ScrewAxis drawn (screw_axis(S)); `label`; `at`, the
    anchors the lines are centred near."""

    def __init__(self, viewer, name, S_or_axis, *, label, layout, at, labels, style):
        super().__init__(viewer, name)
        self.layout, self._labels, self._style = layout, labels, style
        self.view = None
        self._draw(S_or_axis, label, at)

    def _draw(self, source, label, at) -> None:
        if isinstance(source, sc.ScrewAxis):
            drawn, one = check.screw_axes(source, "axis")
            rows = None
        else:
            rows, one = check.sixes(source, "S", self.layout)
            check.nonzero(rows, "S")
            drawn = sc.screw_axis(rows)
        n = len(drawn.point)
        names = check.labels(label, n)
        anchors = None if at is None else check.points(at, "at", n)
        with self.viewer._drawing():
            if self.view is None or self.view.count != n:
                if self.view is not None:
                    self.view.root.remove()
                shown = self._labels if self._labels is not None else n <= MAX_LABELS
                self.view = ScrewAxesView(self.viewer.scene, self.name, n, names=names, labels=shown, **self._style)
            self.view.names = names
            self.view.update(drawn, anchors=anchors)
        self.axis_drawn = sc.ScrewAxis(*(np.asarray(a)[0] for a in drawn)) if one else drawn
        self.S_drawn = None if rows is None else (rows[0] if one else rows)
        self._inputs = dict(source=source, label=label, at=at)

    @property
    def S(self):
        """The screws drawn: rows (N, 6), or (6,) for one; None when drawn from a ScrewAxis."""
        return self.S_drawn

    @S.setter
    def S(self, value) -> None:
        self._live()
        self._draw(value, self.label, self.at)

    @property
    def axis(self) -> sc.ScrewAxis:
        """The ScrewAxis drawn (screw_axis(S))."""
        return self.axis_drawn

    @axis.setter
    def axis(self, value) -> None:
        self._live()
        if not isinstance(value, sc.ScrewAxis):
            raise ValueError(f"axis must be a screwcore.ScrewAxis, got {type(value).__name__}")
        self._draw(value, self.label, self.at)

    label = _input("label")
    at = _input("at")


class TwistHandle(Handle):
    """A twist V = (ω, v) drawn at the reference point `at` (TwistView: ω, v_at = v + ω × at, and the
    velocity of the body point `point`), or N twists (N, 6) at N points (TwistsView, batched). Inputs: V,
    at, point."""

    def __init__(self, viewer, name, V, *, at, point, scale):
        super().__init__(viewer, name)
        self.scale = scale
        self.view = None
        self._draw(V, at, point)

    def _draw(self, V, at, point) -> None:
        rows, one = check.sixes(V, "V")
        ref = check.points(at, "at", len(rows))
        if point is not None and not one:
            raise ValueError("point: the velocity of a body point is drawn for one twist V (6,), not a batch")
        body = None if point is None else check.points(point, "point", 1)[0]
        with self.viewer._drawing():
            kind = TwistView if one else TwistsView
            if not isinstance(self.view, kind):
                if self.view is not None:
                    self.view.root.remove()
                self.view = kind(self.viewer.scene, self.name, scale=self.scale)
            if one:
                self.view.update(rows[0], ref[0], body)
            else:
                self.view.update(rows, ref)
        self._inputs = dict(V=rows[0] if one else rows, at=ref[0] if one else ref, point=body)

    V = _input("V")
    at = _input("at")
    point = _input("point")


class FieldHandle(Handle):
    """The helicoidal velocity field v + ω × p of a twist V on a grid of side 2·extent, density points a side,
    centred on V's axis near `near` (VelocityFieldView). Inputs: V, extent, density, near."""

    def __init__(self, viewer, name, V, *, extent, density, near):
        super().__init__(viewer, name)
        self.view = None
        self._draw(V, extent, density, near)

    def _draw(self, V, extent, density, near) -> None:
        rows, one = check.sixes(V, "V")
        if not one:
            raise ValueError(f"V must be one twist of shape (6,) (a field is drawn for one twist), got {rows.shape}")
        check.nonzero(rows, "V", "twist")
        extent, density = check.positive(extent, "extent"), check.count(density, "density", 2)
        near = check.points(near, "near", 1)[0]
        with self.viewer._drawing():
            if self.view is None:
                self.view = VelocityFieldView(self.viewer.scene, self.name, extent=extent, density=density)
            self.view.draw(self.view.compute(rows[0], near=near, extent=extent, density=density))
        self._inputs = dict(V=rows[0], extent=extent, density=density, near=near)

    @property
    def count(self) -> int:
        """The number of arrows drawn."""
        return self.view.count

    V = _input("V")
    extent = _input("extent")
    density = _input("density")
    near = _input("near")


class WrenchHandle(Handle):
    """A wrench F = (m, f) as the force f through `at` (default: the point of F's axis nearest the origin)
    and the couple c = m − at × f (sc.force_couple), with F's axis and pitch (WrenchView); or N wrenches
    (N, 6), their forces at their axes and the axes (WrenchesView, batched). Inputs: F, at."""

    def __init__(self, viewer, name, F, *, at, scale, labels):
        super().__init__(viewer, name)
        self.scale, self._labels = scale, labels
        self.view = None
        self._draw(F, at)

    def _draw(self, F, at) -> None:
        rows, one = check.sixes(F, "F")
        check.nonzero(rows, "F", "wrench")
        if at is not None and not one:
            raise ValueError("at: a batch of wrenches is drawn at their axes; give `at` for one wrench F (6,)")
        n = len(rows)
        with self.viewer._drawing():
            if one and not isinstance(self.view, WrenchView):
                if self.view is not None:
                    self.view.root.remove()
                self.view = WrenchView(self.viewer.scene, self.name, scale=self.scale)
            elif not one and not (isinstance(self.view, WrenchesView) and self.view.axes.count == n):
                if self.view is not None:
                    self.view.root.remove()
                shown = self._labels if self._labels is not None else n <= MAX_LABELS
                self.view = WrenchesView(self.viewer.scene, self.name, n, scale=self.scale, labels=shown)
            if one:
                point = geometry.wrench_axis(rows[0]).point if at is None else check.points(at, "at", 1)[0]
                f, c = sc.force_couple(rows[0], point)
                self.view.update(rows[0], point, f, c)
            else:
                self.view.update(rows)
        self._inputs = dict(F=rows[0] if one else rows, at=at)

    F = _input("F")
    at = _input("at")


class FrameHandle(Handle):
    """A pose T (4, 4) as axes with a label (FrameView), or N poses (N, 4, 4) as batched axes (FramesView).
    Input: T."""

    def __init__(self, viewer, name, T, *, label, axes_length):
        super().__init__(viewer, name)
        self.label, self.axes_length = label, axes_length
        self.view = None
        self._draw(T)

    def _roots(self) -> list:
        if self.view is None:
            return []
        return [self.view.frame] if isinstance(self.view, FrameView) else [self.view.handle]

    def _draw(self, T) -> None:
        T, one = check.transforms(T, "T")
        with self.viewer._drawing():
            kind = FrameView if one else FramesView
            if not isinstance(self.view, kind):
                for root in self._roots():
                    root.remove()
                if one:
                    self.view = FrameView(self.viewer.scene, self.name, self.label, axes_length=self.axes_length)
                else:
                    self.view = FramesView(self.viewer.scene, self.name, axes_length=self.axes_length)
            self.view.update(T[0] if one else T)
        self._inputs = dict(T=T[0] if one else T)

    T = _input("T")


class PointsHandle(Handle):
    """Points (N, 3) as round markers of one colour and size (PointsView). Input: points."""

    def __init__(self, viewer, name, P, *, color, size):
        super().__init__(viewer, name)
        self.color, self.size = color, size
        self.view = None
        self._draw(P)

    def _roots(self) -> list:
        return [] if self.view is None else [self.view.handle]

    def _draw(self, points) -> None:
        points = check.points(points, "points")
        with self.viewer._drawing():
            if self.view is None:
                self.view = PointsView(self.viewer.scene, self.name, self.color, self.size)
            self.view.update(points)
        self._inputs = dict(points=points)

    points = _input("points")


class RobotHandle(Handle):
    """A POE robot (ChainView): its links, joints, current joint screws S_i(θ) (the columns of J_s), the
    end-effector frame and the tool's velocity ellipsoid, with a readout (σ_min, condition, tool position) in
    a panel folder named after it. Assign theta to move it; `state` holds what screwcore computed for it."""

    def __init__(self, viewer, name, robot: sc.Robot, theta):
        super().__init__(viewer, name)
        self.robot = robot
        self.view = ChainView(viewer.scene, name, robot)
        folder = viewer.gui.add_folder(robot.name)
        self._gui.append(folder)
        with folder:
            self.readout = viewer.gui.add_markdown("")
        self.state = None
        self.theta = np.zeros(robot.dof) if theta is None else theta

    @property
    def dof(self) -> int:
        return self.robot.dof

    @property
    def theta(self) -> np.ndarray:
        return self.state.theta.copy()

    @theta.setter
    def theta(self, value) -> None:
        self._live()
        theta = check.theta(value, self.robot.dof)
        with self.viewer._drawing():
            self.state = self.view.update(theta)
            self.readout.content = chain_text(self.robot, self.state)


class Control(Handle):
    """A slider or number input in the viewer's panel, labelled `label`: `value` (assign it to move the
    control and run its callbacks), `on_change(fn)` adds a callback fn(value). Callbacks run one at a time
    with the current value. One started from a browser that raises shows that tab a notification (the server
    keeps serving); one started by assigning `value` raises to the assigner."""

    def __init__(self, viewer, name, label: str, gui_handle):
        super().__init__(viewer, name)
        self.label = label
        self.gui_handle = gui_handle
        self._gui.append(gui_handle)

    def _roots(self) -> list:
        return []

    @property
    def visible(self) -> bool:
        return self.gui_handle.visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self.gui_handle.visible = bool(value)

    @property
    def value(self):
        return self.gui_handle.value

    @value.setter
    def value(self, value) -> None:
        self._live()
        self.gui_handle.value = value

    def on_change(self, fn):
        """Call fn(value) after every change (usable as a decorator); returns fn."""
        viewer = self.viewer

        def run(event) -> None:
            with viewer.lock:
                if self.removed or viewer.closed:
                    return
                try:
                    with viser_adapter.atomic(viewer.scene):
                        fn(self.gui_handle.value)
                except Exception as exc:
                    if event.client is None:
                        raise
                    log.exception("on_change of %r failed", self.label)
                    notify_error(event.client, f"{self.label}: the callback failed", exc)

        self.gui_handle.on_update(run)
        return fn


class Playback(Handle):
    """A trajectory of configurations played on a robot: a "step" slider and a "play" checkbox in a panel
    folder; a background thread advances one step every dt seconds while "play" is on, from the last step
    back to the first when loop is on (else it stops at the last; "play" again starts over). `wait()`
    blocks until a non-looping playback has shown its last step."""

    def __init__(self, viewer, name, robot: RobotHandle, thetas: np.ndarray, dt: float, loop: bool):
        super().__init__(viewer, name)
        self.robot, self.thetas, self.dt, self.loop = robot, thetas, dt, loop
        gui = viewer.gui
        folder = gui.add_folder(f"trajectory: {robot.robot.name}")
        with folder:
            hint = f"{len(thetas)} configurations, dt = {dt:g} s"
            step = gui.add_slider("step", 0, len(thetas) - 1, 1, 0, hint=hint)
            self.playing = gui.add_checkbox("play", True)
        self._gui += [folder, step, self.playing]
        self.step = Control(viewer, f"{name}/step", "step", step)
        self.step.on_change(lambda i: setattr(self.robot, "theta", self.thetas[int(i)]))
        self.robot.theta = thetas[0]
        self._stop = threading.Event()
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f"screwlab-play{name}", daemon=True)
        viewer._playbacks.append(self)
        self._thread.start()

    def _advance(self) -> None:
        last = len(self.thetas) - 1
        i = int(self.step.value) + 1
        self.step.value = 0 if i > last else i
        if self.step.value == last and not self.loop:
            self.playing.value = False
            self._done.set()

    def _run(self) -> None:
        tick = time.monotonic()
        while not self._stop.is_set():
            with self.viewer.lock:  # remove() and close() set _stop under it: no step after them
                if self._stop.is_set():
                    break
                if self.playing.value:
                    try:
                        self._advance()
                    except Exception:
                        log.exception("playback %s stopped", self.name)
                        break
            tick = max(tick + self.dt, time.monotonic())
            self._stop.wait(tick - time.monotonic())
        self._done.set()

    def wait(self, timeout: float | None = None) -> bool:
        """Block until the last step has been shown (or the playback stopped); False on timeout."""
        return self._done.wait(timeout)

    def _remove(self) -> None:
        self._stop.set()  # the thread ends at its next wake-up, without drawing again
        self.step.removed = True
        super()._remove()


class Viewer:
    """A viser server on `host` (127.0.0.1) and `port` (0: a free one) with one scene, started at once in a
    background thread; prints its URL (unless quiet). Use it as a context manager or call close()."""

    def __init__(self, host: str = "127.0.0.1", port: int = 0, *, quiet: bool = False):
        with viser_adapter.quiet():  # viser's banner: the URL is printed below
            self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.scene, self.gui = self.server.scene, self.server.gui
        self.gui.configure_theme(show_share_button=False, control_width="medium")
        # viser's default environment map stays: without it (configure_environment_map(None)) the links and
        # joints of a robot render nearly black in Chromium
        self.server.initial_camera.position = (2.2, -3.0, 1.8)
        self.server.initial_camera.look_at = (0.0, 0.0, 0.3)
        self.lock = threading.RLock()
        self.handles: dict[str, Handle] = {}
        self.closed = False
        self._closed = threading.Event()
        self._counter = itertools.count(1)
        self._playbacks: list[Playback] = []  # every one started, removed or not: close() joins their threads
        atexit.register(self.close)  # before viser's own stop (atexit runs last-registered first), quietly
        if not quiet:
            print(f"screwlab viewer: {self.url}", flush=True)

    # -- the server ---------------------------------------------------------------------------------------
    @property
    def host(self) -> str:
        return self.server.get_host()

    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}"

    def __repr__(self) -> str:
        return f"<screwlab.Viewer {self.url}{' (closed)' if self.closed else ''}: {len(self.handles)} handles>"

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def show(self, height: int = 520) -> None:
        """In Jupyter, the live view inline (an IFrame of this server); elsewhere, print the URL."""
        if _in_notebook():
            from IPython.display import IFrame, display

            display(IFrame(self.url, width="100%", height=int(height)))
        else:
            print(f"screwlab viewer: {self.url}", flush=True)

    def wait(self) -> None:
        """Serve until Ctrl-C or close() (a script's last line); at once when SCREWLAB_HEADLESS is set."""
        if headless() or self.closed:
            return
        try:
            while not self._closed.wait(0.5):
                pass
        except KeyboardInterrupt:
            pass
        self.close()

    def close(self) -> None:
        """Stop the playbacks and the server and wait for their threads (idempotent)."""
        with self.lock:
            if self.closed:
                return
            self.closed = True
            for p in self._playbacks:  # no step after this
                p._stop.set()
        for p in self._playbacks:
            if threading.current_thread() is not p._thread:
                p._thread.join(5.0)
        with viser_adapter.quiet():  # viser's "Server stopped"
            viser_adapter.stop_server(self.server)
        atexit.unregister(self.close)
        self._closed.set()

    @contextlib.contextmanager
    def _drawing(self):
        """Hold the viewer's lock; the browser applies what is sent inside together."""
        with self.lock:
            if self.closed:
                raise RuntimeError("the viewer is closed")
            with viser_adapter.atomic(self.scene):
                yield

    def _add(self, kind: str, name: str | None, make) -> Handle:
        if name is None:
            node = f"/{kind}{next(self._counter)}"
        else:
            node = "/" + str(name).strip("/")
            if node == "/" or any(not part for part in node[1:].split("/")):
                raise ValueError(f"name must be a non-empty scene path such as 'arm' or 'robots/arm', got {name!r}")
        with self.lock:
            if self.closed:
                raise RuntimeError("the viewer is closed")
            if node in self.handles:  # the same name again replaces it, as in viser
                self.remove(self.handles[node])
            handle = make(node)
            self.handles[node] = handle
            return handle

    # -- drawing --------------------------------------------------------------------------------------------
    def screw(
        self,
        S_or_axis,
        label: str | list[str] | None = None,
        *,
        layout: str | None = None,
        at=None,
        labels: bool | None = None,
        length: float = 2.0,
        arrow_length: float = 0.3,
        thickness: float = 0.012,
        name: str | None = None,
    ) -> ScrewHandle:
        """Screw axes with their pitch: S (6,) or rows (n, 6) (or a Modern Robotics Slist (6, n) with
        layout="mr"), or a ScrewAxis. Each line is centred on its axis point nearest `at` (default: nearest the
        origin); a pure translation is a free arrow there. Labels "label h = … |ω| = …"; a batch of more than 12
        axes has none unless labels=True."""
        length, arrow_length = check.positive(length, "length"), check.positive(arrow_length, "arrow_length")
        thickness = check.positive(thickness, "thickness")

        def make(node):
            style = dict(length=length, arrow_length=arrow_length, thickness=thickness)
            return ScrewHandle(self, node, S_or_axis, label=label, layout=layout, at=at, labels=labels, style=style)

        return self._add("screw", name, make)

    def twist(self, V, at=(0.0, 0.0, 0.0), *, point=None, scale: float = 0.5, name: str | None = None) -> TwistHandle:
        """V = (ω, v) (6,) at the reference point `at`: the ω arrow and the velocity v + ω × at of the body
        point there, and with `point` the velocity of that body point; or twists (N, 6) at `at` (3,) or (N, 3).
        Arrows are `scale` metres per unit."""
        scale = check.positive(scale, "scale")
        return self._add("twist", name, lambda node: TwistHandle(self, node, V, at=at, point=point, scale=scale))

    def field(
        self, V, *, extent: float = 1.0, density: int = 8, near=(0.0, 0.0, 0.0), name: str | None = None
    ) -> FieldHandle:
        """The helicoidal field v + ω × p of one twist V on a density³ grid of side 2·extent centred on V's
        axis (at its point nearest `near`), arrows coloured by speed."""
        extent, density = check.positive(extent, "extent"), check.count(density, "density", 2)
        return self._add(
            "field", name, lambda node: FieldHandle(self, node, V, extent=extent, density=density, near=near)
        )

    def wrench(
        self, F, *, at=None, scale: float = 0.5, labels: bool | None = None, name: str | None = None
    ) -> WrenchHandle:
        """A wrench F = (m, f) (6,): the force through `at` (default: on F's axis), the couple m − at × f and
        F's axis with its pitch; or wrenches (N, 6): their forces on their axes and the axes."""
        scale = check.positive(scale, "scale")
        return self._add("wrench", name, lambda node: WrenchHandle(self, node, F, at=at, scale=scale, labels=labels))

    def frame(self, T, label: str = "", *, axes_length: float = 0.25, name: str | None = None) -> FrameHandle:
        """A pose T ∈ SE(3) (4, 4) as axes (x red, y green, z blue) with a label, or poses (N, 4, 4)."""
        axes_length = check.positive(axes_length, "axes_length")
        return self._add(
            "frame", name, lambda node: FrameHandle(self, node, T, label=str(label), axes_length=axes_length)
        )

    def points(self, P, *, color=palette.BLACK, size: float = 0.03, name: str | None = None) -> PointsHandle:
        """Points (N, 3) (or one (3,)) as round markers of `color` (RGB) and `size` metres."""
        color, size = check.color(color), check.positive(size, "size")
        return self._add("points", name, lambda node: PointsHandle(self, node, P, color=color, size=size))

    def robot(self, robot, theta=None, *, layout: str | None = None, name: str | None = None) -> RobotHandle:
        """A robot from a screwcore Robot, a robot file (path, or a shipped name such as "ur5"), or (S, M):
        space screws S (n, 6) (a Modern Robotics Slist (6, n) with layout="mr") and the home pose M. Drawn at
        theta (default zeros); assign handle.theta to move it."""
        model = check.robot(robot, layout, name)
        if theta is not None:
            theta = check.theta(theta, model.dof)
        handle = self._add("robot", name, lambda node: RobotHandle(self, node, model, theta))
        centre = model.joint_frames[:, :3, 3].mean(axis=0)
        self.server.initial_camera.look_at = tuple(centre)
        self.server.initial_camera.position = tuple(centre + robot_size(model) * np.array([1.2, -1.9, 1.1]))
        return handle

    def play(
        self, thetas, dt: float = 0.05, *, robot: RobotHandle | None = None, loop: bool = True, name: str | None = None
    ) -> Playback:
        """Play configurations thetas (m, n) on a robot (default: the viewer's one robot), one every dt seconds,
        in a background thread; a "step" slider and a "play" checkbox control it in the panel."""
        dt = check.positive(dt, "dt")
        if robot is None:
            robots = [h for h in self.handles.values() if isinstance(h, RobotHandle)]
            if len(robots) != 1:
                raise ValueError(f"robot: the viewer has {len(robots)} robots; pass robot=<a handle from v.robot>")
            robot = robots[0]
        if not isinstance(robot, RobotHandle) or robot.viewer is not self or robot.removed:
            raise ValueError("robot must be a handle returned by this viewer's robot() that is still drawn")
        path = check.thetas(thetas, robot.dof)
        return self._add("play", name, lambda node: Playback(self, node, robot, path, dt, bool(loop)))

    # -- controls -------------------------------------------------------------------------------------------
    def slider(
        self, name: str, lo: float, hi: float, value: float | None = None, *, step: float | None = None, on_change=None
    ) -> Control:
        """A slider from lo to hi (step default (hi − lo)/100) starting at value (default lo); on_change(value)
        runs after every change."""
        lo, hi = check.finite(lo, "lo"), check.finite(hi, "hi")
        if not lo < hi:
            raise ValueError(f"lo must be less than hi, got lo={lo:g}, hi={hi:g}")
        value = lo if value is None else check.finite(value, "value")
        if not lo <= value <= hi:
            raise ValueError(f"value must lie in [lo, hi] = [{lo:g}, {hi:g}], got {value:g}")
        step = (hi - lo) / 100 if step is None else check.positive(step, "step")

        def make(node):
            return Control(self, node, str(name), self.gui.add_slider(str(name), lo, hi, step, value))

        control = self._add("control", None, make)
        if on_change is not None:
            control.on_change(on_change)
        return control

    def number(
        self,
        name: str,
        value: float = 0.0,
        *,
        lo: float | None = None,
        hi: float | None = None,
        step: float | None = None,
        on_change=None,
    ) -> Control:
        """A number input starting at value, optionally bounded by lo and hi; on_change(value) after every change."""
        value = check.finite(value, "value")
        lo = None if lo is None else check.finite(lo, "lo")
        hi = None if hi is None else check.finite(hi, "hi")
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise ValueError(f"value {value:g} lies outside [{lo}, {hi}]")
        step = None if step is None else check.positive(step, "step")

        def make(node):
            return Control(self, node, str(name), self.gui.add_number(str(name), value, min=lo, max=hi, step=step))

        control = self._add("control", None, make)
        if on_change is not None:
            control.on_change(on_change)
        return control

    # -- removing and saving --------------------------------------------------------------------------------
    def remove(self, handle: Handle) -> None:
        """Remove what `handle` drew or added (its scene nodes, panel entries and playback thread); removing a
        robot removes its playbacks too."""
        if not isinstance(handle, Handle) or handle.viewer is not self:
            raise ValueError(f"handle must be one this viewer returned, got {handle!r}")
        with self.lock:
            if handle.removed:
                return
            for p in self._playbacks:
                if p.robot is handle:
                    self.remove(p)
            handle._remove()
            self.handles.pop(handle.name, None)

    def clear(self) -> None:
        """Remove everything drawn and every control."""
        with self.lock:
            for handle in list(self.handles.values()):
                self.remove(handle)

    def save_html(self, path) -> Path:
        """Write the current scene as one self-contained HTML file (view only: no panel, no callbacks)."""
        path = Path(path)
        with self.lock:
            html = self.scene.as_html()
        path.write_text(html, encoding="utf-8")
        return path
