<?xml version="1.0"?>
<!-- Broken on purpose (test_robot_description): <link> is closed by </joint>. -->
<robot name="broken">
  <link name="body">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </joint>
</robot>
