<?xml version="1.0"?>
<!-- Error-path fixture: a moving body with no mass (neither arm nor the marker fixed to it has an
     <inertial>). -->
<robot name="massless">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm"/>
  <joint name="marker_fixed" type="fixed">
    <parent link="arm"/>
    <child link="marker"/>
  </joint>
  <link name="marker"/>
</robot>
