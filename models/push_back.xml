<!-- push-back-v2: move the block back toward the robot (cw10-tasks.md §3.4). -->
<mujoco model="push_back">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="obj" pos="0 0.8 0.02">
      <joint name="objjoint" type="free"/>
      <geom name="objGeom" class="object" type="box" size="0.02 0.02 0.02" friction="2 0.1 0.002"/>
      <!-- the spec's diagonal inertia of 1e5: the block effectively cannot rotate -->
      <inertial pos="0 0 0" mass="0.75" diaginertia="100000 100000 100000"/>
    </body>
    <site name="goal" pos="0 0.65 0.02" size="0.02" rgba="0.2 0.8 0.2 0.5"/>
  </worldbody>
</mujoco>
