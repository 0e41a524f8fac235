<!--
  Pad model "grid" of the +y finger (included by fetch_gripper.xml; mjcf/README.md):
  5 x 3 boxes of 12 x 8.8 mm tiling the pad, their inner faces the pad surface.
-->
<mujoco>
  <geom name="pad_plus_grid00" class="pad_cell" pos="-0.023 0.002 -0.0088"/>
  <geom name="pad_plus_grid01" class="pad_cell" pos="-0.023 0.002 0"/>
  <geom name="pad_plus_grid02" class="pad_cell" pos="-0.023 0.002 0.0088"/>
  <geom name="pad_plus_grid03" class="pad_cell" pos="-0.011 0.002 -0.0088"/>
  <geom name="pad_plus_grid04" class="pad_cell" pos="-0.011 0.002 0"/>
  <geom name="pad_plus_grid05" class="pad_cell" pos="-0.011 0.002 0.0088"/>
  <geom name="pad_plus_grid06" class="pad_cell" pos="0.001 0.002 -0.0088"/>
  <geom name="pad_plus_grid07" class="pad_cell" pos="0.001 0.002 0"/>
  <geom name="pad_plus_grid08" class="pad_cell" pos="0.001 0.002 0.0088"/>
  <geom name="pad_plus_grid09" class="pad_cell" pos="0.013 0.002 -0.0088"/>
  <geom name="pad_plus_grid10" class="pad_cell" pos="0.013 0.002 0"/>
  <geom name="pad_plus_grid11" class="pad_cell" pos="0.013 0.002 0.0088"/>
  <geom name="pad_plus_grid12" class="pad_cell" pos="0.025 0.002 -0.0088"/>
  <geom name="pad_plus_grid13" class="pad_cell" pos="0.025 0.002 0"/>
  <geom name="pad_plus_grid14" class="pad_cell" pos="0.025 0.002 0.0088"/>
</mujoco>
