"""Reading a tab's scene as the browser composes it: a node's pose in world coordinates is the product
of the poses of the nodes on its path (a missing parent is an identity frame), and the joint screws of a
ChainView as the lines, arrows, colours and labels drawn in world coordinates."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tests.screw_strategies import quat_matrix


def pose(handle) -> np.ndarray:
    """T (4, 4) of a scene node relative to its parent."""
    T = np.eye(4)
    T[:3, :3] = quat_matrix(handle.wxyz)
    T[:3, 3] = np.asarray(handle.position, dtype=float)
    return T


def world_pose(client, name: str) -> np.ndarray:
    """Pose of the node `name` in world coordinates: the poses along its path, composed."""
    parts = name.strip("/").split("/")
    assert client.scene.get_handle_by_name(name) is not None, f"no node {name}"
    T = np.eye(4)
    for i in range(1, len(parts) + 1):
        h = client.scene.get_handle_by_name("/" + "/".join(parts[:i]))
        if h is not None:
            T = T @ pose(h)
    return T


def to_world(client, name: str, points) -> np.ndarray:
    """Points (..., 3) given in the coordinates of node `name`, in world coordinates."""
    T = world_pose(client, name)
    return np.asarray(points, dtype=float) @ T[:3, :3].T + T[:3, 3]


@dataclass
class DrawnScrews:
    lines: np.ndarray  # (n, 2, 3) world
    arrows: np.ndarray  # (n, 2, 3) world
    colors: np.ndarray  # (n, 3) line colours
    labels: list[str]
    label_positions: np.ndarray  # (n, 3) world
    visible: list[bool]


def drawn_screws(client, chain) -> DrawnScrews:
    """The joint screws of a ChainView as this tab's scene holds them."""
    lines, arrows, colors, labels, at, visible = [], [], [], [], [], []
    for view in chain.screw_views:
        get = client.scene.get_handle_by_name
        line, arrow, label = get(f"{view.prefix}/lines"), get(f"{view.prefix}/arrows"), get(f"{view.prefix}/label0")
        lines.append(to_world(client, line.name, np.asarray(line.points, dtype=float)[0]))
        arrows.append(to_world(client, arrow.name, np.asarray(arrow.points, dtype=float)[0]))
        colors.append(np.asarray(line.colors)[0, 0])
        labels.append(label.text)
        at.append(world_pose(client, label.name)[:3, 3])
        visible.append(bool(get(view.prefix).visible))
    n = len(lines)
    shape = (n, 2, 3)
    return DrawnScrews(
        np.reshape(lines, shape),
        np.reshape(arrows, shape),
        np.reshape(colors, (n, 3)),
        labels,
        np.reshape(at, (n, 3)),
        visible,
    )
