<!--
  Wheelset on tangent track, seen in the track frame (inertial, translating at V with the
  vehicle): the rails are surfaces translating at -V, drawn as static bars. No collisions.
-->
<mujoco model="wheelset_on_track">
  <include file="wheelset.xml"/>
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <visual>
    <global azimuth="150" elevation="-20"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.25 0.3 0.35" rgb2="0.3 0.35 0.4" width="300" height="300"/>
    <material name="ground" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="rail" rgba="0.55 0.5 0.45 1"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 5" dir="0 0 -1" directional="true"/>
    <geom name="ground" type="plane" size="6 3 0.1" pos="0 0 -0.65" material="ground" contype="0" conaffinity="0"/>
    <geom name="rail_right" type="box" size="5 0.035 0.08" pos="0 -0.75 -0.54" material="rail" contype="0" conaffinity="0"/>
    <geom name="rail_left" type="box" size="5 0.035 0.08" pos="0 0.75 -0.54" material="rail" contype="0" conaffinity="0"/>
  </worldbody>
</mujoco>
