<!-- handle-press-side-v2: press a sideways lever down (cw10-tasks.md §3.6).
     The base "box" is placed at B by writing its model body_pos; its frame is world-aligned (the spec's
     +90 deg rotation is already folded into the world-frame geometry below). -->
<mujoco model="handle_press_side">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="box" pos="-0.3 0.7 0">
      <!-- housing: x in B +- 0.11, y in B +- 0.087, z 0..0.22, with a central slot (|y| < 0.035)
           that reaches only x = B + 0.055; a low foot block sits in the slot at x = B + 0.082 -->
      <geom name="housing_back" class="fixture" type="box" pos="-0.0275 0 0.11" size="0.0825 0.087 0.11"/>
      <geom name="housing_side_l" class="fixture" type="box" pos="0.0825 0.061 0.11" size="0.0275 0.026 0.11"/>
      <geom name="housing_side_r" class="fixture" type="box" pos="0.0825 -0.061 0.11" size="0.0275 0.026 0.11"/>
      <geom name="housing_foot" class="fixture" type="box" pos="0.082 0 0.015" size="0.027 0.035 0.015"/>
      <!-- lever: vertical slide. Its geoms use contype 0 / conaffinity 1, so they touch the hand but
           never the housing or the table (the slot clearance is 3 mm; the joint range does the work). -->
      <body name="handle_link" pos="0 0 0">
        <joint name="handle" type="slide" axis="0 0 1" limited="true" range="-0.1 0" damping="30"
               armature="0.001"/>
        <geom name="lever_arm" class="object" contype="0" conaffinity="1" type="box" pos="0.131 0 0.15"
              size="0.075 0.032 0.011" mass="0.001" rgba="0.8 0.2 0.2 1"/>
        <geom name="handleGeom" class="object" contype="0" conaffinity="1" type="cylinder"
              pos="0.216 0 0.15" zaxis="0 1 0" size="0.022 0.07" mass="0.001" rgba="0.8 0.2 0.2 1"/>
        <site name="handleStart" pos="0.216 0 0.172" size="0.005" rgba="0.9 0.9 0.1 1"/>
      </body>
      <site name="goalPress" pos="0.216 0 0.075" size="0.005" rgba="0.2 0.8 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
