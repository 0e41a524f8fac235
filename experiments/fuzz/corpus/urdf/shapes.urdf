<?xml version="1.0"?>
<robot name="obj">
 <link name="base">
  
  <inertial><mass value="0.2"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  <collision><origin xyz="0 0 0.05" rpy="0 0.3 0"/><geometry><cylinder radius="0.02" length="0.1"/></geometry></collision>
  <collision><origin xyz="0.1 0 0.03"/><geometry><sphere radius="0.03"/></geometry></collision>
 </link>
</robot>
