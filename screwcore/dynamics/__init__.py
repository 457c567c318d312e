"""Dynamics in screw form: spatial inertia, the Newton–Euler equation, serial-chain dynamics (of a Robot with
inertias), simulation."""

from .fixed_frame import LinkWrenches, link_wrenches
from .inertia import body_wrench, coadjoint_bracket, momentum, spatial_inertia
from .models import planar_3r_chain, ur5_chain
from .newton_euler import (
    coriolis_forces,
    end_effector_forces,
    forward_dynamics,
    gravity_forces,
    inverse_dynamics,
    kinetic_energy,
    mass_matrix,
    potential_energy,
)
from .simulation import Trajectory, simulate

__all__ = [
    "LinkWrenches",
    "Trajectory",
    "body_wrench",
    "coadjoint_bracket",
    "coriolis_forces",
    "end_effector_forces",
    "forward_dynamics",
    "gravity_forces",
    "inverse_dynamics",
    "kinetic_energy",
    "link_wrenches",
    "mass_matrix",
    "momentum",
    "planar_3r_chain",
    "potential_energy",
    "simulate",
    "spatial_inertia",
    "ur5_chain",
]
