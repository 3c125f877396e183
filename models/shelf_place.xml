<!-- shelf-place-v2: pick up the block and place it on the shelf's upper board (cw10-tasks.md §3.8). -->
<mujoco model="shelf_place">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="obj" pos="0 0.6 0.02">
      <joint name="objjoint" type="free"/>
      <!-- 4 cm cube, 10 g, inertia 1e5: it cannot rotate -->
      <geom name="objGeom" class="object" type="box" size="0.02 0.02 0.02" friction="2 0.1 0.002"/>
      <inertial pos="0 0 0" mass="0.01" diaginertia="100000 100000 100000"/>
    </body>
    <!-- Static shelf; place() moves it by writing model->body_pos (origin O on the table). -->
    <body name="shelf" pos="0 0.85 0">
      <geom name="shelf_side_l" class="fixture" type="box" pos="-0.11 0 0.32" size="0.01 0.1 0.32"/>
      <geom name="shelf_side_r" class="fixture" type="box" pos="0.11 0 0.32" size="0.01 0.1 0.32"/>
      <geom name="shelf_roof" class="fixture" type="box" pos="0 0 0.65" size="0.12 0.1 0.01"/>
      <geom name="shelf_back" class="fixture" type="box" pos="0 0.09 0.32" size="0.1 0.01 0.32"/>
      <geom name="shelf_plinth" class="fixture" type="box" pos="0 -0.015 0.021" size="0.1 0.095 0.021"/>
      <geom name="shelf_board_low" class="fixture" type="box" pos="0 -0.015 0.05" size="0.1 0.095 0.01"/>
      <geom name="shelf_board_up" class="fixture" type="box" pos="0 -0.015 0.24" size="0.1 0.095 0.01"/>
      <site name="goal" pos="0 0 0.3" size="0.02" rgba="0.2 0.8 0.2 0.5"/>
    </body>
  </worldbody>
</mujoco>
