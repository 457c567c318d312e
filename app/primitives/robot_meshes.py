"""RobotMeshesView: a robot's link meshes, each added once under a frame node for its link."""

from __future__ import annotations

import numpy as np

import screwcore as sc

from . import quaternions
from .layer import Layer


class RobotMeshesView(Layer):
    """Robot.meshes {frame index: [(trimesh, T_frame_mesh)]}, each mesh at its constant T_frame_mesh below
    a frame node for its link frame. `prefix/base` (key -1) is fixed at the space frame; link frame i hangs
    below the chain body that carries it, bodies[min(i + 1, n)] (ChainView.bodies: node k moves with joints
    1..k), at its home pose, since frames(θ)[i] = P_{i+1}(θ) F_i and the last is P_n(θ) M. The meshes follow
    the joints with no update at all."""

    def __init__(self, scene, prefix: str, robot: sc.Robot, bodies, *, visible: bool = True):
        self.scene = scene
        self.prefix = prefix
        self.root = scene.add_frame(prefix, show_axes=False, visible=visible)
        n = robot.dof
        self.links: dict[int, object] = {}
        self.mesh_handles: list = []
        for key in sorted(robot.meshes):
            if key < 0:
                frame = scene.add_frame(f"{prefix}/{self.node(key)}", show_axes=False)
            else:
                F = robot.joint_frames[key] if key < n else robot.home
                frame = scene.add_frame(
                    f"{bodies[min(key + 1, n)].name}/mesh_{self.node(key)}",
                    show_axes=False,
                    position=F[:3, 3],
                    wxyz=quaternions.wxyz(F[:3, :3]),
                    visible=visible,
                )
            self.links[key] = frame
            for j, (mesh, T) in enumerate(robot.meshes[key]):
                T = np.asarray(T, dtype=float)
                self.mesh_handles.append(
                    scene.add_mesh_trimesh(
                        f"{frame.name}/mesh{j}", mesh, position=T[:3, 3], wxyz=quaternions.wxyz(T[:3, :3])
                    )
                )

    @staticmethod
    def node(key: int) -> str:
        return "base" if key < 0 else f"link{key}"

    def _show(self, value: bool) -> None:
        """Show or hide the root and the link frames that hang below the chain's bodies instead."""
        Layer.visible.fset(self, value)
        for key, frame in self.links.items():
            if key >= 0:
                frame.visible = bool(value)

    visible = property(Layer.visible.fget, _show)
