"""The classroom hub: the teacher's process and the student workers exchange small JSON messages.

The hub listens on 127.0.0.1 only, and every connection must prove it knows the session's secret
(multiprocessing.connection's HMAC handshake) before a byte of it is read as a message; messages are JSON
(never pickle). Students' browsers never reach it: they speak to the workers, and a worker sends the hub only
what it decides to (its roster, its students' answers). The hub sends every worker the class state (the
teacher's page and control values, the question put to the class); a worker that connects, or reconnects
after a restart, gets the latest of each at once.
"""

from __future__ import annotations

import json
import logging
import secrets
import threading
from collections.abc import Callable
from multiprocessing.connection import Client, Connection, Listener

log = logging.getLogger("screwlab")

MAX_MESSAGE = 4 * 1024 * 1024  # bytes; a message larger than this closes the connection
SECRET_ENV = "SCREWLAB_HUB_SECRET"
ADDRESS_ENV = "SCREWLAB_HUB_ADDRESS"


def _encode(message: dict) -> bytes:
    return json.dumps(message, separators=(",", ":"), allow_nan=False).encode()


def _decode(data: bytes) -> dict:
    message = json.loads(data)
    if not isinstance(message, dict) or not isinstance(message.get("t"), str):
        raise ValueError("a hub message is a JSON object with a string 't'")
    return message


class Hub:
    """The teacher's side. `broadcast(kind, message)` sends a message to every worker and keeps it as the latest
    of its kind (new workers get the latest of each kind on connecting); `on_message(fn)` registers
    fn(worker_id, message) for what workers send; `on_disconnect(fn)` fn(worker_id) when a worker goes."""

    def __init__(self):
        self.secret = secrets.token_bytes(32)
        self._listener = Listener(("127.0.0.1", 0), authkey=self.secret)
        self.address = self._listener.address
        self._lock = threading.Lock()
        self._send_lock = threading.Lock()  # a Connection is not safe to write from two threads at once
        self._conns: dict[int, Connection] = {}
        self._latest: dict[str, bytes] = {}
        self._handlers: list[Callable[[int, dict], None]] = []
        self._gone: list[Callable[[int], None]] = []
        self._next_id = 0
        self._closed = False
        threading.Thread(target=self._accept, daemon=True, name="hub-accept").start()

    @property
    def env(self) -> dict[str, str]:
        """What a worker needs to connect (passed in its environment, readable by this user only)."""
        return {SECRET_ENV: self.secret.hex(), ADDRESS_ENV: f"{self.address[0]}:{self.address[1]}"}

    def on_message(self, fn: Callable[[int, dict], None]) -> None:
        self._handlers.append(fn)

    def on_disconnect(self, fn: Callable[[int], None]) -> None:
        self._gone.append(fn)

    def _accept(self) -> None:
        while not self._closed:
            try:
                conn = self._listener.accept()  # raises on a failed handshake: that peer is dropped
            except OSError:
                if self._closed:
                    return
                continue
            except Exception:  # AuthenticationError and the like
                log.warning("hub: refused a connection that failed the handshake")
                continue
            with self._send_lock:
                with self._lock:
                    wid = self._next_id
                    self._next_id += 1
                    self._conns[wid] = conn
                    latest = list(self._latest.values())
                try:
                    for data in latest:
                        conn.send_bytes(data)
                except OSError:
                    pass
            threading.Thread(target=self._read, args=(wid, conn), daemon=True, name=f"hub-read-{wid}").start()

    def _read(self, wid: int, conn: Connection) -> None:
        try:
            while True:
                data = conn.recv_bytes(MAX_MESSAGE)
                try:
                    message = _decode(data)
                except ValueError:
                    log.warning("hub: dropped a malformed message from worker %s", wid)
                    continue
                for fn in list(self._handlers):
                    try:
                        fn(wid, message)
                    except Exception:
                        log.exception("hub: handler failed for %r", message.get("t"))
        except (EOFError, OSError, TypeError):  # TypeError: closed under the read by close()
            pass
        finally:
            with self._lock:
                self._conns.pop(wid, None)
            conn.close()
            for fn in list(self._gone):
                try:
                    fn(wid)
                except Exception:
                    log.exception("hub: disconnect handler failed")

    def broadcast(self, message: dict, keep: bool = True) -> None:
        """Send to every worker; with keep, a worker that connects later gets it too (the latest per 't')."""
        data = _encode(message)
        with self._send_lock:
            with self._lock:
                if keep:
                    self._latest[message["t"]] = data
                conns = list(self._conns.items())
            for wid, conn in conns:
                try:
                    conn.send_bytes(data)
                except OSError:
                    log.debug("hub: worker %s went away mid-send", wid)

    def workers(self) -> int:
        with self._lock:
            return len(self._conns)

    def close(self) -> None:
        self._closed = True
        self._listener.close()
        with self._lock:
            conns = list(self._conns.values())
        for c in conns:
            c.close()


class HubLink:
    """A worker's side: connects to the hub named in its environment (retrying while the hub starts), calls
    fn(message) on a thread of its own for every message, and `send`s messages back. It reconnects when the
    connection drops, until close()."""

    def __init__(
        self,
        address: str,
        secret: str,
        on_message: Callable[[dict], None],
        on_connect: Callable[[HubLink], None] | None = None,
    ):
        host, _, port = address.rpartition(":")
        self._address, self._secret = (host, int(port)), bytes.fromhex(secret)
        self._on_message = on_message
        self._on_connect = on_connect
        self._conn: Connection | None = None
        self._lock = threading.Lock()
        self._send_lock = threading.Lock()
        self._closed = threading.Event()
        self._connected = threading.Event()
        self._pending: list[bytes] = []
        threading.Thread(target=self._run, daemon=True, name="hub-link").start()

    @classmethod
    def from_env(cls, environ, on_message, on_connect=None) -> HubLink | None:
        if SECRET_ENV not in environ or ADDRESS_ENV not in environ:
            return None
        return cls(environ[ADDRESS_ENV], environ[SECRET_ENV], on_message, on_connect)

    def wait_connected(self, timeout: float) -> bool:
        return self._connected.wait(timeout)

    def _run(self) -> None:
        while not self._closed.is_set():
            try:
                conn = Client(self._address, authkey=self._secret)
            except OSError:
                self._closed.wait(0.5)
                continue
            try:
                with self._send_lock:
                    with self._lock:
                        self._conn = conn
                        pending, self._pending = self._pending, []
                    self._connected.set()
                    for data in pending:
                        conn.send_bytes(data)
                if self._on_connect is not None:
                    self._on_connect(self)  # e.g. say again who is here: the hub may be new
                while not self._closed.is_set():
                    data = conn.recv_bytes(MAX_MESSAGE)
                    try:
                        message = _decode(data)
                    except ValueError:
                        continue
                    try:
                        self._on_message(message)
                    except Exception:
                        log.exception("hub link: handling %r failed", message.get("t"))
            except (EOFError, OSError, TypeError):
                pass
            finally:
                self._connected.clear()
                with self._lock:
                    self._conn = None
                conn.close()
            self._closed.wait(0.2)

    def send(self, message: dict) -> None:
        """Send now, or as soon as the link is up again (the latest few are kept meanwhile)."""
        data = _encode(message)
        with self._send_lock:
            with self._lock:
                conn = self._conn
                if conn is None:
                    self._pending = [*self._pending[-255:], data]
                    return
            try:
                conn.send_bytes(data)
            except OSError:
                with self._lock:
                    self._pending.append(data)

    def close(self) -> None:
        self._closed.set()
        with self._lock:
            conn = self._conn
        if conn is not None:
            conn.close()
