<?xml version="1.0"?>
<!-- A 3R arm with fixed joints between the moving ones, rotated origins, a tool link, a package://
     mesh (meshes/link.stl, found by searching upward for the package arm_pkg), primitives, a named
     material and one missing mesh (to be drawn as the link's collision box, with a warning). -->
<robot name="arm3">
  <material name="blue"><color rgba="0.1 0.2 0.8 1"/></material>
  <link name="world"/>
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.08" length="0.1"/></geometry><material name="blue"/></visual>
  </link>
  <link name="link1">
    <visual><origin xyz="0 0 0.1" rpy="0 0 0.3"/><geometry><mesh filename="package://arm_pkg/meshes/link.stl"/></geometry></visual>
  </link>
  <link name="spacer1">
    <visual><geometry><sphere radius="0.03"/></geometry></visual>
  </link>
  <link name="link2">
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963 0"/><geometry><mesh filename="package://arm_pkg/meshes/link.stl" scale="1 1 1.5"/></geometry></visual>
  </link>
  <link name="spacer2"/>
  <link name="link3">
    <visual><geometry><mesh filename="package://arm_pkg/meshes/missing.stl"/></geometry></visual>
    <collision><origin xyz="0.05 0 0"/><geometry><box size="0.1 0.03 0.03"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base"/><origin xyz="0.1 -0.2 0.05" rpy="0 0 0.5"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="spacer1_fixed" type="fixed">
    <parent link="link1"/><child link="spacer1"/><origin xyz="0 0.02 0.2" rpy="0.2 -0.1 0.4"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="spacer1"/><child link="link2"/><origin xyz="0.01 0 0.05" rpy="1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="spacer2_fixed" type="fixed">
    <parent link="link2"/><child link="spacer2"/><origin xyz="0.3 0 0" rpy="0 0 -0.3"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="spacer2"/><child link="link3"/><origin xyz="0.02 0.01 0" rpy="0 -0.7 0"/><axis xyz="0.6 0 0.8"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="link3"/><child link="tool"/><origin xyz="0.1 0 0" rpy="3.14159 0 0"/>
  </joint>
</robot>
