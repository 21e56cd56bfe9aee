<!--
  Dicone wheelset: two conical wheels on an axle (model card: models/README.md).
  Frame: x forward, y left, z up; the body origin is the wheelset centre of mass, at the
  nominal centred pose it coincides with the world origin (the track frame, inertial).
  Numbers here are placeholders for the viewer: wheelset_mj.model sets mass, inertia,
  geometry and suspension from the parameter set through mujoco.MjSpec.
  No geom collides: wheel-support forces come from contact_plugin's callback.
-->
<mujoco model="dicone_wheelset">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="wheelset">
      <joint armature="0" damping="0" stiffness="0" limited="false"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="steel" rgba="0.62 0.64 0.68 1"/>
    <material name="tread" rgba="0.35 0.35 0.38 1"/>
    <material name="marker" rgba="0.85 0.25 0.2 1"/>
  </asset>

  <worldbody>
    <body name="wheelset" childclass="wheelset" pos="0 0 0">
      <inertial pos="0 0 0" mass="1618" diaginertia="800 120 800"/>
      <!-- Joint chain: R = Rz(yaw) Rx(roll) Ry(spin); primary suspension as joint springs. -->
      <joint name="longitudinal" type="slide" axis="1 0 0"/>
      <joint name="lateral" type="slide" axis="0 1 0"/>
      <joint name="vertical" type="slide" axis="0 0 1"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <joint name="roll" type="hinge" axis="1 0 0"/>
      <joint name="spin" type="hinge" axis="0 1 0"/>
      <geom name="axle" class="visual" type="cylinder" size="0.08 0.85" euler="1.5707963 0 0" material="steel"/>
      <geom name="wheel_right" class="visual" type="cylinder" size="0.46 0.07" pos="0 -0.75 0" euler="1.5707963 0 0" material="tread"/>
      <geom name="wheel_left" class="visual" type="cylinder" size="0.46 0.07" pos="0 0.75 0" euler="1.5707963 0 0" material="tread"/>
      <geom name="spin_marker_right" class="visual" type="box" size="0.02 0.072 0.2" pos="0 -0.75 0.2" material="marker"/>
      <geom name="spin_marker_left" class="visual" type="box" size="0.02 0.072 0.2" pos="0 0.75 0.2" material="marker"/>
    </body>
  </worldbody>
</mujoco>
