"""The lesson format: one lesson = one module `lessons/course/lNN_<slug>.py` with one Lesson subclass.

A subclass sets the class attributes `id`, `number`, `title`, `summary`, `needs` (the ids of the earlier
lessons it builds on) or `prerequisites` (in words, for the first ones), `text` (Markdown with `$…$` /
`$$…$$` LaTeX, `### ` headed steps, `{lesson:ID}` for a reference to an earlier lesson), `exercises`
(≥ 2 Exercise instances) and optionally `duration` (> 0: animated over `self.t` ∈ [0, 1]), `camera`,
`grid`; and defines `build()` (create scene nodes below `self.name(...)` and controls with `self.slider` /
`checkbox` / `dropdown` / `number_input` / `button`, once) and `update()` (redraw from the controls'
current values and `self.t`, by assignment). lessons/README.md has the rules and a template.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any, ClassVar

from . import mathtext
from .exercise import Exercise


class Lesson:
    """One lesson's live scene and controls in one tab (or on a server scene, for export).

    Class attributes describe the lesson (see the module docstring); an instance builds the scene
    under `root` in `scene` and its controls in the current container of `gui`.
    """

    id: ClassVar[str] = ""
    number: ClassVar[int] = 0
    title: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    needs: ClassVar[tuple[str, ...]] = ()
    prerequisites: ClassVar[str] = ""
    text: ClassVar[str] = ""
    exercises: ClassVar[tuple[Exercise, ...]] = ()
    duration: ClassVar[float] = 0.0
    camera: ClassVar[tuple[tuple[float, ...], tuple[float, ...]]] = ((3.0, -4.0, 2.5), (0.0, 0.0, 0.0))
    grid: ClassVar[bool] = True

    def __init__(self, scene, gui, root: str = "/lesson", guard: Callable | None = None, animate: bool = False):
        """animate: a live tab's lesson, whose *play* runs the motion: the page that shows it calls advance()
        on the app's clock while *play* is ticked (lessons.pages.LessonPage); without it (tests, the export)
        the time moves only by set_time and advance. The lesson opens paused: nothing runs until *play* is
        ticked, and it stops when *play* is unticked or the lesson closes."""
        self.scene = scene
        self.gui = gui
        self.root = root.rstrip("/")
        self.lock = threading.RLock()
        self.controls: list[Any] = []
        self.t = 0.0
        self.closed = False
        self._guard = guard or (lambda fn: fn)
        self._gui_handles: list[Any] = []
        self.animate = animate
        self.root_frame = scene.add_frame(self.root, show_axes=False)
        if self.grid:
            scene.add_grid(self.name("grid"), width=8.0, height=8.0, cell_size=0.5, section_size=1.0)
            scene.add_frame(self.name("world"), axes_length=0.6, axes_radius=0.012)
        with self.lock:
            self.build()
            if self.duration > 0:
                self.time_slider = self.slider("time", 0.0, 1.0, 0.005, 0.0, hint="position along the motion")
                self.playing = self.checkbox("play", False, hint="animate the motion")
            self.update()

    # -- to override ---------------------------------------------------------------------------
    def build(self) -> None:
        """Create the scene nodes and controls (once)."""
        raise NotImplementedError

    def update(self) -> None:
        """Bring the scene up to date with the controls' values and self.t (assign to handles)."""
        raise NotImplementedError

    # -- helpers -------------------------------------------------------------------------------
    def name(self, *parts: str) -> str:
        """A scene-node name below this lesson's root."""
        return "/".join((self.root, *parts))

    def refresh(self, *_: Any) -> None:
        """Run update() under the lock (callbacks may finish out of order: update reads current values)."""
        with self.lock:
            if self.closed:
                return
            if self.duration > 0:
                self.t = float(self.time_slider.value)
            self.update()

    def _control(self, handle):
        handle.on_update(self._guard(self.refresh))
        self.controls.append(handle)
        self._gui_handles.append(handle)
        return handle

    def button(self, label: str, on_click: Callable[[], None], hint: str | None = None):
        """A button whose click runs on_click() under the lesson lock, then update(); listed in self.controls."""

        def clicked(_):
            with self.lock:
                if self.closed:
                    return
                on_click()
            self.refresh()

        handle = self.gui.add_button(label, hint=hint)
        handle.on_click(self._guard(clicked))
        self.controls.append(handle)
        self._gui_handles.append(handle)
        return handle

    def slider(self, label: str, min: float, max: float, step: float, value: float, hint: str | None = None):
        return self._control(self.gui.add_slider(label, min, max, step, value, hint=hint))

    def checkbox(self, label: str, value: bool, hint: str | None = None):
        return self._control(self.gui.add_checkbox(label, value, hint=hint))

    def dropdown(self, label: str, options: tuple[str, ...], value: str | None = None, hint: str | None = None):
        return self._control(self.gui.add_dropdown(label, options, initial_value=value or options[0], hint=hint))

    def number_input(self, label: str, value: float, step: float = 0.1, hint: str | None = None):
        return self._control(self.gui.add_number(label, value, step=step, hint=hint))

    def readout(self, markdown: str = ""):
        """A markdown element (LaTeX rendered) the lesson updates with show()."""
        h = self.gui.add_markdown(mathtext.render(markdown))
        self._gui_handles.append(h)
        return h

    @staticmethod
    def show(handle, markdown: str) -> None:
        handle.content = mathtext.render(markdown)

    def set_time(self, t: float) -> None:
        """Move an animated lesson to t ∈ [0, 1] (as the time slider does)."""
        if self.duration > 0:
            self.time_slider.value = min(max(float(t), 0.0), 1.0)  # its callback runs refresh()
            self.refresh()  # (again, in case the value did not change)

    frame_time: ClassVar[float] = 1.0 / 30.0  # seconds between animation frames while playing
    play_once: ClassVar[bool] = False  # True: *play* runs the motion once and stops at its end (iterations, passes)

    def advance(self, dt: float) -> None:
        """One animation frame, dt seconds on: the time moves on, wrapping round at 1 (or, with play_once,
        stopping there and unticking *play*)."""
        if self.closed or self.duration <= 0:
            return
        t = float(self.time_slider.value) + dt / self.duration
        if not self.play_once:
            self.time_slider.value = t % 1.0
            return
        self.time_slider.value = min(t, 1.0)
        if t >= 1.0:
            self.playing.value = False

    def close(self) -> None:
        """Remove every node and control this lesson created (advance does nothing after)."""
        with self.lock:
            if self.closed:
                return
            self.closed = True
        for h in reversed(self._gui_handles):
            try:
                h.remove()
            except Exception:
                pass
        try:
            self.root_frame.remove()
        except Exception:
            pass
