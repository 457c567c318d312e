"""Learner records: who is learning and what they did, in one SQLite file that outlasts the process.

The file is `records.sqlite3` in the data directory: `--data-dir DIR`, else $SCREWLAB_DATA_DIR, else the
user data directory of platformdirs. It is in WAL mode with synchronous=NORMAL: every write is one short
transaction (BEGIN IMMEDIATE … COMMIT) committed before the call returns, so it survives a killed
process; a power cut may lose the last commits but never the file. Several processes may write at once
(WAL, a busy timeout). The schema has a version (PRAGMA user_version) and a migration from every earlier
version; before migrating, the old file is copied to `records.sqlite3.v<N>-backup`.

Faults never stop the app and never overwrite what is stored: a damaged file is set aside under a new
name (`records.damaged-<time>.sqlite3`) and a new one started; an unwritable directory, a locked
database or a full disk turn the records into an in-memory copy of what the file holds, the writes made
since are kept in a journal and written to the file when it takes them again (tried every RETRY_S
seconds and on close). Each fault is said once on the console and to every subscriber (the app shows it
as one notification per tab). Names and answers are bound parameters, never SQL text.

Records(None) keeps everything in memory only (`--no-records`).
"""

from __future__ import annotations

import hashlib
import hmac
import json
import math
import os
import re
import secrets
import sqlite3
import sys
import threading
import time
import unicodedata
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

FILE_NAME = "records.sqlite3"
SCHEMA_VERSION = 3
BUSY_S = 1.0  # how long a write waits for another process's write before it counts as a fault
RETRY_BUSY_S = 0.05  # the same wait while retrying the journal (the user is waiting for the answer)
RETRY_S = 15.0
DEFAULT_LEARNER = "default"
NAME_MAX = 40
ANSWER_MAX = 2000
PIN_RE = re.compile(r"[0-9]{4,12}")
PIN_TRIES = 5  # wrong PINs in a row before the learner is locked for PIN_LOCK_S
PIN_LOCK_S = 60.0
SCRYPT = {"n": 2**14, "r": 8, "p": 1}

# Error names (sqlite3.Error.sqlite_errorname) that are faults of the file or the machine, not of our SQL.
_FAULTS = ("SQLITE_BUSY", "SQLITE_LOCKED", "SQLITE_FULL", "SQLITE_IOERR", "SQLITE_READONLY", "SQLITE_CANTOPEN")
_FAULTS += ("SQLITE_CORRUPT", "SQLITE_NOTADB", "SQLITE_PERM", "SQLITE_PROTOCOL", "SQLITE_NOLFS", "SQLITE_AUTH")
_DAMAGED = ("SQLITE_CORRUPT", "SQLITE_NOTADB")


class RecordsError(ValueError):
    """A name or PIN that cannot be used; the message says why (shown to the learner)."""


class PinError(RecordsError):
    """A wrong PIN, or too many wrong PINs in a row."""


class NewerSchema(RuntimeError):
    """The file was written by a newer screwlab (its schema version is above SCHEMA_VERSION)."""


@dataclass(frozen=True)
class Learner:
    """One learner. `name` is None for a browser's unnamed learner and for the default learner."""

    id: str
    name: str | None = None
    has_pin: bool = False

    @property
    def label(self) -> str:
        """The name, or '#' and the start of the id for an unnamed learner ('(default)' for the default one)."""
        if self.name:
            return self.name
        return "(default)" if self.id == DEFAULT_LEARNER else "#" + self.id[:6]


@dataclass(frozen=True)
class Solve:
    """A solved exercise: the latest correct answer, the numbers it was solved for (JSON, read on demand),
    when it was first solved and when last."""

    lesson: str
    exercise: str
    answer: str
    params_json: str
    first_at: float
    at: float

    @property
    def params(self) -> dict:
        return json.loads(self.params_json)


@dataclass(frozen=True)
class Place:
    """Where a learner last was: a page key, its parameters (JSON values), and when."""

    page: str
    params: dict
    at: float


@dataclass(frozen=True)
class Activity:
    """One learner's work on one exercise: answers checked, right, hints and solutions opened."""

    learner: Learner
    lesson: str
    exercise: str
    attempts: int
    correct: int
    hints: int
    solutions: int
    solved: bool
    last_at: float


def data_dir(explicit: str | os.PathLike | None = None) -> Path:
    """--data-dir, else $SCREWLAB_DATA_DIR, else platformdirs' user data directory for screwlab."""
    if explicit:
        return Path(explicit).expanduser()
    env = os.environ.get("SCREWLAB_DATA_DIR")
    if env:
        return Path(env).expanduser()
    import platformdirs

    return Path(platformdirs.user_data_dir("screwlab", appauthor=False))


def _text(value) -> str:
    """str(value) as SQLite can store it (a lone surrogate, which UTF-8 cannot hold, becomes U+FFFD)."""
    text = str(value)
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        text = text.encode("utf-8", "surrogatepass").decode("utf-8", "replace")
    return text


def spreadsheet_safe(text) -> str:
    """A CSV cell a spreadsheet reads as text: a leading = + - @ (or tab, CR) would make it a formula, so
    such a cell is quoted with an apostrophe."""
    text = str(text)
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def name_key(name: str) -> str:
    """The form two names are compared in: NFKC, case-folded ('Ada' and 'ADA' are one learner)."""
    return unicodedata.normalize("NFKC", name).casefold()


def clean_name(text: str) -> str:
    """A learner name as typed, without surrounding white space; RecordsError if empty or too long."""
    name = _text(text).strip()
    if not name:
        raise RecordsError("type a name")
    if len(name) > NAME_MAX:
        raise RecordsError(f"a name has at most {NAME_MAX} characters (this one has {len(name)})")
    return name


def hash_pin(pin: str, salt: bytes | None = None) -> str:
    """'scrypt$n$r$p$salt$hash' (hex) of a PIN with a random 16-byte salt."""
    salt = os.urandom(16) if salt is None else salt
    digest = hashlib.scrypt(pin.encode(), salt=salt, dklen=32, maxmem=64 * 2**20, **SCRYPT)
    return f"scrypt${SCRYPT['n']}${SCRYPT['r']}${SCRYPT['p']}${salt.hex()}${digest.hex()}"


def pin_matches(pin: str, stored: str) -> bool:
    """Whether `pin` hashes to `stored` (a hash_pin string), compared in constant time."""
    try:
        kind, n, r, p, salt, digest = stored.split("$")
        if kind != "scrypt":
            return False
        got = hashlib.scrypt(
            pin.encode(), salt=bytes.fromhex(salt), n=int(n), r=int(r), p=int(p), dklen=32, maxmem=64 * 2**20
        )
    except (ValueError, TypeError):
        return False
    return hmac.compare_digest(got.hex(), digest)


def _json(value: Any) -> str:
    """JSON text of exercise parameters (numpy arrays and scalars become lists and numbers)."""

    def plain(x):
        if hasattr(x, "tolist"):
            return x.tolist()
        raise TypeError(f"cannot store {type(x).__name__} in the records")

    return json.dumps(value, default=plain, allow_nan=True, separators=(",", ":"))


# -- the schema -----------------------------------------------------------------------------------------------
# Version 1, the first layout: learners (the browser key on the learner), answers, places.
_V1 = (
    "CREATE TABLE learners (id TEXT PRIMARY KEY, browser TEXT, name TEXT, created REAL NOT NULL)",
    "CREATE UNIQUE INDEX learners_by_browser ON learners(browser)",
    "CREATE TABLE answers (id INTEGER PRIMARY KEY, learner TEXT NOT NULL REFERENCES learners(id) ON DELETE CASCADE,"
    " lesson TEXT NOT NULL, exercise TEXT NOT NULL, answer TEXT NOT NULL, params TEXT NOT NULL,"
    " correct INTEGER NOT NULL, at REAL NOT NULL)",
    "CREATE INDEX answers_by_learner ON answers(learner, lesson, exercise)",
    "CREATE TABLE places (learner TEXT PRIMARY KEY REFERENCES learners(id) ON DELETE CASCADE,"
    " page TEXT NOT NULL, params TEXT NOT NULL, at REAL NOT NULL)",
    f"INSERT INTO learners (id, created) VALUES ('{DEFAULT_LEARNER}', 0)",
)


def _v1_to_v2(db: sqlite3.Connection) -> None:
    """Version 2: browsers map keys to learners (a browser can switch learner), unique names compared by
    name_key, PINs, reveals (hints and solutions opened), and `solved` (one row per solved exercise, so the
    home screen reads a few rows however many answers are stored)."""
    db.execute(
        "CREATE TABLE browsers (key TEXT PRIMARY KEY, learner TEXT NOT NULL REFERENCES learners(id) ON DELETE CASCADE,"
        " created REAL NOT NULL)"
    )
    db.execute("INSERT INTO browsers SELECT browser, id, created FROM learners WHERE browser IS NOT NULL")
    db.execute("DROP INDEX learners_by_browser")
    db.execute("ALTER TABLE learners DROP COLUMN browser")
    db.execute("ALTER TABLE learners ADD COLUMN name_key TEXT")
    db.execute("ALTER TABLE learners ADD COLUMN pin TEXT")
    db.execute("ALTER TABLE learners ADD COLUMN pin_failures INTEGER NOT NULL DEFAULT 0")
    db.execute("ALTER TABLE learners ADD COLUMN pin_locked_until REAL NOT NULL DEFAULT 0")
    taken: set[str] = set()
    for lid, name in db.execute("SELECT id, name FROM learners WHERE name IS NOT NULL ORDER BY created, id").fetchall():
        base, k = name, 1
        while name_key(name) in taken:  # version 1 allowed two learners of one name: the later gets " (2)"
            k += 1
            name = f"{base} ({k})"
        taken.add(name_key(name))
        db.execute("UPDATE learners SET name = ?, name_key = ? WHERE id = ?", (name, name_key(name), lid))
    db.execute("CREATE UNIQUE INDEX learners_by_name ON learners(name_key)")
    db.execute(
        "CREATE TABLE reveals (id INTEGER PRIMARY KEY, learner TEXT NOT NULL REFERENCES learners(id) ON DELETE CASCADE,"
        " lesson TEXT NOT NULL, exercise TEXT NOT NULL, kind TEXT NOT NULL, at REAL NOT NULL)"
    )
    db.execute("CREATE INDEX reveals_by_learner ON reveals(learner, lesson, exercise)")
    db.execute(
        "CREATE TABLE solved (learner TEXT NOT NULL REFERENCES learners(id) ON DELETE CASCADE, lesson TEXT NOT NULL,"
        " exercise TEXT NOT NULL, answer TEXT NOT NULL, params TEXT NOT NULL, first_at REAL NOT NULL,"
        " at REAL NOT NULL, PRIMARY KEY (learner, lesson, exercise))"
    )
    db.execute(
        "INSERT INTO solved SELECT a.learner, a.lesson, a.exercise, a.answer, a.params, f.first_at, a.at"
        " FROM answers a JOIN (SELECT learner, lesson, exercise, min(at) AS first_at, max(id) AS last FROM answers"
        " WHERE correct GROUP BY learner, lesson, exercise) f ON a.id = f.last"
    )


# Version 3: the answers of a class (`screwlab classroom`), one row per answer the teacher's console received,
# kept for `screwlab classroom --report SESSION` (each student's own records get the answer too).
_V3 = (
    "CREATE TABLE class_answers (id INTEGER PRIMARY KEY, session TEXT NOT NULL, learner TEXT NOT NULL,"
    " name TEXT NOT NULL, question TEXT NOT NULL, title TEXT NOT NULL, seed INTEGER, answer TEXT NOT NULL,"
    " correct INTEGER NOT NULL, kind TEXT NOT NULL, at REAL NOT NULL)",
    "CREATE INDEX class_answers_by_session ON class_answers(session, id)",
)

MIGRATIONS: dict[int, tuple[str, ...] | Callable[[sqlite3.Connection], None]] = {1: _V1, 2: _v1_to_v2, 3: _V3}


def migrate(db: sqlite3.Connection) -> int:
    """Bring `db` to SCHEMA_VERSION in one transaction (another process may be doing the same); the version
    it had. Raises NewerSchema for a file of a newer screwlab (left as it is)."""
    db.execute("BEGIN IMMEDIATE")
    try:
        old = db.execute("PRAGMA user_version").fetchone()[0]
        if old > SCHEMA_VERSION:
            raise NewerSchema(f"schema version {old} is newer than this screwlab's ({SCHEMA_VERSION})")
        for version in range(old + 1, SCHEMA_VERSION + 1):
            step = MIGRATIONS[version]
            if callable(step):
                step(db)
            else:
                for sql in step:
                    db.execute(sql)
        if old != SCHEMA_VERSION:
            db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
        db.execute("COMMIT")
    except BaseException:
        db.execute("ROLLBACK")
        raise
    return old


def _fault(exc: BaseException) -> bool:
    if isinstance(exc, OSError):
        return True
    name = getattr(exc, "sqlite_errorname", "") or ""
    return any(name.startswith(f) for f in _FAULTS)


def _damaged(exc: BaseException) -> bool:
    name = getattr(exc, "sqlite_errorname", "") or ""
    return any(name.startswith(f) for f in _DAMAGED)


def _why(exc: BaseException) -> str:
    """The first line of what went wrong."""
    text = (exc.strerror or str(exc)) if isinstance(exc, OSError) else str(exc)
    return (text or type(exc).__name__).splitlines()[0]


@dataclass
class _Tx:
    """What a transaction function sees: reads, and writes that are also kept for the journal."""

    db: sqlite3.Connection
    writes: list[tuple[str, tuple]] = field(default_factory=list)

    def one(self, sql: str, args: tuple = ()):
        return self.db.execute(sql, args).fetchone()

    def all(self, sql: str, args: tuple = ()) -> list:
        return self.db.execute(sql, args).fetchall()

    def write(self, sql: str, args: tuple = ()) -> None:
        self.db.execute(sql, args)
        self.writes.append((sql, args))


class Records:
    """The records of one data directory (or, with path None, of this process only).

    Every method is safe to call from any thread; none raises for a fault of the file (see the module
    docstring); RecordsError is raised for a name or PIN that cannot be used.
    """

    def __init__(self, path: str | os.PathLike | None, *, busy_s: float = BUSY_S, out=None):
        self.path = Path(path) if path is not None else None
        self.busy_s = busy_s
        self._out = out
        self._lock = threading.RLock()
        self._journal: list[list[tuple[str, tuple]]] = []
        self._retry_at = 0.0
        self._subscribers: list[Callable[[str], None]] = []
        self.notice: str | None = None  # the current fault, said once; None while all is well
        self.faults = 0
        self.in_memory = self.path is None
        self._db = self._open()

    @classmethod
    def in_dir(cls, directory: str | os.PathLike | None = None, **kw) -> Records:
        """The records of a data directory (data_dir(directory))."""
        return cls(data_dir(directory) / FILE_NAME, **kw)

    # -- opening, faults and the journal ------------------------------------------------------------------------
    def _connect(self, target, busy_s: float | None = None, **kw) -> sqlite3.Connection:
        timeout = self.busy_s if busy_s is None else busy_s
        db = sqlite3.connect(target, timeout=timeout, isolation_level=None, check_same_thread=False, **kw)
        db.execute("PRAGMA foreign_keys = ON")
        return db

    def _open(self) -> sqlite3.Connection:
        if self.path is None:
            db = self._connect(":memory:")
            migrate(db)
            return db
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            try:
                db = self._open_file()
            except sqlite3.DatabaseError as exc:
                if not _damaged(exc):
                    raise
                aside = self._set_aside()
                self._say(f"the records file {self.path} was damaged ({_why(exc)}); it is kept as {aside.name}")
                db = self._open_file()
            return db
        except NewerSchema as exc:
            return self._to_memory(f"{self.path} was written by a newer screwlab ({exc}); it is left unchanged")
        except (OSError, sqlite3.Error) as exc:
            if not _fault(exc):
                raise
            return self._to_memory(f"cannot write {self.path} ({_why(exc)})")

    def _open_file(self, busy_s: float | None = None, check: bool = True) -> sqlite3.Connection:
        """The file, checked (quick_check), in WAL mode and migrated (after a copy of an older version). A file
        of a newer version (NewerSchema) or a damaged one is not changed."""
        db = self._connect(self.path, busy_s=busy_s)
        try:
            version = db.execute("PRAGMA user_version").fetchone()[0]
            if version > SCHEMA_VERSION:
                raise NewerSchema(f"schema version {version} is newer than this screwlab's ({SCHEMA_VERSION})")
            result = db.execute("PRAGMA quick_check").fetchone()[0] if check else "ok"
            if result != "ok":
                exc = sqlite3.DatabaseError(f"quick_check: {result}")
                exc.sqlite_errorname = "SQLITE_CORRUPT"
                raise exc
            db.execute("PRAGMA journal_mode = WAL").fetchone()
            db.execute("PRAGMA synchronous = NORMAL")
            if 0 < version < SCHEMA_VERSION:
                backup = self.path.with_name(f"{self.path.name}.v{version}-backup")
                if not backup.exists():
                    with sqlite3.connect(backup) as copy:
                        db.backup(copy)
                    copy.close()
            migrate(db)
        except BaseException:
            db.close()
            raise
        return db

    def _set_aside(self) -> Path:
        """Rename the damaged file (with its -wal and -shm) to a name not taken; the new name."""
        stamp = time.strftime("%Y%m%d-%H%M%S")
        stem = self.path.name.removesuffix(".sqlite3")
        for k in range(1000):
            aside = self.path.with_name(f"{stem}.damaged-{stamp}{f'-{k}' if k else ''}.sqlite3")
            if not any(Path(f"{aside}{s}").exists() for s in ("", "-wal", "-shm")):
                break
        for s in ("-wal", "-shm", ""):  # the main file last: a crash in between leaves it where it was
            if Path(f"{self.path}{s}").exists():
                os.replace(f"{self.path}{s}", f"{aside}{s}")
        return aside

    def _to_memory(self, why: str, source: sqlite3.Connection | None = None) -> sqlite3.Connection:
        """An in-memory database holding what the file holds (as far as it can be read), and say why."""
        mem = self._connect(":memory:")
        sources = [source] if source is not None else []
        if self.path is not None and self.path.exists():
            base = self.path.resolve().as_uri()
            sources += [f"{base}?mode=ro", f"{base}?immutable=1"]
        for src in sources:
            try:
                db = src if isinstance(src, sqlite3.Connection) else self._connect(src, uri=True, busy_s=0.2)
                try:
                    db.execute("SELECT count(*) FROM sqlite_master").fetchone()
                    db.backup(mem)
                finally:
                    if db is not source:
                        db.close()
                migrate(mem)
                break
            except (sqlite3.Error, NewerSchema):
                mem.close()
                mem = self._connect(":memory:")
        else:
            migrate(mem)
        self.in_memory = True
        self._retry_at = time.monotonic() + RETRY_S
        self._say(f"{why}. Progress is kept in memory and written to the file when it can be")
        return mem

    def _say(self, message: str) -> None:
        self.notice = message
        self.faults += 1
        self._print(message)
        for fn in list(self._subscribers):
            try:
                fn(message)
            except Exception:  # a subscriber's tab may have gone
                pass

    def _print(self, message: str) -> None:
        print(f"screwlab: records: {message}", file=self._out or sys.stderr, flush=True)

    def subscribe(self, fn: Callable[[str], None]) -> None:
        """fn(message) is called once for every fault from now on."""
        self._subscribers.append(fn)

    def _retry(self, busy_s: float = RETRY_BUSY_S) -> bool:
        """Write the journal to the file in one transaction; on success go back to the file. Whether it did."""
        if self.path is None or not self.in_memory:
            return not self.in_memory
        self._retry_at = time.monotonic() + RETRY_S
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            db = self._open_file(busy_s=busy_s, check=False)
        except (OSError, sqlite3.Error, NewerSchema):
            return False
        try:
            db.execute("BEGIN IMMEDIATE")
            skipped = 0
            for writes in self._journal:
                db.execute("SAVEPOINT op")
                try:
                    for sql, args in writes:
                        db.execute(sql, args)
                    db.execute("RELEASE op")
                except sqlite3.IntegrityError:  # e.g. another process took the same name meanwhile
                    db.execute("ROLLBACK TO op")
                    db.execute("RELEASE op")
                    skipped += 1
            db.execute("COMMIT")
        except sqlite3.Error:
            if db.in_transaction:
                db.execute("ROLLBACK")
            db.close()
            return False
        n = len(self._journal)
        self._journal.clear()
        self._db.close()
        self._db, self.in_memory, self.notice = db, False, None
        extra = f" ({skipped} could not be written: they clash with records made meanwhile)" if skipped else ""
        self._print(f"written to {self.path} again, with the {n} change{'s' * (n != 1)} kept in memory{extra}")
        return True

    def _run(self, fn: Callable[[_Tx], Any], write: bool = True) -> Any:
        with self._lock:
            if self.in_memory and self._journal and time.monotonic() >= self._retry_at:
                self._retry()
            if not self.in_memory:
                try:
                    return self._tx(fn, write)
                except (OSError, sqlite3.Error) as exc:
                    if not _fault(exc):
                        raise
                    old = self._db
                    self._db = self._to_memory(f"cannot use {self.path} ({_why(exc)})", source=old)
                    old.close()
            result, tx = self._tx(fn, write, keep=True)
            if self.path is not None and tx.writes:
                self._journal.append(tx.writes)
            return result

    def _tx(self, fn, write: bool, keep: bool = False):
        tx = _Tx(self._db)
        self._db.execute("BEGIN IMMEDIATE" if write else "BEGIN")
        try:
            result = fn(tx)
            self._db.execute("COMMIT")
        except BaseException:
            if self._db.in_transaction:
                try:
                    self._db.execute("ROLLBACK")
                except sqlite3.Error:
                    pass
            raise
        return (result, tx) if keep else result

    @property
    def pending(self) -> int:
        """Changes kept in memory that the file has not taken yet."""
        return len(self._journal)

    def flush(self, busy_s: float | None = None) -> bool:
        """Try now to write what is kept in memory to the file; whether the file holds everything."""
        with self._lock:
            return self._retry(self.busy_s if busy_s is None else busy_s) if self._journal else not self.in_memory

    def close(self) -> None:
        """Write what is kept in memory (if the file takes it) and close."""
        with self._lock:
            if self._journal and not self.flush(busy_s=5.0):
                n = self.pending
                self._print(f"{n} change{'s' * (n != 1)} could not be written to {self.path}: they are lost")
            self._db.close()

    # -- learners -------------------------------------------------------------------------------------------
    @staticmethod
    def _learner(row) -> Learner:
        return Learner(row[0], row[1], bool(row[2]))

    def default_learner(self) -> Learner:
        """The learner of a browser that keeps no key (one per data directory)."""
        return self.learner(DEFAULT_LEARNER) or Learner(DEFAULT_LEARNER)

    def learner(self, learner_id: str) -> Learner | None:
        row = self._run(lambda tx: tx.one("SELECT id, name, pin FROM learners WHERE id = ?", (learner_id,)), False)
        return self._learner(row) if row else None

    def find(self, name: str) -> Learner | None:
        """The learner of this name (compared by name_key), or None."""
        sql = "SELECT id, name, pin FROM learners WHERE name_key = ?"
        row = self._run(lambda tx: tx.one(sql, (name_key(str(name).strip()),)), False)
        return self._learner(row) if row else None

    def learners(self) -> list[Learner]:
        """Every learner, named ones first by name, then unnamed ones by when they began."""
        rows = self._run(
            lambda tx: tx.all("SELECT id, name, pin FROM learners ORDER BY name IS NULL, name_key, created"), False
        )
        return [self._learner(r) for r in rows]

    def for_browser(self, key: str) -> Learner:
        """The learner a browser key stands for; a new unnamed learner for a key not seen before."""

        def run(tx: _Tx) -> Learner:
            row = tx.one(
                "SELECT l.id, l.name, l.pin FROM browsers b JOIN learners l ON l.id = b.learner WHERE b.key = ?", (key,)
            )
            if row:
                return self._learner(row)
            lid, now = secrets.token_hex(8), time.time()
            tx.write("INSERT INTO learners (id, created) VALUES (?, ?)", (lid, now))
            tx.write("INSERT INTO browsers (key, learner, created) VALUES (?, ?, ?)", (key, lid, now))
            return Learner(lid)

        return self._run(run)

    def sign_in(self, current: Learner, name: str, pin: str = "", browser: str | None = None) -> tuple[Learner, str]:
        """`name` (and its PIN, if it has one) becomes the learner of this tab, and of `browser` if given.

        A name not taken yet names the current learner when it is an unnamed browser learner (its progress
        comes along), else a new learner; a PIN given with a new name protects it. A name taken with a PIN
        needs that PIN (PIN_TRIES wrong ones lock it for PIN_LOCK_S). A PIN typed for a name that has none
        sets it only when the tab already is that learner. Returns (learner, what happened, as text).
        """
        name = clean_name(name)
        pin = str(pin).strip()
        if pin and not PIN_RE.fullmatch(pin):
            raise RecordsError("a PIN is 4 to 12 digits")
        key = name_key(name)
        pin_hash = hash_pin(pin) if pin else None  # (slow on purpose: outside the transaction)

        def run(tx: _Tx) -> tuple[Learner, str]:
            now = time.time()
            row = tx.one(
                "SELECT id, name, pin, pin_failures, pin_locked_until FROM learners WHERE name_key = ?", (key,)
            )
            if row is None:
                mine = tx.one("SELECT name FROM learners WHERE id = ?", (current.id,))
                if current.id != DEFAULT_LEARNER and mine is not None and mine[0] is None:
                    lid, said = current.id, "named this browser's learner"
                    tx.write(
                        "UPDATE learners SET name = ?, name_key = ?, pin = ? WHERE id = ?", (name, key, pin_hash, lid)
                    )
                else:
                    lid, said = secrets.token_hex(8), "new learner"
                    tx.write(
                        "INSERT INTO learners (id, name, name_key, pin, created) VALUES (?, ?, ?, ?, ?)",
                        (lid, name, key, pin_hash, now),
                    )
                learner = Learner(lid, name, bool(pin_hash))
            else:
                lid, stored, failures, locked_until = row[0], row[2], row[3], row[4]
                if stored is not None:
                    if locked_until > now:
                        return None, f"too many wrong PINs: try again in {math.ceil(locked_until - now)} s"
                    if not pin or not pin_matches(pin, stored):
                        failures += 1
                        lock = now + PIN_LOCK_S if failures >= PIN_TRIES else 0.0
                        tx.write(
                            "UPDATE learners SET pin_failures = ?, pin_locked_until = ? WHERE id = ?",
                            (0 if lock else failures, lock, lid),
                        )
                        return None, "that name has a PIN: type it" if not pin else "wrong PIN"
                    tx.write("UPDATE learners SET pin_failures = 0 WHERE id = ?", (lid,))
                    said = "welcome back"
                elif pin_hash and lid == current.id:
                    tx.write("UPDATE learners SET pin = ? WHERE id = ?", (pin_hash, lid))
                    said = "PIN set"
                else:
                    said = "welcome back" + (" (that name has no PIN; set one from its own tab)" if pin_hash else "")
                learner = Learner(lid, row[1], stored is not None or (said == "PIN set"))
            if browser is not None:
                tx.write(
                    "INSERT INTO browsers (key, learner, created) VALUES (?, ?, ?)"
                    " ON CONFLICT(key) DO UPDATE SET learner = excluded.learner",
                    (browser, learner.id, now),
                )
            return learner, said

        learner, said = self._run(run)
        if learner is None:
            raise PinError(said)
        return learner, said

    def leave(self, browser: str) -> None:
        """This browser forgets its learner (it gets a new unnamed one next time); nothing is deleted."""
        self._run(lambda tx: tx.write("DELETE FROM browsers WHERE key = ?", (browser,)))

    def forget(self, learner_id: str) -> bool:
        """Delete one learner and everything recorded for them; whether there was such a learner. The
        default learner stays (its records are deleted)."""

        def run(tx: _Tx) -> bool:
            if tx.one("SELECT 1 FROM learners WHERE id = ?", (learner_id,)) is None:
                return False
            if learner_id == DEFAULT_LEARNER:
                for table in ("answers", "reveals", "solved", "places", "browsers"):
                    tx.write(f"DELETE FROM {table} WHERE learner = ?", (learner_id,))
            else:
                tx.write("DELETE FROM learners WHERE id = ?", (learner_id,))
            return True

        return self._run(run)

    # -- what learners did -----------------------------------------------------------------------------------
    def record_answer(
        self, learner: Learner, lesson: str, exercise: str, answer: str, params: dict, correct: bool
    ) -> None:
        """One checked answer (committed before this returns); a correct one also marks the exercise solved."""
        text, numbers, now = _text(answer)[:ANSWER_MAX], _json(params), time.time()

        def run(tx: _Tx) -> None:
            tx.write(
                "INSERT INTO answers (learner, lesson, exercise, answer, params, correct, at)"
                " VALUES (?, ?, ?, ?, ?, ?, ?)",
                (learner.id, lesson, exercise, text, numbers, int(bool(correct)), now),
            )
            if correct:
                tx.write(
                    "INSERT INTO solved (learner, lesson, exercise, answer, params, first_at, at)"
                    " VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT(learner, lesson, exercise) DO UPDATE SET"
                    " answer = excluded.answer, params = excluded.params, at = excluded.at",
                    (learner.id, lesson, exercise, text, numbers, now, now),
                )

        self._run(run)

    def record_reveal(self, learner: Learner, lesson: str, exercise: str, kind: str) -> None:
        """A hint or a solution opened ('hint' or 'solution')."""
        if kind not in ("hint", "solution"):
            raise ValueError(f"kind: 'hint' or 'solution', not {kind!r}")
        sql = "INSERT INTO reveals (learner, lesson, exercise, kind, at) VALUES (?, ?, ?, ?, ?)"
        self._run(lambda tx: tx.write(sql, (learner.id, lesson, exercise, kind, time.time())))

    def set_place(self, learner: Learner, page: str, params: dict) -> None:
        """Where the learner is now (a page key and JSON parameters): the home screen's Continue."""
        sql = (
            "INSERT INTO places (learner, page, params, at) VALUES (?, ?, ?, ?)"
            " ON CONFLICT(learner) DO UPDATE SET page = excluded.page, params = excluded.params, at = excluded.at"
        )
        self._run(lambda tx: tx.write(sql, (learner.id, page, _json(params), time.time())))

    def place(self, learner: Learner) -> Place | None:
        row = self._run(
            lambda tx: tx.one("SELECT page, params, at FROM places WHERE learner = ?", (learner.id,)), False
        )
        return Place(row[0], json.loads(row[1]), row[2]) if row else None

    def solved(self, learner: Learner) -> dict[tuple[str, str], Solve]:
        """The learner's solved exercises by (lesson, exercise)."""
        sql = "SELECT lesson, exercise, answer, params, first_at, at FROM solved WHERE learner = ?"
        rows = self._run(lambda tx: tx.all(sql, (learner.id,)), False)
        return {(r[0], r[1]): Solve(*r) for r in rows}

    def answers(self, learner: Learner) -> list[tuple[str, str, str, bool, float]]:
        """Every checked answer of a learner: (lesson, exercise, answer, correct, at), oldest first."""
        sql = "SELECT lesson, exercise, answer, correct, at FROM answers WHERE learner = ? ORDER BY id"
        return [(r[0], r[1], r[2], bool(r[3]), r[4]) for r in self._run(lambda tx: tx.all(sql, (learner.id,)), False)]

    def record_class_answer(
        self,
        session: str,
        learner: str,
        name: str,
        question: str,
        title: str,
        seed: int | None,
        answer: str,
        correct: bool,
        kind: str = "",
    ) -> None:
        """One answer to a question put to a class, as the teacher's console received it."""
        row = (
            _text(session)[:64],
            _text(learner)[:64],
            _text(name)[:NAME_MAX],
            _text(question)[:200],
            _text(title)[:200],
            seed,
            _text(answer)[:ANSWER_MAX],
            int(bool(correct)),
            _text(kind)[:80],
            time.time(),
        )
        sql = (
            "INSERT INTO class_answers (session, learner, name, question, title, seed, answer, correct, kind, at)"
            " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"
        )
        self._run(lambda tx: tx.write(sql, row))

    def class_answers(self, session: str) -> list[dict]:
        """Every answer of one class session, oldest first."""
        sql = (
            "SELECT name, question, title, seed, answer, correct, kind, at, learner FROM class_answers"
            " WHERE session = ? ORDER BY id"
        )
        keys = ("name", "question", "title", "seed", "answer", "correct", "kind", "at", "learner")
        rows = self._run(lambda tx: tx.all(sql, (str(session),)), False)
        return [dict(zip(keys, (*r[:5], bool(r[5]), *r[6:]))) for r in rows]

    def class_sessions(self) -> list[tuple[str, int]]:
        """(session, answers) of every class session with answers, newest first."""
        sql = "SELECT session, count(*), max(at) FROM class_answers GROUP BY session ORDER BY max(at) DESC"
        return [(r[0], r[1]) for r in self._run(lambda tx: tx.all(sql), False)]

    def activity(self) -> list[Activity]:
        """Per learner and exercise: answers, right answers, hints, solutions, solved, last time (for reports)."""
        sql = """
            WITH work AS (
                SELECT learner, lesson, exercise, count(*) AS attempts, sum(correct) AS correct, 0 AS hints,
                       0 AS solutions, max(at) AS last FROM answers GROUP BY learner, lesson, exercise
                UNION ALL
                SELECT learner, lesson, exercise, 0, 0, sum(kind = 'hint'), sum(kind = 'solution'), max(at)
                FROM reveals GROUP BY learner, lesson, exercise)
            SELECT l.id, l.name, l.pin, w.lesson, w.exercise, sum(w.attempts), sum(w.correct), sum(w.hints),
                   sum(w.solutions), max(w.last), s.learner IS NOT NULL
            FROM work w JOIN learners l ON l.id = w.learner
            LEFT JOIN solved s ON s.learner = w.learner AND s.lesson = w.lesson AND s.exercise = w.exercise
            GROUP BY w.learner, w.lesson, w.exercise
            ORDER BY l.name IS NULL, l.name_key, l.created, w.lesson, w.exercise
        """
        rows = self._run(lambda tx: tx.all(sql), False)
        return [Activity(self._learner(r[:3]), r[3], r[4], r[5], r[6], r[7], r[8], bool(r[10]), r[9]) for r in rows]
