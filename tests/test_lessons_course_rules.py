"""Rules of the course as a whole (issue 17): numbering and order, "you need" lines and backward references
only, headed steps each with a display equation, one symbol one meaning, fresh numbers that never make a
question trivial, and every colour a lesson's text names drawn in its scene."""

from __future__ import annotations

import colorsys
import re
from pathlib import Path

import numpy as np
import pytest

from screwlab import viser_adapter
from screwlab.lessons import catalog, conventions, mathtext
from screwlab.lessons.course import __path__ as COURSE_PATH
from tests.test_lessons import _values

LESSONS = catalog.lessons()
EXERCISES = [(cls, ex) for cls in LESSONS for ex in cls.exercises]
FRESH_DRAWS = 500


def _ids(x):
    return x.id if isinstance(x, type) else getattr(x, "key", None)


def _exercise_texts(ex, draws: int = 8):
    rng = np.random.default_rng(17)
    for _ in range(draws):
        p = ex.params(rng)
        yield from (ex.prompt(p), ex.hint(p), ex.solution(p))


def _all_texts(cls):
    yield cls.text
    for ex in cls.exercises:
        yield ex.title
        yield from _exercise_texts(ex)


def test_the_course_is_numbered_one_to_n_in_files_named_by_number():
    assert [c.number for c in LESSONS] == list(range(1, len(LESSONS) + 1))
    for cls in LESSONS:
        module = cls.__module__.rsplit(".", 1)[-1]
        assert re.fullmatch(rf"l{cls.number:02d}_[a-z0-9_]+", module), (cls.id, module)
    files = sorted(p.name for p in Path(COURSE_PATH[0]).glob("l[0-9][0-9]_*.py"))
    assert len(files) == len(LESSONS)


def test_the_four_new_lessons_sit_where_they_belong():
    n = {c.id: c.number for c in LESSONS}
    assert n["lines-brackets"] == n["adjoint"] + 1
    assert n["singularities"] < n["inverse-kinematics"] < n["wrenches"]
    assert n["chain-dynamics"] < n["newton-euler"] < n["grasping"]
    assert n["stewart-platform"] < n["closed-chains"] < n["interpolation"]


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_a_lesson_opens_with_what_it_needs(cls):
    line = catalog.needs_line(cls)
    assert line.startswith("**You need:**"), cls.id
    for i in cls.needs:
        assert catalog.get(i).number < cls.number, f"{cls.id} needs the later lesson {i}"
    if cls.number > 1:
        assert cls.needs, f"{cls.id} builds on no earlier lesson?"


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_references_point_back_and_are_never_written_as_numbers(cls):
    for text in _all_texts(cls):
        assert not re.search(r"\b[Ll]essons? \d", text), f"{cls.id}: write {{lesson:ID}}, not a number: {text[:80]}"
        assert not re.search(r"(^|[.!?]\s+)\{lesson:", text.strip()), f"{cls.id}: a sentence starts {{Lesson:…}}"
        for ref in catalog.references(text):
            assert catalog.get(ref).number < cls.number, f"{cls.id} refers forward to {ref}"
        catalog.expand(text)


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_the_text_comes_in_headed_steps_each_with_a_display_equation(cls):
    sections = re.split(r"^### +(.+)$", cls.text, flags=re.MULTILINE)
    titles, bodies = sections[1::2], sections[2::2]
    steps = [(t, b) for t, b in zip(titles, bodies) if t.strip() != "In the scene"]
    assert len(steps) >= 2, f"{cls.id}: break the text into headed steps"
    assert "In the scene" in [t.strip() for t in titles], f"{cls.id}: a closing 'In the scene' step"
    for title, body in steps:
        assert any(display for _, display in mathtext.fragments(body)), f"{cls.id}: step {title!r} has no $$…$$"
    assert len(sections[0].strip()) < 900, f"{cls.id}: the introduction before the first step is long"


def test_lesson_one_is_qualitative():
    text = catalog.get("chasles").text
    for tex in (r"[S]", r"e^{", r"\log", r"\operatorname{tr}", r"\mathrm{tr}"):
        assert tex not in text, tex
    keys = {e.key for e in catalog.get("exponential").exercises}
    assert {"angle-slide", "axis-point", "log"} <= keys  # lesson 1's old exercises moved to lesson 5


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_one_symbol_one_meaning(cls):
    for text in _all_texts(cls):
        math = " ".join(tex for tex, _ in mathtext.fragments(text))
        for pattern, instead in conventions.FORBIDDEN:
            found = re.search(r"(?<![A-Za-z_\\])" + re.escape(pattern), math)
            assert not found, (
                f"{cls.id}: {pattern!r} in {math[max(0, found.start() - 60) : found.end() + 20]!r}: {instead}"
            )
        assert not re.search(r"(?<![A-Za-z\\])W(?![A-Za-z])", math), f"{cls.id}: a wrench is F, never W"


def test_the_conventions_page_lists_each_symbol_once_and_renders():
    seen = []
    for _, _, rows in conventions.SYMBOLS:
        for tex, _meaning, lesson_id in rows:
            catalog.get(lesson_id)
            seen.append(tex)
    assert len(seen) == len(set(seen))
    html = mathtext.render(conventions.markdown())
    assert html.count("<math") >= len(seen)


@pytest.mark.parametrize("cls,ex", EXERCISES, ids=_ids)
def test_fresh_numbers_never_make_the_question_trivial(cls, ex):
    rng = np.random.default_rng(2024)
    for _ in range(FRESH_DRAWS):
        p = ex.params(rng)
        why = ex.trivial(p)
        assert not why, f"{cls.id}/{ex.key}: {why} for {p}"


# -- colours ---------------------------------------------------------------------------------------------------

COLOURS = ("red", "orange", "yellow", "green", "blue", "purple", "grey", "black")
NOUNS = r"(?:line|lines|arrow|arrows|box|boxes|curve|curves|ghost|ghosts|outline|dots?|points?|bars?|screws?|axis)"
PHRASE = re.compile(rf"\b({'|'.join(COLOURS)})\s+(?:and \w+ )?{NOUNS}\b|\((?:thin |thick )?({'|'.join(COLOURS)})\)")


def colour_name(rgb) -> str:
    r, g, b = (float(x) / 255 for x in rgb[:3])
    h, s, v = colorsys.rgb_to_hsv(r, g, b)
    if v < 0.25:
        return "black"
    if s < 0.2:
        return "grey"
    deg = h * 360
    for name, top in (("red", 15), ("orange", 45), ("yellow", 70), ("green", 170), ("blue", 250), ("purple", 340)):
        if deg < top:
            return name
    return "red"


def _drawn_colours(scene, root: str) -> set[str]:
    nodes = viser_adapter.scene_nodes(scene)
    visible = {}
    out = set()
    for name in sorted(nodes):
        if not name.startswith(root):
            continue
        impl = viser_adapter.node_state(nodes[name])
        parent = name.rsplit("/", 1)[0]
        visible[name] = bool(impl.visible) and visible.get(parent, True)
        if not visible[name]:
            continue
        props = impl.props
        for attr in ("color", "colors"):
            value = getattr(props, attr, None)
            if value is None:
                continue
            a = np.asarray(value)
            if a.dtype.kind == "f" and a.size and a.max() <= 1.0:
                a = a * 255
            for rgb in a.reshape(-1, a.shape[-1])[:, :3] if a.ndim > 1 else [a[:3]]:
                out.add(colour_name(rgb))
    return out


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_every_colour_the_text_names_is_drawn(cls, server):
    text = re.sub(r"\$.*?\$", "", cls.text.lower(), flags=re.DOTALL)
    definite = {m.group(1) or m.group(2) for m in PHRASE.finditer(text)}
    named = {c for c in COLOURS if re.search(rf"\b{c}\b", text)}
    root = f"/colours/{cls.id}"
    lesson = cls(server.scene, server.gui, root=root)
    try:
        for control in lesson.controls:  # labels and options name no lesson by number either
            for words in (control.label, *getattr(control, "options", ())):
                assert not re.search(r"\blesson \d", words), f"{cls.id}: {words!r}"
        at_start = _drawn_colours(server.scene, root)
        missing = definite - at_start
        assert not missing, f"{cls.id}: the text names {sorted(missing)} objects, not drawn when it opens"
        seen = set(at_start)
        for control in lesson.controls:
            if control is getattr(lesson, "playing", None) or not hasattr(control, "value"):
                continue
            initial = control.value
            for v in _values(control):
                control.value = v
                seen |= _drawn_colours(server.scene, root)
            control.value = initial
        assert not named - seen, f"{cls.id}: the text names {sorted(named - seen)}, never drawn"
    finally:
        lesson.close()
