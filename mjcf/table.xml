<!--
  The table for graspscore scenes: a plane whose top is z = 0 in the world, on a mocap body so
  that the hold protocol can move it away (mocap_pos) while the gripper holds the object.
  Its sliding friction is the table friction μ_t of the scene options, set after compiling.

  A plane (not a box) so that mesh objects rest on up to 3 contacts (plane–mesh) instead of the
  single contact of a mesh–box pair in MuJoCo 2.2.2. The plane's origin lies far from the
  scene: MuJoCo 2.2.2's broad phase pairs a plane on a moving (mocap) body with every body and
  again with every body whose bounding box contains the plane's origin, which would duplicate
  the object's table contacts. A plane is infinite, so only its height and normal matter; the
  box table_visual shows where the table is and does not collide.

  Clutter (boxes standing on the table) is composed into the marked place below, as a child
  body of the table: static, touching the gripper and the object like the table, and moving
  away with it in the hold protocol.
-->
<mujoco model="table">
  <worldbody>
    <body name="table" mocap="true" pos="0 0 0">
      <geom name="table_top" type="plane" pos="100 100 0" size="0.6 0.6 0.01" contype="2"
            conaffinity="5" condim="3" priority="2" friction="0.5 0.005 0.0001"
            solref="0.004 1" solimp="0.95 0.99 0.001" group="3" rgba="0.55 0.45 0.35 1"/>
      <!-- In a body of its own: the broad phase bounds each body by all of its geoms. -->
      <body name="table_visual">
        <geom name="table_visual" type="box" pos="0 0 -0.02" size="0.6 0.6 0.02" contype="0"
              conaffinity="0" rgba="0.55 0.45 0.35 1"/>
      </body>
      <!-- obstacles: the scene's clutter goes here (a body of boxes that moves with the table) -->
    </body>
  </worldbody>
</mujoco>
