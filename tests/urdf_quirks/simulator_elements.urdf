<?xml version="1.0"?>
<!-- Quirk: simulator and controller elements around and inside links and joints: <gazebo>,
     <transmission>, ros2_control, a namespaced extension, a second <inertial> (the first one
     counts, as in urdfdom), and joint <dynamics>, <calibration> and <safety_controller> with
     values that are not numbers. None of them changes the rigid-body dynamics. -->
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:sensor="http://example.org/sensor">
  <gazebo reference="base"><material>Gazebo/Grey</material><mu1>0.2</mu1></gazebo>
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
    <sensor:camera name="eye"><origin xyz="not numbers"/></sensor:camera>
  </link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.2" rpy="0.1 0 0"/><mass value="1.5"/><inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.004"/></inertial>
    <inertial><mass value="99"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.8"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool">
    <inertial><mass value="0.3"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="2"/>
    <dynamics damping="${damping}" friction="0.1"/>
    <calibration rising="x"/>
    <safety_controller soft_lower_limit="-1.9"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0 0 0.4" rpy="0 0.2 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
    <xacro:if value="true"><limit lower="-9" upper="9" effort="1" velocity="1"/></xacro:if>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="fore"/><child link="tool"/><origin xyz="0.3 0 0"/>
  </joint>
  <transmission name="shoulder_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="shoulder_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <ros2_control name="hw" type="system"><joint name="elbow"><command_interface name="effort"/></joint></ros2_control>
</robot>
