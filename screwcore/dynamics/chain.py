"""A serial chain with inertia, in Modern Robotics form (Slist, Mlist, Glist)."""

from __future__ import annotations

import numpy as np

from .._checks import as_array, as_transform
from ..kinematics import _joint_exps, _space_product
from ..se3 import _adjoint, _compose
from ..so3 import _skew, _unskew
from ._kernel import Model


def _inv(T: np.ndarray) -> np.ndarray:
    Rt = T[:3, :3].T
    return _compose(Rt, -Rt @ T[:3, 3])


def _transform_coefficients(A: np.ndarray, M_back: np.ndarray) -> tuple[float, np.ndarray]:
    """w = |ω| and C (12, 4) with [R | p] of exp(-[A]θ) M_back = C0 + C1 θ + C2 sin(wθ) + C3 cos(wθ).

    For A = (ω, v), w > 0, K = [ω/w], u = v/w: exp(-[A]θ) has
    R = (I + K²) - sin(wθ) K - cos(wθ) K²  and  p = K u - wθ (I + K²) u + sin(wθ) K² u - cos(wθ) K u;
    for w = 0 (a translation): R = I, p = -v θ.
    """
    w_vec, v = A[:3], A[3:]
    w = float(np.linalg.norm(w_vec))
    I3 = np.eye(3)
    if w == 0.0:
        Rk = [I3, 0 * I3, 0 * I3, 0 * I3]
        pk = [np.zeros(3), -v, np.zeros(3), np.zeros(3)]
    else:
        K = _skew(w_vec / w)
        K2 = K @ K
        u = v / w
        Rk = [I3 + K2, 0 * I3, -K, -K2]
        pk = [K @ u, -w * (u + K2 @ u), K2 @ u, -(K @ u)]
    Rm, pm = M_back[:3, :3], M_back[:3, 3]
    C = np.zeros((12, 4))
    for j in range(4):
        C[:9, j] = (Rk[j] @ Rm).reshape(9)
        C[9:, j] = Rk[j] @ pm + pk[j]
    return w, C


class Chain:
    """A serial chain of n rigid links, in Modern Robotics' conventions.

    screws (n, 6): joint screws S_i in the space frame at home (Slist as rows);
    link_frames (n + 1, 4, 4): M_{i-1,i}, frame {i} (link i's centre-of-mass frame) relative to
    {i-1} at home, the last one the end-effector frame relative to {n} (Mlist);
    link_inertias (n, 6, 6): G_i, the spatial inertia of link i in frame {i} (Glist;
    [[I_c, 0], [0, m·1]] in a centre-of-mass frame, any symmetric positive-semidefinite G_i works).

    The home pose M is the product of link_frames; frame {i} at θ is
    exp([S_1]θ_1)⋯exp([S_i]θ_i) M_{0,i} with M_{0,i} = M_{0,1}⋯M_{i-1,i}.

    Attributes: screws, link_frames, link_inertias (read-only copies of the input), home (M),
    com_frames (n, 4, 4): M_{0,i}; link_screws (n, 6): A_i = Ad_{M_{0,i}⁻¹} S_i, joint i's screw
    in frame {i}; masses (n,); centers_of_mass (n, 3) in each frame {i}.
    """

    def __init__(self, screws, link_frames, link_inertias):
        S = as_array(screws, "screws", (6,))
        if S.ndim != 2 or S.shape[0] == 0:
            raise ValueError(f"screws must have shape (n, 6) with n ≥ 1, got {S.shape}")
        n = S.shape[0]
        Ml = as_transform(link_frames, "link_frames")
        if Ml.shape != (n + 1, 4, 4):
            raise ValueError(f"link_frames must have shape (n + 1, 4, 4) = {(n + 1, 4, 4)}, got {Ml.shape}")
        G = as_array(link_inertias, "link_inertias", (6, 6))
        if G.shape != (n, 6, 6):
            raise ValueError(f"link_inertias must have shape (n, 6, 6) = {(n, 6, 6)}, got {G.shape}")
        scale = np.abs(G).max(axis=(1, 2))
        for i in range(n):
            if np.abs(G[i] - G[i].T).max() > 1e-9 * max(scale[i], 1e-300):
                raise ValueError(f"link_inertias[{i}] is not symmetric")
            if scale[i] == 0 or np.linalg.eigvalsh(G[i]).min() < -1e-9 * scale[i]:
                raise ValueError(f"link_inertias[{i}] is not positive semidefinite (or is zero)")
        if np.any(np.linalg.norm(S, axis=1) == 0):
            raise ValueError("screws contains a zero screw")
        self.screws, self.link_frames, self.link_inertias = S.copy(), Ml.copy(), G.copy()
        for a in (self.screws, self.link_frames, self.link_inertias):
            a.flags.writeable = False

        com = [Ml[0]]
        for i in range(1, n + 1):
            com.append(com[-1] @ Ml[i])
        self.home = com[-1]
        self.com_frames = np.stack(com[:n])  # M_{0,i}, i = 1..n
        # A_i = Ad_{M_{0,i}⁻¹} S_i: joint i's screw in frame {i}.
        self.link_screws = np.stack(
            [_adjoint(inv[:3, :3], inv[:3, 3]) @ S[i] for i, inv in enumerate(_inv(T) for T in com[:n])]
        )
        w, C = zip(*[_transform_coefficients(self.link_screws[i], _inv(Ml[i])) for i in range(n)])
        self._model = Model(self.link_screws, np.array(w), np.array(C), G, _inv(Ml[n]))

    @property
    def dof(self) -> int:
        return self.screws.shape[0]

    @property
    def masses(self) -> np.ndarray:
        """m_i = trace of the lower-right block of G_i / 3."""
        return np.trace(self.link_inertias[:, 3:, 3:], axis1=1, axis2=2) / 3.0

    @property
    def centers_of_mass(self) -> np.ndarray:
        """c_i (n, 3): each link's centre of mass in its own frame {i}, from G_i's block m[c]."""
        C = self.link_inertias[:, :3, 3:] / self.masses[:, None, None]
        return _unskew(C)

    def frames(self, theta) -> np.ndarray:
        """Poses (..., n + 1, 4, 4) of the link frames {1}..{n} and the end-effector frame at θ."""
        theta = as_array(theta, "theta", (self.dof,))
        R, p = _joint_exps(self.screws, theta)
        out = []
        for i, (Ra, pa) in enumerate(_space_product(R, p, self.dof)):
            if i > 0:
                Mi = self.com_frames[i - 1]
                out.append(_compose(Ra @ Mi[:3, :3], Ra @ Mi[:3, 3] + pa))
        out.append(_compose(Ra @ self.home[:3, :3], Ra @ self.home[:3, 3] + pa))
        return np.stack(out, axis=-3)

    def __repr__(self) -> str:
        return f"Chain(dof={self.dof}, masses={np.round(self.masses, 4).tolist()})"
