"""Serving from several processes: one URL, tabs spread over the workers, a dead worker started again, and no
worker left behind when the supervisor stops or dies. Linux only (SO_REUSEPORT, /proc)."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from proc_util import alive, children, peer_ports

from screwlab import workers
from screwlab.testing import FakeBrowser, wait_for

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="SO_REUSEPORT and /proc")


def test_reserve_port_skips_a_busy_port():
    busy = socket.socket()
    busy.bind(("127.0.0.1", 0))
    busy.listen()
    port = busy.getsockname()[1]
    try:
        s = workers.reserve_port("127.0.0.1", port)
        assert s.getsockname()[1] != port
        s.close()
    finally:
        busy.close()


def test_a_second_reservation_does_not_share_the_port():
    first = workers.reserve_port("127.0.0.1", 0)
    port = first.getsockname()[1]
    try:
        second = workers.reserve_port("127.0.0.1", port)
        assert second.getsockname()[1] != port  # the first one's workers keep their port to themselves
        second.close()
    finally:
        first.close()


def _workers(pid: int, gone=()) -> list[int] | None:
    """The supervisor's two worker pids, once it has two and none of them is in `gone`."""
    c = children(pid)
    return c if len(c) == 2 and not set(c) & set(gone) else None


@pytest.fixture
def supervised(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "screwlab", "robot", "planar_3r", "--port", "0", "--workers", "2"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    line = ""
    deadline = time.monotonic() + 180
    while "serving" not in line and time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line and proc.poll() is not None:
            break
    m = re.search(r"http://127\.0\.0\.1:(\d+)", line)
    assert m, f"no URL printed: {line!r}"
    yield proc, int(m.group(1))
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            proc.kill()


def test_tabs_spread_over_the_workers_and_a_dead_worker_comes_back(supervised):
    proc, port = supervised
    pids = wait_for(lambda: _workers(proc.pid), timeout=30)
    tabs = [FakeBrowser(port) for _ in range(16)]
    try:
        wait_for(lambda: all(t.bytes_received > 30_000 for t in tabs), timeout=60)  # each got its robot page
        counts = lambda: [len(peer_ports(p, port)) for p in pids]  # noqa: E731
        served = wait_for(lambda: (n := counts()) and sum(n) == 16 and n, timeout=30)
        assert all(k > 0 for k in served), served  # 2⁻¹⁵ of a chance that a fair split leaves one idle
        os.kill(pids[0], signal.SIGKILL)
        new = wait_for(lambda: _workers(proc.pid, gone=pids[:1]), timeout=60)
        assert pids[1] in new
        later = [FakeBrowser(port) for _ in range(4)]
        wait_for(lambda: all(t.bytes_received > 30_000 for t in later), timeout=60)
        tabs += later
    finally:
        for t in tabs:
            t.close()


def test_workers_stop_with_the_supervisor(supervised):
    proc, _ = supervised
    pids = wait_for(lambda: _workers(proc.pid), timeout=30)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(30) == 0
    wait_for(lambda: not any(Path(f"/proc/{p}").exists() for p in pids), timeout=30)


def test_workers_stop_when_the_supervisor_is_killed(supervised):
    proc, _ = supervised
    pids = wait_for(lambda: _workers(proc.pid), timeout=30)
    proc.kill()
    proc.wait(10)
    wait_for(lambda: not any(alive(p) for p in pids), timeout=30)
