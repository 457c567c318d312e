"""How far a robot reaches at a configuration: the box around its link frames and its meshes."""

from __future__ import annotations

import numpy as np

from ..geometry import bounding_box

_CORNERS = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], dtype=float)


def bounds(robot, theta=None) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (3,): the axis-aligned box around the base origin, the link frames' origins at θ (default 0)
    and the corners of each mesh's own box carried to its pose at θ (frames(θ)[i] · T_frame_mesh)."""
    theta = np.zeros(robot.dof) if theta is None else np.asarray(theta, dtype=float)
    F = robot.joint_frames_at(theta) if robot.dof else robot.home[None]
    points = [np.zeros((1, 3)), F[:, :3, 3]]
    for key, items in robot.meshes.items():
        P = np.eye(4) if key < 0 else F[min(key, len(F) - 1)]
        for mesh, T in items:
            lo, hi = np.asarray(mesh.bounds, dtype=float)
            corners = lo + _CORNERS * (hi - lo)
            X = P @ np.asarray(T, dtype=float)
            points.append(corners @ X[:3, :3].T + X[:3, 3])
    return bounding_box(np.concatenate(points, axis=0))
