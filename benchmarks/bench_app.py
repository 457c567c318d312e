"""The UR5 robot view driven over the websocket as a browser would: server time and bytes per slider update.

`screwlab robot ur5` runs as a subprocess on 127.0.0.1. A raw websocket client speaks viser's protocol
(subprotocol ``viser-v<version>``; it sends a ViewerCameraMessage so the server counts it as a connected
tab; every server frame is [8 B msgpack size][8 B compressed size][zstd msgpack][binary buffers]). It turns
the velocity field on (and gives the joint rates non-zero values so the field is not all zero), then moves
the first joint slider with GuiUpdateMessages, one at a time, waiting after each until the server has been
quiet for QUIET_S: first from the pose the page opens with (θ = 0, a singular pose of the UR5, where the
view explains which screws are dependent), then with the other joints at a generic pose.

Per update: server time = the server's own `timestampSec` stamp on the last frame the update caused
(perf_counter, CLOCK_MONOTONIC on Linux, shared by both processes) minus the moment the client sent the
update; round trip = the moment the client received that frame minus the moment it sent the update; bytes
= the websocket payload bytes of the frames the update caused; server CPU time = the user + system CPU
time the server process used over all timed updates, divided by their number (it does not grow when the
machine is busy, unlike the times, which include waiting for a core).
"""

from __future__ import annotations

import asyncio
import os
import time
import urllib.parse
from dataclasses import dataclass, field
from pathlib import Path

import msgspec
import numpy as np
import viser

from screwlab.testing import decode_frame, serving

UPDATES = 150
WARMUP = 10
QUIET_S = 0.08  # > 4 viser message windows (1/60 s each)
UPDATE_TIMEOUT_S = 5.0
START_TIMEOUT_S = 90.0
MIN_ARROWS = 1000
TARGETS = {"median_ms": 5.0, "p95_ms": 15.0, "kb": 40.0}
FIELD_WORDS = ("field",)
GENERIC_POSE = (-0.6, 1.1, -0.5, 0.8, 0.3)  # joints 2.. for the second sweep (the UR5 at θ = 0 is singular)
RATE_WORDS = ("rate", "θ̇", "dot", "speed", "velocity")


CAMERA = {
    "type": "ViewerCameraMessage",
    "wxyz": (1.0, 0.0, 0.0, 0.0),
    "position": (2.0, -2.0, 1.5),
    "fov": 1.3,
    "near": 0.01,
    "far": 1000.0,
    "image_height": 800,
    "image_width": 1280,
    "look_at": (0.0, 0.0, 0.3),
    "up_direction": (0.0, 0.0, 1.0),
}


@dataclass
class Tab:
    """What a browser tab knows: the GUI components, and the arrow nodes with their count and visibility."""

    gui: dict[str, dict] = field(default_factory=dict)  # uuid -> {"type", "label", "value", "props", "order"}
    arrows: dict[str, int] = field(default_factory=dict)  # node name -> number of arrows
    visible: dict[str, bool] = field(default_factory=dict)
    updated: set[str] = field(default_factory=set)  # scene nodes updated since last reset
    errors: list[str] = field(default_factory=list)  # red notifications: a callback failed

    def apply(self, payload: dict, buffers: list[memoryview]) -> None:
        for m in payload["messages"]:
            t = m["type"]
            if t.startswith("Gui") and "props" in m and "uuid" in m and "value" in m:
                p = m["props"]
                self.gui[m["uuid"]] = {"type": t, "label": p.get("label") or "", "value": m["value"], "props": p}
            elif t == "GuiUpdateMessage" and m["uuid"] in self.gui and "value" in m["updates"]:
                self.gui[m["uuid"]]["value"] = m["updates"]["value"]
            elif t == "GuiRemoveMessage":
                self.gui.pop(m["uuid"], None)
            elif t == "NotificationShowMessage" and m["props"].get("color") == "red":
                self.errors.append(f"{m['props']['title']}: {m['props']['body']}")
            elif t == "ArrowMessage":
                self.arrows[m["name"]] = _count(m["props"]["points"], buffers)
                self.updated.add(m["name"])
            elif t == "SceneNodeUpdateMessage":
                if m["name"] in self.arrows and "points" in m["updates"]:
                    self.arrows[m["name"]] = _count(m["updates"]["points"], buffers)
                self.updated.add(m["name"])
            elif t == "SetSceneNodeVisibilityMessage":
                self.visible[m["name"]] = m["visible"]
            elif t == "RemoveSceneNodeMessage":
                self.arrows.pop(m["name"], None)

    def shown_arrows(self) -> int:
        """Arrows in the largest visible arrow node (the field; a node is hidden if it or a parent is)."""

        def shown(name: str) -> bool:
            parts = name.split("/")
            return all(self.visible.get("/".join(parts[:i]) or "/", True) for i in range(2, len(parts) + 1))

        return max((n for name, n in self.arrows.items() if shown(name)), default=0)

    def controls(self, kind: str, words: tuple[str, ...] = ()) -> list[dict]:
        items = sorted(
            ({"uuid": u, **c} for u, c in self.gui.items() if c["type"] == kind),
            key=lambda c: c["props"].get("order", 0),
        )
        if words:
            items = [c for c in items if any(w in c["label"].lower() for w in words)]
        return items


def _count(placeholder, buffers) -> int:
    if isinstance(placeholder, dict) and "__binary_index" in placeholder:
        return buffers[placeholder["__binary_index"]].nbytes // (6 * np.dtype(placeholder["dtype"]).itemsize)
    return len(placeholder)


class Client:
    """A raw websocket client acting as one browser tab."""

    def __init__(self, ws):
        self.ws = ws
        self.tab = Tab()

    async def send(self, message: dict) -> float:
        t = time.perf_counter()
        await self.ws.send(msgspec.msgpack.encode(message))
        return t

    async def drain(self, quiet: float = QUIET_S, timeout: float = UPDATE_TIMEOUT_S) -> list[tuple[float, int, float]]:
        """Wait up to `timeout` s for a first frame, then receive until the server has been quiet for `quiet` s.

        Returns [(received at, bytes, server stamp)] per frame."""
        frames, deadline = [], time.perf_counter() + timeout
        while (left := deadline - time.perf_counter()) > 0:
            try:
                frame = await asyncio.wait_for(self.ws.recv(), min(left, quiet) if frames else left)
            except TimeoutError:
                break
            received = time.perf_counter()
            payload, buffers = decode_frame(frame)
            self.tab.apply(payload, buffers)
            for m in payload["messages"]:  # a browser without a stored learner key: it answers "none"
                if m["type"] == "LocalStorageGetItemRequestMessage":
                    reply = {"type": "LocalStorageGetItemResponseMessage", "value": None, "error": None}
                    await self.send({**reply, "request_uuid": m["request_uuid"]})
            frames.append((received, len(frame), float(payload["timestampSec"])))
        return frames

    async def set_value(self, uuid: str, value) -> tuple[float, list]:
        sent = await self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})
        frames = await self.drain()
        if self.tab.errors:
            raise RuntimeError(f"the app showed an error after setting {uuid} to {value}: {self.tab.errors[0]}")
        return sent, frames


def sweep(lo: float, hi: float, step: float, n: int) -> np.ndarray:
    """n slider values going back and forth over the middle half of [lo, hi]; consecutive values differ."""
    half = max(1, int(0.25 * (hi - lo) / step))  # steps from the middle to either end of the sweep
    stride = max(1, min(half, (4 * half) // 40))  # about 40 updates per back-and-forth
    i = (np.arange(n) * stride) % (4 * half)
    tri = np.where(i <= 2 * half, i, 4 * half - i)  # 0 .. 2*half .. 0
    return 0.5 * (lo + hi) + (tri - half) * step


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far (Linux /proc), or NaN where that is not readable."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


async def drive(port: int, updates: int = UPDATES, pid: int | None = None) -> dict:
    import websockets

    url = f"ws://127.0.0.1:{port}"
    async with websockets.connect(url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None) as ws:
        c = Client(ws)
        await c.send(CAMERA)
        deadline = time.perf_counter() + START_TIMEOUT_S
        while time.perf_counter() < deadline:  # until the page has built its panel
            await c.drain(quiet=1.0, timeout=START_TIMEOUT_S)
            if c.tab.controls("GuiCheckboxMessage", FIELD_WORDS) and c.tab.controls("GuiSliderMessage"):
                break
        if c.tab.errors:
            raise RuntimeError(f"the app showed an error while opening the robot view: {c.tab.errors[0]}")
        boxes = c.tab.controls("GuiCheckboxMessage", FIELD_WORDS)
        if not boxes:
            raise RuntimeError("the robot view has no checkbox whose label mentions the velocity field")
        for box in boxes:
            if not box["value"]:
                await c.set_value(box["uuid"], True)
        sliders = c.tab.controls("GuiSliderMessage")
        rates = [s for s in sliders if any(w in s["label"].lower() for w in RATE_WORDS)]
        for k, r in enumerate(rates):  # non-zero joint rates, so the end-effector twist and its field are not zero
            lo, hi = r["props"]["min"], r["props"]["max"]
            await c.set_value(r["uuid"], float(np.clip(0.3 + 0.1 * k, lo, hi)))
        joints = [s for s in sliders if s not in rates]
        if not joints:
            raise RuntimeError("the robot view has no joint slider")
        joint = joints[0]
        results = {"arrows": c.tab.shown_arrows(), "joint": joint["label"]}
        results["home pose"] = await sweep_joint(c, joint, updates, pid)
        for other, value in zip(joints[1:], GENERIC_POSE):  # then away from the home pose, which is singular
            await c.set_value(other["uuid"], float(np.clip(value, other["props"]["min"], other["props"]["max"])))
        results["generic pose"] = await sweep_joint(c, joint, updates, pid)
        return results


async def sweep_joint(c: Client, joint: dict, updates: int, pid: int | None) -> dict:
    """Move one slider `updates` times (after WARMUP untimed ones); times, bytes and CPU per update."""
    lo, hi, step = joint["props"]["min"], joint["props"]["max"], joint["props"]["step"] or 0.01
    values = sweep(lo, hi, step, updates + WARMUP)
    server_ms, round_ms, nbytes, frames_per, field_updates = [], [], [], [], 0
    cpu0 = float("nan")
    for k, v in enumerate(values):
        if k == WARMUP and pid is not None:
            cpu0 = cpu_seconds(pid)
        c.tab.updated.clear()
        sent, frames = await c.set_value(joint["uuid"], float(v))
        if not frames:
            raise RuntimeError(f"no scene message after setting {joint['label']!r} to {v}")
        if k < WARMUP:
            continue
        server_ms.append(1e3 * (frames[-1][2] - sent))
        round_ms.append(1e3 * (frames[-1][0] - sent))
        nbytes.append(sum(f[1] for f in frames))
        frames_per.append(len(frames))
        field_updates += any(n in c.tab.updated for n in c.tab.arrows)
    cpu = (cpu_seconds(pid) - cpu0) if pid is not None else float("nan")
    return {
        "cpu_ms": 1e3 * cpu / max(len(server_ms), 1),
        "server_ms": np.array(server_ms),
        "round_ms": np.array(round_ms),
        "bytes": np.array(nbytes),
        "frames": np.array(frames_per),
        "field_updates": field_updates,
    }


def measure(updates: int = UPDATES) -> dict:
    with serving("robot", "ur5", "--workers", "1", timeout=START_TIMEOUT_S) as (url, proc):  # one process: its CPU
        port = urllib.parse.urlparse(url).port
        return asyncio.run(asyncio.wait_for(drive(port, updates, proc.pid), timeout=600))


def table():
    r = measure()
    phases = ("home pose", "generic pose")

    def ok(values, target):
        return "yes" if all(v <= target for v in values) else "NO"

    def stat(f):
        return [float(f(r[p])) for p in phases]

    n = len(r["home pose"]["server_ms"])
    med = stat(lambda x: np.median(x["server_ms"]))
    p95 = stat(lambda x: np.percentile(x["server_ms"], 95))
    kb_med = stat(lambda x: np.median(x["bytes"]) / 1024)
    kb_max = stat(lambda x: np.max(x["bytes"]) / 1024)
    changed = [r[p]["field_updates"] for p in phases]
    rows = [
        ["arrows in the shown velocity field", r["arrows"], "", f">= {MIN_ARROWS}", ok([-r["arrows"]], -MIN_ARROWS)],
        ["updates that changed the field", *(f"{k}/{n}" for k in changed), "all", ok([n - k for k in changed], 0)],
        ["server time, median (ms)", *med, f"<= {TARGETS['median_ms']}", ok(med, TARGETS["median_ms"])],
        ["server time, p95 (ms)", *p95, f"<= {TARGETS['p95_ms']}", ok(p95, TARGETS["p95_ms"])],
        ["server CPU time per update (ms)", *stat(lambda x: x["cpu_ms"]), "", ""],
        ["round trip, median (ms)", *stat(lambda x: np.median(x["round_ms"])), "", ""],
        ["round trip, p95 (ms)", *stat(lambda x: np.percentile(x["round_ms"], 95)), "", ""],
        ["KB sent per update, median", *kb_med, f"<= {TARGETS['kb']}", ok(kb_med, TARGETS["kb"])],
        ["KB sent per update, max", *kb_max, f"<= {TARGETS['kb']}", ok(kb_max, TARGETS["kb"])],
        ["frames per update, median", *stat(lambda x: np.median(x["frames"])), "", ""],
    ]
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    title = f"UR5 robot view over the websocket: {n} updates of slider {r['joint']!r}, field on (load {load})"
    return title, ["quantity", *phases, "target", "met"], rows


if __name__ == "__main__":
    from benchmarks.__main__ import format_table

    print(format_table(*table()))
