<?xml version="1.0"?>
<!-- R P R with a tilted prismatic axis; a side branch (a gripper finger) that the default chain skips. -->
<robot name="rpr">
  <link name="base"/><link name="column"/><link name="slider"/><link name="hand"/><link name="finger"/>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="column"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="column"/><child link="slider"/><origin xyz="0.1 0 0.3" rpy="0 0.4 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="twist" type="revolute">
    <parent link="slider"/><child link="hand"/><origin xyz="0.05 0 0" rpy="0 0 0.25"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="finger_joint" type="fixed">
    <parent link="slider"/><child link="finger"/><origin xyz="0 0.05 0"/>
  </joint>
</robot>
