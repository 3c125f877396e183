<!-- stick-pull-v2: grasp the stick, hook it through the thermos handle, drag the thermos to the goal
     (cw10-tasks.md §3.5). -->
<mujoco model="stick_pull">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <default>
    <!-- The thermos: contype 0 / conaffinity 1 like the scenery, so it meets the stick and the gripper
         but not the table; only its base meets the table, for the cost of the drag (below).
         Its contacts win by priority and are stiff. A contact's softness scales with 1/mass, and the
         stick weighs 20 g: when the hand presses it down onto the 1 cm lower arm of the handle (the
         drag target is at table height), the fixture defaults let it sink through in ~1 episode in 5,
         the stick's own solref 0.02 / solimp 0.998 let it sink 8 mm, and solref 0.01 / solimp 0.998
         3 mm. -->
    <default class="thermos">
      <geom contype="0" conaffinity="1" priority="1" solref="0.01 1" solimp="0.998 0.998 0.001"
            rgba="0.25 0.3 0.35 1"/>
    </default>
  </default>
  <worldbody>
    <body name="stick" pos="-0.05 0.6 0.02">
      <joint name="stickjoint" type="free"/>
      <!-- 0.10 x 0.04 x 0.04 box, 20 g, inertia from the geom -->
      <geom name="stickGeom" class="object" type="box" size="0.05 0.02 0.02" mass="0.02" condim="4"
            solref="0.02 1" solimp="0.998 0.998 0.001" rgba="0.6 0.45 0.25 1"/>
      <site name="stick_end" pos="0.05 0 0" size="0.005"/>
    </body>
    <body name="thermos" pos="0.2 0.6 0">
      <!-- Two slides, x and y: the thermos cannot lift or tilt. The range +-0.2 is declared but not
           enforced (limited="false"), as MuJoCo 2.1 (t-DGR's mujoco-py) treats a range without
           limited="true". MuJoCo 2.2 would enforce it (autolimits) and then goals beyond x ~ 0.445
           cannot be reached: 98% instead of 100% expert success over 1000 episodes. -->
      <joint name="thermos_slidex" type="slide" axis="1 0 0" limited="false" range="-0.2 0.2" damping="1"
             armature="0.001"/>
      <joint name="thermos_slidey" type="slide" axis="0 1 0" limited="false" range="-0.2 0.2" damping="1"
             armature="0.001"/>
      <inertial pos="0 -0.01 0.15" mass="3.33" diaginertia="0.03 0.03 0.006"/>
      <!-- The base alone touches the table (contype 1), resting 0.5 mm into it with friction 0.019: the
           drag's cost. Sliding freely, dragging the thermos cost the hand nothing and the phase after the
           grasp was 27 % short of the original's; the slides' damping (1-60) or frictionloss (up to 150 N)
           do not move it. 0.019 is a calibration of that cost (phase 97 of the original's 102 steps); at
           0.025 the expert falls to 82 %, at 0.05 it never succeeds. -->
      <geom name="thermos_base" class="thermos" contype="1" friction="0.019 0.005 0.0001" type="cylinder"
            pos="0 0 0.0195" size="0.062 0.02"/>
      <geom name="thermos_body" class="thermos" type="cylinder" pos="0 0 0.14" size="0.06 0.1"
            rgba="0.6 0.65 0.7 1"/>
      <geom name="thermos_cap" class="thermos" type="cylinder" pos="0 0 0.285" size="0.0475 0.045"/>
      <!-- the handle loop on the -y side, in the plane x = body +- 0.01; its opening spans
           y = body - 0.13 .. -0.06 (up to the body's surface), z = 0.074 .. 0.19 -->
      <geom name="handle_bar" class="thermos" type="box" pos="0 -0.135 0.132" size="0.01 0.005 0.068"/>
      <geom name="handle_arm_low" class="thermos" type="box" pos="0 -0.09 0.069" size="0.01 0.04 0.005"/>
      <geom name="handle_arm_up" class="thermos" type="box" pos="0 -0.09 0.195" size="0.01 0.04 0.005"/>
      <site name="insertion" pos="0 -0.09 0.132" size="0.01" rgba="0.8 0.2 0.2 0.5"/>
    </body>
    <site name="goal" pos="0.4 0.5 0.02" size="0.02" rgba="0.2 0.8 0.2 0.5"/>
  </worldbody>
</mujoco>
