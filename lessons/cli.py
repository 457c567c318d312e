"""The lessons' subcommands of `screwlab`: `lessons`, `lesson ID`, `export ID -o FILE.html`."""

from __future__ import annotations

import argparse
import sys

from screwlab.cli import add_network_options, serve
from screwlab.extensions import register_subcommand

from . import catalog


def _known(lesson_id: str) -> bool:
    try:
        catalog.get(lesson_id)
    except ValueError as exc:
        print(f"screwlab: {exc}", file=sys.stderr)
        return False
    return True


def run_list(args: argparse.Namespace) -> int:
    for cls in catalog.lessons():
        print(f"{cls.number:3d}  {cls.id:<20s} {cls.title}")
    return 0


def run_lesson(args: argparse.Namespace) -> int:
    if not _known(args.id):
        return 2
    return serve(args, "lesson", {"id": args.id})


def run_export(args: argparse.Namespace) -> int:
    from .export import export_lesson

    if not _known(args.id):
        return 2
    try:
        path = export_lesson(args.id, args.output, fps=args.fps)
    except OSError as exc:
        print(f"screwlab: cannot write {args.output}: {exc}", file=sys.stderr)
        return 1
    print(f"screwlab: wrote {path} ({path.stat().st_size // 1024} KB): open it in a browser, no server needed")
    return 0


@register_subcommand
def add_subcommands(sub) -> None:
    """Add `lessons`, `lesson` and `export` to the `screwlab` subparsers."""
    p = sub.add_parser("lessons", help="list the course: number, id and title of every lesson")
    p.set_defaults(run=run_list)
    p = sub.add_parser("lesson", help="open one lesson (ids: screwlab lessons)")
    p.add_argument("id", help="lesson id, e.g. twists")
    add_network_options(p, False)
    p.set_defaults(run=run_lesson)
    p = sub.add_parser("export", help="write one lesson's scene as a self-contained, view-only HTML file")
    p.add_argument("id", help="lesson id, e.g. chasles")
    p.add_argument("-o", "--output", required=True, help="the HTML file to write")
    p.add_argument("--fps", type=float, default=20.0, help="frames per second of a recorded animation (default 20)")
    p.set_defaults(run=run_export)
