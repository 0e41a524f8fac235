<?xml version="1.0"?>
<robot name="obj">
 <link name="base">
  
  <inertial><mass value="0.2"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  <collision><geometry><box size="0.1 0.05 0.02"/></geometry></collision>
 </link>
</robot>
