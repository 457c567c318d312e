"""The Robot model shared by every loader and by dynamics: kinematics always, inertias when known."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _core, _poe, tolerances
from .._checks import as_array, as_transform
from ..kinematics import fk_jacobian_space, fk_space, jacobian_space


class RobotFileError(ValueError):
    """A robot file that cannot be read; the message names the file and the element."""


@dataclass
class Robot:
    """A serial robot in product-of-exponentials form, in Modern Robotics' conventions.

    screws (n, 6): space-frame joint screws S_i at home; home (4, 4): M;
    joint_types: "revolute" or "prismatic"; limits (n, 2): lower, upper (±inf when unlimited);
    joint_frames (n + 1, 4, 4): home pose of the joint frame fixed to link i, on joint i's axis (what the
    views draw the joint at), the last one the end-effector M. At θ, joint frame i is
    exp([S_1]θ_1)⋯exp([S_i]θ_i) joint_frames[i] (joint_frames_at(θ)).

    Inertias (optional; every dynamics function needs them): link_inertias (n, 6, 6): G_i, the spatial
    inertia of link i in its centre-of-mass frame {i} (MR's Glist; [[I_c, 0], [0, m·1]] there, any
    symmetric positive-semidefinite G_i works); com_frames (n + 1, 4, 4): home pose of frame {i}, the last
    one M again (so that MR's Mlist is mlist = the relative poses M_{i-1,i}); com_frames_at(θ) at θ.
    Robot.from_mr(Slist, Mlist, Glist) builds one from Modern Robotics' lists.

    home is stored as given (only its shape and finiteness are checked), so that a file whose M is not
    in SE(3) still loads and screwcore.robots.lint can report it; fk refuses such an M.
    continuous[i]: joint i is revolute without limits by design (a URDF "continuous" joint).
    link_names (n + 1): names of the links the joint frames are fixed to (URDF link names, or generated).
    meshes: joint-frame index -> list of (trimesh.Trimesh, T_frame_mesh); index -1 is the base (space frame),
    so a mesh's pose at θ is joint_frames_at(θ)[i] @ T_frame_mesh (T_frame_mesh alone for -1).
    reference_fk: θ (..., n) -> (..., 4, 4) from the file's own kinematics (yourdfpy for URDF, the DH
    product for DH tables, MuJoCo for MJCF), or None; reference names it.
    tree: the parsed file when it is a tree of links (URDF, xacro, MJCF), or None: `tree.link_names`, and
    `tree.robot(base, tip)` takes another chain of it without reading the file or its meshes again (see
    rechain); base_link: the link the chain starts from (the tip is link_names[-1]).
    home_theta: the configuration the file names as its home pose (an MJCF keyframe "home"), or None.
    """

    name: str
    screws: np.ndarray
    home: np.ndarray
    joint_names: list[str]
    joint_types: list[str]
    limits: np.ndarray
    joint_frames: np.ndarray
    source: str = ""
    path: str = ""
    meshes: dict = field(default_factory=dict)  # joint-frame index -> list of (trimesh, T_frame_mesh)
    warnings: list[str] = field(default_factory=list)
    reference_fk: object = None  # optional callable theta -> (4, 4) from the file's own kinematics
    reference: str = ""
    continuous: list = None
    link_names: list = None
    link_inertias: np.ndarray | None = None
    com_frames: np.ndarray | None = None
    _dynamics: object = field(default=None, init=False, repr=False, compare=False)  # screwcore.dynamics' cache
    tree: object = None
    base_link: str = ""
    home_theta: np.ndarray | None = None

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
        self.joint_frames = np.asarray(self.joint_frames, dtype=np.float64).reshape(n + 1, 4, 4)
        if self.home_theta is not None:
            self.home_theta = np.asarray(self.home_theta, dtype=np.float64).reshape(n)
        if len(self.joint_names) != n or len(self.joint_types) != n:
            raise ValueError(
                f"robot {self.name!r}: {n} screws but {len(self.joint_names)} names and {len(self.joint_types)} types"
            )
        if (self.link_inertias is None) != (self.com_frames is None):
            raise ValueError(f"robot {self.name!r}: give link_inertias and com_frames together")
        if self.link_inertias is not None:
            self.link_inertias, self.com_frames = _checked_inertias(self.screws, self.link_inertias, self.com_frames)
            self.screws = self.screws.copy()  # read-only like the inertias: dynamics keeps constants built from them
            self.screws.flags.writeable = False

    @classmethod
    def from_mr(cls, screws, mlist, glist, name: str = "chain", joint_names=None, limits=None, **fields) -> Robot:
        """A Robot from Modern Robotics' lists: screws (n, 6) the Slist as rows (S_i in the space frame at
        home); mlist (n + 1, 4, 4) the Mlist, M_{i-1,i}: frame {i} (link i's centre-of-mass frame) relative to
        {i-1} at home, the last one the end-effector frame relative to {n}; glist (n, 6, 6) the Glist, G_i
        in frame {i}. The rest as robot_from_screws(screws, M) with M the product of mlist: joints with ω = 0
        prismatic, the others revolute, joint frames on the axes, names joint1..n, no limits."""
        S = as_array(screws, "screws", (6,))
        if S.ndim != 2 or S.shape[0] == 0:
            raise ValueError(f"screws must have shape (n, 6) with n ≥ 1, got {S.shape}")
        n = S.shape[0]
        Ml = as_transform(mlist, "mlist")
        if Ml.shape != (n + 1, 4, 4):
            raise ValueError(f"mlist must have shape (n + 1, 4, 4) = {(n + 1, 4, 4)}, got {Ml.shape}")
        com = [Ml[0]]
        for Mi in Ml[1:]:
            com.append(com[-1] @ Mi)
        inertias = dict(link_inertias=glist, com_frames=np.stack(com))
        return robot_from_screws(S, com[-1], name=name, joint_names=joint_names, limits=limits, **inertias, **fields)

    @property
    def dof(self) -> int:
        return self.screws.shape[0]

    @property
    def body_screws(self) -> np.ndarray:
        """B_i = Ad_{M⁻¹} S_i."""
        Rt, p = _core.inverse_rp(self.home[:3, :3], self.home[:3, 3])
        return _core.apply_adjoint(Rt, p, self.screws)

    def fk(self, theta) -> np.ndarray:
        """End-effector pose T(θ) = exp([S_1]θ_1)⋯exp([S_n]θ_n) M."""
        return fk_space(self.home, self.screws, theta)

    def jacobian(self, theta) -> np.ndarray:
        return jacobian_space(self.screws, theta)

    def fk_jacobian(self, theta):
        return fk_jacobian_space(self.home, self.screws, theta)

    def joint_frames_at(self, theta) -> np.ndarray:
        """Poses (..., n + 1, 4, 4) of the joint frames at θ: exp([S_1]θ_1)⋯exp([S_i]θ_i) joint_frames[i], the
        last one fk(θ)."""
        return self._frames_at(theta, self.joint_frames)

    def com_frames_at(self, theta) -> np.ndarray:
        """Poses (..., n + 1, 4, 4) of the centre-of-mass frames {1}..{n} at θ, the last one fk(θ)."""
        return self._frames_at(theta, self.require_inertias().com_frames)

    def _frames_at(self, theta, F) -> np.ndarray:
        theta = as_array(theta, "theta", (self.dof,))
        return _poe.frame_poses(_poe.screws(self.screws, "screws"), theta, F)

    # -- inertias -----------------------------------------------------------------------------------------
    @property
    def has_inertias(self) -> bool:
        return self.link_inertias is not None

    def require_inertias(self) -> Robot:
        """self, or ValueError if the robot has no inertias."""
        if self.link_inertias is None:
            raise ValueError(f"robot {self.name!r} has no inertias (link_inertias, com_frames): dynamics needs them")
        return self

    @property
    def mlist(self) -> np.ndarray:
        """MR's Mlist (n + 1, 4, 4): M_{i-1,i} = com_frames[i-1]⁻¹ com_frames[i] (com_frames[-1] = I)."""
        F = self.require_inertias().com_frames
        prev = np.concatenate([np.eye(4)[None], F[:-1]])
        Rt, p = _core.inverse_rp(prev[:, :3, :3], prev[:, :3, 3])
        return _core.compose(Rt, p) @ F

    @property
    def masses(self) -> np.ndarray:
        """m_i = trace of the lower-right block of G_i / 3."""
        return np.trace(self.require_inertias().link_inertias[:, 3:, 3:], axis1=1, axis2=2) / 3.0

    @property
    def centers_of_mass(self) -> np.ndarray:
        """c_i (n, 3): each link's centre of mass in its own frame {i}, from G_i's block m[c]."""
        return _core.unskew(self.link_inertias[:, :3, 3:] / self.masses[:, None, None])

    # -- other robots -------------------------------------------------------------------------------------
    @property
    def tip_link(self) -> str:
        return self.link_names[-1]

    def rechain(self, base_link: str | None = None, tip_link: str | None = None) -> Robot:
        """The chain base_link → tip_link of the same file (None: this robot's base, or the file's default tip),
        its meshes reused; RobotFileError when the robot does not come from a tree of links, or naming the link."""
        if self.tree is None:
            raise RobotFileError(f"{self.name}: not read from a tree of links (URDF, xacro, MJCF): no other chain")
        base = self.base_link if base_link is None else base_link
        return self.tree.robot(base, tip_link)

    def clip(self, theta) -> np.ndarray:
        return np.clip(theta, self.limits[:, 0], self.limits[:, 1])

    def scaled(self, factor: float) -> Robot:
        """The same robot with every length multiplied by `factor` (> 0), e.g. to draw a small arm larger:
        revolute screws (ω, k·v), M and the joint frames at k times their positions, prismatic limits × k
        (prismatic screws (0, v̂) stay). Then fk(θ') has k times the translation of the original at θ, where
        θ' is θ with prismatic values × k. Meshes, inertias and reference_fk are not carried over."""
        k = float(factor) if isinstance(factor, int | float | np.floating) else math.nan
        if not (math.isfinite(k) and k > 0):
            raise ValueError(f"factor must be a positive finite number, got {factor!r}")
        prismatic = np.array([t == "prismatic" for t in self.joint_types], dtype=bool)
        screws = self.screws.copy()
        screws[~prismatic, 3:] *= k
        home, frames, limits = self.home.copy(), self.joint_frames.copy(), self.limits.copy()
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
            joint_frames=frames,
            source=self.source,
            path=self.path,
            warnings=list(self.warnings),
            continuous=list(self.continuous),
            link_names=list(self.link_names),
        )

    def __repr__(self) -> str:
        masses = f", masses={np.round(self.masses, 4).tolist()}" if self.has_inertias else ""
        return f"Robot({self.name!r}, dof={self.dof}{masses})"


def _checked_inertias(S: np.ndarray, link_inertias, com_frames) -> tuple[np.ndarray, np.ndarray]:
    """link_inertias (n, 6, 6) symmetric positive semidefinite and non-zero, com_frames (n + 1, 4, 4) in
    SE(3), no zero screw; returned as read-only copies."""
    n = S.shape[0]
    G = as_array(link_inertias, "link_inertias", (6, 6))
    if G.shape != (n, 6, 6):
        raise ValueError(f"link_inertias must have shape (n, 6, 6) = {(n, 6, 6)}, got {G.shape}")
    F = as_transform(com_frames, "com_frames")
    if F.shape != (n + 1, 4, 4):
        raise ValueError(f"com_frames must have shape (n + 1, 4, 4) = {(n + 1, 4, 4)}, got {F.shape}")
    scale = np.abs(G).max(axis=(1, 2))
    tol = tolerances.INERTIA
    for i in range(n):
        if np.abs(G[i] - G[i].T).max() > tol * max(scale[i], 1e-300):
            raise ValueError(f"link_inertias[{i}] is not symmetric")
        if scale[i] == 0 or np.linalg.eigvalsh(G[i]).min() < -tol * scale[i]:
            raise ValueError(f"link_inertias[{i}] is not positive semidefinite (or is zero)")
    if np.any(np.linalg.norm(S, axis=1) == 0):
        raise ValueError("screws contains a zero screw")
    G, F = G.copy(), F.copy()
    G.flags.writeable = F.flags.writeable = False
    return G, F


def robot_from_screws(
    S, M, *, name="robot", joint_names=None, joint_types=None, limits=None, continuous=None, **fields
) -> Robot:
    """A Robot from space screws S (n, 6) and the home pose M (4, 4), as code holds them (Modern Robotics'
    Slist is S.T). Defaults: joints named joint1…joint n, prismatic where ω_i = 0 (as screw_axis decides it)
    and revolute otherwise, unlimited; joint frames on the joint axes (frames_on_axes). `fields`: other
    Robot fields (e.g. link_inertias and com_frames)."""
    S = np.asarray(S, dtype=np.float64).reshape(-1, 6)
    M = np.asarray(M, dtype=np.float64)
    n = S.shape[0]
    if joint_types is None:
        w, whole = np.linalg.norm(S[:, :3], axis=1), np.linalg.norm(S, axis=1)
        joint_types = ["prismatic" if a <= tolerances.ZERO_ROTATION * b else "revolute" for a, b in zip(w, whole)]
    return Robot(
        name=str(name),
        screws=S,
        home=M,
        joint_names=[f"joint{i + 1}" for i in range(n)] if joint_names is None else list(joint_names),
        joint_types=list(joint_types),
        limits=np.tile([-np.inf, np.inf], (n, 1)) if limits is None else limits,
        joint_frames=frames_on_axes(S, M),
        continuous=continuous,
        **fields,
    )


def joint_screw(w, p, prismatic: bool) -> np.ndarray:
    """The space screw of a joint with unit axis w through p: (0, w) when prismatic, else (w, −w × p)."""
    return np.concatenate([np.zeros(3), w]) if prismatic else np.concatenate([w, -_core.cross(w, p)])


def _chained_axis_points(screws: np.ndarray) -> np.ndarray:
    """A point on each joint axis at home: the one nearest the previous joint's point (origin first);
    prismatic joints (ω = 0) keep the previous point."""
    pts, prev = [], np.zeros(3)
    for S in screws:
        w, v = S[:3], S[3:]
        nw = np.linalg.norm(w)
        if nw <= tolerances.ZERO_ROTATION * np.linalg.norm(S):
            pts.append(prev.copy())
            continue
        q0 = _core.axis_point(w, v)
        d = w / nw
        q = q0 + d * np.dot(prev - q0, d)
        pts.append(q)
        prev = q
    return np.array(pts).reshape(-1, 3)


def frames_on_axes(screws: np.ndarray, home: np.ndarray) -> np.ndarray:
    """joint_frames for a model given only by screws: identity rotation at _chained_axis_points, then M."""
    n = screws.shape[0]
    F = np.tile(np.eye(4), (n + 1, 1, 1))
    F[:n, :3, 3] = _chained_axis_points(screws)
    F[n] = home
    return F
