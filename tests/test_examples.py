"""The examples/ scripts, run as a user runs them (headless: SCREWLAB_HEADLESS=1 makes Viewer.wait()
return), and in this process to read the scene each one built; and examples/notebook.ipynb, executed."""

from __future__ import annotations

import os
import runpy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import screwcore as sc
from screwcore.robots import example_data
from screwlab import viser_adapter
from screwlab.viewer import (
    Control,
    FieldHandle,
    Playback,
    PointsHandle,
    ScrewHandle,
    Viewer,
    WrenchHandle,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("*.py"))
needs_examples_folder = pytest.mark.skipif(not EXAMPLES.is_dir(), reason="examples/ is not beside tests/")
HAVE_ROBOT_DATA = example_data.example_data_dir() is not None


def run(name: str, monkeypatch) -> tuple[dict, Viewer]:
    """Run examples/<name> in this process, headless; its globals and its one viewer."""
    if name == "05_urdf_vs_dh.py" and not HAVE_ROBOT_DATA:
        pytest.skip("needs the optional package example-robot-data")
    monkeypatch.setenv("SCREWLAB_HEADLESS", "1")
    namespace = runpy.run_path(str(EXAMPLES / name), run_name="__main__")
    (viewer,) = [x for x in namespace.values() if isinstance(x, Viewer)]
    return namespace, viewer


@pytest.fixture
def example(monkeypatch):
    viewers = []

    def start(name):
        namespace, viewer = run(name, monkeypatch)
        viewers.append(viewer)
        return namespace, viewer

    yield start
    for viewer in viewers:
        viewer.close()


def kinds(viewer) -> list[str]:
    return sorted(type(h).__name__ for h in viewer.handles.values())


def drawn(viewer, handle) -> list[str]:
    return [k for k in viser_adapter.scene_nodes(viewer.scene) if k.startswith(handle.name + "/")]


@needs_examples_folder
def test_there_are_the_five_examples_each_with_a_docstring():
    assert [p.name for p in SCRIPTS] == [
        "01_screw_and_field.py",
        "02_ur5_sliders.py",
        "03_ik_trajectory.py",
        "04_wrench_and_reciprocal_twist.py",
        "05_urdf_vs_dh.py",
    ]
    for path in SCRIPTS:
        text = path.read_text(encoding="utf-8")
        assert text.startswith('"""') and len(text.split('"""')[1].strip().splitlines()) >= 3, path.name
        assert "v.wait()" in text, path.name


@needs_examples_folder
@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: p.stem)
def test_every_example_runs_as_a_script_and_exits_when_headless(path):
    if path.name == "05_urdf_vs_dh.py" and not HAVE_ROBOT_DATA:
        pytest.skip("needs the optional package example-robot-data")
    env = {**os.environ, "SCREWLAB_HEADLESS": "1", "PYTHONUNBUFFERED": "1"}
    done = subprocess.run(
        [sys.executable, str(path)], cwd=path.parent, env=env, capture_output=True, text=True, timeout=180
    )
    assert done.returncode == 0, done.stderr
    assert "screwlab viewer: http://127.0.0.1:" in done.stdout
    assert done.stderr == "" and "(viser)" not in done.stdout


@needs_examples_folder
def test_screw_and_field(example):
    ns, v = example("01_screw_and_field.py")
    assert kinds(v) == ["Control", "FieldHandle", "ScrewHandle"]
    axis = next(h for h in v.handles.values() if isinstance(h, ScrewHandle))
    field = next(h for h in v.handles.values() if isinstance(h, FieldHandle))
    assert drawn(v, axis) and field.count > 300
    pitch = next(h for h in v.handles.values() if isinstance(h, Control))
    before = viser_adapter.scene_nodes(v.scene)
    pitch.value = 0.0
    assert sc.pitch(axis.S) == 0.0 and sc.pitch(field.V) == 0.0
    assert "h = 0" in v.scene.get_handle_by_name(f"{axis.name}/label0").text
    assert viser_adapter.scene_nodes(v.scene).keys() == before.keys()


@needs_examples_folder
def test_ur5_sliders(example):
    ns, v = example("02_ur5_sliders.py")
    assert kinds(v) == ["Control"] * 6 + ["RobotHandle"]
    ur5 = v.handles["/ur5"]
    np.testing.assert_allclose(ur5.robot.screws, ns["Slist"].T)
    sliders = ns["sliders"]
    sliders[1].value = -0.5
    sliders[2].value = 1.0
    np.testing.assert_allclose(ur5.theta, [0, -0.5, 1.0, 0, 0, 0])
    np.testing.assert_allclose(ur5.state.T, sc.fk_space(ns["M"], ns["Slist"].T, ur5.theta), atol=1e-12)
    assert len(drawn(v, ur5)) > 30  # links, joints, six screws, the tool frame, the ellipsoid


@needs_examples_folder
def test_ik_trajectory(example):
    ns, v = example("03_ik_trajectory.py")
    assert kinds(v) == ["Playback", "PointsHandle", "RobotHandle"]
    robot = ns["robot"]
    np.testing.assert_allclose(sc.fk_space(robot.home, robot.screws, ns["thetas"]), ns["targets"], atol=1e-9)
    play = next(h for h in v.handles.values() if isinstance(h, Playback))
    points = next(h for h in v.handles.values() if isinstance(h, PointsHandle))
    np.testing.assert_allclose(points.points, ns["targets"][:, :3, 3])
    assert play._thread.is_alive() and play.step.gui_handle.max == 59
    assert np.abs(np.diff(ns["thetas"], axis=0)).max() < 0.1  # warm-started: a smooth path


@needs_examples_folder
def test_wrench_and_reciprocal_twist(example):
    ns, v = example("04_wrench_and_reciprocal_twist.py")
    assert kinds(v) == ["Control", "FieldHandle", "ScrewHandle", "WrenchHandle"]
    wrench = next(h for h in v.handles.values() if isinstance(h, WrenchHandle))
    axis = next(h for h in v.handles.values() if isinstance(h, ScrewHandle))
    alpha = next(h for h in v.handles.values() if isinstance(h, Control))
    m, f = wrench.F[:3], wrench.F[3:]
    for degrees in (0.0, 30.0, -60.0, 75.0):
        alpha.value = degrees
        V = axis.S
        assert abs(V[:3] @ m + V[3:] @ f) < 1e-9  # V does no work against F
        np.testing.assert_allclose(V[:3], [np.sin(np.radians(degrees)), 0, np.cos(np.radians(degrees))], atol=1e-12)
    alpha.value = 0.0
    assert sc.pitch(axis.S) == pytest.approx(-0.2)  # parallel axes: the pitches add to zero


@needs_examples_folder
def test_urdf_vs_dh(example):
    ns, v = example("05_urdf_vs_dh.py")
    assert kinds(v) == ["RobotHandle", "ScrewHandle"]
    urdf, dh = v.handles["/urdf"], v.handles["/dh"]
    np.testing.assert_allclose(ns["turned"], urdf.robot.screws, atol=1e-9)
    differs = np.abs(ns["published"] - urdf.robot.screws).max(axis=1) > 1e-6
    assert differs.tolist() == [False, True, True, True, True, True]
    assert dh.S.shape == (6, 6) and "DH 6" in v.scene.get_handle_by_name(f"{dh.name}/label5").text


@needs_examples_folder
def test_the_notebook_runs_without_errors_and_shows_the_live_view(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(EXAMPLES / "notebook.ipynb", as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")  # stored without outputs
    nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    printed = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    url = printed.split("screwlab viewer: ")[1].split()[0]
    frames = [o.data["text/html"] for o in outputs if o.output_type == "display_data" and "text/html" in o.data]
    assert len(frames) == 1 and "<iframe" in frames[0] and f'src="{url}"' in frames[0]  # only screwlab's view
    assert "viser" not in printed and "viser" not in frames[0]
    results = [o.data["text/plain"] for o in outputs if o.output_type == "execute_result"]
    assert "True" in results  # arm.state.J_s is jacobian_space at arm.theta
    assert (tmp_path / "ur5_scene.html").stat().st_size > 100_000
