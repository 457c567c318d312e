"""Component-wise arithmetic: a quantity is a list of components, each a float64 array of shape (N,) (one
entry per configuration of a batch), a Python float, or a symbol recording a program (see _tape).

The zeros of a model (in a joint screw, an inertia, a transform, a zero gravity or velocity) are the
constant ZERO, which makes products with it vanish and sums skip it at no cost, and its ones are ONE, which
multiplies for free: the same code then does only the arithmetic a particular robot needs. The POE engine
(_poe) and the Newton–Euler kernels (dynamics._kernel) are written with these.
"""

from __future__ import annotations


class _Zero(float):
    """An exact, known zero: ZERO·x = ZERO, ZERO + x = x, at no arithmetic cost."""

    __array_ufunc__ = None  # numpy arrays defer to the methods below

    def __new__(cls):
        return super().__new__(cls, 0.0)

    def __mul__(self, other):
        return self

    __rmul__ = __truediv__ = __mul__

    def __add__(self, other):
        return other

    __radd__ = __rsub__ = __add__

    def __sub__(self, other):
        return -other

    def __neg__(self):
        return self

    def __repr__(self):
        return "ZERO"


class _One(float):
    """An exact, known one: ONE·x = x at no arithmetic cost; otherwise it is the number 1."""

    __array_ufunc__ = None

    def __new__(cls):
        return super().__new__(cls, 1.0)

    def __mul__(self, other):
        return other

    __rmul__ = __mul__

    def __add__(self, other):
        return 1.0 + other

    def __radd__(self, other):
        return other + 1.0

    def __sub__(self, other):
        return 1.0 - other

    def __rsub__(self, other):
        return other - 1.0

    def __neg__(self):
        return -1.0

    def __truediv__(self, other):
        return 1.0 / other

    def __rtruediv__(self, other):
        return other

    def __repr__(self):
        return "ONE"


ZERO, ONE = _Zero(), _One()
ZEROS6 = [ZERO] * 6


def known_constants(x):
    """The nested list x with every exact 0.0 replaced by ZERO and every 1.0 by ONE."""
    if isinstance(x, list):
        return [known_constants(v) for v in x]
    return ZERO if x == 0.0 else ONE if x == 1.0 else x


def dot(a, b):
    """Σ a_k b_k, accumulating in place once the sum is an array of its own."""
    out, owned = ZERO, False
    for x, y in zip(a, b):
        t = x * y
        if t is ZERO:
            continue
        if owned:
            out += t
        elif out is ZERO:
            out, owned = t, t is not x and t is not y  # ONE·y is y itself, not a new array
        else:
            out, owned = out + t, True
    return out


def sparse(row) -> tuple:
    """The (k, c) pairs of the non-zero entries of a constant row (ZERO entries dropped)."""
    return tuple((k, c) for k, c in enumerate(row) if c is not ZERO)


def sdot(terms, x):
    """Σ c·x_k over the (k, c) pairs of a sparse constant row."""
    out, owned = ZERO, False
    for k, c in terms:
        t = c * x[k]
        if t is ZERO:
            continue
        if owned:
            out += t
        elif out is ZERO:
            out, owned = t, t is not x[k]
        else:
            out, owned = out + t, True
    return out


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def cross_add(c, a, b):
    """c + a × b, summed in one pass (no negations for a known-zero first product)."""
    return [
        c[0] + a[1] * b[2] - a[2] * b[1],
        c[1] + a[2] * b[0] - a[0] * b[2],
        c[2] + a[0] * b[1] - a[1] * b[0],
    ]


def cross_sub(c, a, b):
    """c - a × b."""
    return [
        c[0] - a[1] * b[2] + a[2] * b[1],
        c[1] - a[2] * b[0] + a[0] * b[2],
        c[2] - a[0] * b[1] + a[1] * b[0],
    ]


def vadd(a, b):
    return [x + y for x, y in zip(a, b)]


def rot(R, x):
    """R x for R given row-major as 9 components."""
    return [dot(R[0:3], x), dot(R[3:6], x), dot(R[6:9], x)]


def rot_t(R, x):
    """Rᵀ x."""
    return [dot(R[0::3], x), dot(R[1::3], x), dot(R[2::3], x)]


def adjoint(T, V):
    """Ad_T V = (R ω, p × R ω + R v) for T = (R, p)."""
    R, p = T
    w = rot(R, V[:3])
    return w + cross_add(rot(R, V[3:]), p, w)


def adjoint_t(T, F):
    """Ad_Tᵀ F = (Rᵀ(m - p × f), Rᵀ f) for T = (R, p), F = (m, f)."""
    R, p = T
    return rot_t(R, cross_sub(F[:3], p, F[3:])) + rot_t(R, F[3:])


def add_lie_bracket(Z, X, Y):
    """Z + [X, Y], with [X, Y] = ad_X Y = (ω_X × ω_Y, v_X × ω_Y + ω_X × v_Y)."""
    return cross_add(Z[:3], X[:3], Y[:3]) + cross_add(cross_add(Z[3:], X[3:], Y[:3]), X[:3], Y[3:])


def add_coadjoint_bracket(Z, V, P, com_frame: bool):
    """Z + {V, P}, with {V, P} = (ω × J + v × l, ω × l) = -ad_Vᵀ P; in a centre-of-mass frame
    l = m v, so v × l = 0 and is left out."""
    w = cross_add(Z[:3], V[:3], P[:3])
    return (w if com_frame else cross_add(w, V[3:], P[3:])) + cross_add(Z[3:], V[:3], P[3:])


def matvec(G, x):
    """G x for G given as sparse rows."""
    return [sdot(row, x) for row in G]


def scale(c, x):
    return [c * v for v in x]
