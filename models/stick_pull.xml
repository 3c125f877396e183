<!-- stick-pull-v2: grasp the stick, hook it through the thermos handle, drag the thermos to the goal
     (cw10-tasks.md §3.5). -->
<mujoco model="stick_pull">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="stick" pos="-0.05 0.6 0.02">
      <joint name="stickjoint" type="free"/>
      <geom name="stickGeom" class="object" type="box" size="0.05 0.02 0.02" mass="0.02" condim="4"
            solref="0.02 1" solimp="0.998 0.998 0.001" rgba="0.6 0.45 0.25 1"/>
      <site name="stick_end" pos="0.05 0 0" size="0.005"/>
    </body>
    <!-- The thermos slides in x and y only (it cannot lift or tilt). Its geoms are contype 0 /
         conaffinity 1 like the scenery: they meet the stick and the fingers but not the table, which
         could not push back on a body without a vertical degree of freedom anyway. -->
    <body name="thermos" pos="0.2 0.6 0">
      <joint name="thermos_slidex" type="slide" axis="1 0 0" limited="false" range="-0.2 0.2" damping="1"
             armature="0.001"/>
      <joint name="thermos_slidey" type="slide" axis="0 1 0" limited="false" range="-0.2 0.2" damping="1"
             armature="0.001"/>
      <inertial pos="0 -0.01 0.15" mass="3.33" diaginertia="0.03 0.03 0.006"/>
      <geom name="thermos_base" class="fixture" priority="1" solref="0.01 1" solimp="0.998 0.998 0.001" type="cylinder" pos="0 0 0.02" size="0.062 0.02"
            rgba="0.25 0.3 0.35 1"/>
      <geom name="thermos_body" class="fixture" priority="1" solref="0.01 1" solimp="0.998 0.998 0.001" type="cylinder" pos="0 0 0.14" size="0.06 0.1"
            rgba="0.6 0.65 0.7 1"/>
      <geom name="thermos_cap" class="fixture" priority="1" solref="0.01 1" solimp="0.998 0.998 0.001" type="cylinder" pos="0 0 0.285" size="0.0475 0.045"
            rgba="0.25 0.3 0.35 1"/>
      <!-- handle loop on the -y side, in the plane x = body +- 0.01 -->
      <geom name="handle_bar" class="fixture" priority="1" solref="0.01 1" solimp="0.998 0.998 0.001" type="box" pos="0 -0.135 0.132" size="0.01 0.005 0.068"
            rgba="0.25 0.3 0.35 1"/>
      <geom name="handle_arm_low" class="fixture" priority="1" solref="0.01 1" solimp="0.998 0.998 0.001" type="box" pos="0 -0.09 0.069" size="0.01 0.04 0.005"
            rgba="0.25 0.3 0.35 1"/>
      <geom name="handle_arm_up" class="fixture" priority="1" solref="0.01 1" solimp="0.998 0.998 0.001" type="box" pos="0 -0.09 0.195" size="0.01 0.04 0.005"
            rgba="0.25 0.3 0.35 1"/>
      <site name="insertion" pos="0 -0.09 0.132" size="0.01" rgba="0.8 0.2 0.2 0.5"/>
    </body>
    <site name="goal" pos="0.4 0.5 0.02" size="0.02" rgba="0.2 0.8 0.2 0.5"/>
  </worldbody>
</mujoco>
