"""A robot file uploaded in the browser, loaded where it cannot stall the server.

`load_upload(name, content)` loads the file in a child process (a fresh Python, not a fork of the server and
its threads) that limits its own memory and CPU time; the server waits at most UploadLimits.seconds and kills
the child after that. The child writes the bytes to a fresh temporary directory, loads them with
load_robot (whose work is bounded by screwcore.robots.file_limits) and sends the Robot back pickled. Errors
are RobotFileErrors naming the uploaded file, never the temporary path.

`UPLOADS` runs at most WORKERS loads at once on threads of its own (never viser's thread pool) and keeps at
most QUEUED waiting; more are refused at once with UploadBusy.

A URDF arrives without its meshes, and its mesh paths point wherever its author chose: no mesh file is opened
(load_robot(mesh_files=False) draws each mesh of the parsed tree as the link's collision shape or a box).
"""

from __future__ import annotations

import concurrent.futures
import os
import pickle
import signal
import subprocess
import sys
import tempfile
import threading
from dataclasses import dataclass
from pathlib import Path, PurePosixPath, PureWindowsPath

import screwcore as sc
from screwcore.robots import RobotFileError

SUFFIXES = (".yaml", ".yml", ".json", ".urdf")
MAX_BYTES = 10_000_000
MAX_NAME = 100  # characters of the uploaded file's name as the server keeps it
WORKERS = 2
QUEUED = 6


@dataclass(frozen=True)
class UploadLimits:
    seconds: float = 30.0  # wall-clock time for one load (the child also gets as much CPU time)
    memory: int = 1 << 30  # bytes the child may allocate beyond what it started with


class UploadBusy(RobotFileError):
    """Too many uploads are loading or waiting."""


def upload_name(name: str) -> str:
    """The uploaded file's base name, without any directory part a browser may send, at most MAX_NAME
    characters (its suffix kept)."""
    base = PureWindowsPath(PurePosixPath(str(name)).name).name.strip()
    base = "".join(c if c.isalnum() or c in "._- " else "_" for c in base)
    if len(base) > MAX_NAME:
        stem, dot, suffix = base.rpartition(".")
        suffix = dot + suffix if dot and len(suffix) <= 8 else ""
        base = base[: MAX_NAME - len(suffix) - 1] + "…" + suffix
    return base if base.strip(". ") else "upload"


def _address_space() -> int:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))


CHILD = "from screwlab.robot_upload import _child_main; _child_main()"


def _child_main() -> None:
    """In the child: read (fn, args, limits) pickled on stdin, limit memory and CPU time, run fn(*args) and
    write ("ok", result), ("memory", "") or ("error", message) pickled on stdout."""
    import resource

    fn, args, limits = pickle.loads(sys.stdin.buffer.read())
    import screwcore.robots  # noqa: F401  (imported before the limit, which then counts only the work)

    try:
        room = _address_space() + limits.memory
        resource.setrlimit(resource.RLIMIT_AS, (room, room))
        cpu = int(limits.seconds) + 1
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
    except (OSError, ValueError, StopIteration):  # no /proc or no rlimits: the parent's wall clock still holds
        pass
    try:
        answer = ("ok", fn(*args))
    except MemoryError:
        answer = ("memory", "")
    except RobotFileError as exc:
        answer = ("error", str(exc))
    except BaseException as exc:  # anything else from a parser is still the file's fault, said in one line
        answer = ("error", f"{type(exc).__name__}: {' '.join(str(exc).split())[:300]}")
    try:
        data = pickle.dumps(answer)
    except MemoryError:
        data = pickle.dumps(("memory", ""))
    sys.stdout.buffer.write(data)
    sys.stdout.buffer.flush()


def run_limited(fn, args: tuple, name: str, limits: UploadLimits = UploadLimits()):
    """fn(*args) in a fresh Python process with `limits` (fn and args are pickled to it, the result back);
    the result, or a RobotFileError naming `name`. A new interpreter, not a fork: the server's threads and
    its main module are not carried into the child."""
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-I", "-c", CHILD],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        env=env,
    )
    slow = RobotFileError(f"{name}: loading took longer than the {limits.seconds:g} s allowed")
    try:
        out, _ = proc.communicate(pickle.dumps((fn, args, limits)), timeout=limits.seconds + 1.0)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise slow from None
    try:
        kind, value = pickle.loads(out)
    except Exception:  # the child died before it answered
        if proc.returncode in (-signal.SIGXCPU, -signal.SIGKILL):
            raise slow from None
        raise RobotFileError(f"{name}: the loader stopped (exit code {proc.returncode})") from None
    if kind == "memory":
        raise RobotFileError(f"{name}: loading needed more memory than the {limits.memory >> 20} MB allowed")
    if kind == "error":
        raise RobotFileError(value)
    return value


def check_upload(name: str, size: int) -> tuple[str, str]:
    """(base name, suffix) of an upload that may be loaded; RobotFileError otherwise."""
    base = upload_name(name)
    suffix = Path(base).suffix.lower()
    if suffix not in SUFFIXES:
        raise RobotFileError(
            f"{base}: unsupported file type {suffix[:12] or '(none)'!r}; upload .yaml, .yml, .json or .urdf"
        )
    if size == 0:
        raise RobotFileError(f"{base}: the file is empty")
    if size > MAX_BYTES:
        raise RobotFileError(f"{base}: {size} bytes is more than the {MAX_BYTES} allowed")
    return base, suffix


def load_file(base: str, content: bytes) -> sc.Robot:
    """In the child: the Robot of an uploaded file (written to a fresh temporary directory, then removed)."""
    with tempfile.TemporaryDirectory(prefix="screwlab-upload-") as tmp:
        path = Path(tmp) / base
        path.write_bytes(content)

        def named(msg: str) -> str:
            return msg.replace(str(path.resolve()), base).replace(str(path), base).replace(tmp, ".")

        try:
            robot = sc.load_robot(str(path), mesh_files=False)
        except RobotFileError as exc:
            raise RobotFileError(named(str(exc))) from None
        except RecursionError:
            raise RobotFileError(f"{base}: nested too deeply") from None
        except Exception as exc:  # anything else from a parser is still the file's fault, said in one line
            raise RobotFileError(named(f"{base}: {type(exc).__name__}: {' '.join(str(exc).split())[:300]}")) from None
    robot.path = ""  # the temporary file is gone
    tree = getattr(robot, "tree", None)  # a URDF's tree, kept for choosing another chain of it later
    if tree is not None:
        tree.path = tree.shown = Path(base)  # (its messages name the upload; it reads no mesh file: mesh_files)
    robot.source = f"uploaded {base}" + (f"; {robot.source}" if robot.source else "")
    robot.warnings = [named(w) for w in robot.warnings]
    if any("mesh file" in w for w in robot.warnings):
        robot.warnings.append(f"{base}: to see its meshes, run `screwlab robot FILE` beside the mesh files")
    return robot


def load_upload(name: str, content: bytes, limits: UploadLimits = UploadLimits()) -> sc.Robot:
    """A Robot from an uploaded file's name and bytes, loaded in a child process with `limits`;
    RobotFileError (naming the file) otherwise."""
    base, _ = check_upload(name, len(content))
    return run_limited(load_file, (base, bytes(content)), base, limits)


class Uploads:
    """At most `workers` loads at once, `queued` waiting; submit() refuses more with UploadBusy."""

    def __init__(self, workers: int = WORKERS, queued: int = QUEUED):
        self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=workers, thread_name_prefix="screwlab-upload")
        self._room = threading.BoundedSemaphore(workers + queued)

    def submit(self, name: str, content: bytes) -> concurrent.futures.Future:
        if not self._room.acquire(blocking=False):
            raise UploadBusy(f"{upload_name(name)}: the server is loading other uploads; try again in a moment")
        try:
            future = self._pool.submit(load_upload, name, content)
        except BaseException:
            self._room.release()
            raise
        future.add_done_callback(lambda _: self._room.release())
        return future


UPLOADS = Uploads()
