"""singularity_report from a Jacobian already computed, with the dependent sets found in batches.

Same definitions, tolerances and sentences as lint.singularity_report / lint.dependent_groups: a set of
k columns of J (each scaled to unit length) is dependent when fewer than k of its singular values exceed
tol; the groups are the minimal dependent sets, smallest first. Here every candidate set is zero-padded to
the same width and all their singular values come from one batched SVD; the sets are then taken by size,
skipping those that contain a group already found, as in the one-at-a-time search. Columns whose removal
lowers the rank of J (coloops) are in no dependent set, so the sets are drawn from the other columns only.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

from .lint import RANK_TOL, SingularityReport, _explanations, _rank, _unit_columns, dependent_groups


def dependent_groups_batched(
    J: np.ndarray, tol: float = RANK_TOL, max_joints: int = 12, rank: int | None = None
) -> list[list[int]]:
    """lint.dependent_groups(J, tol, max_joints), with one batched SVD for all candidate sets. `rank`: the
    rank of J with its columns scaled to unit length, when the caller has it."""
    J = np.asarray(J, dtype=np.float64)
    if J.ndim != 2 or J.shape[0] != 6:
        raise ValueError(f"J must have shape (6, n), got {J.shape}")
    n = J.shape[1]
    if n > max_joints:
        return dependent_groups(J, tol, max_joints)
    Jn, zero = _unit_columns(J, tol)
    groups = [[i] for i in zero]
    rank_all = _rank(Jn, tol) if rank is None else rank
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
    for c, r in zip(subsets, ranks):  # by size, then in combinations order, as lint.dependent_groups
        if r < len(c) and not any(g <= set(c) for g in found):
            groups.append(list(c))
            found.append(set(c))
    return groups


def singularity_report_from_jacobian(robot, J, tol: float = RANK_TOL, singular_values=None) -> SingularityReport:
    """lint.singularity_report(robot, θ) given J = robot.jacobian(θ) (6, n): rank of J, the minimal
    dependent groups of joint screws and the sentence saying why, without recomputing J. The group search
    runs only when the rank test (one SVD of the unit-length columns) finds J rank-deficient.
    `singular_values`: those of J (descending), when the caller has them."""
    J = np.asarray(J, dtype=np.float64)
    n = robot.dof
    if J.shape != (6, n):
        raise ValueError(f"J must have shape (6, {n}) for robot {robot.name!r}, got {J.shape}")
    full = min(6, n)
    Jn, _ = _unit_columns(J, tol)
    s = np.linalg.svd(J, compute_uv=False) if singular_values is None else np.asarray(singular_values, dtype=float)
    sigma_min = float(s[full - 1]) if full else 0.0
    rank = _rank(Jn, tol)
    if rank >= full:
        msg = f"not singular (rank {rank}, σ_min = {sigma_min:.3g})"
        return SingularityReport(False, rank, full, sigma_min, [], [], msg)
    groups = dependent_groups_batched(J, tol, rank=rank)
    dependent = sorted({i for g in groups for i in g})
    reasons = "; ".join(_explanations(robot, J, groups)) or "dependent screws"
    msg = f"singular (rank {rank} of {full}, σ_min = {sigma_min:.3g}): {reasons}"
    return SingularityReport(True, rank, full, sigma_min, groups, dependent, msg)
