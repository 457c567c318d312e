"""Limits on robot files, and the readers that check them before the expensive step.

A robot file may come from anywhere (an upload, a path typed by someone else), so reading one is bounded work:
the file's size is checked before it is read, a YAML or JSON document's nesting and its size *with every alias
expanded* are counted on the parser's event stream before any object is built (a 600-byte "billion laughs"
expands to 10⁹ nodes), and counts of joints, screws and URDF elements are checked before the per-joint work.
Each refusal is a RobotFileError whose one line names the file and the limit.

Numbers written as text (URDF attributes) follow one ASCII grammar, `[+-]digits[.digits][e[+-]digits]`:
Python's float() would also take `٣`, `１`, `1_0`, `nan` and `infinity`.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from .model import RobotFileError

MAX_FILE_BYTES = 10_000_000  # a URDF (the largest shipped by example-robot-data is 0.2 MB)
MAX_TEXT_BYTES = 1_000_000  # a YAML or JSON robot file (64 joints take about 20 kB)
MAX_NODES = 1_000_000  # values in a YAML document, every alias expanded (a 1 MB file without aliases has fewer)
MAX_DEPTH = 32  # nesting of lists and mappings in a YAML/JSON document
MAX_JOINTS = 64  # movable joints (screws) of one robot
MAX_URDF_LINKS = 512  # <link> elements of a URDF (the whole tree, not only the chain)
MAX_URDF_JOINTS = 512  # <joint> elements of a URDF
MAX_URDF_GEOMETRIES = 2048  # <visual> and <collision> elements of a URDF
MAX_NAME = 200  # characters of a robot, joint or link name
MAX_SOURCE = 1000  # characters of a file's `source` (a citation)

_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def parse_float(text: str) -> float:
    """An ASCII decimal number; ValueError for anything else (Unicode digits, `1_0`, `nan`, `inf`, hex)."""
    if not isinstance(text, str) or not _NUMBER.fullmatch(text):
        raise ValueError(f"not a decimal number: {text!r}")
    return float(text)


def read_bytes(path: Path, limit: int) -> bytes:
    """The file's bytes, refused before reading when it is larger than `limit`."""
    try:
        size = path.stat().st_size
        if size > limit:
            raise RobotFileError(f"{path}: the file has {size} bytes, more than the {limit} allowed")
        with open(path, "rb") as f:
            data = f.read(limit + 1)  # the file may have grown since stat()
    except OSError as exc:
        raise RobotFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise RobotFileError(f"{path}: the file has more than the {limit} bytes allowed")
    return data


def read_text(path: Path, limit: int = MAX_TEXT_BYTES) -> str:
    data = read_bytes(path, limit)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise RobotFileError(f"{path}: not UTF-8 text (byte {exc.start})") from None


def check_count(count: int, limit: int, path: Path, what: str) -> None:
    """Refuse `count` things when it is over `limit` (`what` names them, e.g. "joints")."""
    if count > limit:
        raise RobotFileError(f"{path}: {count} {what}, more than the {limit} allowed")


def check_name(value, path: Path, where: str, limit: int = MAX_NAME) -> str:
    """A name from a file: text (or a number) of at most `limit` characters."""
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise RobotFileError(f"{path}: {where}: expected a name (text), got a {type(value).__name__}")
    text = str(value)
    if len(text) > limit:
        raise RobotFileError(f"{path}: {where}: the name has {len(text)} characters, more than the {limit} allowed")
    return text


def _where(mark) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else "?"


def _yaml_loader():
    import yaml

    return getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _yaml_error(exc, path: Path) -> RobotFileError:
    """The parser's problem and position, without the snippet of the file it would quote."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    problem = " ".join(str(getattr(exc, "problem", None) or getattr(exc, "context", None) or "").split())[:160]
    at = f" at {_where(mark)}" if mark is not None else ""
    return RobotFileError(f"{path}: malformed YAML{at}: {problem or type(exc).__name__}")


def check_yaml(text: str, path: Path) -> None:
    """Walk the parser's events (no objects built) and refuse nesting deeper than MAX_DEPTH, more than
    MAX_NODES values with every alias expanded, and an alias to a collection that is still open (a cycle)."""
    import yaml

    open_: list[list] = []  # [expanded size so far, anchor] of each open collection
    sizes: dict[str, int] = {}
    total = 0
    aliases = False

    def add(n: int, event) -> None:
        nonlocal total
        if open_:
            open_[-1][0] += n
            count = open_[-1][0]
        else:
            total += n
            count = total
        if count > MAX_NODES:
            how = " with every alias expanded (aliases of aliases multiply)" if aliases else ""
            raise RobotFileError(f"{path}: line {event.start_mark.line + 1}: more than {MAX_NODES} values{how}")

    try:
        for event in yaml.parse(text, Loader=_yaml_loader()):
            if isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                open_.append([1, event.anchor])
                if len(open_) > MAX_DEPTH:
                    raise RobotFileError(
                        f"{path}: line {event.start_mark.line + 1}: lists and mappings nested more than "
                        f"{MAX_DEPTH} deep"
                    )
            elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                size, anchor = open_.pop()
                if anchor is not None:
                    sizes[anchor] = size
                add(size, event)
            elif isinstance(event, yaml.ScalarEvent):
                if event.anchor is not None:
                    sizes[event.anchor] = 1
                add(1, event)
            elif isinstance(event, yaml.AliasEvent):
                aliases = True
                if any(anchor == event.anchor for _, anchor in open_):
                    raise RobotFileError(
                        f"{path}: line {event.start_mark.line + 1}: the alias *{event.anchor[:40]} refers to a "
                        "list or mapping that contains it (a cycle)"
                    )
                add(sizes.get(event.anchor, 1), event)
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, path) from None


def yaml_data(text: str, path: Path):
    """The YAML document, after check_yaml has bounded it."""
    import yaml

    check_yaml(text, path)
    try:
        return yaml.load(text, Loader=_yaml_loader())
    except yaml.YAMLError as exc:
        raise _yaml_error(exc, path) from None
    except (ValueError, TypeError, OverflowError) as exc:  # e.g. an integer of more than 4300 digits
        raise RobotFileError(f"{path}: malformed YAML: {' '.join(str(exc).split())[:160]}") from None


_JSON_TOKENS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


def json_data(text: str, path: Path):
    """The JSON document, its nesting checked first (JSON has no aliases: its size bounds its values)."""
    depth, line = 0, 1
    for m in _JSON_TOKENS.finditer(text):
        ch = m.group()
        if ch in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                line = text.count("\n", 0, m.start()) + 1
                raise RobotFileError(f"{path}: line {line}: lists and objects nested more than {MAX_DEPTH} deep")
        elif ch in "]}":
            depth -= 1
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise RobotFileError(f"{path}: malformed JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}") from None
    except (ValueError, RecursionError) as exc:  # e.g. an integer of more than 4300 digits
        raise RobotFileError(f"{path}: malformed JSON: {' '.join(str(exc).split())[:160]}") from None
