<?xml version="1.0"?>
<!--
  two_arm_torso.urdf - a 3-D two-arm upper body for evasolve's several-end-effector tasks: a
  fixed pelvis, a waist joint and a torso carrying two 6-joint arms (a 3-joint shoulder, an
  elbow and a 2-joint wrist), each ending in a hand frame.

  Designed for evasolve (no real product); lengths and masses are those of an adult's upper
  body (about 42 kg in all), the inertias those of boxes and cylinders of these sizes.

  Frames: x forward, y to the robot's left, z up. Zero configuration: upright, arms hanging
  straight down.

  Tree:
    pelvis -waist(z)-> torso
      torso -left_shoulder_pitch(y)-> left_shoulder_a -left_shoulder_roll(x)-> left_shoulder_b
            -left_shoulder_yaw(z)-> left_upper_arm -left_elbow(y)-> left_forearm
            -left_wrist_pitch(y)-> left_wrist -left_wrist_roll(x)-> left_palm
            =left_hand_frame=> left_hand
      torso -right_...(the mirror image in the x-z plane)-> right_hand

  13 degrees of freedom. The right arm mirrors the left: y offsets negated, the x and z axes
  negated (pseudo-vectors), so that a positive angle means the same motion on both sides.
  A negative shoulder pitch raises the arm forward; a negative elbow angle bends it forward.
-->
<robot name="two_arm_torso">
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.32 0.15"/></geometry>
    </visual>
  </link>
  <joint name="waist" type="revolute">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="150" velocity="2.0"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="20.0"/>
      <inertia ixx="0.6208" ixy="0" ixz="0" iyy="0.5208" iyz="0" izz="0.3083"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.25 0.35 0.5"/></geometry>
    </visual>
  </link>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="left_shoulder_a"/>
    <origin xyz="0 0.21 0.45" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.0" upper="1.0" effort="80" velocity="3.0"/>
  </joint>
  <link name="left_shoulder_a">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder_a"/>
    <child link="left_shoulder_b"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="2.6" effort="80" velocity="3.0"/>
  </joint>
  <link name="left_shoulder_b">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="left_shoulder_yaw" type="revolute">
    <parent link="left_shoulder_b"/>
    <child link="left_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="60" velocity="3.0"/>
  </joint>
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0139" ixy="0" ixz="0" iyy="0.0139" iyz="0" izz="0.0016"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.28"/></geometry>
    </visual>
  </link>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.0" effort="50" velocity="3.0"/>
  </joint>
  <link name="left_forearm">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0066" ixy="0" ixz="0" iyy="0.0066" iyz="0" izz="0.00074"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
    </visual>
  </link>
  <joint name="left_wrist_pitch" type="revolute">
    <parent link="left_forearm"/>
    <child link="left_wrist"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="15" velocity="4.0"/>
  </joint>
  <link name="left_wrist">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2e-05" ixy="0" ixz="0" iyy="2e-05" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <joint name="left_wrist_roll" type="revolute">
    <parent link="left_wrist"/>
    <child link="left_palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="15" velocity="4.0"/>
  </joint>
  <link name="left_palm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.00043" ixy="0" ixz="0" iyy="0.00046" iyz="0" izz="0.00012"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.08 0.10"/></geometry>
    </visual>
  </link>
  <joint name="left_hand_frame" type="fixed">
    <parent link="left_palm"/>
    <child link="left_hand"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <link name="left_hand"/>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="right_shoulder_a"/>
    <origin xyz="0 -0.21 0.45" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.0" upper="1.0" effort="80" velocity="3.0"/>
  </joint>
  <link name="right_shoulder_a">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder_a"/>
    <child link="right_shoulder_b"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="2.6" effort="80" velocity="3.0"/>
  </joint>
  <link name="right_shoulder_b">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="right_shoulder_yaw" type="revolute">
    <parent link="right_shoulder_b"/>
    <child link="right_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.6" upper="1.6" effort="60" velocity="3.0"/>
  </joint>
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0139" ixy="0" ixz="0" iyy="0.0139" iyz="0" izz="0.0016"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.28"/></geometry>
    </visual>
  </link>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.0" effort="50" velocity="3.0"/>
  </joint>
  <link name="right_forearm">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0066" ixy="0" ixz="0" iyy="0.0066" iyz="0" izz="0.00074"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
    </visual>
  </link>
  <joint name="right_wrist_pitch" type="revolute">
    <parent link="right_forearm"/>
    <child link="right_wrist"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="15" velocity="4.0"/>
  </joint>
  <link name="right_wrist">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2e-05" ixy="0" ixz="0" iyy="2e-05" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <joint name="right_wrist_roll" type="revolute">
    <parent link="right_wrist"/>
    <child link="right_palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="15" velocity="4.0"/>
  </joint>
  <link name="right_palm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.00043" ixy="0" ixz="0" iyy="0.00046" iyz="0" izz="0.00012"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.08 0.10"/></geometry>
    </visual>
  </link>
  <joint name="right_hand_frame" type="fixed">
    <parent link="right_palm"/>
    <child link="right_hand"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <link name="right_hand"/>
</robot>
