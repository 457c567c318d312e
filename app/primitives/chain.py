"""ChainView: a product-of-exponentials chain with its joint screws, tool frame and manipulability."""

from __future__ import annotations

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots.configuration import Configuration, configuration

from .. import viser_adapter
from . import palette, quaternions, shapes
from .frame import FrameView
from .screw_axis import ScrewAxisView


def robot_size(robot: sc.Robot) -> float:
    """A length for glyph sizes: the largest distance of a home link frame from the origin (≥ 0.2 m)."""
    return max(float(np.linalg.norm(robot.joint_frames[:, :3, 3], axis=-1).max(initial=0.0)), 0.2)


class ChainView:
    """A serial chain drawn as a tree of frames: node `bodies[k]` is the body moved by joints 1..k, posed
    relative to `bodies[k-1]` by exp([S_k]θ_k) (so its pose is exp([S_1]θ_1)⋯exp([S_k]θ_k), and moving
    joint k re-poses that one node). Joint k's disc (revolute) or box (prismatic), and its current screw
    S_k(θ) (column k of J_s) as a screw axis with its label, hang below `bodies[k]` at their home
    geometry, since exp([S_k]θ_k) leaves the axis of S_k in place. The end-effector frame hangs below the
    last body at M, the tool's linear-velocity ellipsoid below it. Links are batched cylinders between
    consecutive link-frame origins, in space coordinates. "body" mode labels the same lines as the
    columns of J_b (the joint screws in end-effector coordinates)."""

    def __init__(self, scene, prefix: str, robot: sc.Robot, *, screws: str = "space", ellipsoid_scale: float = 0.3):
        self.scene = scene
        self.prefix = prefix
        self.robot = robot
        self.ellipsoid_scale = ellipsoid_scale
        n = robot.dof
        size = robot_size(robot)
        self.radius = 0.025 * size
        self.root = scene.add_frame(prefix, show_axes=False)
        cyl = shapes.unit_cylinder()
        self.links = scene.add_batched_meshes_simple(
            f"{prefix}/links",
            cyl.vertices,
            cyl.faces,
            np.tile([1.0, 0, 0, 0], (n + 1, 1)),
            np.zeros((n + 1, 3)),
            batched_scales=np.zeros((n + 1, 3)),
            batched_colors=np.array(palette.LINK),
            lod="off",
        )
        self.base = scene.add_box(
            f"{prefix}/base",
            color=palette.LINK,
            dimensions=(6 * self.radius, 6 * self.radius, 2 * self.radius),
            position=(0, 0, -self.radius),
        )
        self.bodies = [self.root]
        for k in range(n):
            self.bodies.append(scene.add_frame(f"{self.bodies[-1].name}/b{k + 1}", show_axes=False))
        home_axes = sc.screw_axis(robot.screws) if n else None
        anchors = robot.joint_frames[:n, :3, 3]
        self.joint_meshes = []
        self.screw_views: list[ScrewAxisView] = []
        self.names = list(robot.joint_names)
        for k in range(n):
            body = self.bodies[k + 1].name
            axis = sc.ScrewAxis(*(np.asarray(a)[k] for a in home_axes))
            T = geometry.axis_frame(anchors[k], axis.direction)
            prismatic = robot.joint_types[k] == "prismatic"
            self.joint_meshes.append(
                scene.add_box(
                    f"{body}/joint",
                    color=palette.PRISMATIC,
                    dimensions=tuple(np.array((3.0, 3.0, 6.0)) * self.radius),
                    position=T[:3, 3],
                    wxyz=quaternions.wxyz(T[:3, :3]),
                )
                if prismatic
                else scene.add_cylinder(
                    f"{body}/joint",
                    radius=1.8 * self.radius,
                    height=4.0 * self.radius,
                    color=palette.REVOLUTE,
                    position=T[:3, 3],
                    wxyz=quaternions.wxyz(T[:3, :3]),
                )
            )
            view = ScrewAxisView(
                scene,
                f"{body}/screw",
                name=self.names[k],
                length=0.6 * size,
                arrow_length=0.25 * size,
                thickness=0.3 * self.radius,
                show_magnitude=False,
            )
            view.update(axis, anchor=anchors[k])
            self.screw_views.append(view)
        self.ee = FrameView(scene, f"{self.bodies[-1].name}/ee", "end-effector", axes_length=0.2 * size)
        self.ee.update(robot.home)
        self.ellipsoid = scene.add_icosphere(
            f"{self.ee.frame.name}/ellipsoid",
            radius=1.0,
            color=palette.ELLIPSOID,
            opacity=0.35,
            subdivisions=3,
            cast_shadow=False,
        )
        self.mode = "space"
        self.highlight: dict[int, tuple[int, int, int]] = {}
        self.put = viser_adapter.Assigner()
        self.set_mode(screws)

    def set_mode(self, mode: str) -> None:
        """ "space": label the joint screws as S_i(θ) = columns of J_s; "body": as columns of J_b."""
        if mode not in ("space", "body"):
            raise ValueError(f"mode must be 'space' or 'body', got {mode!r}")
        self.mode = mode
        suffix = " (body)" if mode == "body" else ""
        self.set_labels([f"{name}{suffix}" for name in self.names])

    def set_labels(self, names: list[str]) -> None:
        """The text before 'h = …' in each joint screw's label."""
        for view, name in zip(self.screw_views, names):
            if view.names[0] != name:
                view.names[0] = name
                view.relabel()

    def set_highlight(self, highlight: dict[int, tuple[int, int, int]]) -> None:
        """Colours drawn instead of the pitch class for some joint screws (joint index -> RGB)."""
        if highlight == self.highlight:
            return
        for k, view in enumerate(self.screw_views):
            colour = highlight.get(k)
            if view.highlight.get(0) != colour:
                view.highlight = {} if colour is None else {0: colour}
                view.refresh()
        self.highlight = dict(highlight)

    @property
    def ellipsoid_visible(self) -> bool:
        return self.ellipsoid.visible

    @ellipsoid_visible.setter
    def ellipsoid_visible(self, value: bool) -> None:
        self.ellipsoid.visible = bool(value)

    @property
    def screws_visible(self) -> bool:
        return any(v.visible for v in self.screw_views)

    @screws_visible.setter
    def screws_visible(self, value: bool) -> None:
        for view in self.screw_views:
            view.visible = bool(value)

    def update(self, theta) -> Configuration:
        c = configuration(self.robot, theta, body=self.mode == "body")
        self.draw(c)
        return c

    def draw(self, s: Configuration) -> None:
        points = np.concatenate([np.zeros((1, 3)), s.frames[:, :3, 3]], axis=0)
        middle, q_links, lengths = geometry.segment_poses(points[:-1], points[1:])
        r = np.where(lengths > 1e-9, self.radius, 0.0)  # a zero-length link is not drawn
        R_ell, radii = s.ellipsoid
        R_local = s.T[:3, :3].T @ R_ell  # the ellipsoid hangs below the end-effector frame
        # one quaternion conversion for the joint motions and the ellipsoid
        n = len(s.motions)
        q = quaternions.wxyz(np.concatenate([s.motions[:, :3, :3], R_local[None]], axis=0))
        put = self.put
        for k in range(n):
            put.props(self.bodies[k + 1], position=s.motions[k, :3, 3], wxyz=q[k])
        put.props(
            self.links,
            batched_positions=middle,
            batched_wxyzs=q_links,
            batched_scales=np.stack([r, r, lengths], axis=-1),
        )
        scale = tuple(float(x) for x in np.maximum(radii * self.ellipsoid_scale, 1e-4))
        put.props(self.ellipsoid, wxyz=q[-1], scale=scale)
