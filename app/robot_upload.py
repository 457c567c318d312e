"""A robot file uploaded in the browser: written to a fresh temporary directory, loaded with load_robot,
the directory removed again. Errors are RobotFileErrors naming the uploaded file (not the temporary path).

A URDF arrives alone, without its meshes: every <mesh filename> is reduced to its bare file name before
loading, so nothing outside the temporary directory is read, and each mesh is drawn as the link's
collision shape or a small box, with a warning.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path, PurePosixPath, PureWindowsPath

import screwcore as sc
from screwcore.robots import RobotFileError

SUFFIXES = (".yaml", ".yml", ".json", ".urdf")
MAX_BYTES = 10_000_000
_MESH = re.compile(r"""(<mesh\b[^>]*?\bfilename\s*=\s*)(["'])(.*?)\2""", re.DOTALL)


def upload_name(name: str) -> str:
    """The uploaded file's base name, without any directory part a browser may send."""
    base = PureWindowsPath(PurePosixPath(str(name)).name).name.strip()
    base = re.sub(r"[^\w.\- ]", "_", base)
    return base if base.strip(". ") else "upload"


def without_mesh_paths(text: str) -> tuple[str, int]:
    """(URDF text with each <mesh filename> cut to its base name, number of meshes); lines are kept."""

    def bare(m: re.Match) -> str:
        value = m.group(3)
        tail = value.split("://", 1)[-1].replace("\\", "/").rstrip("/").split("/")[-1]
        tail = "".join(tail.split()) or "mesh"
        return f"{m.group(1)}{m.group(2)}{tail}{m.group(2)}" + "\n" * value.count("\n")

    return _MESH.subn(bare, text)


def load_upload(name: str, content: bytes) -> sc.Robot:
    """A Robot from an uploaded file's name and bytes; RobotFileError (naming the file) otherwise."""
    base = upload_name(name)
    suffix = Path(base).suffix.lower()
    if suffix not in SUFFIXES:
        raise RobotFileError(
            f"{base}: unsupported file type {suffix or '(none)'!r}; upload .yaml, .yml, .json or .urdf"
        )
    if len(content) == 0:
        raise RobotFileError(f"{base}: the file is empty")
    if len(content) > MAX_BYTES:
        raise RobotFileError(f"{base}: {len(content)} bytes is more than the {MAX_BYTES} allowed")
    meshes = 0
    if suffix == ".urdf":
        try:
            text = content.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise RobotFileError(f"{base}: not UTF-8 text (byte {exc.start})") from None
        text, meshes = without_mesh_paths(text)
        content = text.encode("utf-8")
    with tempfile.TemporaryDirectory(prefix="screwlab-upload-") as tmp:
        path = Path(tmp) / base
        path.write_bytes(content)

        def named(msg: str) -> str:
            return msg.replace(str(path), base).replace(str(path.resolve()), base).replace(tmp, ".")

        try:
            robot = sc.load_robot(str(path))
        except RobotFileError as exc:
            raise RobotFileError(named(str(exc))) from None
        except Exception as exc:  # anything else from a parser is still the file's fault, said in one line
            raise RobotFileError(named(f"{base}: {type(exc).__name__}: {' '.join(str(exc).split())}")) from None
    robot.path = ""  # the temporary file is gone
    robot.source = f"uploaded {base}" + (f"; {robot.source}" if robot.source else "")
    robot.warnings = [named(w) for w in robot.warnings]
    if meshes:
        robot.warnings.insert(
            0,
            f"{base}: a URDF is uploaded without its {meshes} mesh file{'s' * (meshes != 1)}; "
            "they are drawn as simple shapes (run `screwlab robot FILE` beside the meshes to see them)",
        )
    return robot
