<?xml version="1.0"?>
<!-- The clean arm with masses edited and their inertias not: 'upper' 1.5 kg made 1500 kg (radius
     of gyration 4.5 mm, no body of 1500 kg is that compact) and 'tool' 0.3 kg made 4 g with
     moments of 0.5 kg m^2 (radius of gyration 11 m). 'grip' also breaks the triangle
     inequality, which is its one warning; 'marker' is a point mass and 'sensor' too light to
     judge, so neither warns. -->
<robot name="arm">
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.2" rpy="0.1 0 0"/><mass value="1500"/><inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.004"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.8"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool">
    <inertial><mass value="0.004"/><inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>
  </link>
  <link name="grip">
    <inertial><mass value="1000"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="3e-6"/></inertial>
  </link>
  <link name="marker">
    <inertial><mass value="0.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <link name="sensor">
    <inertial><mass value="0.0005"/><inertia ixx="1e-15" ixy="0" ixz="0" iyy="1e-15" iyz="0" izz="1e-15"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0 0 0.4" rpy="0 0.2 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="fore"/><child link="tool"/><origin xyz="0.3 0 0"/>
  </joint>
  <joint name="grip_mount" type="fixed">
    <parent link="tool"/><child link="grip"/><origin xyz="0.05 0 0"/>
  </joint>
  <joint name="marker_mount" type="fixed">
    <parent link="tool"/><child link="marker"/><origin xyz="0.02 0 0"/>
  </joint>
  <joint name="sensor_mount" type="fixed">
    <parent link="fore"/><child link="sensor"/><origin xyz="0.1 0 0"/>
  </joint>
</robot>
