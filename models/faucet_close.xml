<!-- faucet-close-v2: rotate the faucet handle to the closed side (cw10-tasks.md §3.3).
     The base "faucetBase" is placed by writing its model body_pos. -->
<mujoco model="faucet_close">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="faucetBase" pos="0 0.8 0">
      <geom name="faucet_disc" class="fixture" type="cylinder" pos="0 0 0.009" size="0.046 0.009"
            rgba="0.7 0.7 0.75 1"/>
      <geom name="faucet_column" class="fixture" type="cylinder" pos="0 0 0.061" size="0.017 0.044"
            rgba="0.7 0.7 0.75 1"/>
      <!-- the rotating link: hinge about z at height 0.124. Its geoms use contype 0 / conaffinity 1,
           so they touch the hand but not the base they sit on. At angle 0 the arm points to -y. -->
      <body name="faucet_link" pos="0 0 0.124">
        <joint name="knob_Joint_1" type="hinge" axis="0 0 1" limited="true" range="-1.57 1.57" damping="2"
               armature="0.001"/>
        <geom name="faucet_head" class="object" contype="0" conaffinity="1" type="cylinder" size="0.032 0.02"
              mass="0.18" rgba="0.8 0.2 0.2 1"/>
        <geom name="faucet_stub" class="object" contype="0" conaffinity="1" type="cylinder" pos="0 -0.05 0"
              zaxis="0 1 0" size="0.012 0.021" mass="0.018" rgba="0.8 0.2 0.2 1"/>
        <geom name="faucet_handle" class="object" contype="0" conaffinity="1" type="capsule" pos="0 -0.12 0"
              zaxis="0 1 0" size="0.017 0.055" mass="0.07" rgba="0.8 0.2 0.2 1"/>
        <site name="handleStartClose" pos="0.015 -0.175 0" size="0.005" rgba="0.9 0.9 0.1 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
