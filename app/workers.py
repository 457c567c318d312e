"""Serving from several processes: one URL, each tab served by one of N worker processes.

One Python process answers about 200 slider updates per second (its work holds the GIL), so a room of forty
tabs needs every core. The supervisor (the `screwlab` command the user started) reserves host:port with a
socket bound under SO_REUSEPORT that never listens, then starts N workers: each runs the same command line
again with SCREWLAB_WORKER_PORT set and binds its viser server to that host:port under SO_REUSEPORT (see
viser_adapter.sharing_port). The kernel hands each new connection, a tab's websocket or a page's HTTP request,
to one of the listening workers, and a tab's state lives in the worker that serves its websocket. A worker that
exits is started again; the browsers of its tabs reconnect by themselves and are served by a live worker. A
worker whose supervisor is gone (its stdin closes) stops.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
import time

from . import viser_adapter

WORKER_ENV = "SCREWLAB_WORKER_PORT"
READY = "screwlab-worker ready"
START_TIMEOUT = 180.0  # s for a worker to load its robot and bind (a URDF with meshes on a busy machine)
RESTART_DELAY = 1.0  # s between a worker's exit and its restart


def default_workers() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def worker_port() -> int | None:
    """The port this process serves as a worker (None in the supervisor or a single-process app)."""
    value = os.environ.get(WORKER_ENV)
    return int(value) if value else None


def reserve_port(host: str, port: int, tries: int = 100) -> socket.socket:
    """A socket bound to host:port under SO_REUSEPORT (not listening), so workers can bind the same port; a
    busy port is replaced by the next one (port 0: one the system picks). A port is busy when a plain bind
    fails, so that a second screwlab never shares the first one's port."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    last: OSError | None = None
    for p in [0] if port == 0 else range(port, port + tries):
        if p:
            probe = socket.socket(family, socket.SOCK_STREAM)
            try:
                probe.bind((host, p))
            except OSError as exc:
                last = exc
                continue
            finally:
                probe.close()
        s = socket.socket(family, socket.SOCK_STREAM)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
        try:
            s.bind((host, p))
        except OSError as exc:
            s.close()
            last = exc
            continue
        return s
    raise OSError(f"no free port from {port} to {port + tries - 1} on {host}: {last}")


class _Worker:
    def __init__(self, index: int):
        self.index = index
        self.process: subprocess.Popen | None = None
        self.ready = threading.Event()
        self.starts = 0


class Supervisor:
    """Starts `count` workers running `argv` (the screwlab command line, without the program name) on
    host:port, restarts any that exits, and stops them all on stop()."""

    def __init__(self, argv: list[str], host: str, port: int, count: int, log=None, env: dict | None = None):
        self.argv, self.host, self.count = list(argv), host, int(count)
        self.env = dict(env or {})  # more for the workers' environment (e.g. how to reach a classroom hub)
        self.log = log or sys.stderr
        self._socket = reserve_port(host, port)
        self.port = self._socket.getsockname()[1]
        self.workers = [_Worker(i) for i in range(self.count)]
        self._stopping = threading.Event()
        self._lock = threading.Lock()
        self._watcher: threading.Thread | None = None

    # -- workers -------------------------------------------------------------------------------------------
    def _spawn(self, w: _Worker) -> None:
        env = dict(os.environ, **self.env, **{WORKER_ENV: str(self.port), "SCREWLAB_WORKER_INDEX": str(w.index)})
        w.ready.clear()
        w.starts += 1
        w.process = subprocess.Popen(
            [sys.executable, "-m", "screwlab", *self.argv],
            env=env,
            stdin=subprocess.PIPE,  # closed when this process ends: the worker then stops
            stdout=subprocess.PIPE,
            stderr=None,
            text=True,
            start_new_session=True,  # Ctrl-C reaches the supervisor only; it stops the workers
        )
        threading.Thread(target=self._read, args=(w, w.process), daemon=True, name=f"worker-{w.index}-out").start()

    def _read(self, w: _Worker, process: subprocess.Popen) -> None:
        for line in process.stdout:
            if line.startswith(READY):
                w.ready.set()
            else:
                print(f"[worker {w.index}] {line.rstrip()}", file=self.log, flush=True)

    def start(self) -> Supervisor:
        """Start every worker and wait until each serves; RuntimeError if one exits first."""
        for w in self.workers:
            self._spawn(w)
        deadline = time.monotonic() + START_TIMEOUT
        for w in self.workers:
            while not w.ready.wait(0.1):
                code = w.process.poll()
                if code is not None or time.monotonic() > deadline:
                    self.stop()
                    why = f"exited with status {code}" if code is not None else "did not start in time"
                    raise RuntimeError(f"worker {w.index} {why}")
        self._watcher = threading.Thread(target=self._watch, daemon=True, name="screwlab-supervisor")
        self._watcher.start()
        return self

    def _watch(self) -> None:
        while not self._stopping.wait(0.2):
            for w in self.workers:
                code = w.process.poll()
                if code is None or self._stopping.is_set():
                    continue
                print(
                    f"screwlab: worker {w.index} (pid {w.process.pid}) exited with status {code}; starting it again",
                    file=self.log,
                    flush=True,
                )
                if self._stopping.wait(RESTART_DELAY):
                    return
                with self._lock:
                    if not self._stopping.is_set():
                        self._spawn(w)

    def pids(self) -> list[int]:
        return [w.process.pid for w in self.workers if w.process is not None and w.process.poll() is None]

    def stop(self, timeout: float = 5.0) -> None:
        """Stop every worker (SIGTERM, then SIGKILL after `timeout`) and release the port."""
        with self._lock:
            self._stopping.set()
        procs = [w.process for w in self.workers if w.process is not None]
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + timeout
        for p in procs:
            try:
                p.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
            for stream in (p.stdin, p.stdout):
                if stream is not None:
                    stream.close()
        self._socket.close()


def serve_as_worker(app, port: int) -> int:
    """The body of a worker process: say it is ready, then serve until SIGTERM or until the supervisor is gone
    (stdin closed)."""
    if app.port != port:
        app.stop()
        print(f"screwlab: worker could not bind port {port} (got {app.port})", file=sys.stderr, flush=True)
        return 1
    done = threading.Event()

    def supervisor_gone() -> None:
        try:
            sys.stdin.read()
        except Exception:
            pass
        done.set()

    signal.signal(signal.SIGTERM, lambda *_: done.set())
    signal.signal(signal.SIGINT, lambda *_: done.set())
    threading.Thread(target=supervisor_gone, daemon=True, name="supervisor-gone").start()
    print(f"{READY} {os.getpid()} {port}", flush=True)
    try:
        while not done.wait(1.0):
            pass
    finally:
        with viser_adapter.quiet():  # viser's "Server stopped"
            app.stop()
    return 0
