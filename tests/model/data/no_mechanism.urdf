<?xml version="1.0"?>
<robot name="plain">
  <!-- A valid URDF without the <hexplorer:mechanism> extension (test_robot_description). -->
  <link name="base_link">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>
