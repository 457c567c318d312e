<!-- Included by arm6.xml: the joint class of the arm and its home keyframe. -->
<mujoco>
  <default>
    <default class="arm">
      <joint type="hinge" axis="0 1 0" range="-3.1 3.1"/>
    </default>
  </default>
  <keyframe>
    <key name="home" qpos="0 -1.2 1.5 -0.3 -1.5708 0"/>
  </keyframe>
</mujoco>
