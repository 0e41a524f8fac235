<!--
  Fetch parallel-jaw gripper for graspscore, built from boxes after the public
  fetch_description URDF (see DESIGN.md, "The Fetch gripper").

  Frames: the body gripper_link is the gripper frame G: origin at the grasp centre (between
  the pads' inner faces), +x approach, +y closing axis, +z = x × y.

  The hand floats: gripper_link has a free joint and follows the mocap body hand_mocap
  through a weld. The two fingers slide along ±y (0–0.05 m each), are coupled by a joint
  equality (one leadscrew on the real hand, so the object ends centred) and are driven by one
  force-limited actuator on the opening tendon (opening = sum of both finger travels); its
  force limit is the squeeze force, set from the gripper spec (100 N).

  Each finger includes its pad from a file of its own: pad_dome_<side>.xml as written here
  (the default; torsional friction (2/3)·μ·a for μ 0.8 and a 1 mm patch), pad_box_<side>.xml
  or pad_grid_<side>.xml when mjcf/scene.cc composes a scene with another pad model; it also
  sets the friction from the object. mjcf/README.md explains each setting.

  Collision categories (contype bit / conaffinity): gripper 1 / table+object (6),
  table 2 / gripper+object (5), object 4 / gripper+table (3). Gripper geoms never collide
  with each other. Priorities pick whose contact parameters apply: table 2 > gripper 1 >
  object 0.
-->
<mujoco model="fetch_gripper">
  <compiler angle="radian" autolimits="false" boundmass="0" boundinertia="0"/>

  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10" solver="Newton"
          iterations="100" tolerance="1e-10" noslip_iterations="3" noslip_tolerance="1e-8"
          gravity="0 0 -9.81"/>

  <size nconmax="100" njmax="500"/>

  <default>
    <default class="gripper">
      <geom type="box" contype="1" conaffinity="6" condim="3" priority="1"
            friction="0.8 0.000533 0.0001" solref="0.004 1" solimp="0.95 0.99 0.0005"
            rgba="0.35 0.37 0.40 1"/>
      <default class="pad">
        <geom condim="4" rgba="0.10 0.10 0.10 1"/>
        <default class="pad_cell">
          <geom size="0.006 0.002 0.0044"/>
        </default>
      </default>
    </default>
  </default>

  <asset>
    <!-- The finger bodies behind the pads, as convex meshes (boxes): a mesh pair gives one
         contact, so an object edge reaching past a pad never meets a box–box patch whose
         torsion would differ from the pad's. -->
    <mesh name="finger_plus_shell" vertex="-0.029 0.001 -0.0132  0.031 0.001 -0.0132
        -0.029 0.014 -0.0132  0.031 0.014 -0.0132  -0.029 0.001 0.0132  0.031 0.001 0.0132
        -0.029 0.014 0.0132  0.031 0.014 0.0132"/>
    <mesh name="finger_minus_shell" vertex="-0.029 -0.001 -0.0132  0.031 -0.001 -0.0132
        -0.029 -0.014 -0.0132  0.031 -0.014 -0.0132  -0.029 -0.001 0.0132  0.031 -0.001 0.0132
        -0.029 -0.014 0.0132  0.031 -0.014 0.0132"/>
  </asset>

  <worldbody>
    <body name="hand_mocap" mocap="true" pos="0 0 0.5">
      <site name="hand_target" size="0.004" rgba="0.9 0.2 0.2 0.5" group="4"/>
    </body>

    <body name="gripper_link" pos="0 0 0.5">
      <freejoint name="hand_free"/>
      <!-- 1.5175 kg (URDF); inertia of a solid box of the palm's extent. -->
      <inertial pos="-0.093 0 0" mass="1.5175" diaginertia="0.002817 0.002692 0.003892"/>
      <!-- x ∈ [−0.154, −0.032], y ±0.063, z ±0.040 -->
      <geom name="palm" class="gripper" size="0.061 0.063 0.040" pos="-0.093 0 0"/>
      <site name="grasp_center" size="0.003" rgba="0.2 0.9 0.2 0.5" group="4"/>

      <body name="finger_plus">
        <joint name="finger_plus" type="slide" axis="0 1 0" limited="true" range="0 0.05"
               damping="30"/>
        <!-- 0.0798 kg (URDF); inertia of a solid box 0.060 × 0.014 × 0.0264 m (the URDF's
             (0.002, 0, 0) is not a valid inertia). -->
        <inertial pos="0.001 0.007 0" mass="0.0798" diaginertia="5.94e-6 2.86e-5 2.52e-5"/>
        <!-- finger body: x ∈ [−0.029, 0.031], y 1–14 mm, z ±0.0132. Its inner face lies 1 mm
             behind the pad surface (y = 0 at zero travel): behind the pads, but in front of the
             dome's mid-plane (1.5 mm), so that an object edge pressed into the dome's thin rim
             meets the finger body before it passes the dome's middle, where the ellipsoid's
             contact normal would flip. -->
        <geom name="finger_plus_shell" class="gripper" type="mesh" mesh="finger_plus_shell"/>
        <!-- the pad: mjcf/scene.cc includes pad_<model>_plus.xml instead for other models -->
        <include file="pad_dome_plus.xml"/>
      </body>

      <body name="finger_minus">
        <joint name="finger_minus" type="slide" axis="0 -1 0" limited="true" range="0 0.05"
               damping="30"/>
        <inertial pos="0.001 -0.007 0" mass="0.0798" diaginertia="5.94e-6 2.86e-5 2.52e-5"/>
        <geom name="finger_minus_shell" class="gripper" type="mesh" mesh="finger_minus_shell"/>
        <include file="pad_dome_minus.xml"/>
      </body>
    </body>
  </worldbody>

  <equality>
    <weld name="hand_weld" body1="gripper_link" body2="hand_mocap" relpose="0 0 0 1 0 0 0"
          solref="0.01 1" solimp="0.95 0.99 0.001"/>
    <joint name="finger_coupling" joint1="finger_plus" joint2="finger_minus"
           polycoef="0 1 0 0 0" solref="0.004 1" solimp="0.95 0.99 0.001"/>
  </equality>

  <tendon>
    <fixed name="opening">
      <joint joint="finger_plus" coef="1"/>
      <joint joint="finger_minus" coef="1"/>
    </fixed>
  </tendon>

  <actuator>
    <!-- force = 2000 N/m · (ctrl − opening), clamped to ±grip force: ctrl below 0 squeezes with
         the full grip force; ctrl = an opening holds the fingers there. -->
    <general name="grip" tendon="opening" gainprm="2000" biastype="affine" biasprm="0 -2000 0"
             ctrllimited="true" ctrlrange="-0.05 0.1" forcelimited="true" forcerange="-100 100"/>
  </actuator>
</mujoco>
