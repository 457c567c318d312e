"""The lessons' two app pages: the table of contents ("lessons") and one lesson ("lesson", id=...).

Importing this module registers both (app.server imports it when the app starts).
"""

from __future__ import annotations

import html

import numpy as np

from screwlab.learners import markdown_text
from screwlab.page import Page, register_page

from . import catalog, conventions, progress
from .exercise import Exercise
from .lesson import Lesson


def _safe(markdown_with_latex: str) -> str:
    """Render trusted markdown+LaTeX (lesson text, prompts, feedback built from our own strings), with the
    `{lesson:ID}` references numbered."""
    return catalog.render(markdown_with_latex)


@register_page
class LessonMenuPage(Page):
    """The table of contents: one button per lesson, with the learner's progress in it (k of n solved, which)."""

    key = "lessons"
    title = "Lessons"
    control_width = "large"  # the lessons' titles whole, not cut at the button's end
    menu = True
    order = 50
    description = "A self-study course in screw theory, with live scenes and checked exercises."

    def __init__(self, client, app=None, **params):
        super().__init__(client, app, **params)
        self.progress = progress.for_tab(client, app)
        self.buttons: dict[str, object] = {}
        self.solved_lines: dict[str, object] = {}
        with self.panel:
            self.gui.add_markdown(
                "**A course in screw theory.** Every lesson has a live scene, controls and exercises whose "
                f"answers are checked. Progress: {self.progress.summary()}."
            )
            for cls in catalog.lessons():
                done, total = self.progress.count(cls.id)
                mark = "✓ " if total and done == total else ""  # (in front: a long title is cut at the end)
                b = self.gui.add_button(f"{mark}{cls.number}. {cls.title}", hint=cls.summary or None)
                self.on(b, lambda _, i=cls.id: self.open_lesson(i))
                self.buttons[cls.id] = b
                if done:
                    which = [f"✓ {i}. {cls.exercises[i - 1].title}" for i in self.progress.which(cls.id)]
                    line = f"{done} of {total} solved: " + " · ".join(which)
                    self.solved_lines[cls.id] = self.gui.add_markdown(line)

    def open_lesson(self, lesson_id: str) -> None:
        if self.app is None:
            raise RuntimeError("no app to open the lesson with")
        self.app.open(self.client, "lesson", id=lesson_id)


class ExerciseView:
    """One exercise in the panel: prompt, answer field, Check, New numbers, Hint, Solution."""

    def __init__(self, page: LessonPage, index: int, exercise: Exercise, expand: bool = False):
        self.page, self.exercise, self.index = page, exercise, index
        gui = page.gui
        self.folder = gui.add_folder(self._label(), expand_by_default=expand)
        with self.folder:
            self.prompt = gui.add_markdown("")
            self.answer = gui.add_text("answer", "", hint="a number, (x, y, z) vector or [a b; c d] matrix")
            self.check_button = page.on(gui.add_button("Check"), lambda _: self.check())
            self.feedback = gui.add_markdown("")
            self.new_button = page.on(gui.add_button("New numbers"), lambda _: self.new_numbers())
            self.hint_button = page.on(gui.add_button("Hint"), lambda _: self.reveal("hint"))
            self.solution_button = page.on(gui.add_button("Solution"), lambda _: self.reveal("solution"))
            self.hint = gui.add_markdown("", visible=False)
            self.solution = gui.add_markdown("", visible=False)
        self.new_numbers()

    def _label(self) -> str:
        solved = self.page.progress.is_solved(self.page.lesson_cls.id, self.exercise.key)
        return f"Exercise {self.index + 1}: {self.exercise.title}" + (" ✓" if solved else "")

    def new_numbers(self) -> None:
        ex = self.exercise
        self.params = ex.params(self.page.rng)
        self.prompt.content = _safe(ex.prompt(self.params) + f"\n\nType {ex.expected(self.params)}.")
        self.hint.content = _safe("**Hint.** " + ex.hint(self.params))
        self.solution.content = _safe("**Solution.** " + ex.solution(self.params))
        self.hint.visible = self.solution.visible = False
        self.feedback.content = ""
        self.answer.value = ""

    def check(self):
        """Check the typed answer; record it (committed before the verdict shows) and show the verdict."""
        typed = self.answer.value
        fb = self.exercise.check(typed, self.params)
        lesson, key = self.page.lesson_cls.id, self.exercise.key
        self.page.progress.visit(lesson, "exercises", key)
        self.page.progress.check(lesson, key, typed, self.params, fb.correct)
        self.feedback.content = _safe(("**✓** " if fb.correct else "✗ ") + fb.message)
        if fb.correct:
            self.folder.label = self._label()
            self.page.show_progress()
        return fb

    def reveal(self, kind: str) -> None:
        """Show the hint or the solution ('hint' / 'solution'), and record that it was opened."""
        lesson, key = self.page.lesson_cls.id, self.exercise.key
        self.page.progress.visit(lesson, "exercises", key)
        self.page.progress.reveal(lesson, key, kind)
        (self.hint if kind == "hint" else self.solution).visible = True


@register_page
class ConventionsPage(Page):
    """The course's symbols and conventions (lessons.conventions), with a way back to the lesson."""

    key = "conventions"
    title = "Conventions and symbols"
    control_width = "large"

    def __init__(self, client, app=None, back: str | None = None, **params):
        super().__init__(client, app, back=back, **params)
        self.back = catalog.get(back) if back else None
        with self.panel:
            if self.back is not None:
                label = f"◀ back to {self.back.number}. {self.back.title}"
                self.back_button = self.on(self.gui.add_button(label), lambda _: self.go_back())
            self.contents_button = self.on(self.gui.add_button("Contents"), lambda _: self._open("lessons"))
            self.table = self.gui.add_markdown(_safe(conventions.markdown()))

    def _open(self, key: str, **params) -> None:
        if self.app is None:
            raise RuntimeError("no app to open pages with")
        self.app.open(self.client, key, **params)

    def go_back(self) -> None:
        self._open("lesson", id=self.back.id)


@register_page
class LessonPage(Page):
    """One lesson: navigation, progress, the text, the scene's controls and the exercises. `exercise` (a key)
    opens that exercise's folder (the home screen's Continue); the first one's otherwise."""

    key = "lesson"
    title = "Lesson"
    control_width = "large"  # a reading column, not viser's narrow default

    def __init__(
        self, client, app=None, id: str | None = None, seed: int | None = None, exercise: str | None = None, **params
    ):
        self.lesson_cls: type[Lesson] = catalog.get(id or catalog.lessons()[0].id)
        self.title = f"Lesson {self.lesson_cls.number}: {self.lesson_cls.title}"
        super().__init__(client, app, id=self.lesson_cls.id, **params)
        self.rng = np.random.default_rng(seed)
        self.progress = progress.for_tab(client, app)
        keys = [e.key for e in self.lesson_cls.exercises]
        current = keys.index(exercise) if exercise in keys else 0
        self.progress.visit(self.lesson_cls.id, "exercises" if exercise in keys else "text", exercise)
        self.previous, self.next = catalog.neighbours(self.lesson_cls.id)
        self.lesson: Lesson | None = None
        with self.panel:
            self.contents_button = self.on(self.gui.add_button("Contents"), lambda _: self.go("lessons"))
            self.conventions_button = self.on(
                self.gui.add_button("Conventions and symbols", hint="what every symbol of the course means"),
                lambda _: self.go("conventions", back=self.lesson_cls.id),
            )
            if self.previous is not None:
                label = f"◀ {self.previous.number}. {self.previous.title}"
                self.previous_button = self.on(self.gui.add_button(label), lambda _: self.go_lesson(self.previous))
            if self.next is not None:
                label = f"{self.next.number}. {self.next.title} ▶"
                self.next_button = self.on(self.gui.add_button(label), lambda _: self.go_lesson(self.next))
            self.progress_md = self.gui.add_markdown("")
            tabs = self.gui.add_tab_group()
            with tabs.add_tab("Text"):
                self.needs = self.gui.add_markdown(_safe(catalog.needs_line(self.lesson_cls)))
                self.need_buttons = {
                    i: self.on(
                        self.gui.add_button(
                            f"{catalog.get(i).number}. {catalog.get(i).title}", hint="open that lesson"
                        ),
                        lambda _, i=i: self.go("lesson", id=i),
                    )
                    for i in self.lesson_cls.needs
                }
                self.text = self.gui.add_markdown(_safe(self.lesson_cls.text))
            with tabs.add_tab("Scene"):
                self.lesson = self.lesson_cls(
                    self.scene, self.gui, root=self.name("scene"), guard=self._scene_guard, animate=True
                )
            with tabs.add_tab("Exercises"):
                self.exercises = [
                    ExerciseView(self, i, e, expand=i == current) for i, e in enumerate(self.lesson_cls.exercises)
                ]
        self.show_progress()
        if self.lesson.duration > 0:  # the animation runs on the app's clock while "play" is ticked
            self.on(self.lesson.playing, lambda _: self.sync_clock())
        try:
            client.camera.position = self.lesson_cls.camera[0]  # (moves look_at along: set it after)
            client.camera.look_at = self.lesson_cls.camera[1]
        except Exception:  # a test stand-in for a tab may have no camera
            pass

    def _scene_guard(self, fn):
        """The page's guard for the lesson's controls; a move made in the browser puts the learner at the scene."""

        def moved(*args):
            if args and getattr(args[0], "client", None) is not None:
                self.progress.visit(self.lesson_cls.id, "scene")
            return fn(*args)

        return self.guard(moved)

    def show_progress(self) -> None:
        n = len(catalog.lessons())
        i = [c.id for c in catalog.lessons()].index(self.lesson_cls.id) + 1
        who = self.progress.learner.name
        self.progress_md.content = html.escape(f"Lesson {i} of {n} · {self.progress.summary(self.lesson_cls.id)}") + (
            f" · {markdown_text(who)}" if who else ""
        )

    def go(self, key: str, **params) -> None:
        if self.app is None:
            raise RuntimeError("no app to open pages with")
        self.app.open(self.client, key, **params)

    def go_lesson(self, cls: type[Lesson]) -> None:
        self.go("lesson", id=cls.id)

    def sync_clock(self) -> None:
        """Play the lesson's motion while its "play" checkbox is ticked: a frame every lesson.frame_time s
        on the app's one clock (a tab left idle for IDLE_PAUSE s pauses it; see Page.start_clock)."""
        if self.lesson.playing.value and not self.closed:
            dt = self.lesson.frame_time
            self.start_clock(dt, lambda: self.lesson.advance(dt), on_idle=self.pause)
        else:
            self.stop_clock()

    def pause(self) -> None:
        self.lesson.playing.value = False

    def close(self) -> None:
        self.closed = True
        self.stop_clock()
        if self.lesson is not None:
            self.lesson.close()
        super().close()
