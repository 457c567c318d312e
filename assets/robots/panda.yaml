# Franka Emika Panda (FR3's predecessor), 7 revolute joints, modified (Craig) Denavit–Hartenberg table.
# Source: Franka Emika, "Robot and interface specifications", Franka Control Interface (FCI)
# documentation, https://frankaemika.github.io/docs/control_parameters.html — section
# "Denavit–Hartenberg parameters" (a, d, α, θ per joint, plus the flange d = 0.107 m) and
# section "Limits for Panda" (joint position limits q_min, q_max in rad).
# Row i holds a_{i-1}, α_{i-1}, d_i as in Franka's table; θ_i = q_i (no offsets).
# Note: θ = 0 is outside joint 4's range [-3.0718, -0.0698]; the home pose M is the pose at θ = 0.
name: Franka Emika Panda
source: Franka FCI documentation, "Robot and interface specifications" (DH table and joint limits)
dh:
  convention: modified
  joints:
    - {name: panda_joint1, type: revolute, a: 0.0,     alpha: 0.0,                 d: 0.333, limits: [-2.8973, 2.8973]}
    - {name: panda_joint2, type: revolute, a: 0.0,     alpha: -1.5707963267948966, d: 0.0,   limits: [-1.7628, 1.7628]}
    - {name: panda_joint3, type: revolute, a: 0.0,     alpha: 1.5707963267948966,  d: 0.316, limits: [-2.8973, 2.8973]}
    - {name: panda_joint4, type: revolute, a: 0.0825,  alpha: 1.5707963267948966,  d: 0.0,   limits: [-3.0718, -0.0698]}
    - {name: panda_joint5, type: revolute, a: -0.0825, alpha: -1.5707963267948966, d: 0.384, limits: [-2.8973, 2.8973]}
    - {name: panda_joint6, type: revolute, a: 0.0,     alpha: 1.5707963267948966,  d: 0.0,   limits: [-0.0175, 3.7525]}
    - {name: panda_joint7, type: revolute, a: 0.088,   alpha: 1.5707963267948966,  d: 0.0,   limits: [-2.8973, 2.8973]}
  tool: {a: 0.0, alpha: 0.0, d: 0.107, theta: 0.0}   # the flange
