<!-- Simulator options and contact defaults shared by every CW10 scene (cw10-tasks.md §1.1). -->
<mujocoinclude>
  <compiler angle="radian" inertiafromgeom="auto" coordinate="local"/>
  <option timestep="0.0025" solver="Newton" iterations="50" tolerance="1e-10" jacobian="dense"
          cone="elliptic" integrator="Euler"/>
  <!-- Sized to these scenes instead of MuJoCo's 10 MB default stack and 500-row constraint buffers:
       creation takes ~0.1 ms instead of ~8 ms of page faults, and the buffers stay in cache. The
       memory tests check d->maxuse_stack against nstack, and a full buffer is reported as a fault. -->
  <size njmax="300" nconmax="80" nstack="20000"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <default>
    <geom friction="1 0.005 0.0001" condim="3" solref="0.02 1" solimp="0.9 0.95 0.001"/>
    <default class="fixture">
      <!-- static scenery: touched by the hand and objects, never by other scenery -->
      <geom contype="0" conaffinity="1" rgba="0.55 0.45 0.35 1"/>
    </default>
    <default class="object">
      <geom contype="1" conaffinity="1" condim="4" solref="0.01 1" solimp="0.99 0.99 0.01"
            rgba="0.2 0.4 0.8 1"/>
    </default>
  </default>
</mujocoinclude>
