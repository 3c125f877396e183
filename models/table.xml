<!-- The table (top surface is the plane z = 0), its four retaining boards, the floor and the lights. -->
<mujocoinclude>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.45 0.42 0.38" rgb2="0.5 0.47 0.42"
             width="256" height="256"/>
    <material name="table" texture="grid" texrepeat="6 4"/>
  </asset>
  <worldbody>
    <light name="key" pos="0 0.3 1.5" dir="0 0.2 -1" directional="true"/>
    <!-- A plane, not a box: cylinders resting on a box get a single contact point and jump. -->
    <geom name="table_top" class="fixture" type="plane" pos="0 0.6 0" size="0.7 0.4 0.02" material="table"/>
    <geom name="wall_near" class="fixture" type="box" pos="0 0.21 0.06" size="0.7 0.01 0.06"/>
    <geom name="wall_far" class="fixture" type="box" pos="0 0.99 0.06" size="0.7 0.01 0.06"/>
    <geom name="wall_left" class="fixture" type="box" pos="-0.69 0.6 0.06" size="0.01 0.4 0.06"/>
    <geom name="wall_right" class="fixture" type="box" pos="0.69 0.6 0.06" size="0.01 0.4 0.06"/>
    <geom name="floor" class="fixture" type="plane" pos="0 0.6 -0.913" size="2 2 0.1" rgba="0.3 0.3 0.3 1"/>
  </worldbody>
</mujocoinclude>
