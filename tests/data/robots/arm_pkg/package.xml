<?xml version="1.0"?>
<package format="2">
  <name>arm_pkg</name>
  <version>0.0.1</version>
  <description>Test fixture for screwlab's URDF loader: a 3R arm with fixed joints in between.</description>
  <maintainer email="dev@example.com">screwlab</maintainer>
  <license>BSD-3-Clause</license>
</package>
