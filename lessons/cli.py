"""The lessons' subcommands of `screwlab`: `lessons`, `lesson ID`, `export ID -o FILE.html`, `progress`."""

from __future__ import annotations

import argparse
import sys

from screwlab.cli import add_serving_options, serve
from screwlab.extensions import register_subcommand

from . import catalog


def _find(key: str) -> str | None:
    """The id of the lesson named by id or number, or None after printing why not."""
    try:
        return catalog.find(key).id
    except ValueError as exc:
        print(f"screwlab: {exc}", file=sys.stderr)
        return None


def run_list(args: argparse.Namespace) -> int:
    for cls in catalog.lessons():
        print(f"{cls.number:3d}  {cls.id:<20s} {cls.title}")
    return 0


def run_lesson(args: argparse.Namespace) -> int:
    lesson_id = _find(args.id)
    if lesson_id is None:
        return 2
    return serve(args, "lesson", {"id": lesson_id})


def run_export(args: argparse.Namespace) -> int:
    from .export import export_lesson

    lesson_id = _find(args.id)
    if lesson_id is None:
        return 2
    try:
        path = export_lesson(lesson_id, args.output, fps=args.fps)
    except OSError as exc:
        print(f"screwlab: cannot write {args.output}: {exc}", file=sys.stderr)
        return 1
    print(f"screwlab: wrote {path} ({path.stat().st_size // 1024} KB): open it in a browser, no server needed")
    return 0


def run_progress(args: argparse.Namespace) -> int:
    from screwlab.learners import printable
    from screwlab.records import Records

    from . import progress

    if getattr(args, "no_records", False):
        print("screwlab: progress: --no-records keeps nothing to show", file=sys.stderr)
        return 2
    records = Records.in_dir(args.data_dir, out=sys.stderr)
    try:
        if args.forget is not None:
            return _forget(records, args.forget, args.yes)
        table = progress.rows(records)
        if args.csv:
            try:
                progress.write_csv(table, args.csv)
            except OSError as exc:
                print(f"screwlab: cannot write {args.csv}: {exc.strerror or exc}", file=sys.stderr)
                return 1
            print(f"screwlab: wrote {len(table)} rows to {args.csv}")
            return 0
        where = "in memory only" if records.in_memory else str(records.path)
        if not table:
            print(f"No learner has worked on a lesson yet (records: {printable(where)}).")
            return 0
        print(f"Learner records: {printable(where)}\n")
        progress.write_table(table, sys.stdout)
        return 0
    finally:
        records.close()


def _forget(records, name: str, yes: bool) -> int:
    from screwlab.learners import printable

    learner = records.find(name)
    if learner is None and name.startswith("#") and len(name) > 1:  # an unnamed learner, as the table shows it
        matches = [x for x in records.learners() if x.name is None and x.label.startswith(name)]
        learner = matches[0] if len(matches) == 1 else None
    if learner is None and name == "(default)":
        learner = records.default_learner()
    if learner is None:
        print(f"screwlab: no learner {printable(name)} (screwlab progress lists them)", file=sys.stderr)
        return 2
    if records.in_memory:
        print(f"screwlab: cannot change {records.path} now: nothing deleted", file=sys.stderr)
        return 1
    n = len(records.answers(learner))
    if not yes:
        prompt = f"Delete every record of {printable(learner.label)} ({n} checked answers)? Type yes to confirm: "
        try:
            answer = input(prompt)
        except EOFError:
            answer = ""
        if answer.strip().lower() not in ("y", "yes"):
            print("screwlab: nothing deleted")
            return 1
    records.forget(learner.id)
    print(f"screwlab: deleted the records of {printable(learner.label)} ({n} checked answers)")
    return 0


@register_subcommand
def add_subcommands(sub) -> None:
    """Add `lessons`, `lesson` and `export` to the `screwlab` subparsers."""
    p = sub.add_parser("lessons", help="list the course: number, id and title of every lesson")
    p.set_defaults(run=run_list)
    p = sub.add_parser("lesson", help="open one lesson by id or number (both: screwlab lessons)")
    p.add_argument("id", help="lesson id or number, e.g. twists or 2")
    add_serving_options(p, False)
    p.set_defaults(run=run_lesson)
    p = sub.add_parser("export", help="write one lesson's scene as a self-contained, view-only HTML file")
    p.add_argument("id", help="lesson id or number, e.g. chasles or 1")
    p.add_argument("-o", "--output", required=True, help="the HTML file to write")
    p.add_argument("--fps", type=float, default=20.0, help="frames per second of a recorded animation (default 20)")
    p.set_defaults(run=run_export)
    p = sub.add_parser("progress", help="each learner's progress: solved exercises, attempts, hints, solutions")
    p.add_argument("--csv", metavar="FILE", help="write the table to FILE as CSV instead of printing it")
    p.add_argument("--forget", metavar="NAME", help="delete one learner's records (asks first)")
    p.add_argument("--yes", action="store_true", help="with --forget: do not ask")
    p.add_argument(
        "--data-dir", default=argparse.SUPPRESS, metavar="DIR", help="the records' directory (as for serving)"
    )
    p.set_defaults(run=run_progress)
