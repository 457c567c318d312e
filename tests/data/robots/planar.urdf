<?xml version="1.0"?>
<robot name="planar">
  <link name="floor"/><link name="cart"/>
  <joint name="glide" type="planar"><parent link="floor"/><child link="cart"/><axis xyz="0 0 1"/></joint>
</robot>
