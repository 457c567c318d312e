"""Time integration of a Robot's forward dynamics (classical 4th-order Runge–Kutta)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import as_array
from . import newton_euler as ne


@dataclass
class Trajectory:
    """t (steps + 1,); theta, dtheta (steps + 1, ..., n): the state at each time."""

    t: np.ndarray
    theta: np.ndarray
    dtheta: np.ndarray


def simulate(robot, theta0, dtheta0, tau, dt, steps, gravity=ne.GRAVITY, f_tip=None) -> Trajectory:
    """Integrate θ̈ = forward_dynamics(θ, θ̇, τ) from (θ0, θ̇0) with RK4 steps of dt.

    tau: a constant (..., n) array, or a function tau(t, theta, dtheta) -> (..., n) evaluated at
    each Runge–Kutta stage. gravity and f_tip are held constant.
    """
    n = ne.check_robot(robot).dof
    th = as_array(theta0, "theta0", (n,))
    dth = as_array(dtheta0, "dtheta0", (n,))
    dt = float(as_array(dt, "dt"))
    if not dt > 0:
        raise ValueError(f"dt must be positive, got {dt}")
    if int(steps) != steps or steps < 0:
        raise ValueError(f"steps must be a non-negative integer, got {steps}")
    steps = int(steps)
    g = as_array(gravity, "gravity", (3,))
    ft = None if f_tip is None else as_array(f_tip, "f_tip", (6,))
    if callable(tau):

        def torque(t, q, dq):
            return as_array(tau(t, q, dq), "tau(t, theta, dtheta)", (n,))
    else:
        tau_c = as_array(tau, "tau", (n,))

        def torque(t, q, dq):
            return tau_c

    shape = np.broadcast_shapes(th.shape, dth.shape, torque(0.0, th, dth).shape)
    th, dth = np.broadcast_to(th, shape).copy(), np.broadcast_to(dth, shape).copy()

    def f(t, q, dq):
        return dq, ne.forward_dynamics(robot, q, dq, torque(t, q, dq), g, ft)

    ts = dt * np.arange(steps + 1)
    out_th, out_dth = np.empty((steps + 1,) + shape), np.empty((steps + 1,) + shape)
    out_th[0], out_dth[0] = th, dth
    for s in range(steps):
        t = ts[s]
        k1q, k1v = f(t, th, dth)
        k2q, k2v = f(t + dt / 2, th + dt / 2 * k1q, dth + dt / 2 * k1v)
        k3q, k3v = f(t + dt / 2, th + dt / 2 * k2q, dth + dt / 2 * k2v)
        k4q, k4v = f(t + dt, th + dt * k3q, dth + dt * k3v)
        th = th + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        dth = dth + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        out_th[s + 1], out_dth[s + 1] = th, dth
    return Trajectory(ts, out_th, out_dth)
