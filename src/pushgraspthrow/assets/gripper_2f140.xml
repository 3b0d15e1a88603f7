<!--
  A Robotiq 2F-140-class parallel gripper, written for pushgraspthrow.

  Two prismatic fingers close symmetrically along the gripper's local x axis: stroke 0..140 mm
  (opening = 0.14 - 2 * q, q = finger travel in [0, 0.07] m). The right finger follows the left by
  an equality constraint, as the real gripper's linkage does. One position actuator drives the
  left finger; its force limit is the grip force (10..125 N, set at run time through
  Gripper.grip_force). The closing speed (2F-140: up to 150 mm/s) is rate-limited by the
  controller. Mass ~1.0 kg. The frame's z axis is the approach direction; the "tcp" site is the
  centre between the pads, 0.185 m from the flange.
  Its weight is compensated like a payload setting on the real arm (gravcomp).
  Contact: pads use condim 4 (torsional friction) and high friction so that grasps hold in MuJoCo
  (with the scene's elliptic cones, impratio and noslip iterations; see tests/test_grasp_hold.py).
-->
<mujoco model="gripper_2f140">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="gripper">
      <geom contype="1" conaffinity="1" group="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.15 0.15 0.17 1"/>
      <joint type="slide" range="0 0.07" armature="0.01" damping="5"/>
      <default class="pad">
        <geom condim="4" friction="1.5 0.02 0.0002" solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.35 0.35 0.38 1" priority="1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="gripper_base" childclass="gripper" gravcomp="1">
      <inertial mass="0.8" pos="0 0 0.06" diaginertia="0.0025 0.0015 0.002"/>
      <geom name="coupling" type="cylinder" size="0.038 0.007" pos="0 0 0.007"/>
      <geom name="palm" type="box" size="0.1 0.035 0.05" pos="0 0 0.064"/>
      <site name="tcp" pos="0 0 0.185" size="0.004" rgba="0 1 0 0" group="5"/>
      <body name="left_finger" pos="0 0 0.114" gravcomp="1">
        <inertial mass="0.1" pos="0.088 0 0.045" diaginertia="0.0001 0.0001 0.00002"/>
        <joint name="left_finger_joint" axis="-1 0 0"/>
        <geom name="left_finger_geom" type="box" size="0.01 0.0125 0.045" pos="0.088 0 0.045"/>
        <geom name="left_pad" class="pad" type="box" size="0.004 0.012 0.022" pos="0.074 0 0.071"/>
      </body>
      <body name="right_finger" pos="0 0 0.114" gravcomp="1">
        <inertial mass="0.1" pos="-0.088 0 0.045" diaginertia="0.0001 0.0001 0.00002"/>
        <joint name="right_finger_joint" axis="1 0 0"/>
        <geom name="right_finger_geom" type="box" size="0.01 0.0125 0.045" pos="-0.088 0 0.045"/>
        <geom name="right_pad" class="pad" type="box" size="0.004 0.012 0.022" pos="-0.074 0 0.071"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="left_finger" body2="right_finger"/>
  </contact>

  <equality>
    <joint joint1="right_finger_joint" joint2="left_finger_joint" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <position name="gripper" joint="left_finger_joint" kp="3000" kv="60" ctrlrange="0 0.07" forcelimited="true" forcerange="-60 60"/>
  </actuator>
</mujoco>
