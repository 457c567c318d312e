"""Two robots with inertias: Modern Robotics' UR5 and a planar 3R arm of uniform rods."""

from __future__ import annotations

import numpy as np

from ..robots.model import Robot


def _frame(R, p) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def ur5_chain() -> Robot:
    """The UR5 with Modern Robotics' inertial parameters.

    Source: the UR5 model distributed with K. M. Lynch and F. C. Park, "Modern Robotics: Mechanics,
    Planning, and Control" (Cambridge University Press, 2017) and its course materials (the UR5
    simulated in the Chapter 8 dynamics exercises and the capstone project), whose link masses
    (kg) 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 are those of Universal Robots' UR5 description.
    Mlist: frame {i} relative to {i-1} at home; Glist = diag(Ixx, Iyy, Izz, m, m, m) in each link's
    centre-of-mass frame; Slist in the space frame. Its kinematics differ by up to about a
    millimetre from the rounded Example 4.5 numbers in assets/robots/ur5.yaml.
    """
    I3 = np.eye(3)
    Mlist = [
        _frame(I3, (0, 0, 0.089159)),
        _frame([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], (0.28, 0.13585, 0)),
        _frame(I3, (0, -0.1197, 0.395)),
        _frame([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], (0, 0, 0.14225)),
        _frame(I3, (0, 0.093, 0)),
        _frame(I3, (0, 0, 0.09465)),
        _frame([[1, 0, 0], [0, 0, 1], [0, -1, 0]], (0, 0.0823, 0)),
    ]
    Glist = [
        np.diag([0.010267495893, 0.010267495893, 0.00666, 3.7, 3.7, 3.7]),
        np.diag([0.22689067591, 0.22689067591, 0.0151074, 8.393, 8.393, 8.393]),
        np.diag([0.049443313556, 0.049443313556, 0.004095, 2.275, 2.275, 2.275]),
        np.diag([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        np.diag([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        np.diag([0.0171364731454, 0.0171364731454, 0.033822, 0.1879, 0.1879, 0.1879]),
    ]
    Slist = [
        [0, 0, 1, 0, 0, 0],
        [0, 1, 0, -0.089159, 0, 0],
        [0, 1, 0, -0.089159, 0, 0.425],
        [0, 1, 0, -0.089159, 0, 0.81725],
        [0, 0, -1, -0.10915, 0.81725, 0],
        [0, 1, 0, 0.005491, 0, 0.81725],
    ]
    names = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]
    limits = np.tile([-2 * np.pi, 2 * np.pi], (6, 1))  # ±2π, the UR5 datasheet's
    return Robot.from_mr(Slist, Mlist, Glist, name="UR5 (Modern Robotics' inertias)", joint_names=names, limits=limits)


def planar_3r_chain(length: float = 1.0, mass: float = 1.0) -> Robot:
    """A planar 3R arm in the x–y plane, joints about z at x = 0, L, 2L, three uniform thin rods of
    length L and mass m along x (centre of mass at each rod's middle, I_c = diag(0, mL²/12, mL²/12)),
    end-effector frame at x = 3L. Its kinematics are those of assets/robots/planar_3r.yaml for L = 1.
    Gravity in the plane of motion: pass gravity=(0, -9.81, 0)."""
    L, m = float(length), float(mass)
    if not (L > 0 and m > 0 and np.isfinite(L) and np.isfinite(m)):
        raise ValueError(f"length and mass must be positive and finite, got {length}, {mass}")
    I3 = np.eye(3)
    Mlist = [_frame(I3, (L / 2, 0, 0)), _frame(I3, (L, 0, 0)), _frame(I3, (L, 0, 0)), _frame(I3, (L / 2, 0, 0))]
    G = np.diag([0.0, m * L * L / 12, m * L * L / 12, m, m, m])
    Slist = [[0, 0, 1, 0, -i * L, 0] for i in range(3)]
    return Robot.from_mr(Slist, Mlist, [G, G, G], name=f"planar 3R (L = {L:g} m, m = {m:g} kg)")
