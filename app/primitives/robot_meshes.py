"""RobotMeshesView: a robot's link meshes, each added once under a frame node for its link."""

from __future__ import annotations

import numpy as np

import screwcore as sc

from . import style
from .style import Layer


class RobotMeshesView(Layer):
    """Robot.meshes {frame index: [(trimesh, T_frame_mesh)]}, each mesh at its constant T_frame_mesh below
    a frame node for its link frame; `prefix/base` (key -1) is fixed at the space frame.

    Without `bodies` the link frames are nodes `prefix/link{i}` posed at frames(θ)[i] by update(). With
    `bodies` (ChainView.bodies: node k moves with joints 1..k) link frame i hangs below the body that
    carries it, bodies[min(i + 1, n)], at its home pose (frames(θ)[i] = P_{i+1}(θ) F_i, and the last is
    P_n(θ) M): the meshes then follow the joints with no update at all."""

    def __init__(self, scene, prefix: str, robot: sc.Robot, *, bodies=None, visible: bool = True):
        self.scene = scene
        self.prefix = prefix
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        self.nested = bodies is not None
        n = robot.dof
        self.links: dict[int, object] = {}
        self.mesh_handles: list = []
        for key in sorted(robot.meshes):
            if key < 0 or not self.nested:
                frame = scene.add_frame(f"{prefix}/{self.node(key)}", show_axes=False)
            else:
                F = robot.link_frames[key] if key < n else robot.home
                frame = scene.add_frame(
                    f"{bodies[min(key + 1, n)].name}/mesh_{self.node(key)}",
                    show_axes=False,
                    position=F[:3, 3],
                    wxyz=style.wxyz(F[:3, :3]),
                    visible=visible,
                )
            self.links[key] = frame
            for j, (mesh, T) in enumerate(robot.meshes[key]):
                T = np.asarray(T, dtype=float)
                self.mesh_handles.append(
                    scene.add_mesh_trimesh(f"{frame.name}/mesh{j}", mesh, position=T[:3, 3], wxyz=style.wxyz(T[:3, :3]))
                )
        self.put = style.Assigner()

    @staticmethod
    def node(key: int) -> str:
        return "base" if key < 0 else f"link{key}"

    def _show(self, value: bool) -> None:
        """Show or hide the root and the link frames that hang below the chain's bodies instead."""
        Layer.visible.fset(self, value)
        for key, frame in self.links.items():
            if self.nested and key >= 0:
                frame.visible = bool(value)

    visible = property(Layer.visible.fget, _show)

    def update(self, frames) -> None:
        """frames (n + 1, 4, 4): Robot.frames(θ) (nothing to do when the links hang below the chain's bodies)."""
        keys = [k for k in self.links if k >= 0]
        if self.nested or not keys:
            return
        F = np.asarray(frames, dtype=float)[keys]
        q = style.wxyz(F[:, :3, :3])
        for i, k in enumerate(keys):
            self.put.props(self.links[k], position=F[i, :3, 3], wxyz=q[i])
