<?xml version="1.0"?>
<!-- Error-path fixture: not well-formed XML (the link element is never closed). -->
<robot name="malformed">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
</robot>
