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
    """Run kernel(model, scalar, **components) over the broadcast batch of the inputs.

    inputs: name -> (value or None, trailing length). Each input is split into its components
    (arrays of shape (N,), or Python floats for an unbatched input such as a constant gravity).
    """
    k = _model(robot)
    arrays = {name: None if v is None else as_array(v, name, (m,)) for name, (v, m) in inputs.items()}
    batch = np.broadcast_shapes(*[a.shape[:-1] for a in arrays.values() if a is not None])
    N = math.prod(batch)
    args = {}
    for name, a in arrays.items():
        if a is None:
            args[name] = [K.ZERO] * inputs[name][1]
        elif a.ndim == 1:
            args[name] = K.known_constants(a.tolist())
    if N <= FLOAT_LOOP_MAX:
        rows = []
        for j in range(N):
            for name, a in arrays.items():
                if a is not None and a.ndim > 1:
                    args[name] = np.broadcast_to(a, batch + a.shape[-1:]).reshape(N, -1)[j].tolist()
            rows.append(kernel(k, True, **args))
        return np.array(rows, dtype=np.float64).reshape(batch + out_shape)
    for name, a in arrays.items():
        if a is not None and a.ndim > 1:
            flat = np.broadcast_to(a, batch + a.shape[-1:]).reshape(N, -1)
            args[name] = [flat[:, j] for j in range(flat.shape[1])]  # strided views: no copy
    out = kernel(k, False, **args)
    result = np.empty((N,) + out_shape)
    for idx in np.ndindex(*out_shape):
        c = out
        for i in idx:
            c = c[i]
        result[(slice(None),) + idx] = c
    return result.reshape(batch + out_shape)


def _bases(k, scalar, theta):
    sin, cos, _ = K.functions(scalar)
    return k.bases(theta, sin, cos)


def _rnea(robot, theta, dtheta=None, ddtheta=None, gravity=None, f_tip=None) -> np.ndarray:
    """Recursive Newton–Euler over the batch; a None input counts as zero."""
    n = check_robot(robot).dof
    inputs = dict(dtheta=(dtheta, n), ddtheta=(ddtheta, n), gravity=(gravity, 3), f_tip=(f_tip, 6))
    return _evaluate(robot, _id_kernel, (n,), theta=(theta, n), **inputs)


def _id_kernel(k, scalar, theta, dtheta, ddtheta, gravity, f_tip):
    return K.rnea(k, _bases(k, scalar, theta), dtheta, ddtheta, gravity, f_tip)


def _mass_kernel(k, scalar, theta):
    return K.mass_matrix(k, _bases(k, scalar, theta))


def _fd_kernel(k, scalar, theta, dtheta, tau, gravity, f_tip):
    T = _bases(k, scalar, theta)
    h = K.rnea(k, T, dtheta, [K.ZERO] * k.n, gravity, f_tip)
    return K.cholesky_solve(K.mass_matrix(k, T), [t - x for t, x in zip(tau, h)], K.functions(scalar)[2])


def _ke_kernel(k, scalar, theta, dtheta):
    M = K.mass_matrix(k, _bases(k, scalar, theta))
    return [0.5 * K.dot(dtheta, [K.dot(row, dtheta) for row in M])]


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
