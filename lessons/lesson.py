"""The lesson format. One lesson = one module `lessons/course/lNN_<slug>.py` defining one Lesson subclass.

Template (copy, rename, fill in; the catalog finds it by itself, the tests test it by themselves):

    import numpy as np
    import screwcore as sc
    from lessons.exercise import Exercise
    from lessons.latexfmt import TWIST, num, vec
    from lessons.lesson import Lesson

    class HingeTwist(Exercise):
        key = "hinge"                      # unique within the lesson
        title = "The twist of a hinge"
        labels = TWIST                     # LaTeX names of the answer's components (optional)

        def params(self, rng):             # random numbers from rng only (per-tab RNG)
            return {"q": rng.integers(-3, 4, 3).astype(float), "rate": float(rng.integers(1, 5))}

        def prompt(self, p):               # markdown + LaTeX
            return f"A hinge along $z$ through $q = {vec(p['q'])}$ turns at {num(p['rate'])} rad/s. Find $V$."

        def answer(self, p):               # computed by screwcore from p alone
            return sc.twist_from_screw(p["q"], [0, 0, 1], 0.0, p["rate"])

        def hint(self, p):
            return r"$v = -\\omega \\times q$."

        def solution(self, p):
            return f"$V = {vec(self.answer(p))}$."

    class MyLesson(Lesson):
        id = "my-topic"                    # URL/CLI id: `screwlab lesson my-topic`
        number = 5                         # position in the course (unique)
        title = "My topic"
        summary = "One line for the table of contents."
        text = r\"\"\"Markdown with $inline$ and $$display$$ LaTeX (write \\lbrack for a '[' in a matrix cell).\"\"\"
        exercises = (HingeTwist(), AnotherExercise())   # at least two
        duration = 0.0                     # > 0: animated over self.t in [0, 1] (Play button, export records it)

        def build(self):                   # create scene nodes (names from self.name) and controls, once
            self.rate = self.slider("rate (rad/s)", 0.0, 5.0, 0.1, 3.0)
            self.axis = self.scene.add_line_segments(self.name("axis"), np.zeros((1, 2, 3)), (200, 0, 0))

        def update(self):                  # redraw from the controls' current .value (and self.t): assign, never re-add
            self.axis.points = ...

Rules: nodes go below `self.root` (use `self.name("x")`); controls are made with `self.slider`,
`self.checkbox`, `self.dropdown`, `self.number_input` (they re-run `update` under the lesson lock and are listed
in `self.controls` for the tests); readouts via `self.readout(markdown)`, whose `.content` you may set
with `self.show(handle, markdown)` (math rendered). The scene must depend only on the controls and
`self.t`, never on exercise parameters. No math in drawing: compute with screwcore, then assign.
"""

from __future__ import annotations

import threading
import time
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
    text: ClassVar[str] = ""
    exercises: ClassVar[tuple[Exercise, ...]] = ()
    duration: ClassVar[float] = 0.0
    camera: ClassVar[tuple[tuple[float, ...], tuple[float, ...]]] = ((3.0, -4.0, 2.5), (0.0, 0.0, 0.0))
    grid: ClassVar[bool] = True

    def __init__(self, scene, gui, root: str = "/lesson", guard: Callable | None = None, animate: bool = False):
        self.scene = scene
        self.gui = gui
        self.root = root.rstrip("/")
        self.lock = threading.RLock()
        self.controls: list[Any] = []
        self.t = 0.0
        self.closed = False
        self._guard = guard or (lambda fn: fn)
        self._gui_handles: list[Any] = []
        self._thread: threading.Thread | None = None
        self.root_frame = scene.add_frame(self.root, show_axes=False)
        if self.grid:
            scene.add_grid(self.name("grid"), width=8.0, height=8.0, cell_size=0.5, section_size=1.0)
            scene.add_frame(self.name("world"), axes_length=0.6, axes_radius=0.012)
        with self.lock:
            self.build()
            if self.duration > 0:
                self.time_slider = self.slider("time", 0.0, 1.0, 0.005, 0.0, hint="position along the motion")
                self.playing = self.checkbox("play", animate, hint="animate the motion")
            self.update()
        if self.duration > 0 and animate:
            self._thread = threading.Thread(target=self._play, name=f"lesson-{self.id}", daemon=True)
            self._thread.start()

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

    def _play(self) -> None:
        dt = 1.0 / 30.0
        while not self.closed:
            time.sleep(dt)
            try:
                if self.playing.value and not self.closed:
                    self.time_slider.value = (float(self.time_slider.value) + dt / self.duration) % 1.0
            except Exception:  # the tab went away mid-update
                if self.closed:
                    return

    def close(self) -> None:
        """Stop the animation and remove every node and control this lesson created."""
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
