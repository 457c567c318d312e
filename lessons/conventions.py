"""The course's conventions: one symbol, one meaning (the page "Conventions and symbols" shows this table).

SYMBOLS holds (LaTeX symbol, meaning, id of the lesson that introduces it); every lesson writes these
letters with these meanings only. FORBIDDEN lists the old double meanings the tests look for in lesson text.
"""

from __future__ import annotations

from . import catalog

SYMBOLS: tuple[tuple[str, str, tuple[tuple[str, str, str], ...]], ...] = (
    (
        "Frames and poses",
        "",
        (
            (r"\{s\}, \{b\}", "the fixed (space) frame; a body or tool frame", "chasles"),
            (r"T = (R, p),\ T_{ab}", "a pose (a 4×4 matrix); the pose of frame {b} seen from frame {a}", "chasles"),
            (r"R", "a rotation matrix (3×3)", "chasles"),
            (r"p", "a position: a point, or a frame's origin (points are always lower case)", "chasles"),
            (r"q", "a point on a screw axis (the one nearest the origin, when so said)", "twists"),
            (r"I", "the identity matrix", "chasles"),
            (r"t", "time (s), or the fraction of a motion from 0 to 1", "chasles"),
        ),
    ),
    (
        "Motion",
        "",
        (
            (
                r"V = (\omega, v)",
                "a twist: the angular velocity $\\omega$ (rad/s) first, then $v$, the velocity (m/s) of "
                "the body point passing through the origin",
                "twists",
            ),
            (r"\hat\omega,\ \hat s", "the unit direction of a screw axis", "twists"),
            (r"h", "the pitch of a screw: m/rad for a twist, m for a wrench", "chasles"),
            (r"\theta,\ \dot\theta,\ \ddot\theta", "an angle (rad); joint angles, rates, accelerations", "chasles"),
            (
                r"d",
                "a distance along a screw's axis or across to another axis: the slide of a screw motion, the "
                "distance between two axes along their common normal (m)",
                "chasles",
            ),
            (
                r"S,\ S\theta",
                "a unit screw ($\\omega$ of length 1, or $\\omega = 0$ and $v$ of length 1); exponential coordinates",
                "exponential",
            ),
            (
                r"\lbrack\omega\rbrack,\ \lbrack V\rbrack",
                "the skew matrix of ω; the 4×4 matrix of a twist",
                "exponential",
            ),
            (r"e^{[S]\theta},\ \log T", "the exponential map and its inverse, the logarithm", "exponential"),
            (r"\mathrm{Ad}_T", r"the adjoint of a pose: $V_a = \mathrm{Ad}_{T_{ab}} V_b$", "adjoint"),
            (
                r"\mathrm{ad}_V,\ \lbrack V_1, V_2\rbrack",
                r"the bracket's 6×6 matrix, $\lbrack V_1, V_2\rbrack = \mathrm{ad}_{V_1} V_2$",
                "lines-brackets",
            ),
            (
                r"\{V, H\}",
                r"the co-adjoint bracket $-\mathrm{ad}_V^{\mathsf T} H$, acting on a wrench or a momentum",
                "rigid-body-dynamics",
            ),
        ),
    ),
    (
        "Robots",
        "",
        (
            (r"n", "the number of joints of an arm", "poe"),
            (r"S_i,\ B_i", "joint i's screw at home, in the space frame; in the tool frame", "poe"),
            (r"M", "the tool's home pose (every joint at zero); nothing else", "poe"),
            (
                r"J,\ J_s,\ J_b",
                "a Jacobian (space, body): its columns are the current joint screws; nothing else",
                "jacobian",
            ),
            (r"\ell_i", "the link lengths of the planar arms (m)", "poe"),
        ),
    ),
    (
        "Forces",
        "",
        (
            (
                r"F = (m, f)",
                "a wrench: its moment m about the origin (N·m) first, then the force f (N); W is never a wrench",
                "wrenches",
            ),
            (r"c", "a couple: the moment of a pure couple (N·m)", "wrenches"),
            (r"\tau", "joint torques (N·m; forces, N, for prismatic joints)", "statics"),
            (r"V\circ F", r"the reciprocal product $\omega\cdot m + v\cdot f$", "power-reciprocity"),
            (r"P", r"power, $P = V\circ F$ (W); never a point or a momentum", "power-reciprocity"),
        ),
    ),
    (
        "Dynamics",
        "In lessons 16–18 only, m is also a body's mass (kg), as in Modern Robotics: no formula there names a "
        "wrench's moment m. This is the one letter with two jobs.",
        (
            (
                r"N",
                "the spatial inertia (6×6) of a body, in the frame its twist is written in; never a count",
                "rigid-body-dynamics",
            ),
            (
                r"I_c,\ r_c",
                "the rotational inertia about the centre of mass (3×3); the centre of mass",
                "rigid-body-dynamics",
            ),
            (
                r"H = NV",
                r"momentum: the angular momentum about the origin $H_\omega$ first, then the linear momentum $H_v$",
                "rigid-body-dynamics",
            ),
            (r"D(\theta)", "the mass matrix (n×n)", "chain-dynamics"),
            (
                r"\tau_c(\theta, \dot\theta),\ \tau_g(\theta)",
                "the velocity-product torques; the gravity torques",
                "chain-dynamics",
            ),
            (r"g", "the gravitational acceleration: a vector, or its size 9.81 m/s²; nothing else", "chain-dynamics"),
            (r"K,\ U", "kinetic and potential energy (J)", "chain-dynamics"),
            (r"s_i,\ \dot s_i", "link i's twist and its rate of change, in the fixed frame", "chain-dynamics"),
        ),
    ),
    (
        "Grasps and parallel mechanisms",
        r"Grübler–Kutzbach counts are written in words: "
        r"$\mathrm{dof} = \lambda(\text{links} - 1 - \text{joints}) + \sum_i f_i$.",
        (
            (r"G", "the grasp map: its columns are the contacts' primitive wrenches", "grasping"),
            (r"\mu", "the friction coefficient", "grasping"),
            (r"L", "a parallel platform's line matrix: its columns are the legs' unit wrenches", "stewart-platform"),
            (r"l_i,\ u_i", "leg lengths (m); the legs' unit directions", "stewart-platform"),
        ),
    ),
)

# Old double meanings (issue 17) that must not come back: a LaTeX pattern and what to write instead.
FORBIDDEN = (
    (r"M(\theta)", "the mass matrix is D(θ)"),
    (r"M_{", "mass-matrix entries are D_ij (M is the home pose)"),
    (r"g(\theta)", "the gravity torques are τ_g(θ)"),
    (r"c(\theta", "the velocity-product torques are τ_c(θ, θ̇)"),
    (r"P = NV", "momentum is H = NV (P is power)"),
    (r"P = N V", "momentum is H = NV (P is power)"),
    (r"(J, l)", "momentum is (H_ω, H_v) (J is a Jacobian)"),
    (r"J_x", "angular momentum is H_ω (J is a Jacobian)"),
    (r"v_P", "points are lower case: v_p"),
    (r"P_i", "points are lower case (the platform points are p̄_i)"),
    (r"W_b", "a wrench is F, never W"),
    (r"W = ", "a wrench is F, never W"),
    (r"N - 1 - J", "Grübler counts are written in words (links, joints)"),
    (r"M = 6(", "mobility is written dof (M is the home pose)"),
    (r"M = \lambda", "mobility is written dof (M is the home pose)"),
)


COLOURS = (
    "**Colours.** A screw axis is coloured by its pitch class in every scene: blue for pitch 0 (a turn, a force "
    "on a line), orange for a positive and purple for a negative pitch, green for an infinite pitch (a translation, "
    "a couple), then drawn as a direction only. Angular velocity $\\omega$ is red and the velocity $v$ blue; a force "
    "is red and a couple purple. Where a lesson's text names another colour for an object, that object is drawn in it."
)


def markdown() -> str:
    """The conventions page: one table per topic, symbols as LaTeX, each with the lesson that introduces it."""
    parts = [
        "**Conventions.** Twists $V = (\\omega, v)$ and wrenches $F = (m, f)$ put the angular part first. SI "
        "units, angles in radians (type `60 deg` to give degrees). Screws, home poses and Jacobians follow "
        "Modern Robotics (Lynch and Park): $S_i$, $B_i$, $M$, $J_s$, $J_b$. Every symbol below has one meaning in "
        "the whole course; letters used inside one lesson only are defined where they appear."
    ]
    for title, note, rows in SYMBOLS:
        lines = [f"**{title}**", "", "| symbol | meaning | from |", "|---|---|---|"]
        for tex, meaning, lesson_id in rows:
            cls = catalog.get(lesson_id)
            lines.append(f"| ${tex}$ | {meaning} | {cls.number}. {cls.title} |")
        if note:
            lines += ["", note]
        parts.append("\n".join(lines))
    parts.append(COLOURS)
    return "\n\n".join(parts)
