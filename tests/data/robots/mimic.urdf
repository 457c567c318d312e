<?xml version="1.0"?>
<!-- A gripper whose second finger mimics the first: loading the chain through it is refused. -->
<robot name="mimic">
  <link name="base"/><link name="arm"/><link name="finger1"/><link name="finger2"/>
  <joint name="arm_joint" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="finger1_joint" type="prismatic">
    <parent link="arm"/><child link="finger1"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
  <joint name="finger2_joint" type="prismatic">
    <parent link="finger1"/><child link="finger2"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
    <mimic joint="finger1_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
