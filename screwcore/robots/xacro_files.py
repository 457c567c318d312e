"""xacro files (`.urdf.xacro`, `.xacro`): expanded by the optional `xacro` package, then read as a URDF.

expand(path, args) runs xacro with its substitution arguments (`$(arg name)` ← args[name]) and returns the
URDF text; a failure is one RobotFileError line naming the file xacro was reading and, where it can be found,
the line: an XML error carries its line, and for xacro's own errors (an undefined name, an unknown macro,
a missing include or argument) the line is the first one of that file holding the name the message quotes.
xacro keeps its state in module globals, so one expansion runs at a time. Its warnings are returned too.
xacro evaluates `${...}` expressions as restricted Python and reads included files from disk: expand files
you trust (the app does not expand uploads).
"""

from __future__ import annotations

import contextlib
import io
import re
import threading
from pathlib import Path

from .model import RobotFileError

MAX_BYTES = 10_000_000
INSTALL = "pip install xacro  (or pip install 'screwlab[robots]')"
ARG_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_LOCK = threading.Lock()


def is_xacro(path: Path) -> bool:
    return path.name.lower().endswith(".xacro")


def parse_arg(text: str) -> tuple[str, str]:
    """`name:=value` (as xacro's command line takes it) → (name, value); ValueError otherwise."""
    name, sep, value = str(text).partition(":=")
    if not sep or not ARG_NAME.fullmatch(name.strip()):
        raise ValueError(f"xacro argument {text!r}: expected name:=value (a name of letters, digits and _)")
    return name.strip(), value


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _find_line(file: str, message: str) -> int | None:
    """The first line of `file` that holds a name the message quotes (an expression, a macro, an argument)."""
    try:
        lines = Path(file).read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return None
    names = re.findall(r"'([^']+)'", message)
    names += re.findall(r"(xacro:[\w.-]+)", message)
    names += re.findall(r"(?:argument|macro name:|property|file or directory:)\s+([^\s\[]+)", message)
    tokens = [t for n in names for t in (n.strip(), Path(n.strip()).name) if len(t) >= 2]
    for token in tokens:
        for i, line in enumerate(lines, 1):
            if token in line:
                return i
    return None


def expand(path: Path, args: dict | None = None) -> tuple[bytes, list[str]]:
    """(the URDF that xacro makes of `path` with substitution arguments `args`, xacro's warnings)."""
    try:
        import xacro
    except ImportError:
        raise RobotFileError(f"{path}: reading xacro needs the optional package xacro; {INSTALL}") from None
    import xml.parsers.expat

    path = Path(path).resolve()
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise RobotFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if size > MAX_BYTES:
        raise RobotFileError(f"{path}: {size} bytes is more than the {MAX_BYTES} a robot file may have")
    mappings = {str(k): str(v) for k, v in (args or {}).items()}
    err = io.StringIO()
    with _LOCK:
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(err):
                doc = xacro.process_file(str(path), mappings=mappings)
            text = doc.toxml(encoding="utf-8")
        except Exception as exc:  # xacro's own, expat's, or one from an expression it evaluated
            stack = [f for f in (getattr(xacro, "filestack", None) or []) if f]
            file = stack[-1] if stack else str(path)
            if isinstance(exc, xml.parsers.expat.ExpatError):
                where, what = f"line {exc.lineno}: ", f"malformed XML: {xml.parsers.expat.ErrorString(exc.code)}"
            else:
                message = _one_line(exc) or type(exc).__name__
                line = _find_line(file, message)
                where, what = (f"line {line}: " if line else ""), message
            macros = [m.body.getAttribute("name") for m in (getattr(xacro, "macrostack", None) or [])]
            inside = f" (in macro {macros[-1]!r})" if macros else ""
            raise RobotFileError(f"{file}: {where}xacro: {what}{inside}") from None
        finally:
            xacro.init_stacks(None)
    warnings = [f"{path}: xacro: {_one_line(w)}" for w in err.getvalue().splitlines() if w.startswith("warning")]
    return text, warnings


def robot_from_xacro(path: Path, args: dict | None = None, base_link=None, tip_link=None, meshes=True):
    """The Robot of a xacro file's expansion (see expand); meshes are found beside the xacro file."""
    from .urdf import UrdfFile

    text, warnings = expand(path, args)
    shown = f"{path} (as expanded by xacro)"
    robot = UrdfFile(Path(path), text=text, shown=shown, source="xacro").robot(base_link, tip_link, meshes=meshes)
    robot.warnings[:0] = warnings
    return robot
