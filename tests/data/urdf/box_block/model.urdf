<?xml version="1.0" ?>
<robot name="model.urdf">
  <link name="baseLink">
    <contact>
      <lateral_friction value="0.7"/>
      <contact_cfm value="0.0"/>
      <contact_erp value="1.0"/>
    </contact>
    <inertial>
       <origin rpy="0 0 0" xyz="0.03 0.03 0.03"/>
       <mass value=".2"/>
       <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
    <visual>
      <origin rpy="0 0 1.5707963267948966" xyz="0.01 0 0.02"/>
      <geometry>
        <box size="0.05 0.03 0.08"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 1.5707963267948966" xyz="0.01 0 0.02"/>
      <geometry>
        <box size="0.05 0.03 0.08"/>
      </geometry>
    </collision>
  </link>
</robot>
