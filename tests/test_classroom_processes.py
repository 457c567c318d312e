"""`screwlab classroom` as a teacher starts it: students join over the websocket, a student worker is killed
mid-session, it is started again, its students come back by themselves (the browser remembers its learner
and the session) and the teacher's console counts them; the session's answers are exported as CSV.
Linux only (the worker processes are found in /proc)."""

from __future__ import annotations

import csv
import os
import re
import signal
import subprocess
import sys
import time

import pytest
from proc_util import children, peer_ports

from screwlab.testing import FakeBrowser, wait_for

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc")
T = 60.0


@pytest.fixture
def classroom(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "screwlab", "classroom", "--host", "127.0.0.1", "--port", "0", "--teacher-port", "0"]
        + ["--workers", "2", "--data-dir", str(tmp_path / "data")],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    lines: list[str] = []
    deadline = time.monotonic() + 180
    while not any("teacher's console" in x for x in lines) and time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line and proc.poll() is not None:
            break
        lines.append(line)
    text = "".join(lines)
    code = re.search(r"join code (\w+)", text)
    students = re.search(r"students: http://127\.0\.0\.1:(\d+)", text)
    teacher = re.search(r"teacher's console: http://127\.0\.0\.1:(\d+)", text)
    session = re.search(r"session (\S+),", text)
    assert code and students and teacher and session, text
    yield proc, code.group(1), int(students.group(1)), int(teacher.group(1)), session.group(1), tmp_path
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            proc.kill()


def _connect(port: int, storage: dict, page: str = "") -> FakeBrowser:
    """A tab on the join page (or, with `page`, showing a markdown with that text); as a browser does, it
    connects again when a busy worker sends it back."""

    def arrived(b):
        return any(page in m for m in b.markdown()) if page else b.find("text", "your name")

    deadline = time.monotonic() + T
    while time.monotonic() < deadline:
        b = FakeBrowser(port, storage=storage)
        try:
            wait_for(lambda b=b: arrived(b) or not _alive(b), timeout=T)
        except TimeoutError:
            break
        if _alive(b):
            return b
    raise TimeoutError("no page")


def _join(port: int, storage: dict, name: str, code: str) -> FakeBrowser:
    b = _connect(port, storage)
    (field,) = wait_for(lambda: b.find("text", "your name"), timeout=T)
    (code_field,) = b.find("text", "join code")
    b.set_value(field["uuid"], name)
    b.set_value(code_field["uuid"], code)
    (button,) = b.find("button", "Join", exact=True)
    b.set_value(button["uuid"], True)
    wait_for(lambda: any("following the teacher" in m for m in b.markdown()), timeout=T)
    return b


def _joined(teacher: FakeBrowser) -> int | None:
    for m in teacher.markdown():
        found = re.search(r"\*\*(\d+)\*\* joined", m)
        if found:
            return int(found.group(1))
    return None


def _alive(b: FakeBrowser) -> bool:
    return b._thread.is_alive()


def test_a_killed_student_worker_comes_back_with_its_students(classroom):
    proc, code, sport, tport, _, _ = classroom
    teacher = FakeBrowser(tport)
    storages = [{}, {}, {}, {}]
    students = [_join(sport, s, name, code) for s, name in zip(storages, ("Ann", "Bo", "Cy", "Di"))]
    try:
        wait_for(lambda: _joined(teacher) == 4, timeout=T)
        workers = wait_for(lambda: (c := children(proc.pid)) and len(c) == 2 and c, timeout=T)
        first = students[0]._ws.local_address[1]
        (victim,) = [w for w in workers if first in peer_ports(w, sport)]  # the worker serving Ann
        os.kill(victim, signal.SIGKILL)
        wait_for(lambda: not _alive(students[0]), timeout=T)
        time.sleep(1.0)
        lost = [i for i, b in enumerate(students) if not _alive(b)]
        assert 0 in lost
        wait_for(lambda: _joined(teacher) == 4 - len(lost), timeout=T)  # the console keeps counting
        wait_for(lambda: (c := children(proc.pid)) and len(c) == 2 and victim not in c, timeout=T)
        for i in lost:  # the browser reconnects (a new tab on a live worker) and joins again by itself
            b = _connect(sport, storages[i], page="following the teacher")
            students[i] = b
        wait_for(lambda: _joined(teacher) == 4, timeout=T)
    finally:
        for b in [teacher, *students]:
            b.close()


def test_the_session_report_is_written_as_csv(classroom):
    proc, code, sport, tport, session, tmp = classroom
    data = tmp / "data"
    from screwlab.records import Records

    records = Records.in_dir(data)
    try:  # two answers as the teacher's console keeps them (the in-process test drives the console itself)
        records.record_class_answer(session, "k1", "Ann", "twists/t1", "A twist", 7, "(1, 2, 3)", True)
        records.record_class_answer(
            session, "k2", "=HYPERLINK()", "twists/t1", "A twist", 7, "(0, 0, 0)", False, "sign"
        )
    finally:
        records.close()
    out = tmp / "report.csv"
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "screwlab",
            "classroom",
            "--report",
            session,
            "--csv",
            str(out),
            "--data-dir",
            str(data),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    rows = list(csv.reader(out.open(encoding="utf-8")))
    assert rows[0][:3] == ["session", "name", "question"] and len(rows) == 3
    assert rows[1][1] == "Ann" and rows[1][6] == "yes" and rows[2][1] == "'=HYPERLINK()" and rows[2][7] == "sign"
    missing = subprocess.run(
        [sys.executable, "-m", "screwlab", "classroom", "--report", "nope", "--data-dir", str(data)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert missing.returncode == 2 and session in missing.stderr


def test_new_tabs_keep_the_workers_even(classroom):
    """The kernel spreads connections over the workers at random; a worker with two more tabs than the other
    sends a new one back (its browser connects again), so 12 tabs connected one after another end split 6 and 6."""
    proc, _, sport, tport, _, _ = classroom
    teacher = FakeBrowser(tport)
    workers = wait_for(lambda: (c := children(proc.pid)) and len(c) == 2 and c, timeout=T)
    time.sleep(2.0)  # both workers have told the teacher's process how many tabs they serve
    tabs = []
    try:
        for _ in range(12):
            tabs.append(_connect(sport, {}))
            time.sleep(0.3)  # (the other worker's count reaches this one through the teacher's process)
        counts = [len(peer_ports(w, sport)) for w in workers]
        assert sum(counts) == 12 and max(counts) - min(counts) <= 1, counts
    finally:
        for b in [teacher, *tabs]:
            b.close()
