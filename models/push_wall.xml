<!-- push-wall-v2: push the puck around a wall to a goal behind it (cw10-tasks.md §3.2). -->
<mujoco model="push_wall">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free"/>
      <geom name="objGeom" class="object" type="cylinder" size="0.02 0.02" friction="1 0.1 0.002"/>
      <inertial pos="0 0 0" mass="0.75" diaginertia="0.00088 0.00088 0.00088"/>
    </body>
    <!-- static wall: x in [-0.02, 0.22], y in [0.74, 0.76], 0.12 tall -->
    <body name="wall" pos="0.1 0.75 0.06">
      <geom name="wall_geom" class="fixture" type="box" size="0.12 0.01 0.06" rgba="0.7 0.3 0.3 1"/>
    </body>
    <site name="goal" pos="0 0.875 0.02" size="0.02" rgba="0.2 0.8 0.2 0.5"/>
  </worldbody>
</mujoco>
