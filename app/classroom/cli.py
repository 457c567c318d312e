"""`screwlab classroom`: serve a class. Students on every interface of this machine (the one command that
does so by default, and it says so); the teacher's console on 127.0.0.1 only, unless --teacher-host exposes it
(then it asks for a PIN printed here)."""

from __future__ import annotations

import argparse
import contextlib
import io
import secrets
import signal
import socket
import sys
import time

from .. import viser_adapter, workers
from ..cli import add_records_options, open_records
from ..records import spreadsheet_safe

STUDENTS_HOST = "0.0.0.0"
STUDENTS_PORT = 8080
TEACHER_HOST = "127.0.0.1"
TEACHER_PORT = 8090


def local_addresses() -> list[str]:
    """This machine's IPv4 addresses other than loopback, on interfaces that are up (Linux: from the kernel's
    table; elsewhere: the address a UDP socket would use for the outside)."""
    found: list[str] = []
    try:
        import fcntl
        import struct

        for _, name in socket.if_nameindex():
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
                try:
                    req = struct.pack("256s", name[:15].encode())
                    addr = socket.inet_ntoa(fcntl.ioctl(s.fileno(), 0x8915, req)[20:24])  # SIOCGIFADDR
                except OSError:
                    continue
            if not addr.startswith("127."):
                found.append(addr)
    except ImportError:
        pass
    if not found:
        with contextlib.suppress(OSError), socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.connect(("192.0.2.1", 9))  # TEST-NET-1: nothing is sent
            found.append(s.getsockname()[0])
    return sorted(set(found))


def student_urls(host: str, port: int) -> list[str]:
    hosts = local_addresses() if host in ("0.0.0.0", "") else [host]
    return [f"http://{h}:{port}" for h in hosts] or [f"http://{host}:{port}"]


def terminal_qr(text: str) -> str:
    import segno

    out = io.StringIO()
    segno.make(text, error="m").terminal(out=out, compact=True)
    return out.getvalue()


def _interrupt(*_) -> None:
    raise KeyboardInterrupt


def run_classroom(args: argparse.Namespace) -> int:
    from ..server import App
    from .console import TeacherRole
    from .hub import Hub
    from .session import Session

    if workers.worker_port() is not None:  # this process is one of the class's students' workers
        return run_student_worker(args)
    if args.report:
        return write_report(args)
    count = args.workers or workers.default_workers()
    session = Session()
    hub = Hub()
    pin = f"{secrets.randbelow(10**8):08d}" if args.teacher_host not in ("127.0.0.1", "localhost", "::1") else None
    try:
        argv = ["classroom", "--host", args.host, *records_argv(args)]
        students = workers.Supervisor(argv, args.host, args.port, count, env=hub.env).start()
    except (OSError, RuntimeError) as exc:
        print(f"screwlab classroom: cannot serve the students on {args.host}:{args.port}: {exc}", file=sys.stderr)
        hub.close()
        return 1
    urls = student_urls(args.host, students.port)
    try:
        with viser_adapter.quiet():
            teacher = App(host=args.teacher_host, port=args.teacher_port, start="class", records=open_records(args))
        role = TeacherRole(teacher, hub, session, urls, pin)
        teacher.gate = lambda client, key: key == "teacher-pin" or role.allowed(client)
    except OSError as exc:
        print(f"screwlab classroom: cannot serve the console on {args.teacher_host}: {exc}", file=sys.stderr)
        students.stop()
        hub.close()
        return 1
    everyone = args.host in ("0.0.0.0", "", "::")
    print(f"screwlab classroom: session {session.id}, join code {session.code}", flush=True)
    print(
        f"  students: {'  '.join(urls)}  ({count} worker processes)"
        + (
            "\n  served on every network interface of this machine: anyone on these networks can open it"
            if everyone
            else ""
        ),
        flush=True,
    )
    print(terminal_qr(urls[0]), flush=True)
    where = "this machine only" if pin is None else f"reachable beyond this machine: it asks for the PIN {pin}"
    print(f"  teacher's console: {teacher.url}  ({where})  Ctrl-C ends the class", flush=True)
    signal.signal(signal.SIGTERM, _interrupt)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        print("screwlab classroom: class ended", flush=True)
    finally:
        role.close()
        students.stop()
        with viser_adapter.quiet():
            teacher.stop()
        hub.close()
    return 0


def records_argv(args: argparse.Namespace) -> list[str]:
    """The records options again, for the workers' command line."""
    if getattr(args, "no_records", False):
        return ["--no-records"]
    return ["--data-dir", str(args.data_dir)] if getattr(args, "data_dir", None) else []


def write_report(args: argparse.Namespace) -> int:
    """`screwlab classroom --report SESSION --csv FILE`: every answer of a past session, as CSV."""
    import csv

    records = open_records(args)
    try:
        rows = records.class_answers(args.report)
        if not rows:
            known = ", ".join(s for s, _ in records.class_sessions()[:10]) or "none yet"
            print(f"screwlab classroom: no answers for session {args.report!r} (sessions: {known})", file=sys.stderr)
            return 2
        out = open(args.csv, "w", newline="", encoding="utf-8") if args.csv else sys.stdout  # noqa: SIM115
        try:
            w = csv.writer(out)
            w.writerow(["session", "name", "question", "title", "same numbers", "answer", "correct", "mistake", "time"])
            for r in rows:
                at = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(r["at"]))
                cells = [
                    args.report,
                    r["name"],
                    r["question"],
                    r["title"],
                    "yes" if r["seed"] is not None else "no",
                    r["answer"],
                    "yes" if r["correct"] else "no",
                    r["kind"],
                    at,
                ]
                w.writerow([spreadsheet_safe(c) for c in cells])
        finally:
            if out is not sys.stdout:
                out.close()
        if args.csv:
            print(f"screwlab classroom: wrote {len(rows)} answers of session {args.report} to {args.csv}")
        return 0
    except OSError as exc:
        print(f"screwlab classroom: cannot write {args.csv}: {exc}", file=sys.stderr)
        return 1
    finally:
        records.close()


def run_student_worker(args: argparse.Namespace) -> int:
    """The body of a students' worker: `screwlab classroom` run again by the class's supervisor."""
    from ..cli import serve
    from .student import StudentRole

    return serve(args, "join", setup=StudentRole)


def add_subcommands(sub) -> None:
    p = sub.add_parser(
        "classroom",
        help="serve a class: students follow the teacher on their own devices; the teacher leads from a console",
    )
    p.add_argument(
        "--host", default=STUDENTS_HOST, help=f"students' address (default {STUDENTS_HOST}: every interface)"
    )
    p.add_argument("--port", type=int, default=STUDENTS_PORT, help=f"students' port (default {STUDENTS_PORT})")
    p.add_argument(
        "--teacher-host", default=TEACHER_HOST, help=f"the console's address (default {TEACHER_HOST}: this machine)"
    )
    p.add_argument(
        "--teacher-port", type=int, default=TEACHER_PORT, help=f"the console's port (default {TEACHER_PORT})"
    )
    p.add_argument("--workers", type=int, default=None, metavar="N", help="students' worker processes (default: cores)")
    p.add_argument("--report", metavar="SESSION", help="write the answers of a past session (as CSV) and exit")
    p.add_argument("--csv", metavar="FILE", help="the file --report writes (default: the terminal)")
    add_records_options(p, True)
    p.set_defaults(run=run_classroom)
