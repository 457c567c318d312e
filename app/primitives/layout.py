"""Placing labels so that they do not overlap: each takes the first of its candidate places that is at least
`gap` from every label already placed, in priority order, or is hidden (the first in the order always shows)."""

from __future__ import annotations

import numpy as np

# where along a joint's drawn axis (in half-lengths from its centre) its label may go, in order of preference
ALONG_AXIS = (1.0, -1.0, 0.55, -0.55, 1.35, -1.35)


def place_apart(candidates, order, gap: float, taken=()) -> list[int]:
    """candidates (n, m, 3): m places for each of n labels; order: label indices by priority; taken: places
    of other labels already there. Returns, per label, the index of its chosen place, or -1 for a hidden
    label (none of its places was free)."""
    cand = np.asarray(candidates, dtype=float)
    chosen = [-1] * len(cand)
    placed: list[np.ndarray] = [np.asarray(p, dtype=float) for p in taken]
    for rank, i in enumerate(order):
        for j, p in enumerate(cand[i]):
            if all(float(np.linalg.norm(p - q)) >= gap for q in placed):
                chosen[i] = j
                break
        if chosen[i] < 0 and rank == 0:
            chosen[i] = 0
        if chosen[i] >= 0:
            placed.append(cand[i, chosen[i]])
    return chosen
