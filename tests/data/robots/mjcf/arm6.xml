<!-- A 6R arm with the UR5's dimensions of Modern Robotics Example 4.5 (W1 0.109, W2 0.082, L1 0.425, L2 0.392,
     H1 0.089, H2 0.095), its zero configuration that of the book; the joints' class (axis y, limits) comes from
     the included file, and the tool body's quaternion turns it as M does. Written for screwlab's tests. -->
<mujoco model="arm6">
  <compiler angle="radian"/>
  <include file="arm6_defaults.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="base_link">
      <geom type="cylinder" size="0.06 0.02" pos="0 0 0.02"/>
      <body name="shoulder_link">
        <joint name="shoulder_pan" class="arm" axis="0 0 1"/>
        <geom type="capsule" size="0.05" fromto="0 0 0 0 0 0.089"/>
        <body name="upper_arm_link" pos="0 0 0.089">
          <joint name="shoulder_lift" class="arm"/>
          <geom type="capsule" size="0.04" fromto="0 0 0 0.425 0 0"/>
          <body name="forearm_link" pos="0.425 0 0">
            <joint name="elbow" class="arm"/>
            <geom type="capsule" size="0.035" fromto="0 0 0 0.392 0 0"/>
            <body name="wrist_1_link" pos="0.392 0 0">
              <joint name="wrist_1" class="arm"/>
              <geom type="box" size="0.03 0.05 0.03" pos="0 0.05 0"/>
              <body name="wrist_2_link" pos="0 0.109 0">
                <joint name="wrist_2" class="arm" axis="0 0 -1"/>
                <geom type="cylinder" size="0.03 0.04" pos="0 0 -0.04"/>
                <body name="wrist_3_link" pos="0 0 -0.095">
                  <joint name="wrist_3" class="arm"/>
                  <geom type="sphere" size="0.03"/>
                  <body name="tool0" pos="0 0.082 0" quat="0 0 1 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
