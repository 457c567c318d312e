<?xml version="1.0"?>
<!-- The 6R arm of ../mjcf/arm6.xml as xacro (the UR5 of Modern Robotics Example 4.5); the tool's offset W2 is
     the argument tool_offset. Written for screwlab's tests. -->
<robot name="arm6" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="tool_offset" default="0.082"/>
  <xacro:include filename="arm6_macros.xacro"/>
  <xacro:property name="L1" value="0.425"/>
  <xacro:property name="L2" value="0.392"/>
  <link name="base_link"/>
  <xacro:segment name="shoulder_pan" parent="base_link" child="shoulder_link" xyz="0 0 0" axis="0 0 1"/>
  <xacro:segment name="shoulder_lift" parent="shoulder_link" child="upper_arm_link" xyz="0 0 0.089"/>
  <xacro:segment name="elbow" parent="upper_arm_link" child="forearm_link" xyz="${L1} 0 0"/>
  <xacro:segment name="wrist_1" parent="forearm_link" child="wrist_1_link" xyz="${L2} 0 0"/>
  <xacro:segment name="wrist_2" parent="wrist_1_link" child="wrist_2_link" xyz="0 0.109 0" axis="0 0 -1"/>
  <xacro:segment name="wrist_3" parent="wrist_2_link" child="wrist_3_link" xyz="0 0 -0.095"/>
  <link name="tool0"/>
  <joint name="tool_fixed" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 $(arg tool_offset) 0" rpy="${pi/2} 0 ${pi}"/>
  </joint>
</robot>
