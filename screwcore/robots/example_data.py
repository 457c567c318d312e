"""The optional example-robot-data package (PyPI, BSD-3): its URDFs by name, for "example:NAME".

The wheel installs the ROS package tree under <site-packages>/cmeel.prefix/share/example-robot-data
(robots/<x>_description/{urdf,robots}/*.urdf with meshes beside them); it has no Python module.
Names are URDF file stems ("ur5_robot", "panda"), plus the stem without "_robot" when that is free
("ur5"); a stem found in two packages is "<package>/<stem>" (package without "_description").
"""

from __future__ import annotations

import difflib
import os
from functools import lru_cache
from pathlib import Path

from .model import RobotFileError

DIST = "example-robot-data"
INSTALL = "pip install example-robot-data  (or pip install 'screwlab[robots]')"


@lru_cache(maxsize=1)
def example_data_dir() -> Path | None:
    """The installed share/example-robot-data directory, or None; $EXAMPLE_ROBOT_DATA overrides."""
    env = os.environ.get("EXAMPLE_ROBOT_DATA")
    if env:
        return Path(env) if Path(env).is_dir() else None
    try:
        from importlib.metadata import PackageNotFoundError, distribution

        dist = distribution(DIST)
    except PackageNotFoundError:
        return None
    for f in dist.files or ():
        if str(f).replace("\\", "/").endswith("share/example-robot-data/package.xml"):
            d = Path(dist.locate_file(f)).parent
            if d.is_dir():
                return d
    return None


@lru_cache(maxsize=1)
def _index(root: Path) -> dict[str, Path]:
    files = [f for f in sorted((root / "robots").glob("*/*/*.urdf")) if "<link" in f.read_text(errors="replace")]
    stems: dict[str, list[Path]] = {}
    for f in files:
        stems.setdefault(f.stem, []).append(f)
    names: dict[str, Path] = {}
    for stem, paths in stems.items():
        if len(paths) == 1:
            names[stem] = paths[0]
        else:
            for p in paths:
                names[f"{p.parents[1].name.removesuffix('_description')}/{stem}"] = p
    for stem in list(names):
        short = stem.removesuffix("_robot")
        if short != stem and short not in names and short not in stems:
            names[short] = names[stem]
    return dict(sorted(names.items()))


def example_robots() -> dict[str, Path]:
    """name -> URDF path of every robot in example-robot-data; RobotFileError if it is not installed."""
    root = example_data_dir()
    if root is None:
        raise RobotFileError(f"example robots: the optional package example-robot-data is not installed; {INSTALL}")
    return _index(root)


def example_robot_path(name: str) -> Path:
    robots = example_robots()
    if name in robots:
        return robots[name]
    close = difflib.get_close_matches(name, list(robots), n=4, cutoff=0.5)
    hint = f"did you mean {', '.join(close)}?" if close else f"{len(robots)} robots, e.g. {', '.join(list(robots)[:6])}"
    raise RobotFileError(f"example:{name}: no such robot in example-robot-data ({hint})")
