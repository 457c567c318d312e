"""Progress outlasts the process: `screwlab` as a subprocess, an exercise solved over the websocket by a
stand-in browser that works the answer out from the prompt it was shown, the process killed with SIGKILL,
started again on the same data directory (served by two worker processes this time): the same browser finds
the exercise solved, and the home screen offers to continue there."""

from __future__ import annotations

import html
import os
import re
import signal
import sqlite3
import urllib.parse

import numpy as np

from screwlab.records import FILE_NAME
from screwlab.testing import FakeBrowser, serving, wait_for

START_S = 120


def numbers_after(name: str, text: str) -> np.ndarray:
    """The tuple written after 'name =' in a prompt (MathML stripped to its text)."""
    plain = html.unescape(re.sub(r"<[^>]+>", "", text)).replace("\u2212", "-")
    m = re.search(rf"\b{name}\s*=\s*\(([^)]*)\)", plain)
    assert m, f"no {name} = (...) in {plain!r}"
    return np.array([float(x) for x in m.group(1).split(",")])


def port_of(url: str) -> int:
    return urllib.parse.urlparse(url).port


def test_a_solved_exercise_survives_sigkill_and_home_offers_to_continue(tmp_path):
    data = tmp_path / "data"
    storage: dict[str, str] = {}  # the browser's localStorage, kept across the restart
    # one process (--workers 1), so that the SIGKILL hits the process that wrote the answer
    with serving("lesson", "velocity-field", "--data-dir", str(data), "--workers", "1", timeout=START_S) as (url, proc):
        b = FakeBrowser(port_of(url), storage=storage)
        try:
            folder = wait_for(lambda: b.find("folder", "Exercise 1:"), timeout=60)[0]
            prompt = wait_for(lambda: [m for m in b.markdown(folder["uuid"]) if "velocity of its point" in m])[0]
            V, p = numbers_after("V", prompt), numbers_after("p", prompt)
            v_p = V[3:] + np.cross(V[:3], p)  # v + ω × p, worked out here from the numbers shown
            (answer,) = b.find("text", "answer", exact=True, inside=folder["uuid"])
            (check,) = b.find("button", "Check", exact=True, inside=folder["uuid"])
            b.set_value(answer["uuid"], "(" + ", ".join(f"{x:g}" for x in v_p) + ")")
            b.set_value(check["uuid"], True)
            wait_for(lambda: any("Correct" in m for m in b.markdown(folder["uuid"])), timeout=30)
            os.kill(proc.pid, signal.SIGKILL)  # at once: no shutdown, no flush
            proc.wait(30)
        finally:
            b.close()
    assert proc.returncode == -signal.SIGKILL
    with sqlite3.connect(data / FILE_NAME) as db:
        assert db.execute("SELECT count(*) FROM answers WHERE correct").fetchone()[0] == 1

    with serving("--data-dir", str(data), "--workers", "2", timeout=START_S) as (url, _):  # worker processes now
        b = FakeBrowser(port_of(url), storage=storage)
        try:
            # (a page arrives in several frames: wait for all of what is checked)
            wait_for(lambda: any("1 of 3 solved (1) in this lesson" in m for m in b.markdown()), timeout=60)
            first = b.find("button")[0]
            assert first["label"] == "Continue: lesson 4"
            b.set_value(first["uuid"], True)
            folders = wait_for(lambda: (f := b.find("folder", "Exercise ")) and len(f) == 3 and f, timeout=60)
            assert folders[0]["label"].endswith("✓") and folders[0]["label"].startswith("Exercise 1:")
            assert not any(f["label"].endswith("✓") for f in folders[1:])
            assert not [n for n in b.notifications if n.get("color") in ("red", "yellow")]
        finally:
            b.close()
