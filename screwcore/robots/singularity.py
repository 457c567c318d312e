"""Singular configurations: which joint screws are dependent and why, in words with the numbers.

The rule is the one every readout uses (tolerances.SINGULAR): J (6, n) is singular when the rank of its
columns scaled to unit length is below min(6, n). The dependent groups are the minimal dependent sets of
columns, smallest first. dependent_groups tries the sets one at a time; dependent_groups_batched zero-pads
every candidate set to the same width and takes all their singular values from one batched SVD; the sets
are then taken by size, skipping those that contain a group already found, as in the one-at-a-time search.
Columns whose removal lowers the rank of J (coloops) are in no dependent set, so the sets are drawn from the
other columns only.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from .. import _core, tolerances

RANK_TOL = tolerances.SINGULAR


def fmt(x) -> str:
    """A vector or matrix as text: 4 digits, small entries as 0."""
    return np.array2string(np.asarray(x, dtype=float), precision=4, suppress_small=True, separator=", ")


@dataclass(frozen=True)
class SingularityReport:
    """rank of J(θ) (of full_rank = min(6, n)); groups: minimal sets of dependent joints (0-based);
    dependent: their union, sorted; message: a sentence saying which joints and why."""

    singular: bool
    rank: int
    full_rank: int
    sigma_min: float
    groups: list
    dependent: list
    message: str


def dependent_groups(J: np.ndarray, tol: float = RANK_TOL, max_joints: int = 12) -> list[list[int]]:
    """Minimal linearly dependent sets of columns of J (6, n) (columns scaled to unit length first).
    For n > max_joints, the support of the null space (or of the rank-deficient part) as one group."""
    Jn, short = _core.unit_columns(J, tol)
    zero = np.flatnonzero(short).tolist()
    n = J.shape[1]
    if n > max_joints:
        _, s, vt = np.linalg.svd(Jn)
        null = vt[int((s > tol).sum()) :]
        support = np.abs(null).max(axis=0) > tolerances.NULL_SUPPORT
        return [sorted(set(np.nonzero(support)[0].tolist()))] if len(null) else []
    groups = [[i] for i in zero]
    rank_all = int(_core.column_rank(J, tol))
    for k in range(2, min(n, rank_all + 1) + 1):
        for c in combinations([i for i in range(n) if i not in zero], k):
            if any(set(g) <= set(c) for g in groups):
                continue
            if int(_core.column_rank(Jn[:, c], tol)) < k:
                groups.append(list(c))
    return groups


def _label(robot, idx) -> str:
    nums = [str(i + 1) for i in idx]
    names = [robot.joint_names[i] for i in idx]
    joined = nums[0] if len(nums) == 1 else ", ".join(nums[:-1]) + " and " + nums[-1]
    return f"joint{'s' if len(idx) > 1 else ''} {joined} ({', '.join(names)})"


def _lines(cols: np.ndarray):
    """directions (k, 3) and points (k, 3) of zero-pitch twists (ω ≠ 0)."""
    w, v = cols[:3].T, cols[3:].T
    return w / np.linalg.norm(w, axis=1, keepdims=True), _core.axis_point(w, v)


def _common_point(d, q, tol):
    """A point on every line, or None: least squares over Σ (I − d dᵀ)(x − q) = 0."""
    P = np.eye(3)[None] - d[:, :, None] * d[:, None, :]
    A, b = P.sum(0), np.einsum("kij,kj->i", P, q)
    x = np.linalg.lstsq(A, b, rcond=None)[0]
    res = np.linalg.norm(np.einsum("kij,kj->ki", P, x[None] - q), axis=1).max()
    return x if res < tol and np.linalg.matrix_rank(A, tol) == 3 else None


def _common_plane(d, q, tol) -> bool:
    """True if every line lies in one plane."""
    pts = np.concatenate([q, q + d])
    centred = pts - pts.mean(0)
    s = np.linalg.svd(centred, compute_uv=False)
    return bool(s[-1] < tol * max(1.0, s[0]))


def explain_group(robot, J: np.ndarray, group: list[int], tol: float = tolerances.LINT) -> str:
    """Why the screws J[:, group] (a minimal dependent set) are dependent, in words."""
    cols = J[:, group]
    who = _label(robot, group)
    k = len(group)
    if k == 1:
        return f"{who} contributes a zero twist"
    w = cols[:3]
    rot = np.linalg.norm(w, axis=0) > tol
    if not rot.any():
        shape = "parallel" if k == 2 else "coplanar" if k == 3 else "dependent"
        return f"{who} translate along {shape} directions"
    if rot.all():
        pitches = np.einsum("ik,ik->k", w, cols[3:]) / np.einsum("ik,ik->k", w, w)
        if np.abs(pitches).max() < tol:
            d, q = _lines(cols)
            parallel = np.abs(_core.cross(d[0], d)).max() < tol
            plane = _common_plane(d, q, tol)
            point = None if parallel else _common_point(d, q, tol)
            if k == 2:
                return f"{who} have the same axis (collinear)"
            if parallel and (k == 4 or plane):
                where = " and lie in one plane" if k == 3 else ""
                return f"{who} have parallel axes{where}; they give only {k - 1} independent twists"
            if point is not None:
                where = " and lie in one plane" if k == 3 else ""
                return f"{who} have axes meeting at one point {fmt(point)}{where}"
            if plane:
                return f"{who} have axes lying in one plane"
    coeff = np.linalg.svd(cols / np.linalg.norm(cols, axis=0))[2][-1]
    combo = " + ".join(f"{c:.3g}·Ŝ{i + 1}" for c, i in zip(coeff, group))
    return f"{who} have linearly dependent screws ({combo} = 0, Ŝ = S/|S|)"


def _explanations(robot, J, groups) -> list[str]:
    """explain_group for each group, with dependent pairs (collinear axes) merged into one sentence per axis."""
    pairs = [g for g in groups if len(g) == 2]
    merged: list[set] = []
    for g in pairs:
        hit = [m for m in merged if m & set(g)]
        for m in hit:
            merged.remove(m)
        merged.append(set(g).union(*hit))
    out = []
    for m in merged:
        idx = sorted(m)
        text = explain_group(robot, J, idx[:2])
        out.append(text.replace(_label(robot, idx[:2]), _label(robot, idx)) if len(idx) > 2 else text)
    return out + [explain_group(robot, J, g) for g in groups if len(g) != 2]


def singularity_report(robot, theta, tol: float = RANK_TOL) -> SingularityReport:
    """Which joint screws are dependent at θ and why: rank of J_s(θ), minimal dependent groups, a sentence."""
    theta = np.asarray(theta, dtype=np.float64).reshape(robot.dof)
    return singularity_report_from_jacobian(robot, robot.jacobian(theta), tol)


def dependent_groups_batched(
    J: np.ndarray, tol: float = RANK_TOL, max_joints: int = 12, rank: int | None = None
) -> list[list[int]]:
    """dependent_groups(J, tol, max_joints), with one batched SVD for all candidate sets. `rank`: the
    rank of J with its columns scaled to unit length, when the caller has it."""
    J = np.asarray(J, dtype=np.float64)
    if J.ndim != 2 or J.shape[0] != 6:
        raise ValueError(f"J must have shape (6, n), got {J.shape}")
    n = J.shape[1]
    if n > max_joints:
        return dependent_groups(J, tol, max_joints)
    Jn, short = _core.unit_columns(J, tol)
    zero = np.flatnonzero(short).tolist()
    groups = [[i] for i in zero]
    rank_all = int(_core.column_rank(J, tol)) if rank is None else rank
    live = [i for i in range(n) if i not in zero]
    if len(live) > 2 and rank_all < len(live):
        # a column whose removal lowers the rank (a coloop) is in no dependent set: search the others
        others = np.array([[j for j in live if j != i] for i in live])
        drop = (np.linalg.svd(Jn[:, others].transpose(1, 0, 2), compute_uv=False) > tol).sum(axis=-1)
        live = [i for i, r in zip(live, drop.tolist()) if r == rank_all]
    sizes = range(2, min(len(live), rank_all + 1) + 1)
    subsets = [c for k in sizes for c in combinations(live, k)]
    if not subsets:
        return groups
    # every candidate set as 6 × k_max columns, zero-padded (a zero column adds a zero singular value,
    # which never counts towards the rank): the ranks of all of them from one batched SVD
    k_max = max(len(c) for c in subsets)
    padded = np.array([c + (n,) * (k_max - len(c)) for c in subsets])  # column n: zeros
    stack = np.concatenate([Jn, np.zeros((6, 1))], axis=1)[:, padded].transpose(1, 0, 2)  # (sets, 6, k_max)
    ranks = (np.linalg.svd(stack, compute_uv=False) > tol).sum(axis=-1).tolist()
    found: list[set] = [set(g) for g in groups]
    for c, r in zip(subsets, ranks):  # by size, then in combinations order, as dependent_groups
        if r < len(c) and not any(g <= set(c) for g in found):
            groups.append(list(c))
            found.append(set(c))
    return groups


def singularity_report_from_jacobian(
    robot, J, tol: float = RANK_TOL, singular_values=None, rank: int | None = None
) -> SingularityReport:
    """singularity_report(robot, θ) given J = robot.jacobian(θ) (6, n): rank of J, the minimal
    dependent groups of joint screws and the sentence saying why, without recomputing J. The group search
    runs only when the rank test (one SVD of the unit-length columns) finds J rank-deficient.
    `singular_values` (those of J, descending) and `rank` (of its unit-length columns): when the caller has
    them, e.g. from configuration(robot, θ)."""
    J = np.asarray(J, dtype=np.float64)
    n = robot.dof
    if J.shape != (6, n):
        raise ValueError(f"J must have shape (6, {n}) for robot {robot.name!r}, got {J.shape}")
    full = min(6, n)
    s = np.linalg.svd(J, compute_uv=False) if singular_values is None else np.asarray(singular_values, dtype=float)
    sigma_min = float(s[full - 1]) if full else 0.0
    rank = int(_core.column_rank(J, tol)) if rank is None else int(rank)
    if rank >= full:
        msg = f"not singular (rank {rank}, σ_min = {sigma_min:.3g})"
        return SingularityReport(False, rank, full, sigma_min, [], [], msg)
    groups = dependent_groups_batched(J, tol, rank=rank)
    dependent = sorted({i for g in groups for i in g})
    reasons = "; ".join(_explanations(robot, J, groups)) or "dependent screws"
    msg = f"singular (rank {rank} of {full}, σ_min = {sigma_min:.3g}): {reasons}"
    return SingularityReport(True, rank, full, sigma_min, groups, dependent, msg)
