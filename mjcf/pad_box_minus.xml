<!--
  Pad model "box" of the −y finger (included by fetch_gripper.xml; mjcf/README.md):
  one thin box over the whole pad, 60 x 26.4 x 4 mm, its inner face the pad surface.
-->
<mujoco>
  <geom name="pad_minus_box" class="pad" size="0.030 0.002 0.0132" pos="0.001 -0.002 0"/>
</mujoco>
