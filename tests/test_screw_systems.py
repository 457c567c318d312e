"""Screw systems: spans, reciprocal systems, 1-system kinds and the cylindroid, against hand derivations."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import screwcore as sc

SET = settings(max_examples=100, deadline=None)
screw_sets = arrays(np.float64, (2, 6), elements=st.floats(-3.0, 3.0))


def line(point, direction, h=0.0):
    return sc.twist_from_screw(point, direction, h)


def projector(B):
    Q, _ = np.linalg.qr(np.asarray(B).T)
    return Q @ Q.T


def test_swap_is_same_screw():
    # A twist and a wrench on the axis through q along s with pitch h.
    q, s, h = np.array([1.0, 2.0, -1.0]), np.array([0.0, 0.6, 0.8]), 0.3
    V = sc.twist_from_screw(q, s, h)
    F = sc.wrench_from_force(s, q, couple=h * s)
    np.testing.assert_allclose(sc.twist_to_wrench(V), F, atol=1e-15)
    np.testing.assert_allclose(sc.wrench_to_twist(F), V, atol=1e-15)
    axis = sc.screw_axis(sc.wrench_to_twist(F))
    assert axis.pitch == pytest.approx(h)
    np.testing.assert_allclose(np.cross(axis.point - q, s), 0, atol=1e-12)


def test_span_dimension_and_basis():
    S = np.array([line([0, 0, 0], [1, 0, 0]), line([0, 0, 1], [0, 1, 0]), np.zeros(6)])
    S[2] = 2 * S[0] - 3 * S[1]
    span = sc.screw_span(S)
    assert span.dimension == 2
    np.testing.assert_allclose(span.basis @ span.basis.T, np.eye(2), atol=1e-12)
    np.testing.assert_allclose(projector(span.basis), projector(S[:2]), atol=1e-12)
    assert sc.screw_span(np.eye(6)).dimension == 6
    assert sc.screw_span(np.zeros((3, 6))).dimension == 0


def test_reciprocal_of_revolute_joint():
    # A revolute joint about z through the origin: the reciprocal wrenches are every force through the
    # z axis (m has no z part, m ⟂ the force's foot) and couples perpendicular to z: 5 of them.
    V = line([0, 0, 0], [0, 0, 1])
    R = sc.reciprocal_wrenches(V)
    assert R.shape == (5, 6)
    np.testing.assert_allclose(R @ V, 0, atol=1e-14)
    expected = [sc.wrench_from_force(f, [0, 0, z]) for f, z in [([1, 0, 0], 0), ([0, 1, 0], 0), ([0, 0, 1], 0)]]
    expected += [sc.wrench_from_force([1, 0, 0], [0, 0, 1]), sc.wrench_from_force([0, 1, 0], [0, 0, 1])]
    np.testing.assert_allclose(projector(R), projector(expected), atol=1e-12)
    # A pure force along x through the origin: reciprocal twists are those that do no work on it.
    T = sc.reciprocal_twists(sc.wrench_from_force([1, 0, 0], [0, 0, 0]))
    np.testing.assert_allclose(T[:, 3], 0, atol=1e-14)  # v_x = 0: no velocity along the force


@SET
@given(arrays(np.float64, (3, 6), elements=st.floats(-3, 3)))
def test_reciprocity_and_dimension_count(S):
    span = sc.screw_span(S)
    R = sc.reciprocal_wrenches(S)
    assert span.dimension + R.shape[0] == 6
    np.testing.assert_allclose(R @ S.T, 0, atol=1e-8 * (1 + np.abs(S).max()))
    back = sc.reciprocal_twists(R)
    assert back.shape[0] == span.dimension
    if span.dimension:
        np.testing.assert_allclose(projector(back), projector(span.basis), atol=1e-7)


def test_one_systems():
    revolute = sc.classify_screws(line([1, 2, 3], [0, 0, 2]))
    assert (revolute.dimension, revolute.kind, revolute.pitches[0]) == (1, "line", 0.0)
    helical = sc.classify_screws(3 * line([1, 0, 0], [0, 1, 0], 0.25))
    assert helical.kind == "screw"
    assert helical.pitches[0] == pytest.approx(0.25)
    np.testing.assert_allclose(helical.principal[0], line([1, 0, 0], [0, 1, 0], 0.25), atol=1e-12)
    prismatic = sc.classify_screws([0, 0, 0, 0, 0, 5.0])
    assert prismatic.kind == "free vector" and prismatic.pitches[0] == math.inf


def test_skew_perpendicular_lines():
    # Zero-pitch screws along x through the origin and along y through (0, 0, d). The member
    # cos ψ S1 + sin ψ S2 has ω = (c, s, 0), v = (-s d, 0, 0), so h(ψ) = -d sin ψ cos ψ: principal
    # pitches ∓d/2 at ψ = ±45°, both axes through (0, 0, d/2), nodal axis z.
    d = 0.8
    S = [line([0, 0, 0], [1, 0, 0]), line([0, 0, d], [0, 1, 0])]
    cyl = sc.cylindroid(S)
    np.testing.assert_allclose(cyl.pitches, [-d / 2, d / 2], atol=1e-12)
    np.testing.assert_allclose(cyl.center, [0, 0, d / 2], atol=1e-12)
    np.testing.assert_allclose(abs(cyl.nodal_axis[2]), 1.0, atol=1e-12)
    r = 1 / math.sqrt(2)
    np.testing.assert_allclose(abs(cyl.principal[0, :3] @ [r, r, 0]), 1.0, atol=1e-12)
    np.testing.assert_allclose(abs(cyl.principal[1, :3] @ [r, -r, 0]), 1.0, atol=1e-12)
    assert sc.classify_screws(S).kind == "cylindroid"


def test_classic_cylindroid():
    # Principal screws along x (pitch ha) and y (pitch hb) through the origin: the generator at φ has
    # direction (cos φ, sin φ, 0), pitch ha cos²φ + hb sin²φ and height (hb - ha) sin φ cos φ.
    ha, hb = -0.2, 0.5
    cyl = sc.cylindroid([line([0, 0, 0], [0, 1, 0], hb), line([0, 0, 0], [1, 0, 0], ha)])
    np.testing.assert_allclose(cyl.pitches, [ha, hb], atol=1e-12)
    np.testing.assert_allclose(cyl.center, 0, atol=1e-12)
    phi = np.linspace(0, math.pi, 13)
    gen = sc.cylindroid_screws(cyl, phi)
    sa, sb = np.sign(cyl.principal[0, 0]), np.sign(cyl.principal[1, 1])  # the principal screws are ±x, ±y
    X, Y = line([0, 0, 0], [1, 0, 0], ha), line([0, 0, 0], [0, 1, 0], hb)
    for f, p, dvec, h in zip(phi, gen.point, gen.direction, gen.pitch):
        c, s = math.cos(f), math.sin(f)
        V = c * sa * X + s * sb * Y
        assert h == pytest.approx(ha * c * c + hb * s * s)
        assert h == pytest.approx(sc.pitch(V))
        np.testing.assert_allclose(dvec, [c * sa, s * sb, 0], atol=1e-12)
        np.testing.assert_allclose(p, sc.screw_axis(V).point, atol=1e-12)
        np.testing.assert_allclose(p, [0, 0, (hb - ha) * s * c * sa * sb], atol=1e-12)
    # Two zero-pitch screws along x at height +d and along y at height -d: principal pitches ±d.
    d = 0.3
    cyl2 = sc.cylindroid([line([0, 0, d], [1, 0, 0]), line([0, 0, -d], [0, 1, 0])])
    np.testing.assert_allclose(cyl2.pitches, [-d, d], atol=1e-12)
    np.testing.assert_allclose(cyl2.center, 0, atol=1e-12)


@SET
@given(screw_sets, st.floats(-4, 4), arrays(np.float64, 6, elements=st.floats(-1, 1)))
def test_cylindroid_properties(S, phi, V_pose):
    if sc.screw_span(S).dimension != 2 or np.linalg.svd(S[:, :3], compute_uv=False)[-1] < 1e-2:
        return
    cyl = sc.cylindroid(S)
    ha, hb = cyl.pitches
    gen = sc.cylindroid_screws(cyl, phi)
    # The formula agrees with the pitch and axis of the twist itself.
    assert gen.pitch == pytest.approx(sc.pitch(gen.twist), abs=1e-9 * (1 + abs(ha) + abs(hb)))
    axis = sc.screw_axis(gen.twist)
    np.testing.assert_allclose(np.cross(axis.point - gen.point, gen.direction), 0, atol=1e-7 * (1 + abs(hb - ha)))
    # Each generator meets the nodal axis at right angles.
    assert abs(gen.direction @ cyl.nodal_axis) < 1e-9
    np.testing.assert_allclose(np.cross(gen.point - cyl.center, cyl.nodal_axis), 0, atol=1e-8)
    # Every member of the original pencil has its pitch between the principal pitches.
    for a in np.linspace(0, math.pi, 7):
        h = sc.pitch(math.cos(a) * S[0] + math.sin(a) * S[1])
        assert ha - 1e-8 * (1 + abs(ha)) <= h <= hb + 1e-8 * (1 + abs(hb))
    # Principal pitches are frame invariants; the centre moves with the frame.
    T = sc.exp_se3(V_pose)
    moved = sc.cylindroid(sc.transform_twist(T, S))
    np.testing.assert_allclose(moved.pitches, cyl.pitches, atol=1e-8 * (1 + abs(ha) + abs(hb)))
    np.testing.assert_allclose(moved.center, T[:3, :3] @ cyl.center + T[:3, 3], atol=1e-7 * (1 + abs(hb - ha)))


def test_two_system_kinds():
    assert sc.classify_screws([line([0, 0, 0], [1, 0, 0], 0.1), line([0, 0, 0], [0, 1, 0], 0.1)]).kind == (
        "planar pencil"
    )
    parallel = sc.classify_screws([line([0, 0, 0], [0, 0, 1]), line([1, 0, 0], [0, 0, 1])])
    assert parallel.kind == "parallel pencil"
    np.testing.assert_allclose(parallel.pitches, [0.0, math.inf])
    np.testing.assert_allclose(np.abs(parallel.principal[1]), [0, 0, 0, 0, 1, 0], atol=1e-12)
    coax = sc.classify_screws([line([0, 0, 0], [0, 0, 1]), [0, 0, 0, 0, 0, 1]])
    assert coax.kind == "coaxial screws"
    assert sc.classify_screws([line([0, 0, 0], [0, 0, 1]), [0, 0, 0, 0, 1, 1]]).kind == "parallel screws"
    assert sc.classify_screws([[0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0]]).kind == "free vectors"
    assert sc.classify_screws(np.eye(6)[:3]).kind == "3-system"


def test_errors():
    with pytest.raises(ValueError, match="screws"):
        sc.screw_span(np.zeros((2, 5)))
    with pytest.raises(ValueError, match="screws"):
        sc.screw_span(np.zeros((2, 2, 6)))
    with pytest.raises(ValueError, match="2-system"):
        sc.cylindroid([line([0, 0, 0], [1, 0, 0])])
    with pytest.raises(ValueError, match="translation"):
        sc.cylindroid([line([0, 0, 0], [0, 0, 1]), [0, 0, 0, 1, 0, 0]])
    with pytest.raises(ValueError, match="twists"):
        sc.reciprocal_wrenches([np.nan] * 6)
    with pytest.raises(ValueError, match="cyl"):
        sc.cylindroid_screws((1, 2, 3, 4), 0.0)
