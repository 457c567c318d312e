"""What hostile input and careless tabs cost the server (issue 12): the time until a hostile file or value is
refused, and the memory, threads and CPU left behind by tabs that come and go or sit idle.

Everything runs in this process (an App on 127.0.0.1 and FakeBrowser tabs, or load_upload directly, whose
child process is timed with it), so memory is this process's RSS and CPU is its user + system time. The
idle pause is shortened to IDLE_S for the measurement (the app's default is screwlab.page.IDLE_PAUSE).
"""

from __future__ import annotations

import gc
import json
import resource
import threading
import time

import numpy as np

import screwlab.page
from screwlab.robot_upload import load_upload
from screwlab.server import App
from screwlab.testing import FakeBrowser, open_tab, wait_for

IDLE_S = 4.0
ANIMATED = "chasles"


def rss_mb() -> float:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS")) / 1024


def cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def cpu_percent(seconds: float) -> float:
    c0, t0 = cpu_s(), time.monotonic()
    time.sleep(seconds)
    return 100 * (cpu_s() - c0) / (time.monotonic() - t0)


def hostile_files() -> dict[str, tuple[str, bytes]]:
    leaf = ", ".join(["0"] * 9)
    bomb = [f"l0: &l0 [{leaf}]"] + [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]" for i in range(1, 9)]
    joints = [{"name": f"j{i}", "screw": [0, 0, 1, 0, 0, 0]} for i in range(10_000)]
    many = {"home": np.eye(4).tolist(), "joints": joints}
    urdf = ['<robot name="r"><link name="l0"/>']
    for i in range(1000):
        urdf.append(
            f'<link name="l{i + 1}"/><joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
            '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        )
    urdf.append("</robot>")
    return {
        "YAML alias bomb (597 B)": ("bomb.yaml", ("\n".join(bomb) + "\nhome: *l8\njoints: []\n").encode()),
        "screw list of 10,000 screws": ("many.json", json.dumps(many).encode()),
        "URDF of 1,000 joints": ("long.urdf", "\n".join(urdf).encode()),
        "JSON nested 100,000 deep": ("deep.json", ("[" * 100_000 + "]" * 100_000).encode()),
    }


def refusals(browser) -> int:
    return len(browser.notes())


def upload_rows() -> list:
    rows = []
    for what, (name, content) in hostile_files().items():
        t0 = time.monotonic()
        try:
            load_upload(name, content)
            verdict = "loaded"
        except ValueError as exc:
            verdict = str(exc).split(": ", 1)[-1][:60]
        rows.append([f"upload: {what}", time.monotonic() - t0, "s", verdict])
    return rows


def browser_rows() -> list:
    rows = []
    app = App(port=0, start="robot", start_params={"robot": "ur5"})
    try:
        b, c = open_tab(app.server, record=True)
        page = wait_for(lambda: app.page(c))
        for label, value in (("field points per side = 250", 250), ("field points per side = 1e9", 1e9)):
            n, t0 = refusals(b), time.monotonic()
            b.set_gui(page.field_density, value)
            wait_for(lambda n=n: refusals(b) > n, timeout=30)
            rows.append([f"browser sends {label}", time.monotonic() - t0, "s", "refused, nothing redrawn"])
        n, t0 = refusals(b), time.monotonic()
        b.upload(viser_uuid(page.menu_part.upload), "big.yaml", b"#" * 1024, size=200_000_000)
        wait_for(lambda: refusals(b) > n, timeout=30)
        rows.append(["upload declaring 200 MB", time.monotonic() - t0, "s", "refused before any part"])
        b.close()
    finally:
        app.stop()
    return rows


def tab_rows() -> list:
    rows = []
    idle_pause = getattr(screwlab.page, "IDLE_PAUSE", None)
    screwlab.page.IDLE_PAUSE = IDLE_S
    app = App(port=0, start="lesson", start_params={"id": ANIMATED})
    try:
        warm = [open_tab(app.server)[0] for _ in range(2)]  # the pool's threads, the ticker, imports
        time.sleep(1.0)
        for w in warm:
            w.close()
        wait_for(lambda: not app.server.get_clients(), timeout=30)
        time.sleep(1.0)
        gc.collect()
        rss0, threads0 = rss_mb(), threading.active_count()
        rows.append(["idle server: RSS", rss0, "MB", f"{threads0} threads"])
        for i in range(100):
            tab = FakeBrowser(app.port)
            time.sleep(0.0005 * i)  # closes 0–50 ms after connecting
            tab.close()
        time.sleep(3.0)
        wait_for(lambda: not app.server.get_clients(), timeout=60)
        gc.collect()
        rows.append(["100 tabs closed 0–50 ms after connecting: pages kept", float(len(app.pages)), "", ""])
        threads = f"{threading.active_count()} threads"
        rows.append(["  RSS after them (idle before)", rss_mb() - rss0, "MB more", threads])
        opened = [open_tab(app.server) for _ in range(10)]
        tabs = [b for b, _ in opened]
        wait_for(lambda: all(app.page(c) is not None for _, c in opened), timeout=60)
        for b, c in opened:
            lesson = getattr(app.page(c), "lesson", None)
            if lesson is not None and lesson.playing.value is False:
                b.set_gui(lesson.playing, True)  # (a lesson opens paused: each tab presses play)
        time.sleep(1.0)
        rows.append([f"10 tabs of lesson {ANIMATED}, playing: CPU", cpu_percent(3.0), "% of a core", ""])
        time.sleep(IDLE_S + 1.0)
        cpu = cpu_percent(3.0)
        playing = sum(
            bool(getattr(getattr(p, "lesson", None), "playing", None) and p.lesson.playing.value)
            for p in list(app.pages.values())
        )
        rows.append([f"  the same tabs after {IDLE_S:g} s idle: CPU", cpu, "% of a core", f"{playing} of 10 playing"])
        for t in tabs:
            t.close()
        wait_for(lambda: not app.server.get_clients(), timeout=60)
        time.sleep(1.0)
        gc.collect()
        threads = f"{threading.active_count()} threads, {len(app.pages)} pages kept"
        rows.append(["  all closed: RSS", rss_mb() - rss0, "MB more", threads])
    finally:
        screwlab.page.IDLE_PAUSE = idle_pause
        app.stop()
    return rows


def table():
    rows = upload_rows() + browser_rows() + tab_rows()
    return "Hostile input and idle tabs (issue 12)", ["measure", "value", "unit", "note"], rows


def viser_uuid(handle) -> str:
    from screwlab import viser_adapter

    return viser_adapter.gui_uuid(handle)
