<?xml version="1.0"?>
<!-- Warning: a 1e-6 kg dummy root link whose six inertia entries are all 1e-6 (a rank-one
     tensor: principal moments 0, 0 and 3e-6), and an antenna whose moments 0.001, 0.001, 0.005
     break the triangle inequality: one warning per link, and the model computes. -->
<robot name="dog">
  <link name="base">
    <inertial>
      <mass value="0.000001"/>
      <inertia ixx="0.000001" ixy="0.000001" ixz="0.000001" iyy="0.000001" iyz="0.000001" izz="0.000001"/>
    </inertial>
  </link>
  <link name="trunk">
    <inertial><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial>
  </link>
  <link name="antenna">
    <inertial><origin xyz="0.2 0 0"/><mass value="0.01"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="base_to_trunk" type="fixed">
    <parent link="base"/><child link="trunk"/>
  </joint>
  <joint name="yaw" type="revolute">
    <parent link="trunk"/><child link="antenna"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
