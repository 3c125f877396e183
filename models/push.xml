<!-- push-v2: push the puck to the goal (cw10-tasks.md §3.7). -->
<mujoco model="push">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free"/>
      <geom name="objGeom" class="object" type="cylinder" size="0.02 0.02" friction="1 0.1 0.002"/>
      <inertial pos="0 0 0" mass="0.75" diaginertia="0.00088 0.00088 0.00088"/>
    </body>
    <site name="goal" pos="0 0.85 0.02" size="0.02" rgba="0.2 0.8 0.2 0.5"/>
  </worldbody>
</mujoco>
