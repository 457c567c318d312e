<?xml version="1.0"?>
<!-- Links p and q are each other's parent: a cycle cut off from the root. -->
<robot name="cycle">
  <link name="root"/><link name="p"/><link name="q"/>
  <joint name="pq" type="fixed"><parent link="p"/><child link="q"/></joint>
  <joint name="qp" type="fixed"><parent link="q"/><child link="p"/></joint>
</robot>
