"""Learner records inside the App, driven by stand-in browsers over the websocket: a learner per browser
(its key in localStorage), the default learner for a browser that keeps nothing, "Who is learning?" with
names and PINs, progress on the lesson and contents pages, Continue on the home screen, hostile names shown
as text, and a records fault told once to each tab."""

from __future__ import annotations

import io
import sqlite3
import time

import numpy as np
import pytest

from screwlab.learners import STORAGE_KEY, markdown_text, printable
from screwlab.lessons import catalog
from screwlab.lessons.latexfmt import typed
from screwlab.records import FILE_NAME, Records
from screwlab.testing import FakeBrowser, wait_for


@pytest.fixture
def file_app(make_app, tmp_path):
    """make_app with learner records in a file of its own (or the given Records)."""

    def make(records: Records | None = None):
        return make_app(records=records or Records(tmp_path / FILE_NAME, out=io.StringIO()))

    return make


def open_page(app, client, key, **params):
    return app.open(client, key, **params)


def solve(browser, view, right: bool = True, text: str | None = None):
    """Type an answer into an exercise and press Check, in the browser; wait for the verdict."""
    if text is None:
        answer = np.asarray(view.exercise.answer(view.params), dtype=float)
        text = typed(answer if right else np.full(answer.shape, 12345.6), 10)
    view.feedback.content = ""
    browser.set_gui(view.answer, text)
    browser.set_gui(view.check_button, True)
    return wait_for(lambda: view.feedback.content)


def again_views(app, client, lesson_id):
    """The exercise views of a lesson opened again in the tab (to solve the rest)."""
    return open_page(app, client, "lesson", id=lesson_id).exercises[1:]


def home_texts(browser) -> tuple[list[str], list[str]]:
    """(button labels, markdown contents) of the tab's home panel as the browser has it, once all of it has
    arrived (its last line says where progress is kept)."""
    wait_for(lambda: any(m.startswith("Progress is") for m in browser.markdown()))
    return [b["label"] for b in browser.find("button")], browser.markdown()


def test_each_browser_is_its_own_learner_and_sees_only_its_progress(file_app):
    app = file_app()
    ada_storage, ben_storage = {}, {}
    ba, ca = app.tab(ada_storage)
    bb, cb = app.tab(ben_storage)
    wait_for(lambda: STORAGE_KEY in ada_storage and STORAGE_KEY in ben_storage)
    assert set(ada_storage) == {STORAGE_KEY} and set(ben_storage) == {STORAGE_KEY}
    assert ada_storage[STORAGE_KEY] != ben_storage[STORAGE_KEY]
    assert app.learner(ca).id != app.learner(cb).id
    page = open_page(app, ca, "lesson", id="pitch", seed=4)
    assert "Correct" in solve(ba, page.exercises[0])
    assert "Not yet" in solve(ba, page.exercises[1], right=False)
    # Ben, on the same server: nothing solved
    ben = open_page(app, cb, "lesson", id="pitch")
    assert not ben.exercises[0].folder.label.endswith("✓") and "0 of 3 exercises solved here" in ben.progress_md.content
    ben_menu = open_page(app, cb, "lessons")
    assert ben_menu.buttons["pitch"].label == "3. " + catalog.get("pitch").title and not ben_menu.solved_lines
    # Ada in a new tab of her browser (a reload): solved, and the home screen offers to continue there
    ba2, ca2 = app.tab(ada_storage)
    assert app.learner(ca2).id == app.learner(ca).id
    labels, texts = home_texts(ba2)
    assert labels[0] == "Continue: lesson 3"  # Continue comes first
    assert any("1 of 3 solved (1)" in t and "exercise 2" in t for t in texts)
    menu = open_page(app, ca2, "lessons")
    assert menu.buttons["pitch"].label == "3. " + catalog.get("pitch").title
    assert menu.solved_lines["pitch"].content == f"1 of 3 solved: ✓ 1. {catalog.get('pitch').exercises[0].title}"
    again = open_page(app, ca2, "lesson", id="pitch")
    assert again.exercises[0].folder.label.endswith("✓") and not again.exercises[1].folder.label.endswith("✓")
    # Ben's home screen: he opened lesson 3 too, and has solved nothing there
    bb2, _ = app.tab(ben_storage)
    assert home_texts(bb2)[0][0] == "Continue: lesson 3"
    assert any("0 of 3 solved in this lesson, 0 of" in t for t in home_texts(bb2)[1])
    # a browser that never opened a lesson starts at lesson 1
    bc, _ = app.tab({})
    assert home_texts(bc)[0][0] == "Start: lesson 1"
    # all solved: the contents page ticks the lesson
    for view in again_views(app, ca2, "pitch"):
        solve(ba2, view)
    menu = open_page(app, ca2, "lessons")
    assert menu.buttons["pitch"].label == "✓ 3. " + catalog.get("pitch").title
    assert menu.solved_lines["pitch"].content.startswith("3 of 3 solved: ✓ 1. ")


def test_continue_opens_the_lesson_at_the_exercise_the_learner_was_on(file_app):
    app = file_app()
    storage = {}
    b, c = app.tab(storage)
    page = open_page(app, c, "lesson", id="twists")
    b.set_gui(page.exercises[2].hint_button, True)  # the learner works on exercise 3
    wait_for(lambda: page.exercises[2].hint.visible)
    home = open_page(app, c, "home")
    assert home.resume.label == "Continue: lesson 2" and home.resume.params == {
        "id": "twists",
        "exercise": "axis-point",
    }
    b.set_gui(home.continue_button, True)
    lesson = wait_for(lambda: app.page(c) if app.page(c).key == "lesson" else None)
    assert lesson.lesson_cls.id == "twists"
    assert [v.folder._impl.props.expand_by_default for v in lesson.exercises] == [False, False, True]
    # the hint was recorded for this learner
    (work,) = [a for a in app.records.activity() if a.learner.id == app.learner(c).id]
    assert (work.lesson, work.exercise, work.hints, work.attempts) == ("twists", "axis-point", 1, 0)


def test_a_scene_move_in_the_browser_puts_the_learner_at_the_scene(file_app):
    app = file_app()
    b, c = app.tab({})
    page = open_page(app, c, "lesson", id="velocity-field")
    assert app.records.place(app.learner(c)).params == {"id": "velocity-field", "section": "text"}
    slider = next(h for h in page.lesson.controls if hasattr(h, "step"))
    slider.value = slider.min  # an assignment on the server: not the learner
    assert app.records.place(app.learner(c)).params["section"] == "text"
    b.set_gui(slider, slider.max)  # moved by the learner
    wait_for(lambda: app.records.place(app.learner(c)).params.get("section") == "scene")


def test_a_browser_that_keeps_nothing_is_the_default_learner(file_app):
    app = file_app()
    _, c1 = app.tab(None)  # localStorage blocked
    _, c2 = app.tab(None)
    assert app.learner(c1).id == app.learner(c2).id == "default"


def test_a_browser_that_never_answers_does_not_hold_up_other_tabs(file_app):
    app = file_app()
    app.learners.timeout = 2.0
    silent = FakeBrowser(app.server.get_port(), answer_storage=False)
    try:
        wait_for(lambda: app.server.get_clients())  # connected: its tab now waits for the browser's answer
        t0 = time.monotonic()
        _, c = app.tab({})  # served while the silent tab waits for its answer
        assert time.monotonic() - t0 < 1.5 and app.page(c).key == "home"
        wait_for(lambda: len(app.pages) == 2, timeout=10)
        (sid,) = set(app.pages) - {c.client_id}
        assert app.learners._tabs[sid][1].id == "default"
    finally:
        silent.close()


def sign_in(browser, app, client, name: str, pin: str = ""):
    home = app.page(client)
    browser.set_gui(home.name_field, name)
    browser.set_gui(home.pin_field, pin)
    browser.set_gui(home.sign_in_button, True)
    return home


def test_who_is_learning_names_a_learner_and_a_pin_keeps_others_out(file_app):
    app = file_app()
    ada_storage, ben_storage = {}, {}
    ba, ca = app.tab(ada_storage)
    anonymous = app.learner(ca)
    page = open_page(app, ca, "lesson", id="pitch", seed=2)
    solve(ba, page.exercises[0])
    open_page(app, ca, "home")
    old = sign_in(ba, app, ca, "Ada", "2468")
    home = wait_for(lambda: app.page(ca) if app.page(ca) is not old else None)
    ada = app.learner(ca)
    assert ada.id == anonymous.id and ada.name == "Ada" and ada.has_pin  # the browser's work came along
    assert home.who_text.content == "Learning now: **Ada** (with a PIN)" and home.leave_button is not None
    assert old.pin_field.value == ""  # the PIN does not stay on the screen
    wait_for(lambda: any(n["color"] == "green" and "Ada" in n["title"] for n in ba.notifications))

    bb, cb = app.tab(ben_storage)
    ben = app.learner(cb)
    for pin, said in (("", "that name has a PIN: type it"), ("1111", "wrong PIN")):
        home_b = sign_in(bb, app, cb, "ada", pin)
        wait_for(lambda said=said, home_b=home_b: markdown_text(said) in home_b.who_feedback.content)
        assert app.learner(cb).id == ben.id and app.page(cb) is home_b
    sign_in(bb, app, cb, "ADA", "2468")
    wait_for(lambda: app.learner(cb).id == ada.id)
    assert ("pitch", "pitch") in app.records.solved(app.learner(cb))
    # that browser now learns as Ada, in a new tab too; "Someone else is learning" lets it go
    bb2, cb2 = app.tab(ben_storage)
    assert app.learner(cb2).id == ada.id
    home = app.page(cb2)
    bb2.set_gui(home.leave_button, True)
    wait_for(lambda: app.learner(cb2).id not in (ada.id, ben.id))
    assert app.learner(cb2).name is None and ("pitch", "pitch") in app.records.solved(ada)


def rendered(markdown: str) -> tuple[set[str], str]:
    """(the elements, the text) of `markdown` rendered as the panel does: CommonMark with raw HTML allowed."""
    from html.parser import HTMLParser

    from markdown_it import MarkdownIt

    class Collect(HTMLParser):
        def __init__(self):
            super().__init__(convert_charrefs=True)
            self.tags, self.text = set(), []

        def handle_starttag(self, tag, attrs):
            self.tags.add(tag)

        def handle_data(self, data):
            self.text.append(data)

    c = Collect()
    c.feed(MarkdownIt("commonmark", {"html": True}).enable("table").render(markdown))
    return c.tags, "".join(c.text)


HOSTILE_NAME = "<img src=x onerror=alert(1)>**b**\x1b[2J"


def test_hostile_names_and_answers_are_shown_as_text(file_app):
    app = file_app()
    b, c = app.tab({})
    old = sign_in(b, app, c, HOSTILE_NAME)
    home = wait_for(lambda: app.page(c) if app.page(c) is not old else None)
    assert app.learner(c).name == HOSTILE_NAME
    shown = home.who_text.content
    tags, text = rendered(shown)
    assert printable(HOSTILE_NAME) in text and "\x1b" not in text  # the characters typed, the escape visible
    assert tags <= {"p", "strong", "span"} and markdown_text(HOSTILE_NAME) in shown  # (strong: the page's own)
    page = open_page(app, c, "lesson", id="pitch")
    assert "<img" not in page.progress_md.content and markdown_text(HOSTILE_NAME) in page.progress_md.content
    answer = "'); DROP TABLE answers;-- <script>alert(1)</script>\x00"
    verdict = solve(b, page.exercises[0], text=answer)
    assert "<script" not in verdict and "DROP" not in verdict
    assert app.records.answers(app.learner(c))[-1][2] == answer
    assert printable("a\x1bb\u202ec") == "a\\x1bb\\u202ec"


def test_a_records_fault_is_told_once_to_each_tab_and_the_app_goes_on(file_app, tmp_path):
    path = tmp_path / FILE_NAME
    records = Records(path, busy_s=0.1, out=io.StringIO())
    app = file_app(records)
    b1, c1 = app.tab({})
    page = open_page(app, c1, "lesson", id="pitch")
    solve(b1, page.exercises[0])
    assert b1.notifications == []
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("BEGIN IMMEDIATE")  # the database is locked (another process)
    try:
        b2, c2 = app.tab({})  # its new learner is kept in memory: the fault is told here first
        wait_for(lambda: records.in_memory)
        page2 = open_page(app, c2, "lesson", id="pitch")
        solve(b2, page2.exercises[0])
        solve(b1, page.exercises[1], right=False)
        b3, _ = app.tab({})
        time.sleep(0.3)
        for b in (b1, b2, b3):
            notes = [n for n in b.notifications if n["color"] == "yellow"]
            assert len(notes) == 1 and "locked" in notes[0]["body"], b.notifications
        assert ("pitch", "pitch") in app.records.solved(app.learner(c2))  # going on, in memory
    finally:
        other.execute("ROLLBACK")
        other.close()
    assert records.flush()
    with sqlite3.connect(path) as db:
        assert db.execute("SELECT count(*) FROM answers").fetchone()[0] == 3


def test_an_unwritable_data_directory_is_told_on_connect(file_app, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    app = file_app(Records(blocker / "d" / FILE_NAME, out=io.StringIO()))
    b, c = app.tab({})
    wait_for(lambda: b.notifications)
    time.sleep(0.2)
    assert len(b.notifications) == 1 and "cannot write" in b.notifications[0]["body"]
    home = app.page(c)
    assert "kept in memory" in home.where.content
    page = open_page(app, c, "lesson", id="pitch")
    assert "Correct" in solve(b, page.exercises[0])
    assert len(b.notifications) == 1
