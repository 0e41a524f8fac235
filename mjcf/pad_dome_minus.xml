<!--
  Pad model "dome" of the −y finger (included by fetch_gripper.xml; mjcf/README.md):
  one shallow ellipsoid, 60 x 26.4 mm, 1.5 mm deep (curvature radii 0.6 m along x and
  0.12 m along z at its apex), whose apex is the pad surface: one contact per pad at a
  well-defined place whatever the shape of the object.
-->
<mujoco>
  <geom name="pad_minus_dome" class="pad" type="ellipsoid" size="0.030 0.0015 0.0132" pos="0.001 -0.0015 0"/>
</mujoco>
