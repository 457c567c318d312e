<?xml version="1.0"?>
<!-- Included by arm6.urdf.xacro: one revolute joint and its child link. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="segment" params="name parent child xyz axis:='0 1 0'">
    <link name="${child}">
      <visual><geometry><sphere radius="0.03"/></geometry></visual>
    </link>
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/><child link="${child}"/>
      <origin xyz="${xyz}"/><axis xyz="${axis}"/>
      <limit lower="-3.1" upper="3.1" effort="10" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
