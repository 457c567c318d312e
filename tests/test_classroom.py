"""Classroom mode in one process: a teacher's console and a students' server joined by a real hub, a teacher
tab and three student tabs (stand-in browsers). Following, locking, freeing, rejoining; a question put to
the class, its answers aggregated, names hidden; and no student message reaching a teacher's control."""

from __future__ import annotations

import math
from multiprocessing.connection import Client

import numpy as np
import pytest

from screwlab import viser_adapter
from screwlab.classroom import follow
from screwlab.classroom.console import ConsolePage, TeacherRole, bars
from screwlab.classroom.hub import Hub
from screwlab.classroom.session import Session
from screwlab.classroom.student import StudentRole, clean_name
from screwlab.extensions import load_extensions
from screwlab.server import App
from screwlab.testing import open_tab, wait_for

T = 20.0  # s: generous, a loaded 2-core machine


@pytest.fixture
def room():
    load_extensions()
    hub = Hub()
    session = Session()
    teacher = App(port=0, start="class")
    role = TeacherRole(teacher, hub, session, ["http://192.0.2.7:8080"])
    teacher.gate = lambda client, key: key == "teacher-pin" or role.allowed(client)
    students = App(port=0)
    srole = StudentRole(students, link_env=hub.env)
    assert srole.link.wait_connected(T)
    wait_for(lambda: srole.session.get("code") == session.code, timeout=T)
    tb, tc = open_tab(teacher.server)
    wait_for(lambda: teacher.page(tc) is not None, timeout=T)
    tabs = []
    for name in ("Ann", "Bo", "Cy"):
        b, c = open_tab(students.server)
        wait_for(lambda c=c: students.page(c) is not None and students.page(c).key == "join", timeout=T)
        page = students.page(c)
        page.name_field.value, page.code_field.value = name, session.code.lower()
        page.join_button.value = True  # a click, as the browser sends it: the page runs join()
        tabs.append((b, c))
    wait_for(lambda: session.counts() == (3, 3), timeout=T)
    yield teacher, role, tc, students, srole, [c for _, c in tabs]
    for b, _ in [(tb, tc), *tabs]:
        b.close()
    role.close()
    srole.close()
    teacher.stop()
    students.stop()
    hub.close()


def _value(app, client, path):
    return follow.controls(app.page(client))[path].value


def test_students_follow_the_teachers_page_and_values(room):
    teacher, role, tc, students, srole, tabs = room
    teacher.open(tc, "playground")
    page = teacher.page(tc)
    pitch = follow.controls(page)["Screw/pitch h (m/rad)"]
    pitch.value = 0.37
    for c in tabs:
        wait_for(lambda c=c: students.page(c).key == "playground", timeout=T)
        wait_for(lambda c=c: math.isclose(_value(students, c, "Screw/pitch h (m/rad)"), 0.37), timeout=T)
    # each student's scene is built where that student is served: the same axis as the teacher's
    t_nodes = viser_adapter.scene_nodes(tc.scene)
    for c in tabs:
        s_nodes = viser_adapter.scene_nodes(c.scene)
        for name in [n for n in t_nodes if n.startswith("/playground/axis")]:
            a, b = viser_adapter.node_state(t_nodes[name]), viser_adapter.node_state(s_nodes[name])
            if hasattr(a.props, "points"):
                assert np.array_equal(a.props.points, b.props.points), name
    # followers' controls (and their Home button) are disabled; the teacher's are not
    assert all(h.disabled for h in follow.controls(students.page(tabs[0])).values())
    assert students.nav_button(tabs[0]).disabled
    assert not pitch.disabled


def test_lock_free_explore_and_rejoin(room):
    teacher, role, tc, students, srole, tabs = room
    teacher.open(tc, "playground")
    wait_for(lambda: all(students.page(c).key == "playground" for c in tabs), timeout=T)
    role._set("locked", True)
    wait_for(lambda: srole.locked, timeout=T)
    with pytest.raises(ValueError, match="locked"):
        srole.set_following(tabs[0], False)
    role._set("locked", False)
    wait_for(lambda: not srole.locked, timeout=T)
    srole.set_following(tabs[0], False)  # Ann explores
    wait_for(lambda: role.session.counts() == (3, 2), timeout=T)
    explorer = follow.controls(students.page(tabs[0]))
    assert not any(h.disabled for h in explorer.values())
    explorer["Screw/pitch h (m/rad)"].value = -0.5  # her own value
    follow.controls(teacher.page(tc))["Screw/pitch h (m/rad)"].value = 0.25
    wait_for(lambda: math.isclose(_value(students, tabs[1], "Screw/pitch h (m/rad)"), 0.25), timeout=T)
    assert _value(students, tabs[0], "Screw/pitch h (m/rad)") == -0.5  # exploring: not moved
    srole.set_following(tabs[0], True)  # one click back
    wait_for(lambda: math.isclose(_value(students, tabs[0], "Screw/pitch h (m/rad)"), 0.25), timeout=T)
    role._set("locked", True)  # locking pulls explorers back
    srole.set_following(tabs[1], True)
    wait_for(lambda: role.session.counts() == (3, 3), timeout=T)


def test_a_question_put_to_the_class_is_answered_and_aggregated(room):
    teacher, role, tc, students, srole, tabs = room
    from screwlab.lessons import catalog

    teacher.open(tc, "lesson", id="twists")
    wait_for(lambda: all(students.page(c).key == "lesson" for c in tabs), timeout=T)
    role.ask(teacher.page(tc), 0, same_numbers=True)
    posed = role.session.question
    wait_for(lambda: all(srole.tab(c).question is not None for c in tabs), timeout=T)
    ex = catalog.get("twists").exercises[0]
    p = ex.params(np.random.default_rng(posed.seed))
    right = "(" + ", ".join(f"{x:.9g}" for x in np.ravel(ex.answer(p))) + ")"
    wrong = "(" + ", ".join(f"{x + 1:.9g}" for x in np.ravel(ex.answer(p))) + ")"
    for c, text in zip(tabs, (right, wrong, wrong)):
        view = srole.tab(c).question
        view.answer.value = text
        assert view.check().correct is (text == right)
    wait_for(lambda: role.session.results(posed.qid).answered == 3, timeout=T)
    r = role.session.results(posed.qid)
    assert (r.joined, r.answered, r.right) == (3, 3, 1)
    kept = role.records.class_answers(role.session.id)  # the console keeps the session's answers ...
    assert sorted(a["name"] for a in kept) == ["Ann", "Bo", "Cy"] and sum(a["correct"] for a in kept) == 1
    ann = students.learner(tabs[0])  # ... and each student's own records get theirs
    assert ann.name == "Ann" and [a[3] for a in students.records.answers(ann)] == [True]
    assert len(r.wrong) == 1 and r.wrong[0][1] == 2 and not r.missing
    teacher.open(tc, "class")
    console: ConsolePage = teacher.page(tc)
    console.show_results()
    assert "**3** of 3 answered" in console.results.content and "Ann" in console.roster.content
    console.hide_names.value = True
    assert "Ann" not in console.roster.content and "Bo" not in console.results.content
    role.reveal()
    wait_for(lambda: all(srole.tab(c).question.solution.visible for c in tabs), timeout=T)


def test_fresh_numbers_differ_between_students(room):
    teacher, role, tc, students, srole, tabs = room
    teacher.open(tc, "lesson", id="twists")
    wait_for(lambda: all(students.page(c).key == "lesson" for c in tabs), timeout=T)
    role.ask(teacher.page(tc), 0, same_numbers=False)
    wait_for(lambda: all(srole.tab(c).question is not None for c in tabs), timeout=T)
    seeds = {srole.tab(c).question.seed for c in tabs}
    assert len(seeds) == 3


def test_no_student_message_reaches_a_teacher_control(room):
    teacher, role, tc, students, srole, tabs = room
    teacher.open(tc, "playground")
    page = teacher.page(tc)
    # every GUI id of the teacher's tab (the page's controls and its Class folder: lock, camera, projector),
    # sent from a student's browser to the students' server
    handles = [h for _, h in follow.controls(page).items()]
    for folder in page._owned:
        handles += [h for _, h in viser_adapter.gui_inputs(folder)]
    assert len(handles) > len(follow.controls(page))
    ids = [viser_adapter.gui_uuid(h) for h in handles]
    browser, _ = open_tab(students.server)
    for uid in ids:
        browser.send({"type": "GuiUpdateMessage", "uuid": uid, "updates": {"value": 99.0}})
    browser.close()
    assert role.session.locked is False and role.session.projector is False
    assert all(h.value != 99.0 for h in handles)
    # the hub refuses a connection that does not know the session's secret
    with pytest.raises(Exception):  # noqa: B017 (AuthenticationError or a closed connection)
        conn = Client(role.hub.address, authkey=b"not the secret")
        conn.send_bytes(b'{"t":"answer"}')


def test_a_student_cannot_open_pages_before_joining(room):
    teacher, role, tc, students, srole, tabs = room
    b, c = open_tab(students.server)
    try:
        wait_for(lambda: students.page(c) is not None, timeout=T)
        with pytest.raises(PermissionError):
            students.open(c, "playground")
        assert students.page(c).key == "join"
    finally:
        b.close()


def test_names_are_cleaned_and_shown_as_text():
    assert clean_name("  <b>Ann</b>\x00\n  Lee ") == "<b>Ann</b> Lee"
    assert len(clean_name("x" * 500)) == 40
    assert "&lt;script&gt;" in bars([("<script>", 2)], 2)


def test_the_teachers_camera_is_shared_when_asked(room):
    teacher, role, tc, students, srole, tabs = room
    teacher.open(tc, "playground")
    wait_for(lambda: all(students.page(c).key == "playground" for c in tabs), timeout=T)
    tc.camera.position = (4.0, -2.0, 1.5)
    role._set("share_camera", True)
    for c in tabs:
        wait_for(lambda c=c: np.allclose(c.camera.position, (4.0, -2.0, 1.5)), timeout=T)


def test_projector_style_enlarges_labels_and_lines_and_back(room):
    teacher, role, tc, students, srole, tabs = room
    teacher.open(tc, "playground")
    import viser

    def sizes():
        nodes = viser_adapter.scene_nodes(tc.scene).values()
        return sorted(float(h.font_screen_scale) for h in nodes if isinstance(h, viser.LabelHandle))

    before = sizes()
    assert before
    role._set_projector(tc, True)
    assert np.allclose(sizes(), np.array(before) * 1.6)
    teacher.open(tc, "wrench")  # a page opened in projector style is drawn so
    assert all(s >= 1.6 * 0.8 - 1e-9 for s in sizes())
    role._set_projector(tc, False)
    teacher.open(tc, "playground")
    assert np.allclose(sizes(), before)


def test_a_tab_sent_to_another_worker_is_not_counted_while_it_leaves(monkeypatch):
    """A worker two tabs above another sends a new tab back; until that tab's connection has closed, the
    rosters this worker sends count it out (else the other workers see a count that then falls, and take a
    tab too many)."""
    load_extensions()
    sent_back = []
    monkeypatch.setattr(viser_adapter, "reconnect", lambda server, client: sent_back.append(client.client_id))
    students = App(port=0)
    srole = StudentRole(students, link_env={})
    srole.load = {"other": 0}
    browsers = []
    try:
        browsers.append(open_tab(students.server))
        wait_for(lambda: srole.sent and srole.sent[-1]["tabs"] == 1, timeout=T)
        browsers.append(open_tab(students.server))
        wait_for(lambda: len(students.server.get_clients()) == 2 and sent_back, timeout=T)
        assert sent_back == [browsers[1][1].client_id]
        srole.send_roster()
        assert srole.tab_count() == 1 and srole.sent[-1]["tabs"] == 1
        browsers.pop()[0].close()
        wait_for(lambda: len(students.server.get_clients()) == 1, timeout=T)
        srole.load = {"other": 1}
        browsers.append(open_tab(students.server))  # 2 tabs beside 1: kept
        wait_for(lambda: srole.sent[-1]["tabs"] == 2, timeout=T)
        assert len(sent_back) == 1
    finally:
        for b, _ in browsers:
            b.close()
        srole.close()
        students.stop()
