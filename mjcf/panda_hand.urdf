<?xml version="1.0"?>
<!--
  The Franka Emika Panda hand, for graspscore: `--gripper panda` imports this file
  (mjcf/gripper_urdf.cc) with mjcf/panda_gripper.json.

  Links, joints, masses and limits are the public franka_description URDF's (panda_hand,
  panda_leftfinger, panda_rightfinger; panda_finger_joint1/2 prismatic, 0-0.04 m each, effort
  20 N, the second mimicking the first; fingers 0.0584 m along the hand's z; the tool centre
  point 0.1034 m along z). Its collision meshes are replaced by boxes around their extents, as
  the Fetch's are (mjcf/README.md, "The Franka Panda hand"):
  - the hand housing: x +-0.0316, y +-0.1026, z 0-0.0658 m;
  - each finger: a base block (x +-0.0105, 8-26.8 mm out from the closing plane, 0-36 mm
    along z from the finger's origin) and the fingertip pad in front of it (x +-0.009, its
    inner face on the closing plane when the fingers touch, 35.6-54.4 mm along z), so the
    pads' centre lies at the tool centre point, 0.1034 m along the hand's z.
-->
<robot name="panda_hand">
  <link name="panda_hand">
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
    <collision name="hand">
      <origin xyz="0 0 0.0329" rpy="0 0 0"/>
      <geometry><box size="0.0632 0.2052 0.0658"/></geometry>
    </collision>
  </link>

  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0.0152 0.022" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-6" ixy="0" ixz="0" iyy="2.375e-6" iyz="0" izz="7.5e-7"/>
    </inertial>
    <collision name="left_base">
      <origin xyz="0 0.0174 0.018" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0188 0.036"/></geometry>
    </collision>
    <collision name="left_pad">
      <origin xyz="0 0.004 0.045" rpy="0 0 0"/>
      <geometry><box size="0.018 0.008 0.0188"/></geometry>
    </collision>
  </link>

  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 -0.0152 0.022" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-6" ixy="0" ixz="0" iyy="2.375e-6" iyz="0" izz="7.5e-7"/>
    </inertial>
    <collision name="right_base">
      <origin xyz="0 -0.0174 0.018" rpy="0 0 0"/>
      <geometry><box size="0.021 0.0188 0.036"/></geometry>
    </collision>
    <collision name="right_pad">
      <origin xyz="0 -0.004 0.045" rpy="0 0 0"/>
      <geometry><box size="0.018 0.008 0.0188"/></geometry>
    </collision>
  </link>

  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" lower="0.0" upper="0.04" velocity="0.2"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="20" lower="0.0" upper="0.04" velocity="0.2"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>
</robot>
