<!-- A floating Sawyer-style two-finger gripper held by a mocap weld (floating-hand.md). Three slide
     joints translate the hand with its orientation fixed at +90 deg about y, as Meta-World's hand. The
     weld's solref/solimp reproduce the arm's sag (~4 mm) and lag (~4 cm at 1 cm/step) on a hand that
     has no arm links. The pads' contacts are the spec's (solimp width 0.01, no priority), which holds the
     objects as wide as the original's fingers do (issue 20). -->
<mujocoinclude>
  <!-- The arm's shape of response (runtime/include/tdgr/hand_tracking.hpp, issue 20): k_xyz b_xyz c_xyz
       r0 f_xyz h. Damping that grows by 2000 N s/m (x) and 6000 (y) per metre of reach beyond 0.7 from
       a shoulder 0.32 above the base, and a bias of +33 N in x and -4.4 N in z: the hand rests +6.1 mm in x
       and 4.8 mm low (the arm: +6.2, 5.7 low; -8.7 N gives that, but drops shelf-place's expert to 96 %).
       Fitted to the original scenes' episode and phase lengths. -->
  <custom><numeric name="hand_tracking" data="0 0 0 0 0 0 2000 6000 0 0.7 33 0 -4.4 0.32"/></custom>
  <worldbody>
    <body name="mocap" mocap="true" pos="0 0.6 0.2" quat="0.7071068 0 0.7071068 0"/>
    <body name="hand" pos="0 0.6 0.2" quat="0.7071068 0 0.7071068 0">
      <!-- axes in the hand frame: local z = world x, local y = world y, local -x = world z -->
      <joint name="hand_x" type="slide" axis="0 0 1"/>
      <joint name="hand_y" type="slide" axis="0 1 0"/>
      <joint name="hand_z" type="slide" axis="-1 0 0"/>
      <inertial pos="0 0 0" mass="2" diaginertia="0.01 0.01 0.01"/>
      <!-- a world-aligned frame for the gripper's parts -->
      <body name="gripper" quat="0.7071068 0 -0.7071068 0">
        <geom name="gripper_base" type="box" pos="0 0 0.0985" size="0.027 0.0365 0.0535" mass="0"
              rgba="0.15 0.15 0.15 1"/>
        <body name="rightclaw" pos="0 -0.05 0">
          <joint name="r_close" type="slide" axis="0 1 0" limited="true" range="0 0.04" armature="100"
                 damping="1000"/>
          <geom name="rightclaw_it" type="box" size="0.015 0.003 0.045" mass="0.1" condim="4" margin="0.001"
                solref="0.02 1" solimp="0.8 0.9 0.01" rgba="0.6 0.6 0.6 1"/>
          <geom name="rightpad_geom" type="box" pos="0 0.003 0" size="0.015 0.003 0.045" mass="0" condim="4"
                friction="2 0.1 0.002" solref="0.01 1" solimp="0.95 0.99 0.01"
                rgba="0.3 0.3 0.3 1"/>
          <site name="rightEndEffector" pos="0 0 -0.045" size="0.004"/>
        </body>
        <body name="leftclaw" pos="0 0.05 0">
          <joint name="l_close" type="slide" axis="0 1 0" limited="true" range="-0.03 0" armature="100"
                 damping="1000"/>
          <geom name="leftclaw_it" type="box" size="0.015 0.003 0.045" mass="0.1" condim="4" margin="0.001"
                solref="0.02 1" solimp="0.8 0.9 0.01" rgba="0.6 0.6 0.6 1"/>
          <geom name="leftpad_geom" type="box" pos="0 -0.003 0" size="0.015 0.003 0.045" mass="0" condim="4"
                friction="2 0.1 0.002" solref="0.01 1" solimp="0.95 0.99 0.01"
                rgba="0.3 0.3 0.3 1"/>
          <site name="leftEndEffector" pos="0 0 -0.045" size="0.004"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="mocap_weld" body1="mocap" body2="hand" relpose="0 0 0 1 0 0 0" solref="0.032 0.92"
          solimp="0.53 0.53 0.001 0.5 2"/>
  </equality>
  <actuator>
    <!-- targets of +-1 lie far outside the finger travel: the command works as a force -->
    <position name="r_close" joint="r_close" kp="400" ctrllimited="true" ctrlrange="-1 1"/>
    <position name="l_close" joint="l_close" kp="400" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujocoinclude>
