<!--
  The pushgraspthrow work cell (robot, gripper, objects and basket are attached by sim/cell.py).

  World frame: origin at the robot base on the table top, x forward, z up; the table top is z = 0,
  the room's floor is 0.75 m below it.
  Workspace: a walled box in front of the robot, inner area x in [0.25, 0.65], y in [-0.2, 0.2],
  with 3 cm walls (the paper's "box-like" simulated workspace that keeps objects in).
  Camera "topdown": 0.75 m above the workspace centre looking straight down; image right is world -y
  and image up is world +x; vertical field of view 45 deg (Xtion-class, 58 x 45 deg at 4:3).
  Contact options are chosen so that grasps hold: elliptic friction cones, impratio 10 and a few
  noslip iterations (measured with the lift-and-shake test). Bodies at rest sleep (MuJoCo's
  island sleeping), which makes a cluttered cell several times cheaper to step.
-->
<mujoco model="pushgraspthrow_cell">
  <compiler angle="radian" autolimits="true"/>
  <!-- sleep: objects at rest stop costing solver time until something touches them -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10" noslip_iterations="3">
    <flag sleep="enable"/>
  </option>
  <size memory="8M"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
  </visual>

  <default>
    <default class="static">
      <geom contype="1" conaffinity="1" condim="3" friction="0.6 0.005 0.0001" group="0"/>
    </default>
  </default>

  <worldbody>
    <light name="key" pos="0.4 0.3 2.0" dir="-0.1 -0.1 -1" diffuse="0.8 0.8 0.8" castshadow="false"/>
    <light name="fill" pos="-1 -1 2.5" dir="0.3 0.3 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <!-- the room: what rolls off the table (balls, cans) stops on the floor's rolling friction or at
         the walls, inside the world bounds (sim/layout.py) -->
    <geom name="floor" class="static" type="plane" size="4 4 0.1" pos="0.5 0 -0.75" rgba="0.3 0.3 0.32 1"
          condim="6" friction="0.8 0.02 0.005"/>
    <geom name="room_wall_back" class="static" type="box" size="0.05 4 0.3" pos="-3.4 0 -0.45" rgba="0.6 0.6 0.62 1"/>
    <geom name="room_wall_front" class="static" type="box" size="0.05 4 0.3" pos="4.4 0 -0.45" rgba="0.6 0.6 0.62 1"/>
    <geom name="room_wall_left" class="static" type="box" size="4 0.05 0.3" pos="0.5 3.4 -0.45" rgba="0.6 0.6 0.62 1"/>
    <geom name="room_wall_right" class="static" type="box" size="4 0.05 0.3" pos="0.5 -3.4 -0.45" rgba="0.6 0.6 0.62 1"/>
    <geom name="table" class="static" type="box" size="1.5 1.3 0.02" pos="1.0 0 -0.02" rgba="0.82 0.76 0.66 1"/>
    <body name="workspace">
      <geom name="wall_back" class="static" type="box" size="0.01 0.21 0.015" pos="0.24 0 0.015" rgba="0.5 0.5 0.55 1"/>
      <geom name="wall_front" class="static" type="box" size="0.01 0.21 0.015" pos="0.66 0 0.015" rgba="0.5 0.5 0.55 1"/>
      <geom name="wall_left" class="static" type="box" size="0.21 0.01 0.015" pos="0.45 0.21 0.015" rgba="0.5 0.5 0.55 1"/>
      <geom name="wall_right" class="static" type="box" size="0.21 0.01 0.015" pos="0.45 -0.21 0.015" rgba="0.5 0.5 0.55 1"/>
    </body>
    <camera name="topdown" pos="0.45 0 0.75" xyaxes="0 -1 0 1 0 0" fovy="45"/>
    <camera name="overview" pos="2.3 -2.0 1.5" xyaxes="0.762 0.648 0 -0.241 0.283 0.928" fovy="50"/>
    <camera name="closeup" pos="1.3 -1.0 1.0" xyaxes="0.661 0.751 0 -0.387 0.34 0.857" fovy="45"/>
    <!-- the side of a throw: the robot at the left, baskets 1.0-1.6 m ahead at the right, the flight above -->
    <camera name="throw_side" pos="0.55 -3.0 1.05" xyaxes="1 0 0 0 0.18 0.984" fovy="42"/>
  </worldbody>
</mujoco>
