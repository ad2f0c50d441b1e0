<?xml version="1.0"?>
<!-- Error-path fixture: a floating joint inside the tree (only the root is free). -->
<robot name="floating">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="free_joint" type="floating">
    <parent link="base"/>
    <child link="body"/>
  </joint>
  <link name="body">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
