"""Every tolerance screwcore decides with, once, with its reason.

A tolerance here is a threshold below which a computed number counts as zero (or a check as passed).
Each is used by name wherever that decision is made; function arguments called `tol` default to these.
"""

ORTHONORMAL = 1e-6
"""|RᵀR − I| and |last row − (0, 0, 0, 1)| of an input transform: inputs are often written with 4–6 digits
(rpy from a file, a rotation typed by hand), which leaves 1e-7-sized residues; 1e-6 refuses anything that
is visibly not a rotation while accepting those."""

SINGULAR = 1e-8
"""The one rule for a singular Jacobian (manipulability, configuration, lint, singularity reports, the app's
readouts): J (6, n) is singular when its rank is below min(6, n), the rank counting the singular values
above SINGULAR of Ĵ, J with every column scaled to unit length (a column shorter than SINGULAR is a zero
twist). Scaling the columns makes the rule independent of units and of how long each screw is; 1e-8 is
about 10⁷ times the rounding of a column computed through a chain of products (≈ 1e-15), and 10⁴–10⁶
times below the σ_min of poses a slider step (0.01 rad, 1 mm) away from a singularity."""

ZERO_ROTATION = 1e-12
"""|ω| ≤ ZERO_ROTATION·|V| counts as ω = 0 (a pure translation, pitch ∞): a prismatic screw computed from
rotated axes keeps ω-residues of rounding size (1e-16 relative), a real rotation is never that small."""

SPAN = 1e-9
"""Rank of a screw set (screw_span, reciprocal bases, classify_screws): singular values above
SPAN·max(1, σ_max) count. Screws given to 9+ digits keep their rank; rounding residues of 1e-15 do not."""

SPAN_ROTATION = 1e-7
"""Rank of the ω parts of a 2-system's basis (cylindroid, classify_screws): the basis comes from an SVD of
the screws, so its ω rows carry residues of about SPAN·|v|; 1e-7 stays clear above them."""

CLOSURE = 1e-9
"""force_closure: the linear program's margin d* must exceed this to count as closed (simplex residues are
around 1e-12 on unit wrenches)."""

LINT = 1e-6
"""Screw lint on a robot file: |ω| = 1, pitch 0, |v| = 1 for a prismatic joint, M ∈ SE(3), and the geometry
of a dependent set (parallel, meeting, coplanar axes). Files give 4–6 digits (URDF rpy, DH tables), so
their unit axes carry 1e-7-sized residues that are not mistakes."""

NULL_SUPPORT = 1e-6
"""A joint belongs to the null space of J (for chains too long for the subset search) when its entry in a
unit null vector exceeds this."""

INERTIA = 1e-9
"""A spatial inertia must be symmetric and positive semidefinite to this fraction of its largest entry
(inertias computed from CAD carry relative rounding of 1e-12–1e-15)."""

MASS_MATRIX = 1e-12
"""forward_dynamics: a Cholesky pivot below this fraction of its diagonal entry means M(θ) is singular
(a link with no inertia about its own joint); rounding leaves pivots at 1e-16 relative."""

MODEL_ZERO = 1e-15
"""Entries of a chain's constants (link screws, frames) below this fraction of their array's scale are
rounding residue and are made exact zeros, so that the dynamics kernel skips them."""

FIELD_ZERO = 1e-9
"""A helical field's points moving slower than this fraction of the fastest are on the axis: not drawn."""

REAL_PART = 1e-12
"""A dual quaternion whose real part is shorter than this is not a rigid motion."""

COMPARE = 1e-6
"""compare_robots: two models of one robot disagree at a joint when the angle between its axes (rad), the
distance between its lines (m) or its pitches (m/rad) differ by more, and their end-effectors when a pose
error over the samples does. Like LINT: a DH table and a URDF written to 4–6 digits differ by 1e-7-sized
residues that are not disagreements, while a millimetre or a milliradian is."""

PARALLEL = 1e-12
"""Two unit directions whose cross product is shorter than this are parallel (line_distance then measures
between parallel lines; clip_line treats a direction component this small as parallel to that face)."""
