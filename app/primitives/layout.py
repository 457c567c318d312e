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
    placed = np.asarray(taken, dtype=float).reshape(-1, 3)
    for rank, i in enumerate(order):
        far = np.linalg.norm(cand[i][:, None, :] - placed[None, :, :], axis=-1) >= gap  # (m, placed)
        free = np.flatnonzero(far.all(axis=1))
        if free.size:
            chosen[i] = int(free[0])
        elif rank == 0:
            chosen[i] = 0
        if chosen[i] >= 0:
            placed = np.vstack([placed, cand[i, chosen[i]]])
    return chosen
