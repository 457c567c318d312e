"""A class in real Chromium: the teacher's console in one browser context, a student in another. The student
joins with a name and the code, follows the teacher to the twist playground, and sees the teacher's pitch
arrive in their own (disabled) control."""

from __future__ import annotations

import re
import signal
import subprocess
import time

import pytest
from browser_util import ROOT, new_page

from screwlab.testing import app_command, free_port

pytestmark = pytest.mark.browser
SHOTS = ROOT / "docs" / "screenshots"
T = 180_000  # ms: a loaded 2-core machine renders slowly


@pytest.fixture
def classroom(tmp_path):
    sport, tport = free_port(), free_port()
    args = ["classroom", "--host", "127.0.0.1", "--port", str(sport), "--teacher-port", str(tport)]
    proc = subprocess.Popen(
        app_command(*args, "--workers", "1", "--data-dir", str(tmp_path)),
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    text, deadline = "", time.monotonic() + 180
    while "teacher's console" not in text and time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line and proc.poll() is not None:
            break
        text += line
    code = re.search(r"join code (\w+)", text)
    assert code, text
    yield f"http://127.0.0.1:{sport}/", f"http://127.0.0.1:{tport}/", code.group(1)
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(30)
    except subprocess.TimeoutExpired:
        proc.kill()


def _input(page, label: str):
    """The input of the viser control labelled `label` (the label and its input share one flex row)."""
    row = f"//label[normalize-space()='{label}']/ancestor::div[contains(@class, 'mantine-Flex-root')][1]"
    return page.locator(f"xpath={row}//input").first


def test_a_student_follows_the_teacher_in_chromium(browser, classroom):
    students_url, teacher_url, code = classroom
    teacher, t_watch = new_page(browser)
    student, s_watch = new_page(browser)
    try:
        teacher.goto(teacher_url)
        teacher.get_by_text(code, exact=True).first.wait_for(timeout=T)  # the console shows the join code
        student.goto(students_url)
        _input(student, "your name").fill("Ann <b>Lee</b>", timeout=T)
        _input(student, "join code").fill(code.lower())
        student.get_by_role("button", name="Join", exact=True).click()
        student.get_by_text("you are following the teacher").wait_for(timeout=T)
        assert student.locator("b", has_text="Lee").count() == 0  # a name is text, never markup
        teacher.get_by_role("button", name="Home", exact=True).click()
        teacher.get_by_role("button", name="Twist playground").click()
        pitch = _input(teacher, "pitch h (m/rad)")
        pitch.wait_for(timeout=T)
        mine = _input(student, "pitch h (m/rad)")
        mine.wait_for(timeout=T)  # the student's tab opened the same page
        pitch.fill("0.75")
        pitch.press("Enter")
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and mine.input_value() != "0.75":
            time.sleep(0.2)
        assert mine.input_value() == "0.75"
        assert mine.is_disabled() and not pitch.is_disabled()
        assert student.get_by_role("button", name="Home", exact=True).is_disabled()
        SHOTS.mkdir(parents=True, exist_ok=True)
        teacher.screenshot(path=str(SHOTS / "classroom_teacher.png"))
        student.screenshot(path=str(SHOTS / "classroom_student.png"))
        for w in (t_watch, s_watch):
            assert not w.errors, w.errors
            assert not w.outside(("http://127.0.0.1:", "ws://127.0.0.1:", "data:", "blob:"))
    finally:
        teacher.context.close()
        student.context.close()
