"""ChainView: a product-of-exponentials chain with its joint screws, tool frame and manipulability."""

from __future__ import annotations

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots.configuration import Configuration, configuration

from .. import viser_adapter
from . import palette, quaternions, shapes
from .frame import FrameView
from .layout import ALONG_AXIS, place_apart
from .screw_axis import ScrewAxisView

LABEL_MODES = ("none", "names", "full")
LABEL_GAP = 0.12  # labels closer than this fraction of robot_size are placed apart or hidden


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
    columns of J_b (the joint screws in end-effector coordinates).

    Labels (label_mode): "none"; "names", each joint's short text (its name) and the selected joint's full
    text with its pitch; "full" (the default), every joint's full text. set_label_texts gives both texts.
    On each draw the shown labels are placed along their axes so that no two are closer than LABEL_GAP · robot_size, in
    order of priority (the selected joint first), and a label with no free place is hidden. Each joint's
    axis carries a transparent cylinder that, like its disc or box, can be clicked (on_pick)."""

    def __init__(
        self,
        scene,
        prefix: str,
        robot: sc.Robot,
        *,
        screws: str = "space",
        ellipsoid_scale: float = 0.3,
        labels: str = "full",
    ):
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
            view.pitch_in_label = False  # names by default (see set_label_mode)
            view.update(axis, anchor=anchors[k])
            self.screw_views.append(view)
        self.picks = [self._pick(k) for k in range(n)]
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
        self.label_mode = "names"
        self.selected: int | None = None
        self.short_texts = list(self.names)
        self.full_texts = list(self.names)
        self.label_gap = LABEL_GAP * size
        self.set_mode(screws)
        self.set_label_mode(labels)

    def _segment(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """The drawn part of joint k's axis in its body's coordinates: the line, or the free arrow (pitch ∞)."""
        view = self.screw_views[k]
        a, b = np.asarray(view.lines.points, dtype=float)[0]
        if np.linalg.norm(b - a) < 1e-9:
            a, b = np.asarray(view.arrows.points, dtype=float)[0]
        return a, b

    def _pick(self, k: int):
        a, b = self._segment(k)
        middle, q, length = geometry.segment_poses(a, b)
        return self.scene.add_cylinder(
            f"{self.bodies[k + 1].name}/pick",
            radius=0.8 * self.radius,
            height=float(max(length, 1e-6)),
            color=palette.LINK,
            opacity=0.0,
            position=middle,
            wxyz=q,
            cast_shadow=False,
            receive_shadow=False,
        )

    def on_pick(self, fn) -> None:
        """fn(k, event) when joint k's axis or its disc (box) is clicked in a tab."""
        for k in range(len(self.picks)):
            for handle in (self.picks[k], self.joint_meshes[k]):
                handle.on_click(lambda event, k=k: fn(k, event))

    def set_label_mode(self, mode: str) -> None:
        """ "none", "names" (the selected joint in full) or "full"."""
        if mode not in LABEL_MODES:
            raise ValueError(f"label mode must be one of {', '.join(LABEL_MODES)}, got {mode!r}")
        self.label_mode = mode
        self._relabel()

    def select(self, k: int | None) -> None:
        """The joint whose label is shown in full in "names" mode (None: none)."""
        if k is not None and not 0 <= k < len(self.screw_views):
            raise ValueError(f"joint index {k} out of range 0..{len(self.screw_views) - 1}")
        self.selected = k
        self._relabel()

    def set_label_texts(self, short: list[str], full: list[str]) -> None:
        """Each joint's short label (its name, perhaps marked) and full one (the text before 'h = …')."""
        self.short_texts, self.full_texts = list(short), list(full)
        self._relabel()

    def _relabel(self) -> None:
        for k, view in enumerate(self.screw_views):
            full = self.label_mode == "full" or k == self.selected
            text = self.full_texts[k] if full else self.short_texts[k]
            if view.names[0] != text or view.pitch_in_label != full:
                view.names[0], view.pitch_in_label = text, full
                view.relabel()

    def label_order(self) -> list[int]:
        n = len(self.screw_views)
        first = [] if self.selected is None else [self.selected]
        return first + [k for k in range(n) if k != self.selected]

    def layout_labels(self, s, taken=()) -> None:
        """Place the shown labels apart along their axes (or hide them) for the chain at s (see the class),
        and away from other labels at the world points `taken`."""
        n = len(self.screw_views)
        if n == 0:
            return
        if self.label_mode == "none" or not self.screws_visible:
            for view in self.screw_views:
                self.put(view.labels[0], "visible", False)
            return
        t = np.asarray(ALONG_AXIS)
        local = []
        for k in range(n):
            a, b = self._segment(k)
            local.append((a + b) / 2 + t[:, None] * (b - a) / 2)
        local = np.asarray(local)  # (n, m, 3) in each body's coordinates
        P = np.eye(4)
        world = np.empty_like(local)
        for k in range(n):  # body k + 1 is posed by E_1⋯E_{k+1}, as the browser composes the nodes
            P = P @ s.motions[k]
            world[k] = local[k] @ P[:3, :3].T + P[:3, 3]
        chosen = place_apart(world, self.label_order(), self.label_gap, taken)
        for k, view in enumerate(self.screw_views):
            label = view.labels[0]
            self.put(label, "visible", chosen[k] >= 0)
            if chosen[k] >= 0:
                self.put(label, "position", local[k, chosen[k]])

    def set_mode(self, mode: str) -> None:
        """ "space": label the joint screws as S_i(θ) = columns of J_s; "body": as columns of J_b."""
        if mode not in ("space", "body"):
            raise ValueError(f"mode must be 'space' or 'body', got {mode!r}")
        self.mode = mode
        suffix = " (body)" if mode == "body" else ""
        self.set_labels([f"{name}{suffix}" for name in self.names])

    def set_labels(self, names: list[str]) -> None:
        """The same text as each joint screw's short and full label (the full one followed by 'h = …')."""
        self.set_label_texts(names, names)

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

    def draw(self, s: Configuration, taken=()) -> None:
        """Pose the chain for s; `taken`: world points of other labels its labels keep away from."""
        self.layout_labels(s, taken)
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
