"""The Robot model shared by every loader."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._checks import as_array
from ..kinematics import _joint_exps, _space_product, fk_jacobian_space, fk_space, jacobian_space
from ..se3 import _compose


class RobotFileError(ValueError):
    """A robot file that cannot be read; the message names the file and the element."""


@dataclass
class Robot:
    """A serial robot in product-of-exponentials form.

    screws (n, 6): space-frame joint screws S_i at home; home (4, 4): M;
    joint_types: "revolute" or "prismatic"; limits (n, 2): lower, upper (±inf when unlimited);
    link_frames (n + 1, 4, 4): home pose of the link frame after joint i (on joint i's axis),
    the last one the end-effector M. At θ, frame i is exp([S_1]θ_1)⋯exp([S_i]θ_i) link_frames[i].

    home is stored as given (only its shape and finiteness are checked), so that a file whose M is not
    in SE(3) still loads and screwcore.robots.lint can report it; fk refuses such an M.
    continuous[i]: joint i is revolute without limits by design (a URDF "continuous" joint).
    link_names (n + 1): names of the link frames (URDF link names, or generated).
    meshes: link-frame index -> list of (trimesh.Trimesh, T_frame_mesh); index -1 is the base (space frame),
    so a mesh's pose at θ is frames(θ)[i] @ T_frame_mesh (T_frame_mesh alone for -1).
    reference_fk: θ (..., n) -> (..., 4, 4) from the file's own kinematics (yourdfpy for URDF, the DH
    product for DH tables), or None; reference names it.
    """

    name: str
    screws: np.ndarray
    home: np.ndarray
    joint_names: list[str]
    joint_types: list[str]
    limits: np.ndarray
    link_frames: np.ndarray
    source: str = ""
    path: str = ""
    meshes: dict = field(default_factory=dict)  # link-frame index -> list of (trimesh, T_frame_mesh)
    warnings: list[str] = field(default_factory=list)
    reference_fk: object = None  # optional callable theta -> (4, 4) from the file's own kinematics
    reference: str = ""
    continuous: list = None
    link_names: list = None

    def __post_init__(self):
        self.screws = as_array(self.screws, "screws", (6,)).reshape(-1, 6)
        self.home = as_array(self.home, "home", (4, 4)).reshape(4, 4)
        n = self.screws.shape[0]
        self.joint_names = [str(x) for x in self.joint_names]
        self.joint_types = [str(x) for x in self.joint_types]
        self.continuous = [False] * n if self.continuous is None else [bool(c) for c in self.continuous]
        if self.link_names is None:
            self.link_names = [f"link{i + 1}" for i in range(n)] + ["end_effector"]
        if len(self.continuous) != n or len(self.link_names) != n + 1:
            raise ValueError(f"robot {self.name!r}: continuous needs {n} entries and link_names {n + 1}")
        self.limits = np.asarray(self.limits, dtype=np.float64).reshape(n, 2)
        self.link_frames = np.asarray(self.link_frames, dtype=np.float64).reshape(n + 1, 4, 4)
        if len(self.joint_names) != n or len(self.joint_types) != n:
            raise ValueError(
                f"robot {self.name!r}: {n} screws but {len(self.joint_names)} names and {len(self.joint_types)} types"
            )

    @property
    def dof(self) -> int:
        return self.screws.shape[0]

    @property
    def body_screws(self) -> np.ndarray:
        """B_i = Ad_{M⁻¹} S_i."""
        from ..screws import transform_twist
        from ..se3 import inv_se3

        return transform_twist(inv_se3(self.home), self.screws)

    def fk(self, theta) -> np.ndarray:
        """End-effector pose T(θ) = exp([S_1]θ_1)⋯exp([S_n]θ_n) M."""
        return fk_space(self.home, self.screws, theta)

    def jacobian(self, theta) -> np.ndarray:
        return jacobian_space(self.screws, theta)

    def fk_jacobian(self, theta):
        return fk_jacobian_space(self.home, self.screws, theta)

    def frames(self, theta) -> np.ndarray:
        """Poses (..., n + 1, 4, 4) of link_frames at θ."""
        theta = as_array(theta, "theta", (self.dof,))
        R, p = _joint_exps(self.screws, theta)
        out = []
        for i, (Ra, pa) in enumerate(_space_product(R, p, self.dof)):
            if i == 0:
                continue
            F = self.link_frames[i - 1]
            out.append(_compose(Ra @ F[:3, :3], np.einsum("...ij,j->...i", Ra, F[:3, 3]) + pa))
        out.append(fk_space(self.home, self.screws, theta))
        return np.stack(out, axis=-3) if self.dof else self.home[None].copy()

    def clip(self, theta) -> np.ndarray:
        return np.clip(theta, self.limits[:, 0], self.limits[:, 1])

    def scaled(self, factor: float) -> Robot:
        """The same robot with every length multiplied by `factor` (> 0), e.g. to draw a small arm larger:
        revolute screws (ω, k·v), M and the link frames at k times their positions, prismatic limits × k
        (prismatic screws (0, v̂) stay). Then fk(θ') has k times the translation of the original at θ, where
        θ' is θ with prismatic values × k. Meshes and reference_fk are not carried over."""
        k = float(factor) if isinstance(factor, int | float | np.floating) else math.nan
        if not (math.isfinite(k) and k > 0):
            raise ValueError(f"factor must be a positive finite number, got {factor!r}")
        prismatic = np.array([t == "prismatic" for t in self.joint_types], dtype=bool)
        screws = self.screws.copy()
        screws[~prismatic, 3:] *= k
        home, frames, limits = self.home.copy(), self.link_frames.copy(), self.limits.copy()
        home[:3, 3] *= k
        frames[:, :3, 3] *= k
        limits[prismatic] *= k
        return Robot(
            name=f"{self.name} (×{k:g})",
            screws=screws,
            home=home,
            joint_names=list(self.joint_names),
            joint_types=list(self.joint_types),
            limits=limits,
            link_frames=frames,
            source=self.source,
            path=self.path,
            warnings=list(self.warnings),
            continuous=list(self.continuous),
            link_names=list(self.link_names),
        )


def joint_screw(w, p, prismatic: bool) -> np.ndarray:
    """The space screw of a joint with unit axis w through p: (0, w) when prismatic, else (w, −w × p)."""
    return np.concatenate([np.zeros(3), w]) if prismatic else np.concatenate([w, -np.cross(w, p)])


def _chained_axis_points(screws: np.ndarray) -> np.ndarray:
    """A point on each joint axis at home: the one nearest the previous joint's point (origin first);
    prismatic joints (ω = 0) keep the previous point."""
    pts, prev = [], np.zeros(3)
    for S in screws:
        w, v = S[:3], S[3:]
        nw = np.linalg.norm(w)
        if nw < 1e-12:
            pts.append(prev.copy())
            continue
        q0 = np.cross(w, v) / nw**2
        d = w / nw
        q = q0 + d * np.dot(prev - q0, d)
        pts.append(q)
        prev = q
    return np.array(pts).reshape(-1, 3)


def frames_on_axes(screws: np.ndarray, home: np.ndarray) -> np.ndarray:
    """link_frames for a model given only by screws: identity rotation at _chained_axis_points, then M."""
    n = screws.shape[0]
    F = np.tile(np.eye(4), (n + 1, 1, 1))
    F[:n, :3, 3] = _chained_axis_points(screws)
    F[n] = home
    return F
