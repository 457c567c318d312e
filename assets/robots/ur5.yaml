# UR5, in product-of-exponentials form.
# Source: K. M. Lynch and F. C. Park, "Modern Robotics: Mechanics, Planning, and Control",
# Cambridge University Press, 2017, Example 4.5 (Figure 4.11): W1 = 0.109, W2 = 0.082,
# L1 = 0.425, L2 = 0.392, H1 = 0.089, H2 = 0.095 (metres). Joint limits: ±2π (UR5 datasheet).
name: UR5
source: Lynch & Park, Modern Robotics (2017), Example 4.5
frame: space
home:                                  # M = [[-1, 0, 0, L1+L2], [0, 0, 1, W1+W2], [0, 1, 0, H1-H2]]
  - [-1, 0, 0, 0.817]
  - [0, 0, 1, 0.191]
  - [0, 1, 0, -0.006]
  - [0, 0, 0, 1]
joints:                                # screw: (ω, v) with v = -ω × q
  - {name: shoulder_pan, type: revolute, screw: [0, 0, 1, 0, 0, 0], limits: [-6.283185307179586, 6.283185307179586]}
  - {name: shoulder_lift, type: revolute, screw: [0, 1, 0, -0.089, 0, 0], limits: [-6.283185307179586, 6.283185307179586]}
  - {name: elbow, type: revolute, screw: [0, 1, 0, -0.089, 0, 0.425], limits: [-6.283185307179586, 6.283185307179586]}
  - {name: wrist_1, type: revolute, screw: [0, 1, 0, -0.089, 0, 0.817], limits: [-6.283185307179586, 6.283185307179586]}
  - {name: wrist_2, type: revolute, screw: [0, 0, -1, -0.109, 0.817, 0], limits: [-6.283185307179586, 6.283185307179586]}
  - {name: wrist_3, type: revolute, screw: [0, 1, 0, 0.006, 0, 0.817], limits: [-6.283185307179586, 6.283185307179586]}
