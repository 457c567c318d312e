"""Inverse kinematics on every chain: 1 to 9 joints (revolute, prismatic, helical, mixed), redundant or short
of six, reachable or not, with joint limits; the shipped Panda and SCARA.

Reachable targets are fk of a random θ*; the start is θ* moved by at most 0.15 (rad or m) per joint (must
always converge) or by up to 1 (the rate is reported). A target that a chain of n < 6 joints cannot reach is
built so that the remaining error has a lower bound derived by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from screw_strategies import transforms, unit3, vec

import screwcore as sc

KINDS = ("revolute", "prismatic", "helical", "mixed")


def _screw(kind, s, q, h):
    if kind == "prismatic":
        return np.concatenate([np.zeros(3), s])
    return np.concatenate([s, -np.cross(s, q) + (h if kind == "helical" else 0.0) * s])


@st.composite
def chains(draw, min_joints=1, max_joints=9):
    """(M, S) of a random chain: all revolute, all prismatic, all helical (pitch ±0.05 … ±0.5) or mixed."""
    kind = draw(st.sampled_from(KINDS))
    n = draw(st.integers(min_joints, max_joints))
    rows = []
    for _ in range(n):
        k = draw(st.sampled_from(KINDS[:3])) if kind == "mixed" else kind
        h = draw(st.sampled_from([0.05, -0.1, 0.5])) if k == "helical" else 0.0
        rows.append(_screw(k, draw(unit3()), draw(vec(3, 1.0)), h))
    event(f"{kind}, {'n < 6' if n < 6 else 'n = 6' if n == 6 else 'n > 6'}")
    return draw(transforms()), np.array(rows)


def _solve(M, S, T, start, **kw):
    res = sc.ik_space(S, M, T, start, **kw)
    body = sc.ik_body(sc.transform_twist(sc.inv_se3(M), S), M, T, start, **kw)
    return res, body


def _check_converged(M, S, T, res):
    assert res.converged, f"error {res.error:.3g} after {res.iterations} iterations"
    assert np.all(np.isfinite(res.theta)) and res.error <= math.sqrt(2) * 1e-10
    np.testing.assert_allclose(sc.fk_space(M, S, res.theta), T, atol=1e-8)


@given(chains(), st.integers(0, 2**32 - 1))
@settings(max_examples=200)
def test_near_starts_always_converge_on_every_chain(chain, seed):
    M, S = chain
    rng = np.random.default_rng(seed)
    target = rng.uniform(-math.pi, math.pi, len(S))
    T = sc.fk_space(M, S, target)
    start = target + rng.uniform(-0.15, 0.15, len(S))
    for res in _solve(M, S, T, start):
        _check_converged(M, S, T, res)


def _far_start_rate(samples=300, seed=7):
    """The fraction of (chain, target, start ±1 rad) cases that converge, over a fixed sample of chains."""
    rng = np.random.default_rng(seed)
    hits = 0
    for _ in range(samples):
        n = int(rng.integers(1, 10))
        kind = KINDS[int(rng.integers(4))]
        rows = []
        for _ in range(n):
            k = KINDS[int(rng.integers(3))] if kind == "mixed" else kind
            s = rng.normal(size=3)
            rows.append(_screw(k, s / np.linalg.norm(s), rng.uniform(-1, 1, 3), 0.1))
        S = np.array(rows)
        M = sc.exp_se3(rng.normal(size=6))
        target = rng.uniform(-math.pi, math.pi, n)
        T = sc.fk_space(M, S, target)
        res = sc.ik_space(S, M, T, target + rng.uniform(-1.0, 1.0, n))
        assert np.all(np.isfinite(res.theta)) and np.isfinite(res.error)
        if res.converged:
            np.testing.assert_allclose(sc.fk_space(M, S, res.theta), T, atol=1e-8)
        hits += bool(res.converged)
    return hits / samples


def test_far_starts_converge_often(record_property, capsys):
    rate = _far_start_rate()
    record_property("far_start_convergence_rate", rate)
    with capsys.disabled():
        print(f"\nik_space from starts ±1 rad on 300 random chains of 1-9 joints: {rate:.1%} converge")
    assert rate >= 0.95  # measured 100% (seed 7); a start 1 rad away can stall near a singular pose


@pytest.mark.parametrize("name", ["panda", "scara_cobra600"])
def test_shipped_redundant_and_short_arms(name):
    robot = sc.load_robot(name)
    n = robot.dof
    lo, hi = np.where(np.isfinite(robot.limits), robot.limits, [-math.pi, math.pi]).T
    rng = np.random.default_rng(3)
    target = rng.uniform(lo, hi, (50, n))
    T = robot.fk(target)
    start = np.clip(target + rng.uniform(-0.15, 0.15, (50, n)), robot.limits[:, 0], robot.limits[:, 1])
    res = sc.ik_space(robot.screws, robot.home, T, start)  # the 3 of 50 raised LinAlgError here
    assert res.converged.all()
    np.testing.assert_allclose(robot.fk(res.theta), T, atol=1e-8)
    res = sc.ik_space(robot.screws, robot.home, T, start, limits=robot.limits)
    assert np.all(res.theta >= robot.limits[:, 0]) and np.all(res.theta <= robot.limits[:, 1])
    assert res.converged.mean() > 0.9
    np.testing.assert_allclose(robot.fk(res.theta[res.converged]), T[res.converged], atol=1e-8)


def test_panda_from_random_starts_never_raises():
    robot = sc.load_robot("panda")
    rng = np.random.default_rng(11)
    T = robot.fk(rng.uniform(-2, 2, (50, 7)))
    res = sc.ik_space(robot.screws, robot.home, T, rng.uniform(-2, 2, (50, 7)), max_iterations=60)
    assert np.all(np.isfinite(res.theta)) and np.all(np.isfinite(res.error))
    ok = res.converged
    np.testing.assert_allclose(robot.fk(res.theta[ok]), T[ok], atol=1e-8)


@given(st.integers(1, 5), st.floats(0.2, 2.0), st.integers(0, 2**32 - 1))
def test_unreachable_targets_of_short_chains_report_the_remaining_error(n, lift, seed):
    """A planar chain of n revolute joints about z keeps its tool in the plane z = 0 with its z axis vertical:
    a target lifted by `lift` along z is out of reach, and every pose of the chain is at least `lift` away
    from it in position, so the remaining error |V_b| ≥ lift (|v| ≥ |Δp| for the body twist of a pure
    translation relative to an aligned frame, up to the rotation part)."""
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.2, 1.0, n)) - 0.2
    S = np.array([[0, 0, 1, 0, -xi, 0] for xi in x])
    M = np.eye(4)
    M[0, 3] = x[-1] + 0.3
    T = sc.fk_space(M, S, rng.uniform(-3, 3, n))
    T[2, 3] += lift
    for res in _solve(M, S, T, rng.uniform(-3, 3, n), max_iterations=50):
        assert not res.converged and res.iterations == 50
        assert np.all(np.isfinite(res.theta))
        assert res.error >= lift - 1e-9
        # the best the chain can do is the projection onto its plane: it gets there
        assert res.error == pytest.approx(lift, rel=1e-6)


def test_dependent_screws_and_zero_rank_steps_give_no_nan():
    """Two joints on one axis (J never has full column rank), and a start where J = 0 in the error's direction."""
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0]], dtype=float)
    M = np.eye(4)
    T = sc.fk_space(M, S, [0.4, 0.3, 0.2])
    res = sc.ik_space(S, M, T, np.zeros(3))
    assert res.converged
    np.testing.assert_allclose(sc.fk_space(M, S, res.theta), T, atol=1e-9)
    far = sc.exp_se3([0, 0.3, 0, 0, 0, 1.0])  # a tilt and a lift: not reachable by these joints
    res = sc.ik_space(S, M, far, np.zeros(3), max_iterations=20)
    assert not res.converged and np.all(np.isfinite(res.theta)) and res.error > 0.3


@given(chains(min_joints=2, max_joints=7), st.integers(0, 2**32 - 1))
@settings(max_examples=60)
def test_limits_keep_the_result_inside(chain, seed):
    M, S = chain
    n = len(S)
    rng = np.random.default_rng(seed)
    target = rng.uniform(-1, 1, n)
    lower, upper = target - rng.uniform(0, 0.3, n), target + rng.uniform(0, 0.3, n)
    T = sc.fk_space(M, S, target)
    for limits in [(lower, upper), np.stack([lower, upper], axis=1)]:
        res = sc.ik_space(S, M, T, rng.uniform(-2, 2, n), limits=limits)
        assert np.all(res.theta >= lower) and np.all(res.theta <= upper)
        assert np.all(np.isfinite(res.theta))
    # a target only reachable outside the limits: not converged, still inside
    res = sc.ik_space(S, M, T, target, limits=(target + 0.5, target + 1.0), max_iterations=30)
    assert np.all(res.theta >= target + 0.5 - 1e-15) and np.all(res.theta <= target + 1.0 + 1e-15)


def test_bad_limits():
    S = np.array([[0, 0, 1, 0, 0, 0.0]])
    with pytest.raises(ValueError, match="limits"):
        sc.ik_space(S, np.eye(4), np.eye(4), [0.0], limits=([1.0], [0.0]))
    with pytest.raises(ValueError, match="limits"):
        sc.ik_space(S, np.eye(4), np.eye(4), [0.0], limits=np.zeros((3, 2)))
    with pytest.raises(ValueError, match="nan"):
        sc.ik_space(S, np.eye(4), np.eye(4), [0.0], limits=([np.nan], [1.0]))
