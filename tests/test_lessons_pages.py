"""The lesson pages inside the real App (a stand-in tab drives them), the export and the CLI."""

from __future__ import annotations

import base64
import contextlib
import io
import re

import msgspec
import pytest
import zstandard

from screwlab import viser_adapter
from screwlab.lessons import catalog
from screwlab.lessons.export import NOTE, export_lesson
from screwlab.lessons.latexfmt import typed
from screwlab.page import PAGES


class Tab:
    """A browser tab stand-in: the server's scene and GUI, a client id, collected notifications."""

    def __init__(self, server, client_id=1):
        self.scene, self.gui, self.client_id = server.scene, server.gui, client_id
        self.notes = []

    def add_notification(self, **kw):
        self.notes.append(kw)

    def atomic(self):
        return contextlib.nullcontext()

    def flush(self):
        pass


def click(handle):
    for cb in list(handle._impl.update_cb):
        cb(None)


@pytest.fixture(scope="module")
def app():
    from screwlab.server import App

    with contextlib.redirect_stdout(io.StringIO()):
        a = App(port=0)
    yield a
    with contextlib.redirect_stdout(io.StringIO()):
        a.stop()


def test_pages_are_registered_and_listed_on_home(app):
    assert PAGES["lessons"].menu and "lesson" in PAGES
    tab = Tab(app.server, 11)
    home = app.open(tab, "home")
    assert "lessons" in home.buttons


def test_menu_lists_every_lesson_and_opens_one(app):
    tab = Tab(app.server, 12)
    menu = app.open(tab, "lessons")
    assert list(menu.buttons) == [c.id for c in catalog.lessons()]
    click(menu.buttons["twists"])
    page = app.page(tab)
    assert page.key == "lesson" and page.lesson_cls.id == "twists"
    assert not tab.notes


def test_lesson_page_exercise_progress_and_navigation(app):
    tab = Tab(app.server, 13)
    page = app.open(tab, "lesson", id="twists", seed=3)
    assert "<math" in page.text.content and "$" not in re.sub(r"<math.*?</math>", "", page.text.content)
    assert page.lesson.controls and app.server.scene.get_handle_by_name(page.name("scene")) is not None
    view = page.exercises[0]
    first = view.prompt.content
    # a wrong answer: feedback, no progress
    view.answer.value = "(1, 2, 3, 4, 5, 6)"
    click(view.check_button)
    assert "Not yet" in view.feedback.content and "0 of 3 exercises solved here" in page.progress_md.content
    # unreadable input is reported, never evaluated, and cannot inject HTML
    view.answer.value = "<img src=x onerror=alert(1)>"
    click(view.check_button)
    assert "Could not read" in view.feedback.content and "<img" not in view.feedback.content
    # hint and solution are hidden until asked for
    assert not view.hint.visible and not view.solution.visible
    click(view.hint_button)
    click(view.solution_button)
    assert view.hint.visible and view.solution.visible
    # the right answer
    view.answer.value = typed(view.exercise.answer(view.params), 10)
    click(view.check_button)
    assert "Correct" in view.feedback.content
    assert "1 of 3 exercises solved here" in page.progress_md.content and view.folder.label.endswith("✓")
    # new numbers: a new prompt, answer field and reveals reset
    for _ in range(5):
        click(view.new_button)
        if view.prompt.content != first:
            break
    assert view.prompt.content != first and view.answer.value == "" and not view.solution.visible
    # a control drives the scene through the page
    page.lesson.rate.value = 1.0
    assert not tab.notes
    # next lesson, then contents; progress stays with the tab
    old_line = page.lesson.axis.lines
    click(page.next_button)
    nxt = app.page(tab)
    assert nxt.lesson_cls.id == "pitch" and viser_adapter.is_removed(old_line) and page.lesson.closed
    assert "1 of" in nxt.progress_md.content
    click(nxt.previous_button)
    assert app.page(tab).lesson_cls.id == "twists"
    click(app.page(tab).contents_button)
    menu = app.page(tab)
    assert menu.key == "lessons" and menu.buttons["twists"].label.startswith("2. Twists")


def test_first_and_last_lessons_have_one_neighbour(app):
    tab = Tab(app.server, 14)
    first = app.open(tab, "lesson", id=catalog.lessons()[0].id)
    assert not hasattr(first, "previous_button") and hasattr(first, "next_button")
    last = app.open(tab, "lesson", id=catalog.lessons()[-1].id)
    assert hasattr(last, "previous_button") and not hasattr(last, "next_button")
    with pytest.raises(ValueError, match="no lesson"):
        app.open(tab, "lesson", id="no-such-lesson")


def test_animated_lesson_opens_paused_plays_and_stops_on_close(app):
    import time

    tab = Tab(app.server, 15)
    page = app.open(tab, "lesson", id="chasles")
    assert not page.playing and not page.lesson.playing.value  # an idle tab costs nothing
    t0 = page.lesson.time_slider.value
    page.lesson.playing.value = True  # play: the page's clock moves the lesson on
    assert page.playing
    deadline = time.time() + 5
    while page.lesson.time_slider.value == t0 and time.time() < deadline:
        time.sleep(0.05)
    assert page.lesson.time_slider.value != t0
    page.lesson.playing.value = False  # pausing stops the clock
    assert not page.playing
    t1 = page.lesson.time_slider.value
    time.sleep(0.2)
    assert page.lesson.time_slider.value == t1
    page.lesson.playing.value = True  # and playing again starts it
    assert page.playing
    app.open(tab, "home")
    assert not page.playing and page.closed


def _recording(html: str) -> dict:
    data = base64.b64decode(re.search(r'__VISER_EMBED_DATA__="([^"]+)"', html).group(1))
    inner = zstandard.ZstdDecompressor().decompress(data[8:], max_output_size=int.from_bytes(data[:8], "little"))
    n = int.from_bytes(inner[:8], "little")
    return msgspec.msgpack.decode(inner[8 : 8 + n])


@pytest.mark.parametrize("lesson_id", ["chasles", "twists", "newton-euler"])
def test_export_writes_one_offline_file(tmp_path, lesson_id):
    path = export_lesson(lesson_id, tmp_path / f"{lesson_id}.html")
    html = path.read_text(encoding="utf-8")
    assert path.stat().st_size > 100_000 and NOTE in html and f"screwlab lesson {lesson_id}" in html
    assert "{lesson:" not in html and "You need" in html
    assert not re.search(r"""(src|href)=["']https?://""", html), "the export must not load anything online"
    rec = _recording(html)
    if catalog.get(lesson_id).duration > 0:
        assert rec["durationSeconds"] > 0 and len(rec["messages"]) > 50  # the animation is recorded
    else:
        assert len(rec["messages"]) > 5


def test_cli_lists_and_exports(tmp_path, capsys):
    from screwlab import cli

    if "export" not in cli.build_parser().format_help():
        pytest.skip("the lesson subcommands are not in app/cli.py yet")
    assert cli.main(["lessons"]) == 0
    out = capsys.readouterr().out
    for c in catalog.lessons():
        assert c.id in out and c.title in out
    target = tmp_path / "x.html"
    assert cli.main(["export", "pitch", "-o", str(target)]) == 0 and target.stat().st_size > 100_000
    assert cli.main(["export", "nope", "-o", str(target)]) == 2
    assert "no lesson" in capsys.readouterr().err


def test_animation_stops_when_the_tab_disconnects(app):
    tab = Tab(app.server, 16)
    page = app.open(tab, "lesson", id="chasles")
    page.lesson.playing.value = True
    assert page.playing
    app._forget(16)  # what the app does when viser says the tab went away
    assert not page.playing and page.closed and app.page(16) is None


def test_a_lesson_opens_with_its_needs_and_a_way_to_the_conventions(app):
    tab = Tab(app.server, 17)
    page = app.open(tab, "lesson", id="statics")
    assert "You need" in page.needs.content
    assert set(page.need_buttons) == set(catalog.get("statics").needs)
    assert "lesson " in page.text.content and "{lesson:" not in page.text.content  # references numbered
    click(page.need_buttons["jacobian"])
    assert app.page(tab).lesson_cls.id == "jacobian"
    click(app.page(tab).conventions_button)
    conv = app.page(tab)
    assert conv.key == "conventions" and "<math" in conv.table.content and "Colours" in conv.table.content
    click(conv.back_button)
    assert app.page(tab).lesson_cls.id == "jacobian" and not tab.notes


def test_lessons_and_their_contents_read_in_a_wide_panel(app, monkeypatch):
    widths = []
    monkeypatch.setattr(type(app), "_theme", staticmethod(lambda client, width: widths.append(width)))
    tab = Tab(app.server, 18)
    app.open(tab, "home")
    app.open(tab, "lesson", id="twists")
    app.open(tab, "lesson", id="pitch")  # no change between lessons
    app.open(tab, "conventions", back="pitch")
    app.open(tab, "lessons")  # the contents too: a lesson's whole title fits its button
    app.open(tab, "home")
    assert widths == ["large", "medium"]


def test_screwlab_lesson_takes_a_number_as_lessons_prints_it(monkeypatch, capsys):
    from screwlab import cli
    from screwlab.lessons import cli as lesson_cli

    opened = []
    monkeypatch.setattr(lesson_cli, "serve", lambda args, page, params: opened.append((page, params)) or 0)
    assert cli.main(["lesson", "3"]) == 0 and opened[-1] == ("lesson", {"id": "pitch"})
    assert cli.main(["lesson", "03"]) == 0 and opened[-1] == ("lesson", {"id": "pitch"})
    assert cli.main(["lesson", "pitch"]) == 0 and opened[-1] == ("lesson", {"id": "pitch"})
    assert cli.main(["lessons"]) == 0
    assert "  3  pitch" in capsys.readouterr().out
    assert cli.main(["lesson", "99"]) == 2
    assert "no lesson number 99" in capsys.readouterr().err
