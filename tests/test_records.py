"""The learner records store (screwlab.records): what it keeps, its migration from version 1, PINs, hostile
text, and every fault it must survive (damaged file, newer file, unwritable directory, locked database, full
disk) without stopping and without losing what was stored; several processes writing at once."""

from __future__ import annotations

import hashlib
import io
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import textwrap
import time
import traceback
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from screwlab import records as rec
from screwlab.records import FILE_NAME, PinError, Records, RecordsError


def opened(path, **kw) -> Records:
    return Records(path, out=io.StringIO(), **kw)


def rows(path: Path, sql: str, args=()) -> list:
    """Read the file with a connection of its own (what another process would see)."""
    with sqlite3.connect(path) as db:
        return db.execute(sql, args).fetchall()


def test_what_is_recorded_comes_back_from_the_file(tmp_path):
    path = tmp_path / FILE_NAME
    r = opened(path)
    ada = r.for_browser("a" * 32)
    ben = r.for_browser("b" * 32)
    assert ada.id != ben.id and r.for_browser("a" * 32) == ada
    r.record_answer(ada, "pitch", "pitch", "0.4", {"V": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}, False)
    r.record_answer(ada, "pitch", "pitch", "0.5", {"V": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}, True)
    r.record_answer(ada, "pitch", "pitch", "inf", {"V": [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]}, True)
    r.record_reveal(ada, "pitch", "pitch", "hint")
    r.record_reveal(ada, "pitch", "advance", "solution")
    r.set_place(ada, "lesson", {"id": "pitch", "section": "exercises", "exercise": "advance"})
    r.close()

    again = opened(path)
    solved = again.solved(ada)
    assert set(solved) == {("pitch", "pitch")}
    s = solved[("pitch", "pitch")]
    assert s.answer == "inf" and s.params == {"V": [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]} and s.first_at <= s.at
    assert [a[2:4] for a in again.answers(ada)] == [("0.4", False), ("0.5", True), ("inf", True)]
    assert again.place(ada).params == {"id": "pitch", "section": "exercises", "exercise": "advance"}
    work = {(a.exercise): a for a in again.activity() if a.learner.id == ada.id}
    assert (work["pitch"].attempts, work["pitch"].correct, work["pitch"].hints, work["pitch"].solved) == (3, 2, 1, True)
    assert (work["advance"].attempts, work["advance"].solutions, work["advance"].solved) == (0, 1, False)
    # the other learner sees none of it
    assert again.solved(ben) == {} and again.answers(ben) == [] and again.place(ben) is None
    assert not again.in_memory and again.notice is None
    again.close()
    assert rows(path, "PRAGMA journal_mode") == [("wal",)]


def test_no_records_keeps_everything_in_memory_and_writes_no_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = Records(None)
    learner = r.for_browser("k" * 30)
    r.record_answer(learner, "pitch", "pitch", "1", {}, True)
    assert ("pitch", "pitch") in r.solved(learner)
    r.close()
    assert list(tmp_path.iterdir()) == []


def test_data_dir_option_then_environment_then_platformdirs(tmp_path, monkeypatch):
    import platformdirs

    monkeypatch.setenv("SCREWLAB_DATA_DIR", str(tmp_path / "env"))
    assert rec.data_dir(tmp_path / "opt") == tmp_path / "opt"
    assert rec.data_dir() == tmp_path / "env"
    monkeypatch.delenv("SCREWLAB_DATA_DIR")
    assert rec.data_dir() == Path(platformdirs.user_data_dir("screwlab", appauthor=False))


# -- hostile text -----------------------------------------------------------------------------------------------
HOSTILE = [
    "Robert'); DROP TABLE learners;--",
    '<img src=x onerror="alert(1)">',
    "**b** [x](javascript:alert(1)) `c` # h",
    "\x1b[31mred\x1b[0m\x07\r\nsecond line\x00nul",
    "\u202eevil\u202c ünïcödé 名前 🙂",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_names_and_answers_are_stored_as_given(tmp_path, text):
    path = tmp_path / FILE_NAME
    r = opened(path)
    me = r.for_browser("h" * 30)
    learner, _ = r.sign_in(me, text)
    r.record_answer(learner, "pitch", text, text, {"note": text}, True)
    r.close()
    r = opened(path)
    assert r.find(text).name == text.strip() and r.learner(learner.id).name == text.strip()
    assert r.answers(learner) == [("pitch", text, text, True, r.answers(learner)[0][4])]
    assert r.solved(learner)[("pitch", text)].params == {"note": text}
    assert {t for (t,) in rows(path, "SELECT name FROM sqlite_master WHERE type = 'table'")} >= {"learners", "answers"}
    r.close()


@given(name=st.text(min_size=1, max_size=40).filter(lambda s: s.strip()), answer=st.text(max_size=300))
def test_any_text_round_trips(name, answer):
    r = Records(None)
    learner, _ = r.sign_in(r.for_browser("p" * 30), name)
    r.record_answer(learner, "l", "e", answer, {}, False)
    assert r.find(name).id == learner.id and learner.name == name.strip()
    assert r.answers(learner)[0][2] == answer


def test_names_are_one_learner_whatever_their_case_and_must_fit():
    r = Records(None)
    ada, said = r.sign_in(r.for_browser("x" * 30), "  Ada Lovelace ")
    assert ada.name == "Ada Lovelace" and said.startswith("named")
    assert r.sign_in(r.for_browser("y" * 30), "ADA LOVELACE")[0].id == ada.id
    with pytest.raises(RecordsError, match="type a name"):
        r.sign_in(ada, "   ")
    with pytest.raises(RecordsError, match="at most 40"):
        r.sign_in(ada, "x" * 41)


# -- PINs -------------------------------------------------------------------------------------------------------
def test_a_pin_is_stored_as_a_salted_scrypt_hash_and_checked(tmp_path):
    path = tmp_path / FILE_NAME
    r = opened(path)
    ada, _ = r.sign_in(r.for_browser("a" * 30), "Ada", "480916")
    assert ada.has_pin
    (stored,) = rows(path, "SELECT pin FROM learners WHERE id = ?", (ada.id,))[0]
    kind, n, rr, p, salt, digest = stored.split("$")
    expected = hashlib.scrypt(b"480916", salt=bytes.fromhex(salt), n=int(n), r=int(rr), p=int(p), dklen=32)
    assert kind == "scrypt" and len(bytes.fromhex(salt)) == 16 and digest == expected.hex()
    assert rec.hash_pin("480916") != rec.hash_pin("480916")  # a new salt every time
    assert b"480916" not in path.read_bytes() + Path(f"{path}-wal").read_bytes()
    # another browser: the name needs its PIN
    ben = r.for_browser("b" * 30)
    with pytest.raises(PinError, match="type it"):
        r.sign_in(ben, "ada")
    with pytest.raises(PinError, match="wrong PIN"):
        r.sign_in(ben, "ada", "111111")
    with pytest.raises(RecordsError, match="4 to 12 digits"):
        r.sign_in(ben, "ada", "12ab")
    got, said = r.sign_in(ben, "ada", "480916", browser="b" * 30)
    assert got.id == ada.id and said == "welcome back"
    assert r.for_browser("b" * 30).id == ada.id  # that browser now learns as Ada
    r.close()


def test_wrong_pins_lock_the_name_for_a_while(monkeypatch):
    r = Records(None)
    ada, _ = r.sign_in(r.for_browser("a" * 30), "Ada", "2468")
    other = r.for_browser("c" * 30)
    for _ in range(rec.PIN_TRIES):
        with pytest.raises(PinError, match="wrong PIN"):
            r.sign_in(other, "Ada", "1357")
    with pytest.raises(PinError, match="too many wrong PINs"):
        r.sign_in(other, "Ada", "2468")  # even the right PIN, while locked
    later = time.time() + rec.PIN_LOCK_S + 1
    monkeypatch.setattr(rec.time, "time", lambda: later)
    assert r.sign_in(other, "Ada", "2468")[0].id == ada.id


def test_a_pin_is_set_only_by_the_learner_themself():
    r = Records(None)
    ada, _ = r.sign_in(r.for_browser("a" * 30), "Ada")
    ben = r.for_browser("b" * 30)
    got, said = r.sign_in(ben, "Ada", "9999")  # a classmate cannot lock Ada out by giving her a PIN
    assert got.id == ada.id and not got.has_pin and "no PIN" in said
    assert not r.find("Ada").has_pin
    got, said = r.sign_in(ada, "Ada", "9999")
    assert said == "PIN set" and r.find("Ada").has_pin
    with pytest.raises(PinError):
        r.sign_in(ben, "Ada")


def test_forget_deletes_one_learner_and_leave_keeps_the_records(tmp_path):
    r = opened(tmp_path / FILE_NAME)
    ada, _ = r.sign_in(r.for_browser("a" * 30), "Ada")
    ben, _ = r.sign_in(r.for_browser("b" * 30), "Ben")
    for who in (ada, ben):
        r.record_answer(who, "pitch", "pitch", "1", {}, True)
        r.set_place(who, "lesson", {"id": "pitch"})
    r.leave("a" * 30)
    assert r.for_browser("a" * 30).id != ada.id and ("pitch", "pitch") in r.solved(ada)
    assert r.forget(ada.id) and not r.forget(ada.id)
    assert r.find("Ada") is None and r.solved(ada) == {} and r.place(ada) is None and r.answers(ada) == []
    assert ("pitch", "pitch") in r.solved(ben)
    r.close()


# -- migration --------------------------------------------------------------------------------------------------
# The layout version 1 wrote, frozen here: the migration must go on opening files made by it.
V1_SCHEMA = """
CREATE TABLE learners (id TEXT PRIMARY KEY, browser TEXT, name TEXT, created REAL NOT NULL);
CREATE UNIQUE INDEX learners_by_browser ON learners(browser);
CREATE TABLE answers (id INTEGER PRIMARY KEY, learner TEXT NOT NULL REFERENCES learners(id) ON DELETE CASCADE,
  lesson TEXT NOT NULL, exercise TEXT NOT NULL, answer TEXT NOT NULL, params TEXT NOT NULL,
  correct INTEGER NOT NULL, at REAL NOT NULL);
CREATE INDEX answers_by_learner ON answers(learner, lesson, exercise);
CREATE TABLE places (learner TEXT PRIMARY KEY REFERENCES learners(id) ON DELETE CASCADE,
  page TEXT NOT NULL, params TEXT NOT NULL, at REAL NOT NULL);
INSERT INTO learners (id, created) VALUES ('default', 0);
INSERT INTO learners VALUES ('l1', 'key-of-ada-browser-000001', 'Ada', 10),
  ('l2', 'key-of-ben-browser-000002', 'ada', 20), ('l3', 'key-of-cy-browser-0000003', NULL, 30);
INSERT INTO answers (learner, lesson, exercise, answer, params, correct, at) VALUES
  ('l1', 'pitch', 'pitch', '0.3', '{"V":[1,0,0,0.5,0,0]}', 0, 100),
  ('l1', 'pitch', 'pitch', '0.5', '{"V":[1,0,0,0.5,0,0]}', 1, 101),
  ('l1', 'pitch', 'pitch', '2', '{"V":[1,0,0,2,0,0]}', 1, 102),
  ('l2', 'twists', 'hinge', '(0,0,1,0,0,0)', '{}', 0, 103),
  ('l3', 'twists', 'hinge', '(0,0,1,0,0,0)', '{"rate":1}', 1, 104);
INSERT INTO places VALUES ('l1', 'lesson', '{"id":"pitch"}', 105);
PRAGMA user_version = 1;
"""


def test_a_version_1_file_opens_in_version_2_with_everything_kept(tmp_path):
    path = tmp_path / FILE_NAME
    with sqlite3.connect(path) as db:
        db.executescript(V1_SCHEMA)
    db.close()
    before = path.read_bytes()
    r = opened(path)
    assert rows(path, "PRAGMA user_version") == [(rec.SCHEMA_VERSION,)] and not r.in_memory
    backup = tmp_path / f"{FILE_NAME}.v1-backup"
    assert rows(backup, "PRAGMA user_version") == [(1,)] and len(rows(backup, "SELECT * FROM answers")) == 5
    assert len(before) > 0
    # the browsers still find their learners; the two "Ada"s (one name in version 2) are told apart
    ada, ada2, cy = (r.for_browser(k) for k in ("key-of-ada-browser-000001", "key-of-ben-browser-000002",
                                                 "key-of-cy-browser-0000003"))  # fmt: skip
    assert (ada.id, ada.name) == ("l1", "Ada") and (ada2.id, ada2.name) == ("l2", "ada (2)") and cy.id == "l3"
    # every answer is kept; the solved exercises are the ones with a right answer, with its latest numbers
    assert [a[2] for a in r.answers(ada)] == ["0.3", "0.5", "2"]
    solved = r.solved(ada)
    assert set(solved) == {("pitch", "pitch")} and solved[("pitch", "pitch")].params == {"V": [1, 0, 0, 2, 0, 0]}
    assert (solved[("pitch", "pitch")].first_at, solved[("pitch", "pitch")].at) == (101, 102)
    assert r.solved(ada2) == {} and set(r.solved(cy)) == {("twists", "hinge")}
    assert r.place(ada).params == {"id": "pitch"}
    # and version 2 works on it
    got, _ = r.sign_in(ada, "Ada", "1234")
    assert got.id == "l1" and got.has_pin
    r.close()


def test_a_fresh_file_runs_every_migration_and_a_second_open_changes_nothing(tmp_path):
    path = tmp_path / FILE_NAME
    opened(path).close()
    tables = rows(path, "SELECT name, sql FROM sqlite_master ORDER BY name")
    opened(path).close()
    assert rows(path, "SELECT name, sql FROM sqlite_master ORDER BY name") == tables
    assert not (tmp_path / f"{FILE_NAME}.v1-backup").exists()


def test_a_file_of_a_newer_screwlab_is_left_alone(tmp_path):
    path = tmp_path / FILE_NAME
    with sqlite3.connect(path) as db:
        db.execute("CREATE TABLE future (x)")
        db.execute("PRAGMA user_version = 99")
    db.close()
    before = path.read_bytes()
    out = io.StringIO()
    r = Records(path, out=out)
    assert r.in_memory and "newer screwlab" in r.notice and "newer screwlab" in out.getvalue()
    r.record_answer(r.default_learner(), "pitch", "pitch", "1", {}, True)  # goes on, in memory
    assert ("pitch", "pitch") in r.solved(r.default_learner())
    r.close()
    assert path.read_bytes() == before


# -- faults -----------------------------------------------------------------------------------------------------
def _stored(path: Path, n: int = 3) -> Records:
    r = opened(path)
    learner = r.for_browser("s" * 30)
    for i in range(n):
        r.record_answer(learner, "pitch", "pitch", str(i), {"i": i}, i == n - 1)
    return r


@pytest.mark.parametrize("damage", ["garbage", "torn pages"])
def test_a_damaged_file_is_set_aside_and_the_app_goes_on(tmp_path, damage):
    path = tmp_path / FILE_NAME
    if damage == "garbage":
        path.write_bytes(b"this is not a database at all\n" * 200)
    else:
        r = _stored(path, 300)
        r.close()
        data = bytearray(path.read_bytes())
        assert len(data) > 4 * 4096
        data[2 * 4096 : 4 * 4096] = os.urandom(2 * 4096)  # pages 3-4: the header still says SQLite
        path.write_bytes(bytes(data))
    damaged = path.read_bytes()
    out = io.StringIO()
    seen = []
    r = Records(path, out=out)
    r.subscribe(seen.append)
    assert "damaged" in r.notice and "damaged" in out.getvalue() and out.getvalue().count("\n") == 1
    (aside,) = [p for p in tmp_path.iterdir() if ".damaged-" in p.name and p.suffix == ".sqlite3"]
    assert aside.read_bytes() == damaged  # kept, byte for byte
    learner = r.for_browser("n" * 30)
    r.record_answer(learner, "pitch", "pitch", "1", {}, True)
    assert not r.in_memory and seen == []
    r.close()
    assert rows(path, "SELECT count(*) FROM answers") == [(1,)]


def test_a_data_directory_that_cannot_be_made_keeps_the_app_going_in_memory(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    out = io.StringIO()
    r = Records(blocker / "screwlab" / FILE_NAME, out=out)  # mkdir fails, even for root
    assert r.in_memory and "cannot write" in r.notice and out.getvalue().count("screwlab: records:") == 1
    learner = r.for_browser("m" * 30)
    r.record_answer(learner, "pitch", "pitch", "1", {}, True)
    assert ("pitch", "pitch") in r.solved(learner) and r.pending == 2
    r.close()
    assert blocker.read_text() == "not a directory"


READ_ONLY_CHILD = textwrap.dedent(
    """
    import io, json, sys
    from screwlab.records import Records
    out = io.StringIO()
    r = Records(sys.argv[1], out=out)
    learner = r.for_browser("s" * 30)
    before = sorted(r.solved(learner))
    r.record_answer(learner, "twists", "hinge", "new", {}, True)
    after = sorted(r.solved(learner))
    r.close()
    print(json.dumps({"in_memory": r.in_memory, "notice": r.notice, "console": out.getvalue(),
                      "before": before, "after": after}))
    """
)


def test_a_read_only_directory_shows_what_is_stored_and_goes_on_in_memory(tmp_path):
    import json

    base = Path(tempfile.mkdtemp())  # (pytest's tmp_path is in a folder only root may enter)
    base.chmod(0o755)
    folder = base / "records"
    folder.mkdir()
    path = folder / FILE_NAME
    _stored(path).close()
    before = path.read_bytes()
    folder.chmod(0o555)
    path.chmod(0o444)
    try:
        run = _unprivileged if os.geteuid() == 0 else _plain
        got = json.loads(run(READ_ONLY_CHILD, str(path)))
    finally:
        folder.chmod(0o755)
        path.chmod(0o644)
    try:
        assert sorted(p.name for p in folder.iterdir()) == [FILE_NAME]
        assert path.read_bytes() == before
    finally:
        shutil.rmtree(base)
    assert got["in_memory"] and got["notice"] and got["console"].count("screwlab: records:") >= 1
    assert got["before"] == [["pitch", "pitch"]]  # what was stored is there to see
    assert got["after"] == [["pitch", "pitch"], ["twists", "hinge"]]  # and new work goes on


def _plain(code: str, *args: str) -> str:
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, check=True).stdout


def _unprivileged(code: str, *args: str) -> str:
    """Run code in a forked child that has dropped root (root writes anywhere): the interpreter and its
    modules are already loaded, so the child needs no access to where they live."""
    import json  # noqa: F401  (loaded before the fork, for the child)

    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child
        status = 1
        try:
            os.close(r)
            os.setgid(65534)
            os.setuid(65534)
            buf = io.StringIO()
            saved, sys.stdout, sys.argv = sys.stdout, buf, ["-c", *args]
            try:
                exec(compile(code, "<child>", "exec"), {"__name__": "__main__"})
            finally:
                sys.stdout = saved
            os.write(w, buf.getvalue().encode())
            status = 0
        except BaseException:
            os.write(w, f"CHILD FAILED: {traceback.format_exc()}".encode())
        finally:
            os._exit(status)
    os.close(w)
    with os.fdopen(r, "rb") as f:
        text = f.read().decode()
    _, status = os.waitpid(pid, 0)
    assert status == 0, text
    return text


def test_a_locked_database_goes_on_in_memory_and_writes_back_when_free(tmp_path):
    path = tmp_path / FILE_NAME
    r = _stored(path)
    r.busy_s = 0.2
    learner = r.for_browser("s" * 30)
    seen = []
    r.subscribe(seen.append)
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("BEGIN IMMEDIATE")  # another process holds the write lock
    try:
        t0 = time.monotonic()
        r.record_answer(learner, "twists", "hinge", "a", {}, True)
        r.record_answer(learner, "twists", "screw", "b", {}, True)
        assert time.monotonic() - t0 < 2.0
        assert r.in_memory and len(seen) == 1 and "locked" in seen[0]
        assert {("pitch", "pitch"), ("twists", "hinge"), ("twists", "screw")} <= set(r.solved(learner))
        assert not r.flush(busy_s=0.1)  # still locked: kept
    finally:
        other.execute("ROLLBACK")
        other.close()
    assert r.flush() and not r.in_memory and r.pending == 0 and r.notice is None
    r.close()
    stored = rows(path, "SELECT answer FROM answers ORDER BY id")
    assert [a for (a,) in stored] == ["0", "1", "2", "a", "b"]


def test_a_full_disk_goes_on_in_memory_and_loses_nothing(tmp_path):
    path = tmp_path / FILE_NAME
    r = _stored(path)
    learner = r.for_browser("s" * 30)
    # SQLite reports a full disk as SQLITE_FULL; a page limit on the file makes it say exactly that
    pages = r._db.execute("PRAGMA page_count").fetchone()[0]
    r._db.execute(f"PRAGMA max_page_count = {pages}")
    seen = []
    r.subscribe(seen.append)
    for i in range(200):
        r.record_answer(learner, "twists", "hinge", "x" * 500 + str(i), {}, i == 199)
    assert r.in_memory and len(seen) == 1 and "full" in seen[0]
    assert ("twists", "hinge") in r.solved(learner) and len(r.answers(learner)) == 203
    # the space comes back (here: the limit goes); what was kept in memory is written
    assert r.flush()
    r.close()
    assert rows(path, "SELECT count(*) FROM answers") == [(203,)]
    assert rows(path, "SELECT answer FROM answers ORDER BY id LIMIT 3") == [("0",), ("1",), ("2",)]


WRITER = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from screwlab.records import Records
    path, who, n, go = sys.argv[1], sys.argv[2], int(sys.argv[3]), Path(sys.argv[4])
    r = Records(path)
    learner = r.for_browser(who * 30)
    while not go.exists():
        time.sleep(0.005)
    for i in range(n):
        r.record_answer(learner, "pitch", "pitch", f"{who}-{i}", {"i": i}, i % 7 == 0)
    r.close()
    print(r.faults)
    """
)


def test_two_processes_writing_1000_answers_each_at_once_lose_none(tmp_path):
    path = tmp_path / FILE_NAME
    opened(path).close()
    go = tmp_path / "go"
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", WRITER, str(path), who, "1000", str(go)], stdout=subprocess.PIPE, text=True
        )
        for who in ("a", "b")
    ]
    time.sleep(1.0)  # both have opened the file
    go.touch()
    outs = [p.communicate(timeout=300)[0] for p in procs]
    assert [p.returncode for p in procs] == [0, 0], outs
    got = rows(path, "SELECT answer FROM answers")
    assert len(got) == 2000
    assert {a for (a,) in got} == {f"{w}-{i}" for w in "ab" for i in range(1000)}
    assert rows(path, "SELECT count(*) FROM solved") == [(2,)]
