"""RobotMeshesView: a robot's link meshes, each added once under its link frame; moving the robot only
poses the link frames (one position and one quaternion per link)."""

from __future__ import annotations

import numpy as np

import screwcore as sc

from . import style
from .style import Layer


class RobotMeshesView(Layer):
    """Robot.meshes {frame index: [(trimesh, T_frame_mesh)]} drawn under one frame node per key:
    `prefix/link{i}` posed at frames(θ)[i], `prefix/base` (key -1) fixed at the space frame. Each mesh
    sits at its constant T_frame_mesh below its link's node."""

    def __init__(self, scene, prefix: str, robot: sc.Robot, *, visible: bool = True):
        self.scene = scene
        self.prefix = prefix
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        self.links: dict[int, object] = {}
        self.mesh_handles: list = []
        for key in sorted(robot.meshes):
            frame = scene.add_frame(f"{prefix}/{self.node(key)}", show_axes=False)
            self.links[key] = frame
            for j, (mesh, T) in enumerate(robot.meshes[key]):
                T = np.asarray(T, dtype=float)
                self.mesh_handles.append(
                    scene.add_mesh_trimesh(
                        f"{prefix}/{self.node(key)}/mesh{j}",
                        mesh,
                        position=T[:3, 3],
                        wxyz=style.wxyz(T[:3, :3]),
                    )
                )
        self.put = style.Assigner()

    @staticmethod
    def node(key: int) -> str:
        return "base" if key < 0 else f"link{key}"

    def update(self, frames) -> None:
        """frames (n + 1, 4, 4): Robot.frames(θ)."""
        keys = [k for k in self.links if k >= 0]
        if not keys:
            return
        F = np.asarray(frames, dtype=float)[keys]
        q = style.wxyz(F[:, :3, :3])
        for i, k in enumerate(keys):
            self.put(self.links[k], "position", F[i, :3, 3])
            self.put(self.links[k], "wxyz", q[i])
