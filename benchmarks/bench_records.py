"""Learner records: what they add to what the learner waits for, on a data directory holding 10,000 answers.

- record one checked answer: Records.record_answer, the one call the Check button adds (a transaction,
  BEGIN IMMEDIATE … COMMIT, in WAL mode with synchronous=NORMAL), REPEAT times in a file that already holds
  STORED answers of the same learner; then the same while another process writes an answer every
  millisecond into the same file; and, for comparison, with synchronous=FULL (an fsync per answer, which
  would also survive a power cut).
- open the home screen: what the home screen asks the records (the Continue hook: the learner's place and
  solved exercises), and the whole home page built by the App for a tab (the still scene included) with the
  10,000 answers and with an empty data directory; the difference is what the stored answers add.
- find the learner of a known browser key (what a connecting tab asks, after the browser's answer).

Times are wall-clock (time.perf_counter) per call: what the user waits for, on a machine shared with
other work (the load average is in the title).
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

from screwlab.records import FILE_NAME, Records

STORED = 10_000
REPEAT = 400
HOME_REPEAT = 60
TARGET_MS = 5.0
PARAMS = {"V": np.array([1.0, -2.0, 0.5, 0.0, 3.0, 1.0]), "p": np.array([1.0, 0.0, -1.0])}
KEY = "b" * 32

WRITER = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from screwlab.records import Records
    r = Records(sys.argv[1])
    other = r.for_browser("o" * 32)
    stop = Path(sys.argv[2])
    n = 0
    while not stop.exists():
        r.record_answer(other, "pitch", "pitch", str(n), {}, n % 5 == 0)
        n += 1
        time.sleep(0.001)
    r.close()
    print(n)
    """
)


def ms(times: list[float]) -> tuple[float, float]:
    a = 1e3 * np.asarray(times)
    return float(np.median(a)), float(np.percentile(a, 95))


def fill(path: Path) -> Records:
    """A records file with STORED answers of one learner (every exercise of the course touched)."""
    from screwlab.lessons import catalog

    r = Records(path, out=io.StringIO())
    learner = r.for_browser(KEY)
    keys = [(c.id, e.key) for c in catalog.lessons() for e in c.exercises]
    for i in range(STORED):
        lesson, exercise = keys[i % len(keys)]
        r.record_answer(learner, lesson, exercise, f"({i}, 1, 2)", PARAMS, i % 3 == 0)
    r.set_place(learner, "lesson", {"id": "poe", "section": "exercises", "exercise": keys[20][1]})
    return r


def time_answers(r: Records, n: int = REPEAT) -> list[float]:
    learner = r.for_browser(KEY)
    out = []
    for i in range(n):
        t = time.perf_counter()
        r.record_answer(learner, "poe", "fk", f"({i}, 0, 0)", PARAMS, i % 2 == 0)
        out.append(time.perf_counter() - t)
    return out


class _Storage:
    """A browser's localStorage that already holds the learner's key."""

    def get_item(self, key, timeout=None):
        return KEY

    def set_item(self, key, value):
        pass


class _Tab:
    """A tab stand-in for the App (the server's scene and GUI; no websocket)."""

    def __init__(self, server, client_id):
        self.scene, self.gui, self.client_id = server.scene, server.gui, client_id
        self.local_storage = _Storage()

    def add_notification(self, **kw):
        pass

    def atomic(self):
        return contextlib.nullcontext()

    def flush(self):
        pass


def time_home(stored: Records, empty: Records, n: int = HOME_REPEAT) -> dict[str, list[float]]:
    """Seconds per home screen, the two data directories taken in turn (so that load on the machine falls
    on both alike): the records work (the Continue hook) and the whole page."""
    from screwlab.pages.home import resume_for
    from screwlab.server import App

    with contextlib.redirect_stdout(io.StringIO()):
        apps = {"stored": App(port=0, records=stored), "empty": App(port=0, records=empty)}
    times: dict[str, list[float]] = {f"{k} {w}": [] for k in apps for w in ("hook", "page")}
    try:
        tabs = {k: _Tab(a.server, 1) for k, a in apps.items()}
        learners = {k: a.learners.identify(tabs[k]) for k, a in apps.items()}
        for _ in range(n):
            for k, a in apps.items():
                t = time.perf_counter()
                resume_for(a, learners[k])
                times[f"{k} hook"].append(time.perf_counter() - t)
                t = time.perf_counter()
                a.open(tabs[k], "home")
                times[f"{k} page"].append(time.perf_counter() - t)
        return times
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            for a in apps.values():
                a.server.stop()


def measure() -> dict:
    res = {}
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / FILE_NAME
        r = fill(path)
        res["answer"] = time_answers(r)
        t0 = time.perf_counter()
        for _ in range(REPEAT):
            r.for_browser(KEY)
        res["identify_ms"] = 1e3 * (time.perf_counter() - t0) / REPEAT
        stop = Path(d) / "stop"
        writer = subprocess.Popen(
            [sys.executable, "-c", WRITER, str(path), str(stop)], stdout=subprocess.PIPE, text=True
        )
        time.sleep(1.0)
        res["answer_contended"] = time_answers(r)
        stop.touch()
        res["other_writes"] = int(writer.communicate(timeout=60)[0] or 0)
        r._db.execute("PRAGMA synchronous = FULL")  # for comparison only: the app runs NORMAL
        res["answer_full"] = time_answers(r, REPEAT // 4)
        r._db.execute("PRAGMA synchronous = NORMAL")
        res["stored"] = r._db.execute("SELECT count(*) FROM answers").fetchone()[0]
        res["in_memory"] = r.in_memory
        with tempfile.TemporaryDirectory() as d2:
            res.update(time_home(r, Records(Path(d2) / FILE_NAME, out=io.StringIO())))
    return res


def table():
    r = measure()

    def ok(x):
        return "yes" if x <= TARGET_MS else "NO"

    a_med, a_p95 = ms(r["answer"])
    c_med, c_p95 = ms(r["answer_contended"])
    f_med, f_p95 = ms(r["answer_full"])
    h_med, h_p95 = ms(r["stored hook"])
    e_med, e_p95 = ms(r["empty hook"])
    hp_med, hp_p95 = ms(r["stored page"])
    ep_med, ep_p95 = ms(r["empty page"])
    added = hp_med - ep_med
    t = f"<= {TARGET_MS:g}"
    rows = [
        ["record one checked answer", a_med, a_p95, t, ok(a_p95)],
        [f"  ... while another process writes ({r['other_writes']} answers meanwhile)", c_med, c_p95, t, ok(c_p95)],
        ["  ... with synchronous=FULL (not used: fsync per answer)", f_med, f_p95, "", ""],
        ["home screen: records asked (Continue hook)", h_med, h_p95, t, ok(h_p95)],
        ["  ... same, empty data directory", e_med, e_p95, "", ""],
        ["home screen: whole page opened", hp_med, hp_p95, "", ""],
        ["  ... same, empty data directory", ep_med, ep_p95, "", ""],
        ["  ... added by the stored answers (difference of medians)", added, float("nan"), t, ok(added)],
        ["find a browser's learner (a tab connects)", r["identify_ms"], float("nan"), t, ok(r["identify_ms"])],
    ]
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    title = (
        f"Learner records: ms per call, {r['stored']} answers stored{' (IN MEMORY: a fault)' if r['in_memory'] else ''}"
        f" (load {load})"
    )
    return title, ["quantity", "median (ms)", "p95 (ms)", "target", "met"], rows


if __name__ == "__main__":
    from benchmarks.__main__ import format_table

    print(format_table(*table()))
