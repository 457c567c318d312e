"""Inverse and forward dynamics of a Robot with inertias by recursive Newton–Euler in screw form.

Conventions (Modern Robotics, Lynch & Park, Ch. 8): θ, θ̇, θ̈, τ have shape (..., n) and broadcast
together; gravity g (..., 3) is the gravitational acceleration in the space frame (default
(0, 0, -9.81)); f_tip (..., 6) is the wrench (m, f) that the end-effector applies to the environment,
expressed in the end-effector frame (MR's Ftip): the joints must supply it, so it adds Jᵀ-like torques.

τ = M(θ) θ̈ + c(θ, θ̇) + g(θ) + J_bᵀ(θ) f_tip, with c = coriolis_forces, g = gravity_forces and the
last term end_effector_forces.

The arithmetic is in _kernel.py: one or two configurations run on Python floats, larger batches on
arrays with one entry per configuration (see benchmarks/bench_dynamics.py for the speeds).
"""

from __future__ import annotations

import math

import numpy as np

from .. import _components as C
from .. import _tape
from .._checks import as_array
from . import _kernel as K

GRAVITY = (0.0, 0.0, -9.81)
FLOAT_LOOP_MAX = 2  # batches of at most this many configurations run on Python floats, one at a time


def check_robot(robot):
    """robot, if it is a Robot with inertias (ValueError otherwise)."""
    if not callable(getattr(robot, "com_frames_at", None)):
        raise ValueError(f"robot must be a Robot with inertias, got {type(robot).__name__}")
    robot.require_inertias()
    return robot


def _model(robot) -> K.Model:
    """The kernel's constants of a Robot with inertias, built on first use and kept on the robot (rebuilt if
    its screws or inertias were replaced)."""
    check_robot(robot)
    key = (robot.screws, robot.com_frames, robot.link_inertias)
    cached = robot._dynamics
    if cached is None or any(a is not b for a, b in zip(cached[0], key)):
        cached = robot._dynamics = (key, K.build_model(*key))
    return cached[1]


def _evaluate(robot, kernel, out_shape: tuple[int, ...], **inputs):
    """Run kernel(model, sqrt, bases, **components) over the broadcast batch of the inputs.

    inputs: name -> (value or None, trailing length); "theta" becomes the kernel's `bases` (see Model.bases).
    Each input is split into its components: Python floats for one configuration at a time (at most
    FLOAT_LOOP_MAX of them) and for an unbatched input such as a constant gravity, arrays of shape (N,)
    otherwise. On arrays, a kernel without branches on values (all but forward dynamics) is recorded once
    per robot and pattern of inputs as a tape and replayed in blocks (see _tape): 1.3–1.8 times faster than
    running the kernel on the arrays directly, from 3 configurations to 10,000.
    """
    k = _model(robot)
    arrays = {name: None if v is None else as_array(v, name, (m,)) for name, (v, m) in inputs.items()}
    batch = np.broadcast_shapes(*[a.shape[:-1] for a in arrays.values() if a is not None])
    N = math.prod(batch)
    args = {}
    for name, a in arrays.items():
        if a is None:
            args[name] = [C.ZERO] * inputs[name][1]
        elif a.ndim == 1:
            args[name] = C.known_constants(a.tolist())
    if N <= FLOAT_LOOP_MAX:
        rows = []
        for j in range(N):
            for name, a in arrays.items():
                if a is not None and a.ndim > 1:
                    args[name] = np.broadcast_to(a, batch + a.shape[-1:]).reshape(N, -1)[j].tolist()
            theta = args.pop("theta")
            rows.append(kernel(k, math.sqrt, k.bases(theta), **args))
            args["theta"] = theta
        return np.array(rows, dtype=np.float64).reshape(batch + out_shape)
    for name, a in arrays.items():
        if a is not None and a.ndim > 1:
            rows = np.ascontiguousarray(np.broadcast_to(a, batch + a.shape[-1:]).reshape(N, -1).T)
            args[name] = rows if name == "theta" else list(rows)  # contiguous components
    theta = args.pop("theta")
    bases = k.bases(theta if isinstance(theta, np.ndarray) else np.array(theta)[:, None].repeat(N, 1))
    result = np.empty((N,) + out_shape)
    if kernel in _TAPED:
        tape, values = _tape_for(k, kernel, bases, args)
        flat = result.reshape(N, -1)
        size = -(-N // -(-N // TAPE_BLOCK))
        for start in range(0, N, size):
            b = slice(start, min(start + size, N))
            flat[b] = tape.run([v[b] for v in values]).T
        return result.reshape(batch + out_shape)
    out = kernel(k, np.sqrt, bases, **args)
    for idx in np.ndindex(*out_shape):
        c = out
        for i in idx:
            c = c[i]
        result[(slice(None),) + idx] = c
    return result.reshape(batch + out_shape)


TAPE_BLOCK = 8192  # at most this many configurations per pass (equal blocks; medians under load were best from 5000)


def _flatten(x) -> list:
    return [c for item in x for c in _flatten(item)] if isinstance(x, list | tuple) else [x]


def _tape_for(k, kernel, bases, args):
    """(the tape of kernel for this robot and pattern of inputs, the array components it reads): every array
    component of bases and args becomes an input; the constants (ZERO, ONE, numbers) are part of the pattern."""
    values, pattern = [], []

    def mark(x):
        if isinstance(x, np.ndarray):
            values.append(x)
            pattern.append(None)
            return len(values) - 1
        pattern.append(x)
        return x

    shape_b = [[mark(x) for x in row] for row in bases]
    shape_a = {name: [mark(x) for x in comps] for name, comps in args.items()}
    key = (kernel, tuple((type(p).__name__, p) for p in pattern), tuple(shape_a))
    tape = k.tapes.get(key)
    if tape is None:

        def symbolic(inputs):
            b = [tuple(inputs[x] if type(x) is int else x for x in row) for row in shape_b]
            a = {name: [inputs[x] if type(x) is int else x for x in comps] for name, comps in shape_a.items()}
            return _flatten(kernel(k, None, b, **a))

        tape = k.tapes[key] = _tape.record(symbolic, len(values))
    return tape, values


def _rnea(robot, theta, dtheta=None, ddtheta=None, gravity=None, f_tip=None) -> np.ndarray:
    """Recursive Newton–Euler over the batch; a None input counts as zero."""
    n = check_robot(robot).dof
    inputs = dict(dtheta=(dtheta, n), ddtheta=(ddtheta, n), gravity=(gravity, 3), f_tip=(f_tip, 6))
    return _evaluate(robot, _id_kernel, (n,), theta=(theta, n), **inputs)


def _id_kernel(k, sqrt, bases, dtheta, ddtheta, gravity, f_tip):
    return K.rnea(k, bases, dtheta, ddtheta, gravity, f_tip)


def _mass_kernel(k, sqrt, bases):
    return K.mass_matrix(k, bases)


def _fd_kernel(k, sqrt, bases, dtheta, tau, gravity, f_tip):
    h = K.rnea(k, bases, dtheta, [C.ZERO] * k.n, gravity, f_tip)
    return K.cholesky_solve(K.mass_matrix(k, bases), [t - x for t, x in zip(tau, h)], sqrt)


def _ke_kernel(k, sqrt, bases, dtheta):
    M = K.mass_matrix(k, bases)
    return [0.5 * C.dot(dtheta, [C.dot(row, dtheta) for row in M])]


_TAPED = (_id_kernel, _mass_kernel, _ke_kernel)  # kernels without branches on values (forward dynamics checks
# its pivots), which can therefore be recorded as a tape


def inverse_dynamics(robot, theta, dtheta, ddtheta, gravity=GRAVITY, f_tip=None) -> np.ndarray:
    """τ (..., n) = M(θ)θ̈ + c(θ, θ̇) + g(θ) + J_bᵀ f_tip, by recursive Newton–Euler in the link frames:

    V_i = Ad_{T_{i,i-1}} V_{i-1} + A_i θ̇_i,  V̇_i = Ad_{T_{i,i-1}} V̇_{i-1} + [V_i, A_i] θ̇_i + A_i θ̈_i
    (V_0 = 0, V̇_0 = (0, -g)); F_i = Ad_{T_{i+1,i}}ᵀ F_{i+1} + G_i V̇_i + {V_i, G_i V_i} (F_{n+1} = f_tip);
    τ_i = A_iᵀ F_i. A_i is joint i's screw in link frame {i}, T_{i,i-1} = exp(-[A_i]θ_i) M_{i,i-1}.
    """
    return _rnea(robot, theta, dtheta, ddtheta, gravity, f_tip)


def mass_matrix(robot, theta) -> np.ndarray:
    """M(θ) (..., n, n), symmetric positive definite: column j is inverse_dynamics with θ̈ = e_j,
    θ̇ = 0, g = 0, f_tip = 0."""
    n = check_robot(robot).dof
    return _evaluate(robot, _mass_kernel, (n, n), theta=(theta, n))


def coriolis_forces(robot, theta, dtheta) -> np.ndarray:
    """c(θ, θ̇) (..., n): the velocity-product torques, inverse_dynamics with θ̈ = 0, g = 0, f_tip = 0
    (MR's VelQuadraticForces)."""
    return _rnea(robot, theta, dtheta=dtheta)


def gravity_forces(robot, theta, gravity=GRAVITY) -> np.ndarray:
    """g(θ) (..., n): the torques that hold the chain still against gravity, ∂U/∂θ."""
    return _rnea(robot, theta, gravity=gravity)


def end_effector_forces(robot, theta, f_tip) -> np.ndarray:
    """J_b(θ)ᵀ f_tip (..., n): the torques that make the end-effector apply f_tip (end-effector frame)."""
    return _rnea(robot, theta, f_tip=f_tip)


def forward_dynamics(robot, theta, dtheta, tau, gravity=GRAVITY, f_tip=None) -> np.ndarray:
    """θ̈ (..., n) = M(θ)⁻¹ (τ - c(θ, θ̇) - g(θ) - J_bᵀ f_tip), solved by Cholesky."""
    n = check_robot(robot).dof
    return _evaluate(
        robot,
        _fd_kernel,
        (n,),
        theta=(theta, n),
        dtheta=(dtheta, n),
        tau=(tau, n),
        gravity=(gravity, 3),
        f_tip=(f_tip, 6),
    )


def kinetic_energy(robot, theta, dtheta) -> np.ndarray:
    """½ θ̇ᵀ M(θ) θ̇ (...)."""
    n = check_robot(robot).dof
    return _evaluate(robot, _ke_kernel, (1,), theta=(theta, n), dtheta=(dtheta, n))[..., 0]


def potential_energy(robot, theta, gravity=GRAVITY) -> np.ndarray:
    """U(θ) = -Σ_i m_i gᵀ c_i(θ), c_i the centre of mass of link i in the space frame (zero at the origin)."""
    robot = check_robot(robot)
    g = as_array(gravity, "gravity", (3,))
    T = robot.com_frames_at(theta)[..., :-1, :, :]
    c = np.einsum("...ij,...j->...i", T[..., :3, :3], robot.centers_of_mass) + T[..., :3, 3]
    return -np.einsum("i,...ij,...j->...", robot.masses, c, g)
