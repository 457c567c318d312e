# Planar 3R arm in the x–y plane, links L1 = L2 = L3 = 1 m, all joints about z.
# Source: K. M. Lynch and F. C. Park, "Modern Robotics" (2017), Section 4.1.2 (the planar 3R
# open chain of Figure 4.2 / Example 4.1), with L1 = L2 = L3 = 1:
# S1 = (0,0,1, 0,0,0), S2 = (0,0,1, 0,-L1,0), S3 = (0,0,1, 0,-(L1+L2),0),
# M = [[1,0,0,L1+L2+L3],[0,1,0,0],[0,0,1,0],[0,0,0,1]].
name: Planar 3R
source: Lynch & Park, Modern Robotics (2017), Example 4.1 with L1 = L2 = L3 = 1 m
frame: space
home:
  - [1, 0, 0, 3]
  - [0, 1, 0, 0]
  - [0, 0, 1, 0]
  - [0, 0, 0, 1]
joints:
  - {name: joint1, type: revolute, screw: [0, 0, 1, 0, 0, 0], limits: [-3.141592653589793, 3.141592653589793]}
  - {name: joint2, type: revolute, screw: [0, 0, 1, 0, -1, 0], limits: [-3.141592653589793, 3.141592653589793]}
  - {name: joint3, type: revolute, screw: [0, 0, 1, 0, -2, 0], limits: [-3.141592653589793, 3.141592653589793]}
