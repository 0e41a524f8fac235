<?xml version="1.0"?>
<robot name="model.urdf">
 <link name="base">
  <contact><lateral_friction value="0.6"/></contact>
  <inertial><mass value="0.2"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  <collision><geometry><mesh filename="cube.stl" scale="2 1 1"/></geometry></collision>
 </link>
</robot>
