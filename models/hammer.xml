<!-- hammer-v2: drive the nail into the block with the hammer (cw10-tasks.md §3.1). -->
<mujoco model="hammer">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <default>
    <default class="hammer">
      <!-- contype 1 touches the table, block and hand; conaffinity bit 2 also lets the nail touch it -->
      <geom type="cylinder" contype="1" conaffinity="3" condim="4" friction="1 0.005 0.0001" solref="0.01 1"
            solimp="0.99 0.99 0.01" rgba="0.5 0.35 0.2 1"/>
    </default>
    <default class="nail">
      <!-- contype 2 / conaffinity 0: only the hammer (conaffinity 3) touches the nail; it slides freely
           through the block's slot -->
      <geom type="cylinder" contype="2" conaffinity="0" condim="4" solref="0.01 1" solimp="0.99 0.99 0.01"
            rgba="0.75 0.75 0.8 1"/>
    </default>
  </default>
  <worldbody>
    <!-- frame at the centre of the handle, handle along x, head at +0.16 x. The handle carries a 0.5 mm
         contact margin: without any, the fingers often caught the handle above its equator with the hand
         more than 4 cm above the hammer; the expert then keeps pressing down (its phase 2) and deadlocks
         (94 % expert success; 99 % at 0.5 mm). The 3 mm margin of the scenes before issue 20 held the
         grip 0.06 wide of the original's (0.571 against 0.509); 0.5 mm gives 0.520. -->
    <body name="hammer" pos="0 0.45 0.03">
      <joint name="hammer_joint" type="free"/>
      <geom name="hammer_handle" class="hammer" type="capsule" margin="0.0005" size="0.02 0.14" zaxis="1 0 0"
            mass="0.1"/>
      <geom name="hammer_head" class="hammer" pos="0.16 0 0" size="0.026 0.025" zaxis="1 0 0" mass="0.2"
            rgba="0.3 0.3 0.3 1"/>
      <geom name="hammer_neck_r" class="hammer" pos="0.16 -0.026 0" size="0.02 0.015" zaxis="0 1 0" mass="0.1"
            rgba="0.3 0.3 0.3 1"/>
      <geom name="hammer_neck_l" class="hammer" pos="0.16 0.026 0" size="0.02 0.015" zaxis="0 1 0" mass="0.1"
            rgba="0.3 0.3 0.3 1"/>
      <geom name="hammer_face_r" class="hammer" pos="0.16 -0.056 0" size="0.038 0.016" zaxis="0 1 0" mass="0.3"
            rgba="0.3 0.3 0.3 1"/>
      <geom name="hammer_face_l" class="hammer" pos="0.16 0.056 0" size="0.038 0.016" zaxis="0 1 0" mass="0.3"
            rgba="0.3 0.3 0.3 1"/>
    </body>
    <!-- static block 0.2 x 0.2 x 0.22 centred on (0.24, 0.85), front face y = 0.75, with a slot
         0.032 wide (x 0.224..0.256) at z 0.096..0.124 running through it along y -->
    <body name="box" pos="0.24 0.85 0">
      <geom name="box_bottom" class="fixture" type="box" pos="0 0 0.048" size="0.1 0.1 0.048"/>
      <geom name="box_top" class="fixture" type="box" pos="0 0 0.172" size="0.1 0.1 0.048"/>
      <geom name="box_side_l" class="fixture" type="box" pos="-0.058 0 0.11" size="0.042 0.1 0.014"/>
      <geom name="box_side_r" class="fixture" type="box" pos="0.058 0 0.11" size="0.042 0.1 0.014"/>
    </body>
    <!-- the nail slides along +y through the slot; origin at (0.24, 0.64, 0.11) at q = 0 -->
    <body name="nail_link" pos="0.24 0.64 0.11">
      <joint name="NailSlideJoint" type="slide" axis="0 1 0" limited="true" range="0 0.1" damping="2"
             armature="0.001"/>
      <inertial pos="0 0.04 0" mass="0.089" diaginertia="1e-4 2e-5 1e-4"/>
      <geom name="nail_head" class="nail" size="0.03 0.009" zaxis="0 1 0" mass="0"/>
      <geom name="nail_shank" class="nail" pos="0 0.057 0" size="0.01 0.06" zaxis="0 1 0" mass="0"/>
    </body>
    <site name="goal" pos="0.24 0.74 0.11" size="0.01" rgba="0.2 0.8 0.2 0.5"/>
  </worldbody>
</mujoco>
