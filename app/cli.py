"""The `screwlab` command: serve the app, or open one page directly.

Every subcommand is one function that adds its parser and sets `run`: the app's own are in SUBCOMMANDS
below, an extension's are registered with screwlab.extensions.register_subcommand. add_serving_options
(network and records options), open_records and serve are the helpers they share.
"""

from __future__ import annotations

import argparse
import ipaddress
import signal
import sys
import time

from . import viser_adapter, workers
from .extensions import SUBCOMMANDS as EXTENSION_SUBCOMMANDS
from .extensions import load_extensions
from .server import DEFAULT_HOST, DEFAULT_PORT

DESCRIPTION = """\
screwlab: a browser laboratory for screw theory.

Without a subcommand it serves the home screen on http://127.0.0.1:8080 (open it in a browser);
the home screen lists the twist playground, the wrench playground, the robot view and the lessons.
A subcommand opens one page directly. Each takes --host and --port; a busy port is replaced by the
next free one, and the URL actually used is printed. Stop with Ctrl-C.

Learner progress is saved in records.sqlite3 in the user data directory (--data-dir DIR or
$SCREWLAB_DATA_DIR to put it elsewhere, --no-records to save nothing); `screwlab progress` shows it.
Nothing is sent anywhere.
"""


def add_network_options(parser: argparse.ArgumentParser, defaults: bool) -> None:
    d = (lambda v: v) if defaults else (lambda v: argparse.SUPPRESS)
    parser.add_argument("--host", default=d(DEFAULT_HOST), help=f"address to bind (default {DEFAULT_HOST})")
    parser.add_argument(
        "--port", type=int, default=d(DEFAULT_PORT), help=f"port (default {DEFAULT_PORT}; 0 picks a free one)"
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=d(None),
        metavar="N",
        help="processes that serve the tabs, behind one URL (default: this machine's cores; 1: this process)",
    )


def add_records_options(parser: argparse.ArgumentParser, defaults: bool) -> None:
    d = (lambda v: v) if defaults else (lambda v: argparse.SUPPRESS)
    parser.add_argument(
        "--data-dir",
        default=d(None),
        metavar="DIR",
        help="where learner records are kept (default: $SCREWLAB_DATA_DIR, else the user data directory)",
    )
    parser.add_argument(
        "--no-records", action="store_true", default=d(False), help="keep no records: progress lasts until exit"
    )


def add_serving_options(parser: argparse.ArgumentParser, defaults: bool) -> None:
    """--host, --port, --data-dir and --no-records (defaults=False on a subcommand: the main parser's apply)."""
    add_network_options(parser, defaults)
    add_records_options(parser, defaults)


def open_records(args: argparse.Namespace):
    """The learner records the options ask for: Records in --data-dir (or the default), or in memory."""
    from .records import Records

    if getattr(args, "no_records", False):
        return Records(None)
    return Records.in_dir(getattr(args, "data_dir", None))


def say_records(records, out) -> None:
    """One line on where the learner records are kept (a fault has said its own line already)."""
    if records.path is None:
        print("screwlab: keeping no records (--no-records)", file=out, flush=True)
    elif not records.in_memory:
        print(f"screwlab: learner records in {records.path}", file=out, flush=True)


def local_only(host: str) -> bool:
    """Does binding `host` keep the server on this machine (a loopback address or name)?"""
    if str(host).lower() in ("localhost", "localhost.localdomain", "ip6-localhost"):
        return True
    try:
        return ipaddress.ip_address(str(host).strip("[]")).is_loopback
    except ValueError:
        return False


def exposure_warning(host: str, port: int) -> str | None:
    """What to tell the user when the server can be reached from other machines (None when it cannot)."""
    if local_only(host):
        return None
    where = "every network interface" if str(host) in ("0.0.0.0", "::", "") else f"{host}"
    return (
        f"screwlab: warning: serving on {where}: anyone on the network who can reach this machine on port "
        f"{port} can open the app and use its controls. Use --host 127.0.0.1 to keep it on this machine."
    )


def start(args: argparse.Namespace, start: str = "home", params: dict | None = None, out=None):
    """Start the App and print its URL (and the port actually used, when the asked one was busy), and who
    can reach it when that is more than this machine."""
    from .server import App

    out = out or sys.stdout
    records = open_records(args)
    try:
        app = App(host=args.host, port=args.port, start=start, start_params=params, records=records)
    except BaseException:
        records.close()
        raise
    say_records(records, out)
    if args.port not in (0, app.port):
        print(f"screwlab: port {args.port} is busy; using port {app.port} instead", file=out, flush=True)
    print(f"screwlab: serving {start} on {app.url}  (Ctrl-C to stop)", file=out, flush=True)
    warning = exposure_warning(args.host, app.port)
    if warning:
        print(warning, file=out, flush=True)
    return app


def serve(args: argparse.Namespace, start_page: str = "home", params: dict | None = None, setup=None) -> int:
    """Serve until Ctrl-C: from this process (--workers 1), or from worker processes behind one URL (each
    runs this command line again, see screwlab.workers); print the URL. setup(app), if given, runs on each
    serving App once it is up (e.g. to attach a classroom role)."""
    from .server import App

    port = workers.worker_port()
    if port is not None:  # this process is a worker of a supervisor
        records = open_records(args)  # (each worker writes the same file; SQLite keeps them apart)
        try:
            with viser_adapter.quiet():  # viser's banner: the supervisor prints the URL
                app = App(
                    host=args.host, port=port, start=start_page, start_params=params, share_port=True, records=records
                )
        except OSError as exc:
            records.close()
            print(f"screwlab: worker cannot serve on {args.host}:{port}: {exc}", file=sys.stderr)
            return 1
        if setup is not None:
            setup(app)
        return workers.serve_as_worker(app, port)
    count = args.workers if getattr(args, "workers", None) else workers.default_workers()
    if count < 1:
        print(f"screwlab: --workers must be at least 1, got {count}", file=sys.stderr)
        return 2
    try:
        if count == 1:
            server = start(args, start_page, params)
            if setup is not None:
                setup(server)
        else:
            records = open_records(args)  # checked (a damaged file set aside) and migrated once, before the workers
            say_records(records, sys.stdout)
            records.close()
            server = workers.Supervisor(args.argv, args.host, args.port, count).start()
    except (OSError, RuntimeError) as exc:
        print(f"screwlab: cannot serve on {args.host}:{args.port}: {exc}", file=sys.stderr)
        return 1
    signal.signal(signal.SIGTERM, _interrupt)  # `kill` stops it as Ctrl-C does (the workers too)
    try:
        if count > 1:  # (start() printed the URL of a single process)
            url = f"http://{args.host}:{server.port}"
            if args.port not in (0, server.port):
                print(f"screwlab: port {args.port} is busy; using port {server.port} instead", flush=True)
            print(f"screwlab: serving {start_page} on {url}  ({count} worker processes; Ctrl-C to stop)", flush=True)
            warning = exposure_warning(args.host, server.port)
            if warning:
                print(warning, flush=True)
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        print("screwlab: stopped", flush=True)
    finally:
        server.stop()
    return 0


def _interrupt(*_) -> None:
    raise KeyboardInterrupt


def _home(args) -> int:
    return serve(args, "home")


def _playground(sub) -> None:
    p = sub.add_parser("playground", help="the twist playground: a screw axis, its field and motion")
    add_serving_options(p, False)
    p.set_defaults(run=lambda a: serve(a, "playground"))


def _wrench(sub) -> None:
    p = sub.add_parser("wrench", help="the wrench playground: force, point of application, couple")
    add_serving_options(p, False)
    p.set_defaults(run=lambda a: serve(a, "wrench"))


def _robot(sub) -> None:
    p = sub.add_parser(
        "robot",
        help="the robot view: joint sliders, joint screws, Jacobian, manipulability",
        description="Open a robot (a shipped name, example:NAME, or a screw list, DH table, URDF, xacro or "
        "MJCF file) in the robot view; or check it, compare it with another model, or export its screws.",
    )
    p.add_argument("robot", nargs="?", default="ur5", help="a shipped robot name (e.g. ur5, planar_3r) or a file path")
    p.add_argument(
        "--check",
        action="store_true",
        help="print the screw lint findings (exit 1 on errors, 2 on load errors); with --compare, print the "
        "comparison and exit 1 when the models differ beyond --tol",
    )
    p.add_argument(
        "--base", "--base-link", dest="base", metavar="LINK", help="the chain's base link (default: the root)"
    )
    p.add_argument(
        "--tip", "--tip-link", dest="tip", metavar="LINK", help="the chain's tip link (default: the arm's flange)"
    )
    p.add_argument(
        "--xacro-arg",
        action="append",
        default=[],
        metavar="NAME:=VALUE",
        help="a xacro substitution argument (repeatable)",
    )
    p.add_argument("--compare", metavar="B", help="a second model of the same robot to compare with")
    p.add_argument("--tol", type=float, default=None, metavar="T", help="--compare: tolerance (rad, m; default 1e-6)")
    p.add_argument("--export-screws", metavar="OUT", help="write the chain as a screw list (.yaml or .json) and exit")
    add_serving_options(p, False)
    p.set_defaults(run=_run_robot)


def _load(what: str, **kwargs):
    """(robot, None), or (None, exit status 2) after one line on stderr."""
    import screwcore as sc

    try:
        return sc.load_robot(what, **kwargs), None
    except Exception as exc:  # a RobotFileError normally; anything else is still one line, not a traceback
        msg = " ".join(str(exc).split()) or type(exc).__name__
        print(f"screwlab: cannot load robot {what!r}: {msg}", file=sys.stderr)
        return None, 2


def _run_robot(args) -> int:
    from screwcore.robots.xacro_files import parse_arg

    try:
        xacro_args = dict(parse_arg(a) for a in args.xacro_arg)
    except ValueError as exc:
        print(f"screwlab: {exc}", file=sys.stderr)
        return 2
    chain = {"base_link": args.base, "tip_link": args.tip, "xacro_args": xacro_args or None}
    if args.check and not args.compare and not args.export_screws:
        from .robot_check import check_robot

        return check_robot(args.robot, args.base, args.tip, xacro_args=xacro_args or None)
    robot, status = _load(args.robot, **chain)
    if robot is None:
        return status
    if args.export_screws:
        from screwcore.robots.export import export_screws

        try:
            out = export_screws(robot, args.export_screws)
        except (ValueError, OSError) as exc:
            print(f"screwlab: cannot export {robot.name!r}: {exc}", file=sys.stderr)
            return 2
        print(f"screwlab: wrote {out}: {robot.name}, {robot.dof} joint screws")
        return 0
    other = None
    if args.compare:
        other, status = _load(args.compare)
        if other is None:
            return status
        if args.check:
            from .robot_check import compare_check

            return compare_check(robot, other, tol=args.tol)
    return serve(args, "robot", {"robot": robot, "compare": other})


def _classroom(sub) -> None:
    from .classroom.cli import add_subcommands

    add_subcommands(sub)


SUBCOMMANDS = [_playground, _wrench, _robot, _classroom]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="screwlab", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    add_serving_options(parser, True)
    parser.set_defaults(run=_home)
    sub = parser.add_subparsers(title="subcommands", metavar="COMMAND")
    load_extensions()
    for add in SUBCOMMANDS + EXTENSION_SUBCOMMANDS:
        add(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(argv)
    args.argv = argv  # workers run the same command line
    return int(args.run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
