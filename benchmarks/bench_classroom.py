"""A classroom on this machine, its 40 browser tabs included: raw websocket clients on one event loop.

(a) 40 tabs of `screwlab robot ur5` (served by as many worker processes as this machine has cores), each
    with the velocity field on, each dragging the shoulder slider at 10 Hz for 30 s. Round trip of a move =
    from sending it to the first frame the tab receives after it (a frame that comes after several moves,
    because the server drew them once, answers each of them).
(b) `screwlab classroom`: 40 students join and follow; the teacher's tab opens the UR5's robot view and moves
    its shoulder slider 100 times, one move every 0.3 s. Per move: from the teacher's move to the last
    following student's first frame after it.
(c) the teacher puts a lesson's exercise to the class; the 40 students answer at once: every answer must be
    stored (the session's answers in the records), and the console must count them all.

Clients and servers share the 2 cores: the clients' own work (receiving every frame, reading only its
size) is part of the load, as it is when the tabs run on the same laptop.
"""

from __future__ import annotations

import asyncio
import os
import re
import subprocess
import tempfile
import time

import msgspec
import numpy as np
import viser
import websockets

from benchmarks.bench_app import CAMERA, FIELD_WORDS, RATE_WORDS, Tab, decode_frame
from screwlab.testing import app_command, free_port

TABS = 40
RATE_HZ = 10.0
DRAG_S = 30.0
TIMEOUT_S = 5.0
TEACHER_MOVES = 100
MOVE_EVERY_S = 0.3
TARGETS = {"a_p95_ms": 50.0, "b_p95_ms": 100.0}


class Browser:
    """One tab: a websocket, the GUI it was sent (while `parsing`), and the arrival times of its frames."""

    def __init__(self, ws):
        self.ws = ws
        self.tab = Tab()
        self.parsing = True
        self.arrivals: list[float] = []
        self.pending: list[float] = []  # moves sent and not yet answered by a frame
        self.rtts: list[float] = []
        self.texts: dict[str, str] = {}  # markdown uuid -> content
        self.reader = asyncio.get_running_loop().create_task(self._read())

    @classmethod
    async def open(cls, port: int) -> Browser:
        ws = await websockets.connect(
            f"ws://127.0.0.1:{port}", subprotocols=[f"viser-v{viser.__version__}"], max_size=None
        )
        b = cls(ws)
        await b.send(CAMERA)
        return b

    async def _read(self) -> None:
        try:
            async for frame in self.ws:
                now = time.perf_counter()
                self.arrivals.append(now)
                if self.pending:
                    self.rtts += [now - t for t in self.pending]
                    self.pending.clear()
                if self.parsing:
                    payload, buffers = decode_frame(frame)
                    for m in payload["messages"]:
                        if m["type"] == "LocalStorageGetItemRequestMessage":  # a browser without a key yet
                            reply = {"type": "LocalStorageGetItemResponseMessage", "value": None, "error": None}
                            await self.send({**reply, "request_uuid": m["request_uuid"]})
                    self.tab.apply(payload, buffers)
                    for m in payload["messages"]:  # (Tab keeps inputs only: markdown has no value)
                        if m["type"] == "GuiMarkdownMessage":
                            self.texts[m["uuid"]] = m["props"].get("_markdown", "")
                        elif m["type"] == "GuiUpdateMessage" and m["uuid"] in self.texts:
                            self.texts[m["uuid"]] = m["updates"].get("_markdown", self.texts[m["uuid"]])
                        elif m["type"] == "GuiRemoveMessage":
                            self.texts.pop(m["uuid"], None)
        except websockets.exceptions.ConnectionClosed:
            pass

    async def send(self, message: dict) -> float:
        t = time.perf_counter()
        await self.ws.send(msgspec.msgpack.encode(message))
        return t

    async def set(self, uuid: str, value) -> float:
        return await self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})

    async def wait_for(self, predicate, timeout: float = 120.0):
        deadline = time.perf_counter() + timeout
        while time.perf_counter() < deadline:
            value = predicate()
            if value:
                return value
            await asyncio.sleep(0.05)
        raise TimeoutError("a tab did not get what it waited for")

    def find(self, kind: str, words: tuple[str, ...] = (), exact: str | None = None) -> list[dict]:
        found = self.tab.controls(kind, words)
        return [c for c in found if exact is None or c["label"] == exact]

    def markdown(self) -> list[str]:
        return list(self.texts.values())

    async def close(self) -> None:
        await self.ws.close()
        self.reader.cancel()


def _start(args: list[str], tmp: str) -> tuple[subprocess.Popen, str]:
    log = open(os.path.join(tmp, "server.log"), "w+")  # noqa: SIM115
    proc = subprocess.Popen(app_command(*args), stdout=log, stderr=subprocess.STDOUT, cwd=tmp, env=dict(os.environ))
    deadline = time.monotonic() + 240
    text = ""
    while time.monotonic() < deadline:
        log.seek(0)
        text = log.read()
        if ("serving" in text and "robot" in args) or "teacher's console" in text:
            return proc, text
        if proc.poll() is not None:
            break
        time.sleep(0.3)
    proc.kill()
    raise RuntimeError(f"`screwlab {' '.join(args)}` did not start:\n{text[-2000:]}")


def _stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(30)
    except subprocess.TimeoutExpired:
        proc.kill()


def _percentile(xs, q) -> float:
    return float(np.percentile(np.asarray(xs), q)) if len(xs) else float("nan")


# -- (a) -------------------------------------------------------------------------------------------------
async def _robot_tab(port: int) -> tuple[Browser, dict]:
    b = await Browser.open(port)
    await b.wait_for(lambda: b.find("GuiCheckboxMessage", FIELD_WORDS) and b.find("GuiSliderMessage"))
    for box in b.find("GuiCheckboxMessage", FIELD_WORDS):
        if not box["value"]:
            await b.set(box["uuid"], True)
    sliders = b.find("GuiSliderMessage")
    rates = [s for s in sliders if any(w in s["label"].lower() for w in RATE_WORDS)]
    for k, r in enumerate(rates):
        await b.set(r["uuid"], float(np.clip(0.3 + 0.1 * k, r["props"]["min"], r["props"]["max"])))
    joint = next(s for s in sliders if s not in rates)
    await asyncio.sleep(1.0)
    b.parsing = False
    b.rtts.clear()
    return b, joint


async def _drag(b: Browser, joint: dict, offset: float, until: float) -> int:
    lo, hi = joint["props"]["min"], joint["props"]["max"]
    await asyncio.sleep(offset)
    k, sent = 0, 0
    while time.perf_counter() < until:
        v = 0.5 * (lo + hi) + 0.25 * (hi - lo) * np.sin(0.7 * k)
        b.pending.append(await b.set(joint["uuid"], float(v)))
        sent += 1
        k += 1
        await asyncio.sleep(1.0 / RATE_HZ)
    return sent


async def _run_a(port: int) -> dict:
    tabs = []
    for _ in range(TABS):  # one at a time: each builds its page, then waits
        tabs.append(await _robot_tab(port))
    until = time.perf_counter() + DRAG_S
    sent = await asyncio.gather(*[_drag(b, j, i / (TABS * RATE_HZ), until) for i, (b, j) in enumerate(tabs)])
    await asyncio.sleep(TIMEOUT_S)
    rtts = [r for b, _ in tabs for r in b.rtts]
    unanswered = sum(len(b.pending) for b, _ in tabs)
    for b, _ in tabs:
        await b.close()
    return {"sent": sum(sent), "answered": len(rtts), "timeouts": unanswered, "rtt": rtts}


def measure_a() -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        port = free_port()
        proc, _ = _start(["robot", "ur5", "--port", str(port), "--no-records"], tmp)
        try:
            return asyncio.run(_run_a(port))
        finally:
            _stop(proc)


# -- (b) and (c) -------------------------------------------------------------------------------------------
async def _join(port: int, name: str, code: str) -> Browser:
    while True:  # as a browser does, connect again when a busy worker sends the tab back
        b = await Browser.open(port)
        await b.wait_for(
            lambda b=b: (
                b.reader.done() or (b.find("GuiTextMessage", ("your name",)) and b.find("GuiButtonMessage", (), "Join"))
            )
        )
        if not b.reader.done():
            break
    await b.set(b.find("GuiTextMessage", ("your name",))[0]["uuid"], name)
    await b.set(b.find("GuiTextMessage", ("join code",))[0]["uuid"], code)
    await b.set(b.find("GuiButtonMessage", (), "Join")[0]["uuid"], True)
    await b.wait_for(lambda: any("following the teacher" in m for m in b.markdown()))
    return b


async def _click(b: Browser, label: str) -> None:
    (button,) = await b.wait_for(lambda: b.find("GuiButtonMessage", (), label))
    await b.set(button["uuid"], True)


async def _run_bc(sport: int, tport: int, code: str, data: str, session: str) -> dict:
    teacher = await Browser.open(tport)
    await _click(teacher, "Home")
    await _click(teacher, "Robot view")
    slider = await teacher.wait_for(lambda: teacher.find("GuiSliderMessage", (), "shoulder_pan"))
    students = [await _join(sport, f"student {i + 1:02d}", code) for i in range(TABS)]
    for s in students:  # each follows the robot view by now
        await s.wait_for(lambda s=s: s.find("GuiSliderMessage", (), "shoulder_pan"))
    await asyncio.sleep(2.0)
    for s in [teacher, *students]:
        s.parsing = False
    lags = []
    lo, hi = slider[0]["props"]["min"], slider[0]["props"]["max"]
    for k in range(TEACHER_MOVES):
        marks = [len(s.arrivals) for s in students]
        value = 0.5 * (lo + hi) + 0.25 * (hi - lo) * np.sin(0.5 * k + 0.3)  # never the value it has
        t0 = await teacher.set(slider[0]["uuid"], float(value))
        deadline = t0 + TIMEOUT_S
        while time.perf_counter() < deadline and any(len(s.arrivals) == m for s, m in zip(students, marks)):
            await asyncio.sleep(0.002)
        got = [s.arrivals[m] for s, m in zip(students, marks) if len(s.arrivals) > m]
        lags.append(max(got) - t0 if len(got) == len(students) else TIMEOUT_S)  # a student got nothing: 5 s
        await asyncio.sleep(max(0.0, MOVE_EVERY_S - (time.perf_counter() - t0)))
    # (c): the teacher opens the twists lesson and asks its first exercise, the same numbers for all
    for s in [teacher, *students]:
        s.parsing = True
    await _click(teacher, "Home")
    await _click(teacher, "Lessons")
    await _click(teacher, next_lesson_label(teacher))
    await _click(teacher, "Ask the class")
    fields = []
    for s in students:
        await s.wait_for(
            lambda s=s: s.find("GuiTextMessage", (), "answer") and s.find("GuiButtonMessage", (), "Submit")
        )
        answer, submit = s.find("GuiTextMessage", (), "answer"), s.find("GuiButtonMessage", (), "Submit")
        fields.append((s, answer[0]["uuid"], submit[0]["uuid"]))
    t0 = time.perf_counter()
    for s, a, _ in fields:
        await s.set(a, "(1, 2, 3, 4, 5, 6)")
    await asyncio.gather(*[s.set(sub, True) for s, _, sub in fields])
    counted = await teacher.wait_for(lambda: _answered(teacher) == TABS, timeout=60.0) and time.perf_counter() - t0
    from screwlab.records import Records

    records = Records.in_dir(data)
    stored = len(records.class_answers(session))
    records.close()
    for s in [teacher, *students]:
        await s.close()
    return {"lags": lags, "stored": stored, "answer_s": counted}


def next_lesson_label(teacher: Browser) -> str:
    """The contents button of the twists lesson ("N. Twists")."""
    buttons = [c["label"] for c in teacher.find("GuiButtonMessage") if re.match(r"\d+\. Twists\b", c["label"])]
    return buttons[0] if buttons else "2. Twists"


def _answered(teacher: Browser) -> int:
    for m in teacher.markdown():
        found = re.search(r"\*\*(\d+)\*\* of \d+ answered", m)
        if found:
            return int(found.group(1))
    return -1


def measure_bc() -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        sport, tport = free_port(), free_port()
        args = ["classroom", "--host", "127.0.0.1", "--port", str(sport), "--teacher-port", str(tport)]
        proc, text = _start([*args, "--data-dir", tmp], tmp)
        try:
            code = re.search(r"join code (\w+)", text).group(1)
            session = re.search(r"session (\S+),", text).group(1)
            return asyncio.run(_run_bc(sport, tport, code, tmp, session))
        finally:
            _stop(proc)


def table():
    """(title, header, rows) for `python3 -m benchmarks classroom`."""
    load0 = os.getloadavg()
    a = measure_a()
    bc = measure_bc()
    load1 = os.getloadavg()
    rtt_ms = [1e3 * x for x in a["rtt"]]
    lag_ms = [1e3 * x for x in bc["lags"]]
    a95, b95 = _percentile(rtt_ms, 95), _percentile(lag_ms, 95)
    rows = [
        ["(a) moves sent", a["sent"], "", ""],
        ["(a) moves answered", a["answered"], "", ""],
        ["(a) moves with no frame within 5 s", a["timeouts"], "0", "yes" if a["timeouts"] == 0 else "no"],
        ["(a) round trip, median (ms)", round(_percentile(rtt_ms, 50), 1), "", ""],
        [
            "(a) round trip, p95 (ms)",
            round(a95, 1),
            f"<= {TARGETS['a_p95_ms']:g}",
            "yes" if a95 <= TARGETS["a_p95_ms"] else "no",
        ],
        ["(a) moves answered per second", round(a["answered"] / DRAG_S), "", ""],
        ["(b) moves some student got no frame of within 5 s", sum(x >= 1e3 * TIMEOUT_S for x in lag_ms), "0", ""],
        ["(b) teacher's move to the last student's frame, median (ms)", round(_percentile(lag_ms, 50), 1), "", ""],
        [
            "(b) the same, p95 (ms)",
            round(b95, 1),
            f"<= {TARGETS['b_p95_ms']:g}",
            "yes" if b95 <= TARGETS["b_p95_ms"] else "no",
        ],
        ["(c) answers stored", f"{bc['stored']} / {TABS}", f"{TABS}", "yes" if bc["stored"] == TABS else "no"],
        ["(c) all counted on the console after (s)", round(bc["answer_s"], 2) if bc["answer_s"] else "never", "", ""],
    ]
    title = (
        f"A classroom: {TABS} tabs and the servers on this {os.cpu_count()}-core machine "
        f"(load {load0[0]:.1f} before, {load1[0]:.1f} after)"
    )
    return title, ["quantity", "measured", "target", "met"], rows
