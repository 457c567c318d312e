"""screwcore: exact, vectorized screw theory on numpy.

Twists V = (ω, v), wrenches F = (m, f), SI units, float64, Modern Robotics conventions.
Every function broadcasts over leading batch dimensions.
"""

from .kinematics import (
    IKResult,
    Manipulability,
    fk_body,
    fk_jacobian_space,
    fk_space,
    ik_body,
    ik_space,
    jacobian_body,
    jacobian_space,
    jacobian_tool,
    joint_torques,
    manipulability,
)
from .screws import (
    ScrewAxis,
    pitch,
    point_velocity,
    reciprocal_basis,
    reciprocal_product,
    screw_axis,
    transform_twist,
    transform_wrench,
    twist_from_screw,
    wrench_from_force,
)
from .se3 import ad, adjoint, exp_se3, exp_se3_series, hat, inv_se3, log_se3, vee
from .so3 import exp_so3, log_so3, skew, unskew

__all__ = [
    "IKResult",
    "Manipulability",
    "ScrewAxis",
    "ad",
    "adjoint",
    "exp_se3",
    "exp_se3_series",
    "exp_so3",
    "fk_body",
    "fk_jacobian_space",
    "fk_space",
    "hat",
    "ik_body",
    "ik_space",
    "inv_se3",
    "jacobian_body",
    "jacobian_space",
    "jacobian_tool",
    "joint_torques",
    "log_se3",
    "log_so3",
    "manipulability",
    "pitch",
    "point_velocity",
    "reciprocal_basis",
    "reciprocal_product",
    "screw_axis",
    "skew",
    "transform_twist",
    "transform_wrench",
    "twist_from_screw",
    "unskew",
    "vee",
    "wrench_from_force",
]

from .robots import Robot, RobotFileError, load_robot, shipped_robots  # noqa: E402

__all__ += ["Robot", "RobotFileError", "load_robot", "shipped_robots"]

from .dualquat import (  # noqa: E402
    decoupled_interp,
    dualquat_conj,
    dualquat_from_se3,
    dualquat_mul,
    dualquat_to_se3,
    sclerp,
    sclerp_axis,
)

__all__ += [
    "decoupled_interp",
    "dualquat_conj",
    "dualquat_from_se3",
    "dualquat_mul",
    "dualquat_to_se3",
    "sclerp",
    "sclerp_axis",
]

from .screw_systems import (  # noqa: E402
    Cylindroid,
    PencilScrews,
    ScrewSpan,
    ScrewSystemClass,
    classify_screws,
    cylindroid,
    cylindroid_screws,
    reciprocal_twists,
    reciprocal_wrenches,
    screw_span,
    twist_to_wrench,
    wrench_to_twist,
)

__all__ += [
    "Cylindroid",
    "PencilScrews",
    "ScrewSpan",
    "ScrewSystemClass",
    "classify_screws",
    "cylindroid",
    "cylindroid_screws",
    "reciprocal_twists",
    "reciprocal_wrenches",
    "screw_span",
    "twist_to_wrench",
    "wrench_to_twist",
]

from .parallel import (  # noqa: E402
    Singularity,
    StewartLegs,
    StewartPlatform,
    actuator_forces,
    leg_lengths,
    line_matrix,
    mobility,
    singularity_measure,
    stewart_legs,
    stewart_platform,
)

__all__ += [
    "Singularity",
    "StewartLegs",
    "StewartPlatform",
    "actuator_forces",
    "leg_lengths",
    "line_matrix",
    "mobility",
    "singularity_measure",
    "stewart_legs",
    "stewart_platform",
]

from .grasp import CONTACT_MODELS, Closure, contact_wrenches, force_closure, form_closure, grasp_map  # noqa: E402

__all__ += ["CONTACT_MODELS", "Closure", "contact_wrenches", "force_closure", "form_closure", "grasp_map"]

from .dynamics import (  # noqa: E402
    Chain,
    LinkWrenches,
    Trajectory,
    body_wrench,
    coadjoint_bracket,
    coriolis_forces,
    end_effector_forces,
    forward_dynamics,
    gravity_forces,
    inverse_dynamics,
    kinetic_energy,
    link_wrenches,
    mass_matrix,
    momentum,
    planar_3r_chain,
    potential_energy,
    simulate,
    spatial_inertia,
    ur5_chain,
)
from .dynamics import __all__ as _dynamics_all  # noqa: E402

__all__ += _dynamics_all
