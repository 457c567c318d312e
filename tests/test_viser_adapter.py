"""The viser adapter: the fast property path does what viser's public setters do, and the app works with it
switched off (the scene tests run once more in a subprocess with SCREWLAB_VISER_FAST=0)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import viser

from screwlab import viser_adapter

TESTS = Path(__file__).resolve().parent
OFF = os.environ.get("SCREWLAB_VISER_FAST", "1") == "0"


def test_fast_path_follows_the_version_and_the_switch():
    expected = viser.__version__ in viser_adapter.TESTED_VERSIONS and not OFF
    assert viser_adapter.FAST is expected


def test_assigner_poses_like_the_viser_setters(server):
    """put(handle, "position"/"wxyz", v) stores v on the node as the setter would, and leaves it alone for a
    change np.allclose calls equal (as the setter does)."""
    frame = server.scene.add_frame("/f")
    put = viser_adapter.Assigner()
    put(frame, "position", np.array([1.0, 2.0, 3.0]))
    put(frame, "wxyz", (0.0, 1.0, 0.0, 0.0))
    assert np.allclose(frame.position, (1, 2, 3)) and np.allclose(frame.wxyz, (0, 1, 0, 0))
    put(frame, "position", np.array([1.0, 2.0, 3.0 + 1e-9]))
    assert frame.position[2] == 3.0
    put(frame, "position", (1.0, 2.0, 3.5))
    assert np.allclose(frame.position, (1, 2, 3.5))
    frame.remove()
    with pytest.raises(RuntimeError):  # a removed node: viser's own setter and its error
        put(frame, "position", (0.0, 0.0, 0.0))


def test_assigner_props_match_the_public_setters(server):
    """Several props put in one go leave the node as one setattr per prop does."""
    pts = np.array([[[0.0, 0, 0], [1, 2, 3]], [[1, 1, 1], [2, 2, 2]]], dtype=np.float32)
    colors = np.array([[255, 0, 0], [0, 255, 0]], dtype=np.uint8)
    a = server.scene.add_arrows("/a", pts, (1, 2, 3))
    b = server.scene.add_arrows("/b", pts, (1, 2, 3))
    put = viser_adapter.Assigner()
    put.props(a, points=pts * 2, colors=colors)
    b.points, b.colors = pts * 2, colors
    sa, sb = viser_adapter.node_state(a).props, viser_adapter.node_state(b).props
    for name in ("points", "colors"):
        got, want = getattr(sa, name), getattr(sb, name)
        assert got.dtype == want.dtype and np.array_equal(got, want)
    label = server.scene.add_label("/l", "x")
    put(label, "text", "y")
    assert label.text == "y"
    for h in (a, b, label):
        h.remove()


@pytest.mark.skipif(OFF, reason="this is the run with the fast path off")
def test_scene_tests_pass_with_the_fast_path_off():
    env = dict(os.environ, SCREWLAB_VISER_FAST="0")
    files = [str(TESTS / f) for f in ("test_app_scene.py", "test_app_robot_debug.py", "test_viser_adapter.py")]
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *files],
        cwd=TESTS.parent,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
