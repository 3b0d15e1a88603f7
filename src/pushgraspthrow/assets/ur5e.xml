<!--
  UR5e arm, written for pushgraspthrow from Universal Robots' published kinematics and dynamics.

  Kinematics: standard DH table of the UR5e (theta_i is the joint angle):
      i   d_i [m]   a_i [m]   alpha_i
      1   0.1625    0         +pi/2
      2   0         -0.425    0
      3   0         -0.3922   0
      4   0.1333    0         +pi/2
      5   0.0997    0         -pi/2
      6   0.0996    0         0
  Body i is DH frame i-1 rotated by theta_i about its z axis, so every hinge axis is local z and
  each child body sits at Tz(d_i) Tx(a_i) Rx(alpha_i) of its parent. The zero configuration equals
  the real robot's zero (arm stretched out horizontally).
  Dynamics: link masses 3.761, 8.058, 2.846, 1.37, 1.3, 0.365 kg; centres of mass from UR's DH-frame
  table, moved into these body frames; diagonal inertias from solid-cylinder approximations.
  Joint torque limits 150/150/150/28/28/28 Nm; speed limit 180 deg/s (enforced by the trajectory
  planner, see sim/trajectory.py). Collision geometry is primitive (cylinders and capsules).
  Control: each joint has a position servo (kp) plus a velocity servo (kv) whose control is the
  reference velocity, i.e. a PD tracker with velocity feed-forward; gravity is compensated
  through the actuators (gravcomp + actuatorgravcomp), as the UR controller does.
  The flange site "attachment_site" has z out of the tool flange.
-->
<mujoco model="ur5e">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="ur5e">
      <joint axis="0 0 1" armature="0.1" damping="0.5" actuatorgravcomp="true"/>
      <geom contype="1" conaffinity="1" group="1" condim="3" friction="0.8 0.005 0.0001"/>
      <default class="ur5e_size3">
        <joint range="-6.2832 6.2832" actuatorfrcrange="-150 150"/>
      </default>
      <default class="ur5e_elbow">
        <joint range="-3.1416 3.1416" actuatorfrcrange="-150 150"/>
      </default>
      <default class="ur5e_size1">
        <joint range="-6.2832 6.2832" armature="0.05" actuatorfrcrange="-28 28"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="ur5e">
      <geom name="base_geom" type="cylinder" size="0.075 0.045" pos="0 0 0.045" rgba="0.25 0.25 0.28 1"/>
      <body name="shoulder_link" gravcomp="1">
        <inertial mass="3.761" pos="0 -0.00193 0.13689" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan" class="ur5e_size3"/>
        <geom name="shoulder_geom" type="cylinder" size="0.06 0.04" pos="0 0 0.135" rgba="0.55 0.65 0.75 1"/>
        <geom name="shoulder_cap" type="cylinder" size="0.06 0.07" pos="0 -0.01 0.1625" quat="0.7071068 0.7071068 0 0" rgba="0.55 0.65 0.75 1"/>
        <body name="upper_arm_link" pos="0 0 0.1625" quat="0.7071068 0.7071068 0 0" gravcomp="1">
          <inertial mass="8.058" pos="-0.2125 0 0.11336" diaginertia="0.0117 0.1272 0.1272"/>
          <joint name="shoulder_lift" class="ur5e_size3"/>
          <geom name="upper_arm_geom" type="capsule" size="0.054" fromto="-0.05 0 0.135 -0.375 0 0.135" rgba="0.78 0.78 0.8 1"/>
          <geom name="elbow_cap" type="cylinder" size="0.05 0.07" pos="-0.425 0 0.075" rgba="0.55 0.65 0.75 1"/>
          <body name="forearm_link" pos="-0.425 0 0" gravcomp="1">
            <inertial mass="2.846" pos="-0.2422 0 0.0265" diaginertia="0.00228 0.0376 0.0376"/>
            <joint name="elbow" class="ur5e_elbow"/>
            <geom name="forearm_geom" type="capsule" size="0.04" fromto="-0.05 0 0.02 -0.35 0 0.02" rgba="0.78 0.78 0.8 1"/>
            <body name="wrist_1_link" pos="-0.3922 0 0" gravcomp="1">
              <inertial mass="1.37" pos="0 -0.01634 0.1315" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="wrist_1" class="ur5e_size1"/>
              <geom name="wrist_1_geom" type="cylinder" size="0.045 0.05" pos="0 0 0.09" rgba="0.55 0.65 0.75 1"/>
              <body name="wrist_2_link" pos="0 0 0.1333" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                <inertial mass="1.3" pos="0 0.01634 0.0979" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="wrist_2" class="ur5e_size1"/>
                <geom name="wrist_2_geom" type="cylinder" size="0.045 0.04" pos="0 0 0.05" rgba="0.55 0.65 0.75 1"/>
                <body name="wrist_3_link" pos="0 0 0.0997" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                  <inertial mass="0.365" pos="0 0 0.09844" diaginertia="0.0000989 0.0000989 0.0001321"/>
                  <joint name="wrist_3" class="ur5e_size1"/>
                  <geom name="wrist_3_geom" type="cylinder" size="0.04 0.04" pos="0 0 0.055" rgba="0.25 0.25 0.28 1"/>
                  <site name="attachment_site" pos="0 0 0.0996" size="0.005" rgba="1 0 0 0" group="5"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- the base is welded to the world, so MuJoCo's parent-child filter does not apply to it -->
    <exclude body1="base" body2="shoulder_link"/>
  </contact>

  <!-- gains are set per actuator: an MJCF default class holds only one actuator default -->
  <actuator>
    <position name="shoulder_pan_pos" joint="shoulder_pan" kp="3000" ctrlrange="-6.2832 6.2832"/>
    <position name="shoulder_lift_pos" joint="shoulder_lift" kp="3000" ctrlrange="-6.2832 6.2832"/>
    <position name="elbow_pos" joint="elbow" kp="3000" ctrlrange="-3.1416 3.1416"/>
    <position name="wrist_1_pos" joint="wrist_1" kp="500" ctrlrange="-6.2832 6.2832"/>
    <position name="wrist_2_pos" joint="wrist_2" kp="500" ctrlrange="-6.2832 6.2832"/>
    <position name="wrist_3_pos" joint="wrist_3" kp="500" ctrlrange="-6.2832 6.2832"/>
    <velocity name="shoulder_pan_vel" joint="shoulder_pan" kv="300" ctrlrange="-3.1416 3.1416"/>
    <velocity name="shoulder_lift_vel" joint="shoulder_lift" kv="300" ctrlrange="-3.1416 3.1416"/>
    <velocity name="elbow_vel" joint="elbow" kv="300" ctrlrange="-3.1416 3.1416"/>
    <velocity name="wrist_1_vel" joint="wrist_1" kv="30" ctrlrange="-3.1416 3.1416"/>
    <velocity name="wrist_2_vel" joint="wrist_2" kv="30" ctrlrange="-3.1416 3.1416"/>
    <velocity name="wrist_3_vel" joint="wrist_3" kv="30" ctrlrange="-3.1416 3.1416"/>
  </actuator>
</mujoco>
