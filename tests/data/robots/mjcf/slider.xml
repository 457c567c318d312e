<!-- A hinge, a slide and a hinge in one body, then a hinge: bodies turned by quaternions and Euler angles that
     are not about the axes, a joint axis that is not unit and joint anchors off the body origins.
     Written for screwlab's tests. -->
<mujoco model="slider">
  <compiler angle="radian"/>
  <worldbody>
    <body name="column" pos="0.1 -0.2 0.3" quat="0.8 0.2 -0.4 0.4">
      <joint name="turn" type="hinge" axis="0.3 0.4 0.5" pos="0.05 0 0.1" range="-2 2"/>
      <geom type="cylinder" size="0.03 0.2"/>
      <body name="carriage" pos="0 0.15 0.25" quat="0.6 -0.3 0.5 0.55">
        <joint name="lift" type="slide" axis="0 0 1" range="0 0.4"/>
        <joint name="spin" type="hinge" axis="1 0 0" pos="0 0.02 0"/>
        <geom type="box" size="0.05 0.05 0.05"/>
        <body name="hand" pos="0.2 0 0" euler="0.3 0.2 0.1">
          <joint name="bend" type="hinge" axis="0 1 0" range="-1 1"/>
          <geom type="sphere" size="0.03"/>
          <body name="tip" pos="0.1 0 0.02"/>
        </body>
      </body>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0.2 0.1 0 -0.3"/>
  </keyframe>
</mujoco>
