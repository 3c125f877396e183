<!-- peg-unplug-side-v2: pull the plug sideways out of the wall socket (cw10-tasks.md §3.10).
     The socket wall "box" is placed at B by writing its model body_pos. -->
<mujoco model="peg_unplug_side">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <!-- a slab 0.05 thick (x in B +- 0.025), 0.2 wide (y in B +- 0.1), z 0..0.199, with a square hole
         y in B +- 0.022, z 0.109..0.153, built from four boxes around the hole.
         The press fit (the plug's rear sphere r 0.03 in the 0.044 hole: 8 mm interference a side) is
         governed by the socket's contact parameters, which the spec leaves open. With priority 1 they
         override the plug's: a stiff impedance (0.9875) holds the plug firmly, so it does not drop when
         the gripper slips and re-grasps, and friction 0.5 lets it creep out under the expert's pull.
         Measured over 500 expert episodes: 100% success, mean 116.7 steps (72-176), against the spec's
         t-DGR 117 (71-170). Softer fits (MuJoCo's mixed defaults) pull out in ~72 steps, and the plug,
         half out, drops whenever the fingers slip (95%). -->
    <body name="box" pos="-0.2 0.7 0">
      <geom name="socket_left" class="fixture" priority="1" friction="0.5 0.005 0.0001" solref="0.01 1"
            solimp="0.9875 0.9875 0.01" type="box" pos="0 -0.061 0.0995" size="0.025 0.039 0.0995"/>
      <geom name="socket_right" class="fixture" priority="1" friction="0.5 0.005 0.0001" solref="0.01 1"
            solimp="0.9875 0.9875 0.01" type="box" pos="0 0.061 0.0995" size="0.025 0.039 0.0995"/>
      <geom name="socket_below" class="fixture" priority="1" friction="0.5 0.005 0.0001" solref="0.01 1"
            solimp="0.9875 0.9875 0.01" type="box" pos="0 0 0.0545" size="0.025 0.022 0.0545"/>
      <geom name="socket_above" class="fixture" priority="1" friction="0.5 0.005 0.0001" solref="0.01 1"
            solimp="0.9875 0.9875 0.01" type="box" pos="0 0 0.176" size="0.025 0.022 0.023"/>
    </body>
    <!-- the plug, its axis along x. Its XML pose is high above the table: during the hand reset
         (before placement) it falls freely and touches nothing, so no episode depends on where the
         previous one left the wall. place() then puts it in the socket. -->
    <body name="plug1" pos="0 0.6 3">
      <joint name="plug1_joint" type="free"/>
      <geom name="plug_rear" class="object" type="sphere" pos="-0.035 0 0" size="0.03" mass="0.05"
            friction="1 0.005 0.0001" rgba="0.8 0.2 0.2 1"/>
      <geom name="plug_flange" class="object" type="cylinder" pos="-0.013 0 0" zaxis="1 0 0" size="0.045 0.007"
            mass="0.01" friction="1 0.005 0.0001" rgba="0.8 0.2 0.2 1"/>
      <geom name="plug_body" class="object" type="box" pos="0.025 0 0" size="0.035 0.038 0.038" mass="0.01"
            friction="1 0.005 0.0001" rgba="0.8 0.2 0.2 1"/>
      <geom name="plug_front" class="object" type="sphere" pos="0.06 0 0" size="0.04" mass="0.01"
            friction="1 0.005 0.0001" rgba="0.8 0.2 0.2 1"/>
      <site name="pegHead" pos="-0.04 0 0" size="0.005" rgba="0.9 0.9 0.1 1"/>
      <site name="pegEnd" pos="0.04 0 0" size="0.005" rgba="0.9 0.9 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
