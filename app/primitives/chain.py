"""ChainView: a product-of-exponentials chain with its joint screws, tool frame and manipulability."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import screwcore as sc
from screwcore import geometry
from screwcore.robots.configuration import link_frames_at, tool_jacobian

from . import style
from .frame import FrameView
from .screw_axis import ScrewAxesView

SINGULAR_TOL = 1e-6  # σ_min below this fraction of σ_max: the joint screws are dependent


@dataclass
class ChainState:
    """What screwcore computed for one θ (the readout shows these numbers)."""

    theta: np.ndarray
    frames: np.ndarray  # (n + 1, 4, 4) link frames, the last the end-effector
    T: np.ndarray  # fk_space
    J_s: np.ndarray  # (6, n)
    J_b: np.ndarray | None  # (6, n), computed when body=True
    axes: sc.ScrewAxis  # screw_axis of the columns of J_s
    body_axes: sc.ScrewAxis | None  # screw_axis of the columns of J_b (in end-effector coordinates)
    screws: sc.Manipulability  # of J_s: σ_min, condition (joint-screw dependence)
    tool: sc.Manipulability  # of jacobian_tool: the linear-velocity ellipsoid at the tool
    ellipsoid: tuple[np.ndarray, np.ndarray]  # geometry.ellipsoid_pose(tool.linear_axes)

    @property
    def sigma_min(self) -> float:
        return float(self.screws.singular_values[-1])

    @property
    def condition(self) -> float:
        return float(self.screws.condition)

    @property
    def singular(self) -> bool:
        sv = self.screws.singular_values
        return bool(sv[-1] <= SINGULAR_TOL * max(float(sv[0]), 1.0))


def chain_state(robot: sc.Robot, theta, body: bool = True) -> ChainState:
    """frames, fk_space, J_s, manipulability of J_s and of jacobian_tool; J_b and its axes when body=True."""
    theta = np.asarray(theta, dtype=float)
    frames = link_frames_at(robot, theta)
    T, J_s = robot.fk_jacobian(theta)
    J_b = sc.jacobian_body(robot.body_screws, theta) if body else None
    tool = sc.manipulability(tool_jacobian(J_s, T))  # = jacobian_tool(M, S, θ)
    return ChainState(
        theta=theta,
        frames=frames,
        T=T,
        J_s=J_s,
        J_b=J_b,
        axes=sc.screw_axis(J_s.T),
        body_axes=sc.screw_axis(J_b.T) if body else None,
        screws=sc.manipulability(J_s),
        tool=tool,
        ellipsoid=geometry.ellipsoid_pose(tool.linear_axes),
    )


def robot_size(robot: sc.Robot) -> float:
    """A length for glyph sizes: the largest distance of a home link frame from the origin (≥ 0.2 m)."""
    return max(float(np.linalg.norm(robot.link_frames[:, :3, 3], axis=-1).max(initial=0.0)), 0.2)


class ChainView:
    """Links as batched cylinders between consecutive joint points (origin, link frames, tool); revolute
    joints as discs and prismatic joints as boxes along their current axes; each joint's current screw
    S_i(θ) (column i of J_s) as a screw axis — or, in "body" mode, the columns of J_b drawn in the
    end-effector frame (the same lines); the end-effector frame; the tool's linear-velocity ellipsoid."""

    def __init__(self, scene, prefix: str, robot: sc.Robot, *, screws: str = "space", ellipsoid_scale: float = 0.3):
        self.scene = scene
        self.prefix = prefix
        self.robot = robot
        self.ellipsoid_scale = ellipsoid_scale
        n = robot.dof
        size = robot_size(robot)
        self.radius = 0.025 * size
        self.root = scene.add_frame(prefix, show_axes=False)
        cyl = style.unit_cylinder()
        box = style.unit_box()
        ident = np.tile([1.0, 0, 0, 0], (n + 1, 1))
        self.links = scene.add_batched_meshes_simple(
            f"{prefix}/links",
            cyl.vertices,
            cyl.faces,
            ident,
            np.zeros((n + 1, 3)),
            batched_scales=np.zeros((n + 1, 3)),
            batched_colors=np.array(style.LINK),
            lod="off",
        )
        self.revolute = [i for i, t in enumerate(robot.joint_types) if t != "prismatic"]
        self.prismatic = [i for i, t in enumerate(robot.joint_types) if t == "prismatic"]
        self.joints = {}
        for kind, idx, mesh, color, dims in (
            ("revolute", self.revolute, cyl, style.REVOLUTE, (1.8, 1.8, 4.0)),
            ("prismatic", self.prismatic, box, style.PRISMATIC, (3.0, 3.0, 6.0)),
        ):
            if idx:
                self.joints[kind] = scene.add_batched_meshes_simple(
                    f"{prefix}/{kind}",
                    mesh.vertices,
                    mesh.faces,
                    ident[: len(idx)],
                    np.zeros((len(idx), 3)),
                    batched_scales=np.tile(np.array(dims) * self.radius, (len(idx), 1)),
                    batched_colors=np.array(color),
                    lod="off",
                )
        self.base = scene.add_box(
            f"{prefix}/base",
            color=style.LINK,
            dimensions=(6 * self.radius, 6 * self.radius, 2 * self.radius),
            position=(0, 0, -self.radius),
        )
        axis_length = 0.6 * size
        names = list(robot.joint_names)
        self.space_screws = ScrewAxesView(
            scene,
            f"{prefix}/screws",
            n,
            names=names,
            length=axis_length,
            arrow_length=0.25 * size,
            thickness=0.3 * self.radius,
            show_magnitude=False,
        )
        self.ee = FrameView(scene, f"{prefix}/ee", "end-effector", axes_length=0.2 * size)
        self.body_screws = ScrewAxesView(
            scene,
            f"{prefix}/ee/body_screws",
            n,
            names=[f"{s} (body)" for s in names],
            length=axis_length,
            arrow_length=0.25 * size,
            thickness=0.3 * self.radius,
            show_magnitude=False,
            visible=False,
        )
        self.ellipsoid = scene.add_icosphere(
            f"{prefix}/ellipsoid", radius=1.0, color=style.ELLIPSOID, opacity=0.35, subdivisions=3, cast_shadow=False
        )
        self.mode = "space"
        self.state: ChainState | None = None
        self.put = style.Assigner()
        self.set_mode(screws)

    def set_mode(self, mode: str) -> None:
        """ "space": draw S_i(θ) = columns of J_s in the world; "body": columns of J_b in the tool frame."""
        if mode not in ("space", "body"):
            raise ValueError(f"mode must be 'space' or 'body', got {mode!r}")
        self.mode = mode
        self.space_screws.visible = mode == "space"
        self.body_screws.visible = mode == "body"
        if self.state is not None:
            if mode == "body" and self.state.J_b is None:
                self.state = chain_state(self.robot, self.state.theta)
            self._draw_screws(self.state)

    @property
    def ellipsoid_visible(self) -> bool:
        return self.ellipsoid.visible

    @ellipsoid_visible.setter
    def ellipsoid_visible(self, value: bool) -> None:
        self.ellipsoid.visible = bool(value)

    @property
    def screws_visible(self) -> bool:
        return self.space_screws.root.visible or self.body_screws.root.visible

    @screws_visible.setter
    def screws_visible(self, value: bool) -> None:
        self.space_screws.visible = bool(value) and self.mode == "space"
        self.body_screws.visible = bool(value) and self.mode == "body"

    def update(self, theta) -> ChainState:
        state = chain_state(self.robot, theta, body=self.mode == "body")
        self.draw(state)
        return state

    def draw(self, s: ChainState) -> None:
        points = np.concatenate([np.zeros((1, 3)), s.frames[:, :3, 3]], axis=0)
        T_links, lengths = geometry.segment_frame(points[:-1], points[1:])
        r = np.where(lengths > 1e-9, self.radius, 0.0)  # a zero-length link is not drawn
        T_joints = geometry.axis_frame(s.frames[:-1, :3, 3], s.axes.direction)
        R_ell, radii = s.ellipsoid
        # one quaternion conversion for every rotation drawn: links, joints, ellipsoid
        q = style.wxyz(np.concatenate([T_links[:, :3, :3], T_joints[:, :3, :3], R_ell[None]], axis=0))
        n1 = len(T_links)
        q_links, q_joints, q_ell = q[:n1], q[n1:-1], q[-1]
        put = self.put
        with style.atomic(self.scene):
            put(self.links, "batched_positions", T_links[:, :3, 3])
            put(self.links, "batched_wxyzs", q_links)
            put(self.links, "batched_scales", np.stack([r, r, lengths], axis=-1))
            for kind, idx in (("revolute", self.revolute), ("prismatic", self.prismatic)):
                if idx:
                    put(self.joints[kind], "batched_positions", T_joints[idx, :3, 3])
                    put(self.joints[kind], "batched_wxyzs", q_joints[idx])
        self.ee.update(s.T)
        put(self.ellipsoid, "position", s.T[:3, 3])
        put(self.ellipsoid, "wxyz", q_ell)
        put(self.ellipsoid, "scale", tuple(float(x) for x in np.maximum(radii * self.ellipsoid_scale, 1e-4)))
        self._draw_screws(s)
        self.state = s

    def _draw_screws(self, s: ChainState) -> None:
        joints = s.frames[:-1, :3, 3]
        if self.mode == "space":
            self.space_screws.update(s.axes, anchors=joints)
        else:
            # joint points in end-effector coordinates: the anchors of the body-frame screws
            local = geometry.to_frame(s.T, joints)
            self.body_screws.update(s.body_axes, anchors=local)
