"""singularity_report_from_jacobian / dependent_groups_batched: the same report as the one-at-a-time
lint.singularity_report, and groups that are minimal dependent sets by an independent rank count."""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import screwcore as sc
from screwcore.robots import singularity_report
from screwcore.robots.lint import dependent_groups
from screwcore.robots.singularity import dependent_groups_batched, singularity_report_from_jacobian

ROBOTS = {name: sc.load_robot(name) for name in ("ur5", "panda", "planar_3r", "scara_cobra600")}
angle = st.floats(-3.0, 3.0, allow_nan=False)


def rank(A) -> int:
    """Rank of A with its non-zero columns scaled to unit length (the report's definition), by numpy's
    matrix_rank."""
    if A.shape[1] == 0:
        return 0
    norms = np.linalg.norm(A, axis=0)
    return int(np.linalg.matrix_rank(A / np.where(norms < 1e-8, 1.0, norms), tol=1e-8))


@pytest.mark.parametrize("name", sorted(ROBOTS))
@given(data=st.data())
def test_same_report_as_singularity_report(name, data):
    robot = ROBOTS[name]
    theta = np.array(data.draw(st.lists(angle, min_size=robot.dof, max_size=robot.dof)))
    # zero some joints: UR5 θ3 = 0 (elbow) and θ5 = 0 (wrist) and home are singular
    for i in data.draw(st.lists(st.integers(0, robot.dof - 1), max_size=robot.dof)):
        theta[i] = 0.0
    J = robot.jacobian(theta)
    expected = singularity_report(robot, theta)
    assert singularity_report_from_jacobian(robot, J) == expected
    sv = np.linalg.svd(J, compute_uv=False)  # handed in, as the robot view does
    assert singularity_report_from_jacobian(robot, J, singular_values=sv) == expected


def test_ur5_wrist_and_elbow_together():
    robot = ROBOTS["ur5"]
    theta = np.array([0.4, -0.6, 0.0, 0.3, 0.0, 0.2])
    rep = singularity_report_from_jacobian(robot, robot.jacobian(theta))
    assert rep == singularity_report(robot, theta)
    assert rep.singular and rep.rank < 6


@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 7),
    planted=st.lists(st.lists(st.integers(0, 6), min_size=1, max_size=3), max_size=3),
)
def test_groups_are_minimal_dependent_sets(seed, n, planted):
    """Columns made dependent on purpose (copies, sums, zeros): every group is dependent and each of its
    proper subsets is independent; every dependent set of columns contains a group."""
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(6, n))
    for p in planted:
        idx = sorted({i % n for i in p})
        target = idx[-1]
        others = idx[:-1]
        J[:, target] = J[:, others] @ rng.normal(size=len(others)) if others else 0.0
    groups = dependent_groups_batched(J)
    assert groups == dependent_groups(J)
    for g in groups:
        assert rank(J[:, g]) < len(g)
        assert all(rank(J[:, list(c)]) == len(c) for c in combinations(g, len(g) - 1))
    for k in range(1, n + 1):
        for c in combinations(range(n), k):
            if rank(J[:, list(c)]) < k:
                assert any(set(g) <= set(c) for g in groups)


def test_bad_jacobian_shape_is_a_value_error():
    with pytest.raises(ValueError, match="J must have shape"):
        singularity_report_from_jacobian(ROBOTS["ur5"], np.zeros((6, 5)))
    with pytest.raises(ValueError, match="J must have shape"):
        dependent_groups_batched(np.zeros((5, 3)))
