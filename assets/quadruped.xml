<!--
  The quadruped of Teo & Abbass (2002), "Multi-Objectivity for Brain-Behavior Evolution of a
  Physically-Embodied Organism", in MJCF so that MuJoCo and Newton users can load the same creature.

  World frame Z-up, +x forward, +y left (the paper is Y-up: its 4 x 1 x 4 torso is 4 x 4 x 1 here).
  Body frames sit at the joint anchors; geoms sit at the box centres. q = 0 is the straight
  standing pose with the feet resting on the ground plane z = 0.
  Hip range [-1.57, 0]: negative swings the foot forward. Knee range [0, 1.57]: positive folds the
  lower limb back. Motors are velocity servos, torque = clamp(kv (u - qd), -30, 30), |u| <= 3 rad/s.
  The sandbox simulator reads sizes, masses, anchors, axes, ranges, kv, ctrlrange and forcerange
  from this file. Its world (ground friction, gravity) is the simulator's SimConfig; the friction
  and gravity here are for MuJoCo users, equal to SimConfig's defaults (tests/test_mujoco.py).
-->
<mujoco model="teo_abbass_quadruped">
  <compiler angle="radian" inertiafromgeom="true"/>
  <!-- cone="elliptic": with MuJoCo's default pyramidal friction cone at friction 20 the creature
       sinks through the floor (torso z = -1.0 after 500 steps in MuJoCo 4.0.1); with the elliptic
       cone it stands (tests/test_mujoco.py). The sandbox simulator ignores this option. -->
  <option timestep="0.00208333" gravity="0 0 -9.81" integrator="implicitfast" cone="elliptic"/>

  <default>
    <joint type="hinge" axis="0 1 0" limited="true"/>
    <geom type="box" contype="1" conaffinity="0" friction="20 0.005 0.0001"/>
    <velocity kv="50" ctrllimited="true" ctrlrange="-3 3" forcelimited="true" forcerange="-30 30"/>
  </default>

  <worldbody>
    <geom name="ground" type="plane" size="0 0 1" contype="0" conaffinity="1" friction="20 0.005 0.0001"/>
    <body name="torso" pos="0 0 2.5">
      <freejoint name="root"/>
      <geom name="torso" size="2 2 0.5" mass="1" rgba="0.75 0.75 0.78 1"/>

      <body name="FL_upper" pos="1.5 1.5 -0.5">
        <joint name="FL_hip" range="-1.57 0"/>
        <geom name="FL_upper" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.85 0.25 0.25 1"/>
        <body name="FL_lower" pos="0 0 -1">
          <joint name="FL_knee" range="0 1.57"/>
          <geom name="FL_lower" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.6 0.1 0.1 1"/>
          <site name="FL_touch" pos="0 0 -0.5" type="box" size="0.51 0.51 0.51"/>
        </body>
      </body>

      <body name="FR_upper" pos="1.5 -1.5 -0.5">
        <joint name="FR_hip" range="-1.57 0"/>
        <geom name="FR_upper" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.25 0.45 0.85 1"/>
        <body name="FR_lower" pos="0 0 -1">
          <joint name="FR_knee" range="0 1.57"/>
          <geom name="FR_lower" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.1 0.25 0.6 1"/>
          <site name="FR_touch" pos="0 0 -0.5" type="box" size="0.51 0.51 0.51"/>
        </body>
      </body>

      <body name="BL_upper" pos="-1.5 1.5 -0.5">
        <joint name="BL_hip" range="-1.57 0"/>
        <geom name="BL_upper" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.3 0.75 0.3 1"/>
        <body name="BL_lower" pos="0 0 -1">
          <joint name="BL_knee" range="0 1.57"/>
          <geom name="BL_lower" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.1 0.5 0.1 1"/>
          <site name="BL_touch" pos="0 0 -0.5" type="box" size="0.51 0.51 0.51"/>
        </body>
      </body>

      <body name="BR_upper" pos="-1.5 -1.5 -0.5">
        <joint name="BR_hip" range="-1.57 0"/>
        <geom name="BR_upper" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.9 0.7 0.2 1"/>
        <body name="BR_lower" pos="0 0 -1">
          <joint name="BR_knee" range="0 1.57"/>
          <geom name="BR_lower" pos="0 0 -0.5" size="0.5 0.5 0.5" mass="0.5" rgba="0.65 0.45 0.05 1"/>
          <site name="BR_touch" pos="0 0 -0.5" type="box" size="0.51 0.51 0.51"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <velocity name="FL_hip" joint="FL_hip"/>
    <velocity name="FL_knee" joint="FL_knee"/>
    <velocity name="FR_hip" joint="FR_hip"/>
    <velocity name="FR_knee" joint="FR_knee"/>
    <velocity name="BL_hip" joint="BL_hip"/>
    <velocity name="BL_knee" joint="BL_knee"/>
    <velocity name="BR_hip" joint="BR_hip"/>
    <velocity name="BR_knee" joint="BR_knee"/>
  </actuator>

  <sensor>
    <jointpos name="FL_hip" joint="FL_hip"/>
    <jointpos name="FL_knee" joint="FL_knee"/>
    <jointpos name="FR_hip" joint="FR_hip"/>
    <jointpos name="FR_knee" joint="FR_knee"/>
    <jointpos name="BL_hip" joint="BL_hip"/>
    <jointpos name="BL_knee" joint="BL_knee"/>
    <jointpos name="BR_hip" joint="BR_hip"/>
    <jointpos name="BR_knee" joint="BR_knee"/>
    <touch name="FL_touch" site="FL_touch"/>
    <touch name="FR_touch" site="FR_touch"/>
    <touch name="BL_touch" site="BL_touch"/>
    <touch name="BR_touch" site="BR_touch"/>
  </sensor>
</mujoco>
