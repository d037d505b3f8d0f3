<?xml version="1.0"?>
<robot name="arm">
  <link name="base">
    <inertial><origin xyz="0.1 0 0.2" rpy="0 0 0"/><mass value="50"/>
      <inertia ixx="4" ixy="0.1" ixz="0" iyy="5" iyz="0" izz="6"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.5" rpy="0.3 -0.2 0.7"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2" effort="100" velocity="0.5"/><dynamics damping="0.7" friction="0.1"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.4 0 0" rpy="0 0.5 0"/><mass value="8"/>
      <inertia ixx="0.3" ixy="0" ixz="0" iyy="1.2" iyz="0.05" izz="1.1"/></inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="upper"/><child link="tool"/><origin xyz="0.8 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="tool"/>
  <joint name="wrist" type="continuous">
    <parent link="tool"/><child link="hand"/><origin xyz="0 0.1 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="hand">
    <inertial><origin xyz="0 0 0.05"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>
