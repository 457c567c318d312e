"""place_apart against its definition: in priority order, each label takes the first of its candidate places
that is at least `gap` from every label already placed (and from the `taken` points), or is hidden; the
first in the order always shows."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from screwlab.primitives.layout import place_apart


@settings(max_examples=300, deadline=None)
@given(
    n=st.integers(1, 8),
    m=st.integers(1, 6),
    k=st.integers(0, 3),
    gap=st.floats(0.01, 1.0),
    seed=st.integers(0, 2**32 - 1),
)
def test_each_label_takes_its_first_free_place_or_hides(n, m, k, gap, seed):
    rng = np.random.default_rng(seed)
    cand = rng.uniform(-1, 1, (n, m, 3))
    taken = rng.uniform(-1, 1, (k, 3))
    order = list(rng.permutation(n))
    chosen = place_apart(cand, order, gap, taken)
    placed = list(taken)
    for rank, i in enumerate(order):
        free = [j for j in range(m) if all(np.linalg.norm(cand[i, j] - q) >= gap for q in placed)]
        want = free[0] if free else (0 if rank == 0 else -1)
        assert chosen[i] == want
        if want >= 0:
            placed.append(cand[i, want])


def test_two_labels_on_one_spot_the_second_moves_on_and_a_third_hides():
    cand = np.zeros((3, 2, 3))
    cand[1, 1] = (1.0, 0.0, 0.0)
    cand[2, :] = (0.05, 0.0, 0.0), (1.02, 0.0, 0.0)
    assert place_apart(cand, [0, 1, 2], 0.1) == [0, 1, -1]
    # 2 first, at (0.05, 0, 0); 1's origin is 0.05 from it, so 1 goes to (1, 0, 0); 0 has only the origin: hidden
    assert place_apart(cand, [2, 1, 0], 0.1) == [-1, 1, 0]
