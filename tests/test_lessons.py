"""Generic tests over every discovered lesson: format, LaTeX, live scene with driven controls, checkers.

A new lesson file in lessons/course/ is picked up here without any edit.
"""

from __future__ import annotations

import dataclasses
import hashlib
import re

import numpy as np
import pytest

from screwlab import viser_adapter
from screwlab.lessons import catalog, mathtext
from screwlab.lessons.exercise import Exercise, Feedback
from screwlab.lessons.latexfmt import typed

LESSONS = catalog.lessons()
EXERCISES = [(cls, ex) for cls in LESSONS for ex in cls.exercises]
DRAWS = 6  # random parameter draws per exercise


def _ids(x):
    return x.id if isinstance(x, type) else None


def test_course_starts_with_the_first_four_lessons_in_order():
    ids = [c.id for c in LESSONS]
    assert ids[:4] == ["chasles", "twists", "pitch", "velocity-field"]
    numbers = [c.number for c in LESSONS]
    assert numbers == sorted(set(numbers))


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_lesson_declares_the_format(cls):
    assert re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*", cls.id)
    assert cls.title and cls.text.strip() and cls.number > 0
    assert len(cls.exercises) >= 2, "every lesson needs at least two exercises"
    keys = [e.key for e in cls.exercises]
    assert all(keys) and len(set(keys)) == len(keys), f"exercise keys must be unique and non-empty: {keys}"
    assert all(isinstance(e, Exercise) and e.title for e in cls.exercises)
    assert catalog.get(cls.id) is cls


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_lesson_latex_converts(cls):
    frags = mathtext.fragments(cls.text)
    assert frags, "a lesson text without any math"
    for tex, display in frags:
        mathtext.latex(tex, display)  # raises MathError naming the fragment
    html = mathtext.render(cls.text)
    assert html.count("<math") == sum(len(mathtext.display_parts(t)) if display else 1 for t, display in frags)
    assert "$" not in re.sub(r"<math.*?</math>", "", html, flags=re.DOTALL).replace("\\$", "")


@pytest.mark.parametrize("cls,ex", EXERCISES, ids=lambda x: x.id if isinstance(x, type) else x.key)
def test_exercise_texts_convert(cls, ex):
    rng = np.random.default_rng(1)
    for _ in range(DRAWS):
        p = ex.params(rng)
        for text in (ex.prompt(p), ex.hint(p), ex.solution(p), ex.expected(p)):
            assert "nan" not in text
            for tex, display in mathtext.fragments(text):
                mathtext.latex(tex, display)


@pytest.mark.parametrize("cls,ex", EXERCISES, ids=lambda x: x.id if isinstance(x, type) else x.key)
def test_checker_accepts_the_answer_and_rejects_perturbed_ones(cls, ex):
    rng = np.random.default_rng(2)
    for _ in range(DRAWS):
        p = ex.params(rng)
        want = np.asarray(ex.answer(p), dtype=float)
        assert np.all(np.isfinite(want) | np.isinf(want))
        assert ex.check(typed(want, 12), p).correct
        assert ex.check(typed(want, 12).replace(",", " "), p).correct
        for i in range(want.size):
            bad = want.copy().ravel()
            bad[i] = 1.0 if np.isinf(bad[i]) else bad[i] + 0.1 + 0.05 * abs(bad[i])
            fb = ex.check(typed(bad.reshape(want.shape), 12), p)
            assert isinstance(fb, Feedback) and not fb.correct
            assert fb.wrong == (i,), fb.message
        fb = ex.check("1 2" if want.size != 2 else "1 2 3", p)
        assert not fb.correct and "Expected" in fb.message
        fb = ex.check("__import__('os')", p)
        assert not fb.correct and "Could not read" in fb.message


@pytest.mark.parametrize("cls,ex", EXERCISES, ids=lambda x: x.id if isinstance(x, type) else x.key)
def test_parameters_come_from_the_rng(cls, ex):
    a, b = ex.params(np.random.default_rng(7)), ex.params(np.random.default_rng(7))
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    draws = {typed(ex.answer(ex.params(np.random.default_rng(s))), 6) for s in range(12)}
    assert len(draws) > 1, "new numbers should give new answers"


def _scene_digest(scene, root: str, lesson) -> str:
    h = hashlib.sha256()
    for name, handle in sorted(viser_adapter.scene_nodes(scene).items()):
        if not name.startswith(root):
            continue
        impl = viser_adapter.node_state(handle)
        h.update(name.encode())
        for v in (impl.wxyz, impl.position, impl.visible):
            h.update(np.asarray(v, dtype=float).tobytes())
        props = impl.props
        if dataclasses.is_dataclass(props):
            for f in dataclasses.fields(props):
                v = getattr(props, f.name)
                h.update(np.asarray(v).tobytes() if isinstance(v, np.ndarray) else repr(v).encode())
    for g in lesson._gui_handles:
        h.update(repr(getattr(g, "content", "")).encode())
    return h.hexdigest()


def _values(control):
    if hasattr(control, "options"):
        return list(control.options)
    if isinstance(control.value, bool):
        return [not control.value, control.value]
    lo, hi = control.min, control.max
    if lo is None or hi is None:  # an unbounded number input
        return [control.value - 1, control.value + 1]
    return [lo, hi, 0.5 * (lo + hi) if control.step is None else round((lo + hi) / 2 / control.step) * control.step]


@pytest.mark.parametrize("cls", LESSONS, ids=_ids)
def test_lesson_builds_and_every_control_changes_the_scene(cls, server):
    errors = []

    def guard(fn):
        def wrapper(*a, **k):
            try:
                return fn(*a, **k)
            except Exception as exc:  # collected, so that a failing callback fails the test
                errors.append(exc)

        return wrapper

    root = f"/test/{cls.id}"
    lesson = cls(server.scene, server.gui, root=root, guard=guard)
    try:
        assert lesson.controls, "a lesson needs controls"
        playing = getattr(lesson, "playing", None)
        for control in lesson.controls:
            if control is playing:
                continue
            initial = control.value
            seen = {_scene_digest(server.scene, root, lesson)}
            for v in _values(control):
                control.value = v
                seen.add(_scene_digest(server.scene, root, lesson))
            control.value = initial
            assert len(seen) > 1, f"control {control.label!r} changes nothing in the scene or readouts"
        assert not errors, errors
        if cls.duration > 0:
            lesson.set_time(0.0)  # (a step button may have moved the time)
            d0 = _scene_digest(server.scene, root, lesson)
            lesson.set_time(0.5)
            assert _scene_digest(server.scene, root, lesson) != d0, "the animation does not move anything"
    finally:
        lesson.close()
    assert server.scene.get_handle_by_name(root) is None
    assert not [n for n in viser_adapter.scene_nodes(server.scene) if n.startswith(root)]
    assert all(viser_adapter.is_removed(g) for g in lesson._gui_handles)
