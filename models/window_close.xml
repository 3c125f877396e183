<!-- window-close-v2: slide the window pane shut in -x (cw10-tasks.md §3.9).
     The frame "window" is placed at W by writing its model body_pos. -->
<mujoco model="window_close">
  <include file="options.xml"/>
  <include file="table.xml"/>
  <include file="robot.xml"/>
  <worldbody>
    <body name="window" pos="0 0.8 0.2">
      <!-- frame: posts at x +-0.216, bottom slab 0.192 below W, rails at z +-0.166 -->
      <geom name="post_l" class="fixture" type="box" pos="-0.216 0 0" size="0.015 0.03 0.181"/>
      <geom name="post_r" class="fixture" type="box" pos="0.216 0 0" size="0.015 0.03 0.181"/>
      <geom name="slab" class="fixture" type="box" pos="0 0 -0.192" size="0.25 0.06 0.01"/>
      <geom name="rail_top" class="fixture" type="box" pos="0 0 0.166" size="0.201 0.03 0.015"/>
      <geom name="rail_bottom" class="fixture" type="box" pos="0 0 -0.166" size="0.201 0.03 0.015"/>
      <!-- fixed pane at W + (0.1, 0.013, 0); no joint, so it is part of the static frame -->
      <geom name="fixed_pane_glass" class="fixture" type="box" pos="0.1 0.013 0" size="0.1 0.003 0.15"
            rgba="0.6 0.75 0.9 0.4"/>
      <!-- sliding pane in the plane y = W - 0.013. Its geoms use contype 0 / conaffinity 1: they touch
           the hand, never the frame (the x slide and its range keep it in place). -->
      <body name="window_pane" pos="0 0 0">
        <joint name="window_slide" type="slide" axis="1 0 0" limited="true" range="0 0.2" damping="2"
               armature="0.001"/>
        <geom name="pane_glass" class="object" contype="0" conaffinity="1" type="box" pos="0 -0.013 0"
              size="0.09 0.003 0.14" mass="0.15" rgba="0.6 0.75 0.9 0.4"/>
        <geom name="pane_stile_l" class="object" contype="0" conaffinity="1" type="box" pos="-0.095 -0.013 0"
              size="0.005 0.006 0.15" mass="0.1" rgba="0.85 0.85 0.85 1"/>
        <geom name="pane_stile_r" class="object" contype="0" conaffinity="1" type="box" pos="0.095 -0.013 0"
              size="0.005 0.006 0.15" mass="0.1" rgba="0.85 0.85 0.85 1"/>
        <geom name="pane_rail_t" class="object" contype="0" conaffinity="1" type="box" pos="0 -0.013 0.145"
              size="0.09 0.006 0.005" mass="0.1" rgba="0.85 0.85 0.85 1"/>
        <geom name="pane_rail_b" class="object" contype="0" conaffinity="1" type="box" pos="0 -0.013 -0.145"
              size="0.09 0.006 0.005" mass="0.1" rgba="0.85 0.85 0.85 1"/>
        <!-- handle: a vertical bar joined to the pane by two stand-offs along y, with discs at the pane -->
        <geom name="handle_bar" class="object" contype="0" conaffinity="1" type="capsule" pos="-0.014 -0.095 0"
              size="0.008 0.045" mass="0.03" rgba="0.3 0.3 0.3 1"/>
        <geom name="handle_top" class="object" contype="0" conaffinity="1" type="capsule"
              pos="-0.014 -0.054 0.045" zaxis="0 1 0" size="0.008 0.035" mass="0.02" rgba="0.3 0.3 0.3 1"/>
        <geom name="handle_bottom" class="object" contype="0" conaffinity="1" type="capsule"
              pos="-0.014 -0.054 -0.045" zaxis="0 1 0" size="0.008 0.035" mass="0.02" rgba="0.3 0.3 0.3 1"/>
        <geom name="handle_disc_top" class="object" contype="0" conaffinity="1" type="cylinder"
              pos="-0.014 -0.021 0.045" zaxis="0 1 0" size="0.012 0.002" mass="0.009" rgba="0.3 0.3 0.3 1"/>
        <geom name="handle_disc_bottom" class="object" contype="0" conaffinity="1" type="cylinder"
              pos="-0.014 -0.021 -0.045" zaxis="0 1 0" size="0.012 0.002" mass="0.009" rgba="0.3 0.3 0.3 1"/>
        <site name="handleCloseStart" pos="0.01 -0.095 0" size="0.005" rgba="0.9 0.9 0.1 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
