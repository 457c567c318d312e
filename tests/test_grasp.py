"""Grasp maps and closure tests, against hand-derived equilibria and classic grasps."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import screwcore as sc

SET = settings(max_examples=30, deadline=None)

# Seven frictionless contacts on the cube [-1, 1]³: (point, inward normal).
BOX = [
    ((1, 0, 0), (-1, 0, 0)),
    ((-1, -0.5, 0), (1, 0, 0)),
    ((0, 1, -0.5), (0, -1, 0)),
    ((0, -1, 0.5), (0, 1, 0)),
    ((0, -0.5, 1), (0, 0, -1)),
    ((0.5, 0.5, -1), (0, 0, 1)),
    ((-1, 0.5, 0.5), (1, 0, 0)),
]
BOX_P = np.array([p for p, _ in BOX], dtype=float)
BOX_N = np.array([n for _, n in BOX], dtype=float)


def sphere_contacts(angles, radius=1.0):
    """Contacts on the equator of a sphere at the given angles, normals pointing to the centre."""
    p = radius * np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=-1)
    return p, -p / radius


def test_contact_wrench_columns():
    c, n = np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -2.0])  # normal gets normalised
    W = sc.contact_wrenches(c, n)
    np.testing.assert_allclose(W[:, 0], sc.wrench_from_force([0, 0, -1], c), atol=1e-15)
    mu, k = 0.4, 6
    W = sc.contact_wrenches(c, n, "friction", mu, k)
    assert W.shape == (6, k)
    f = W[3:]
    np.testing.assert_allclose(f.T @ [0, 0, -1], 1.0)  # unit normal component
    tangential = f - np.outer([0, 0, -1], [0, 0, -1] @ f)
    np.testing.assert_allclose(np.linalg.norm(tangential, axis=0), mu)  # on the cone's rim
    np.testing.assert_allclose(tangential.sum(axis=1), 0, atol=1e-14)  # evenly spread
    np.testing.assert_allclose(W[:3], np.cross(c, f.T).T, atol=1e-15)
    soft = sc.contact_wrenches(c, n, "soft", mu, k, torsion=0.02)
    assert soft.shape == (6, 2 * k)
    torque_about_normal = soft[:3].T @ [0, 0, -1] - np.cross(c, soft[3:].T) @ [0, 0, -1]
    np.testing.assert_allclose(np.sort(torque_about_normal), [-0.02] * k + [0.02] * k)


def test_grasp_map_shape_and_order():
    G = sc.grasp_map(BOX_P, BOX_N, "friction", 0.3, 5)
    assert G.shape == (6, 35)
    np.testing.assert_allclose(G[:, 5:10], sc.contact_wrenches(BOX_P[1], BOX_N[1], "friction", 0.3, 5))
    batch = sc.grasp_map(np.stack([BOX_P, BOX_P]), np.stack([BOX_N, BOX_N]))
    assert batch.shape == (2, 6, 7)


def test_box_form_closure():
    G = sc.grasp_map(BOX_P, BOX_N)
    # Hand equilibrium: forces x: -α1 + α2 + α7 = 0, y: α4 - α3 = 0, z: α6 - α5 = 0; moments (each
    # contact's c × n): m_x: (-α3 - α4 + α5 + α6)/2 = 0, m_y: (α7 - α6)/2 = 0, m_z: (α2 - α7)/2 = 0,
    # solved by α = (2, 1, 1, 1, 1, 1, 1) > 0. With rank 6 this makes the seven wrenches span ℝ⁶ positively.
    np.testing.assert_allclose(G @ [2, 1, 1, 1, 1, 1, 1], 0, atol=1e-15)
    assert np.linalg.matrix_rank(G) == 6
    result = sc.form_closure(BOX_P, BOX_N)
    assert result.closed is True and result.margin > 0
    # Six frictionless contacts can never positively span ℝ⁶.
    for drop in range(7):
        keep = [i for i in range(7) if i != drop]
        assert sc.form_closure(BOX_P[keep], BOX_N[keep]) == (False, 0.0)
    # Moving contact 2 to (-1, 0, 0) takes away the only positive moment about z (it was (c₂ × n₂)_z = 1/2):
    # the equilibrium equations then force α₃…α₇ = 0, so no strictly positive balance exists.
    moved = BOX_P.copy()
    moved[1] = (-1, 0, 0)
    assert not sc.form_closure(moved, BOX_N).closed


def test_margin_of_cross_polytope():
    # conv{±e_i} in ℝ⁶ has inscribed radius 1/√6; with length L the moment rows shrink by 1/L.
    G = np.hstack([np.eye(6), -np.eye(6)])
    assert sc.force_closure(G).margin == pytest.approx(1 / math.sqrt(6))
    G2 = G * np.array([2.0] * 3 + [1.0] * 3)[:, None]
    assert sc.force_closure(G2, length=2.0).margin == pytest.approx(1 / math.sqrt(6))
    assert sc.force_closure(G[:, :11]) == (False, 0.0)  # drop -e_6: nothing pulls along -e_6


def test_antipodal_sphere():
    p, n = sphere_contacts(np.array([0.0, math.pi]), radius=0.05)
    # Point contacts with friction: the moment about the line joining the contacts (x) is always zero.
    for mu in (0.3, 1.0, 5.0):
        G = sc.grasp_map(p, n, "friction", mu, 8)
        np.testing.assert_allclose(G[0], 0, atol=1e-16)
        assert not sc.force_closure(G, length=0.05).closed
    soft = sc.force_closure(sc.grasp_map(p, n, "soft", 0.5, 8, torsion=0.005), length=0.05)
    assert soft.closed and soft.margin > 0
    assert sc.force_closure(sc.grasp_map(p, n, "soft", 0.0, 8, torsion=0.005), length=0.05) == (False, 0.0)
    assert sc.force_closure(sc.grasp_map(p, n, "soft", 0.5, 8, torsion=0.0), length=0.05) == (False, 0.0)
    assert not sc.force_closure(sc.grasp_map(p, n, "frictionless"), length=0.05).closed


def test_three_fingers_with_friction():
    p, n = sphere_contacts(np.radians([0.0, 120.0, 240.0]))
    margins = [sc.force_closure(sc.grasp_map(p, n, "friction", mu, 6)).margin for mu in (0.0, 0.1, 0.3, 0.6, 1.0)]
    assert margins[0] == 0.0
    assert all(m > 0 for m in margins[1:])
    assert np.all(np.diff(margins) > 0)  # a wider cone contains the narrower one's hull


@SET
@given(arrays(np.float64, 3, elements=st.floats(-3, 3)), st.floats(0.05, 1.0))
def test_margin_is_rotation_invariant_and_inscribed(w, mu):
    R = sc.exp_so3(w)
    # Frictionless contacts have no tangent basis: turning the whole grasp leaves ε unchanged.
    box = sc.form_closure(BOX_P, BOX_N)
    turned = sc.form_closure(BOX_P @ R.T, BOX_N @ R.T)
    assert turned.closed and turned.margin == pytest.approx(box.margin, rel=1e-7)
    # ε depends only on the hull: the rotated primitive wrenches (R m, R f) have the same ε.
    p, n = sphere_contacts(np.radians([0.0, 120.0, 240.0]))
    W = sc.grasp_map(p, n, "friction", mu, 5)
    base = sc.force_closure(W)
    R6 = np.kron(np.eye(2), R)
    assert sc.force_closure(R6 @ W).margin == pytest.approx(base.margin, rel=1e-7)
    # The support function max_j u·w_j of the hull is at least ε in every direction u.
    u = np.random.default_rng(0).normal(size=(200, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    assert np.min(np.max(u @ W, axis=1)) >= base.margin - 1e-12


def test_random_six_frictionless_never_close():
    rng = np.random.default_rng(5)
    for _ in range(20):
        p, n = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
        assert not sc.form_closure(p, n).closed


def test_batched_closure():
    G = np.stack([sc.grasp_map(BOX_P, BOX_N), sc.grasp_map(BOX_P[[0, 1, 2, 3, 4, 5, 5]], BOX_N[[0, 1, 2, 3, 4, 5, 5]])])
    r = sc.force_closure(G)
    assert r.closed.tolist() == [True, False]
    assert r.margin[0] == pytest.approx(sc.form_closure(BOX_P, BOX_N).margin)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"contact": "sticky"}, "contact"),
        ({"contact": "friction", "mu": -0.1}, "mu"),
        ({"contact": "friction", "mu": 0.2, "edges": 2}, "edges"),
        ({"contact": "soft", "mu": 0.2, "torsion": math.nan}, "torsion"),
    ],
)
def test_model_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        sc.grasp_map(BOX_P, BOX_N, **kwargs)


def test_input_errors():
    with pytest.raises(ValueError, match="normal"):
        sc.contact_wrenches([0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="points and normals"):
        sc.grasp_map(BOX_P, BOX_N[:3])
    with pytest.raises(ValueError, match="G"):
        sc.force_closure(np.zeros((5, 7)))
    with pytest.raises(ValueError, match="length"):
        sc.force_closure(np.zeros((6, 7)), length=-1.0)
