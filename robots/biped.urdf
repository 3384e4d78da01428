<?xml version="1.0"?>
<!-- A symmetric biped of 49 kg for contact tasks: a pelvis and two legs of six joints each
     (hip yaw, roll, pitch, knee, ankle pitch, roll), feet 0.2 m apart and 0.84 m below the hip.
     Written for evasolve's contact tests; the root (pelvis) floats with base: free. -->
<robot name="biped">
  <link name="pelvis">
    <inertial><origin xyz="0 0 0.1"/><mass value="20.0"/><inertia ixx="0.3" iyy="0.25" izz="0.2" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_hip_yaw_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_hip_roll_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_thigh">
    <inertial><origin xyz="0 0 -0.2"/><mass value="8.0"/><inertia ixx="0.12" iyy="0.12" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_shank">
    <inertial><origin xyz="0 0 -0.2"/><mass value="4.0"/><inertia ixx="0.06" iyy="0.06" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_ankle_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.2"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_foot">
    <inertial><origin xyz="0.05 0 -0.03"/><mass value="1.3"/><inertia ixx="0.002" iyy="0.006" izz="0.006" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="left_hip_yaw" type="revolute"><parent link="pelvis"/><child link="left_hip_yaw_link"/><origin xyz="0 0.1 0"/><axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="60" velocity="5"/></joint>
  <joint name="left_hip_roll" type="revolute"><parent link="left_hip_yaw_link"/><child link="left_hip_roll_link"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-0.6" upper="0.6" effort="120" velocity="5"/></joint>
  <joint name="left_hip_pitch" type="revolute"><parent link="left_hip_roll_link"/><child link="left_thigh"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.0" upper="0.6" effort="150" velocity="5"/></joint>
  <joint name="left_knee" type="revolute"><parent link="left_thigh"/><child link="left_shank"/><origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/><limit lower="0.0" upper="2.4" effort="150" velocity="5"/></joint>
  <joint name="left_ankle_pitch" type="revolute"><parent link="left_shank"/><child link="left_ankle_link"/><origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/><limit lower="-0.8" upper="0.8" effort="100" velocity="5"/></joint>
  <joint name="left_ankle_roll" type="revolute"><parent link="left_ankle_link"/><child link="left_foot"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-0.4" upper="0.4" effort="60" velocity="5"/></joint>
  <link name="right_hip_yaw_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_hip_roll_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_thigh">
    <inertial><origin xyz="0 0 -0.2"/><mass value="8.0"/><inertia ixx="0.12" iyy="0.12" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_shank">
    <inertial><origin xyz="0 0 -0.2"/><mass value="4.0"/><inertia ixx="0.06" iyy="0.06" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_ankle_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.2"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="right_foot">
    <inertial><origin xyz="0.05 0 -0.03"/><mass value="1.3"/><inertia ixx="0.002" iyy="0.006" izz="0.006" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="right_hip_yaw" type="revolute"><parent link="pelvis"/><child link="right_hip_yaw_link"/><origin xyz="0 -0.1 0"/><axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="60" velocity="5"/></joint>
  <joint name="right_hip_roll" type="revolute"><parent link="right_hip_yaw_link"/><child link="right_hip_roll_link"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-0.6" upper="0.6" effort="120" velocity="5"/></joint>
  <joint name="right_hip_pitch" type="revolute"><parent link="right_hip_roll_link"/><child link="right_thigh"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.0" upper="0.6" effort="150" velocity="5"/></joint>
  <joint name="right_knee" type="revolute"><parent link="right_thigh"/><child link="right_shank"/><origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/><limit lower="0.0" upper="2.4" effort="150" velocity="5"/></joint>
  <joint name="right_ankle_pitch" type="revolute"><parent link="right_shank"/><child link="right_ankle_link"/><origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/><limit lower="-0.8" upper="0.8" effort="100" velocity="5"/></joint>
  <joint name="right_ankle_roll" type="revolute"><parent link="right_ankle_link"/><child link="right_foot"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="-0.4" upper="0.4" effort="60" velocity="5"/></joint>
</robot>
