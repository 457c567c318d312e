# Adept (now Omron) Cobra 600 SCARA: R R P R, standard Denavit–Hartenberg table.
# Source: P. Corke, Robotics Toolbox for Python, model roboticstoolbox.models.DH.Cobra600
# (https://petercorke.github.io/robotics-toolbox-python/, companion to Corke, "Robotics, Vision and
# Control", Springer): d1 = 0.387 m, a1 = 0.325 m (inner link), a2 = 0.275 m (outer link), α2 = π,
# joint 3 prismatic with stroke 0 … 0.210 m (moving the tool down, since z2 points down), joint 4 the
# tool roll; joint limits ±50° and ±88° for joints 1 and 2 as given there.
# Assumption (not in the source, which gives no limit for joint 4): joint 4 limited to ±360°.
name: Cobra 600 SCARA
source: Corke, Robotics Toolbox for Python, models.DH.Cobra600
dh:
  convention: standard
  joints:
    - {name: shoulder, type: revolute,  a: 0.325, alpha: 0.0,               d: 0.387, limits: [-0.8726646259971648, 0.8726646259971648]}
    - {name: elbow,    type: revolute,  a: 0.275, alpha: 3.141592653589793, d: 0.0,   limits: [-1.53588974175501, 1.53588974175501]}
    - {name: quill,    type: prismatic, a: 0.0,   alpha: 0.0,               d: 0.0,   limits: [0.0, 0.210]}
    - {name: roll,     type: revolute,  a: 0.0,   alpha: 0.0,               d: 0.0,   limits: [-6.283185307179586, 6.283185307179586]}
