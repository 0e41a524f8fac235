<?xml version="1.0"?>
<robot name="obj">
 <link name="base">
  
  
  <collision><geometry><mesh filename="package://pkg/cube.stl"/></geometry></collision>
 </link>
</robot>
