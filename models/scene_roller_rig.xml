<!--
  Wheelset on a roller rig: two crowned rollers of radius r_r on a common axis parallel to y,
  turning at Omega_r = V / r_r (analytic: the callback uses the surface velocity; the rollers
  are mocap bodies that wheelset_mj.model turns for the viewer). No collisions.
-->
<mujoco model="wheelset_on_roller_rig">
  <include file="wheelset.xml"/>
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>
  <visual>
    <global azimuth="150" elevation="-20"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.25 0.3 0.35" rgb2="0.3 0.35 0.4" width="300" height="300"/>
    <material name="ground" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="roller" rgba="0.5 0.52 0.58 1"/>
    <material name="roller_marker" rgba="0.9 0.75 0.2 1"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 5" dir="0 0 -1" directional="true"/>
    <geom name="ground" type="plane" size="6 3 0.1" pos="0 0 -2.4" material="ground" contype="0" conaffinity="0"/>
    <body name="rollers" pos="0 0 -1.36" mocap="true">
      <geom name="roller_right" type="cylinder" size="0.9 0.07" pos="0 -0.75 0" euler="1.5707963 0 0" material="roller" density="0" contype="0" conaffinity="0"/>
      <geom name="roller_left" type="cylinder" size="0.9 0.07" pos="0 0.75 0" euler="1.5707963 0 0" material="roller" density="0" contype="0" conaffinity="0"/>
      <geom name="roller_shaft" type="cylinder" size="0.1 0.8" euler="1.5707963 0 0" material="roller" density="0" contype="0" conaffinity="0"/>
      <geom name="roller_marker_right" type="box" size="0.03 0.072 0.4" pos="0 -0.75 0.45" material="roller_marker" density="0" contype="0" conaffinity="0"/>
      <geom name="roller_marker_left" type="box" size="0.03 0.072 0.4" pos="0 0.75 0.45" material="roller_marker" density="0" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
