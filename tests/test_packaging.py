"""The installed package is whole: its import names are screwcore and screwlab, every package folder of the
repository is in it, the shipped files are found through the installed package, and the lessons reach the
app only through its extension registry."""

from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
import sysconfig
import tomllib
import zipfile
from pathlib import Path

import pytest

import screwcore as sc
import screwlab

CHECKOUT = Path(__file__).resolve().parents[1]
PYPROJECT = CHECKOUT / "pyproject.toml"
in_checkout = pytest.mark.skipif(not PYPROJECT.exists(), reason="needs the source tree (run from the checkout)")


def _setuptools():
    return tomllib.loads(PYPROJECT.read_text())["tool"]["setuptools"]


@in_checkout
def test_every_package_folder_is_listed_under_its_import_name():
    cfg = _setuptools()
    dirs = cfg["package-dir"]
    listed = set(cfg["packages"])
    found = set()
    for name, folder in dirs.items():
        for init in (CHECKOUT / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(CHECKOUT / folder)
            found.add(".".join([name, *rel.parts]))
    assert found == listed


@in_checkout
def test_the_wheel_has_no_top_level_app_or_lessons(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), "."],
        cwd=CHECKOUT,
        check=True,
        capture_output=True,
    )
    (wheel,) = tmp_path.glob("screwlab-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert tops == {"screwcore", "screwlab"}
    for must in ("screwcore/assets/robots/ur5.yaml", "screwlab/lessons/course/l01_chasles.py", "screwlab/cli.py"):
        assert must in names
    meta = next(n for n in names if n.endswith(".dist-info/entry_points.txt"))
    text = zipfile.ZipFile(wheel).read(meta).decode()
    assert "screwlab.lessons.extension" in text and "screwlab.cli:main" in text


def test_shipped_robots_come_from_the_installed_package():
    assets = sc.robots.loading.assets()
    assert {"ur5", "planar_3r", "panda", "scara_cobra600"} <= set(sc.shipped_robots())
    assert all(p.is_relative_to(assets) for p in sc.shipped_robots().values())
    if os.environ.get("SCREWLAB_TEST_INSTALLED"):  # CI's run against the wheel: both come from site-packages
        site = Path(sysconfig.get_paths()["purelib"]).resolve()
        for module in (sc, screwlab):
            assert Path(module.__file__).resolve().is_relative_to(site), module.__file__
        assert assets.resolve().is_relative_to(site)


def test_app_never_imports_the_lessons_by_name():
    app_dir = Path(screwlab.__file__).parent  # app/ in the checkout, screwlab/ when installed
    offenders = []
    for path in app_dir.rglob("*.py"):
        if (app_dir / "lessons") in path.parents:  # the installed layout nests the lessons inside
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            else:
                continue
            offenders += [f"{path.name}: {n}" for n in names if "lessons" in n.split(".")]
    assert not offenders


def test_lessons_register_through_the_entry_point():
    from screwlab.extensions import load_extensions
    from screwlab.page import PAGES

    assert "lessons" in load_extensions()
    assert {"lessons", "lesson"} <= set(PAGES)


def test_installed_commands_from_outside_the_checkout(tmp_path):
    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", "screwlab", *args], cwd=tmp_path, capture_output=True, text=True, timeout=300
        )

    lessons = run("lessons")
    assert lessons.returncode == 0 and "chasles" in lessons.stdout
    check = run("robot", "panda", "--check")
    assert check.returncode == 0, check.stdout + check.stderr
    out = tmp_path / "twists.html"
    export = run("export", "twists", "-o", str(out))
    assert export.returncode == 0, export.stdout + export.stderr
    text = out.read_text()
    assert text.lstrip().lower().startswith("<!doctype html") and text.rstrip().lower().endswith("</html>")


VISER_PRIVATE = re.compile(
    r"\bviser\._(?!_)|\bviser\.infra\b|\._impl\b|_websock_interface|_websock_server|_live_connections|_handle_from_node_name"
    r"|_gui_input_handle_from_uuid|_incoming_handlers|_thread_executor|_current_file_upload_states|_queue_scene_message"
    r"|_prop_hints|_background_event_loop|_tab_handles\b"
)


def test_only_the_adapter_touches_viser_internals():
    app_dir = Path(screwlab.__file__).parent
    offenders = [
        f"{path.relative_to(app_dir)}:{i}"
        for path in app_dir.rglob("*.py")
        if path.name != "viser_adapter.py"
        for i, line in enumerate(path.read_text().splitlines(), 1)
        if VISER_PRIVATE.search(line)
    ]
    assert not offenders
