<?xml version="1.0"?>
<!--
  satellite_arm7.urdf - a free-flying robot for evasolve: a 400 kg satellite (a uniform
  1.2 m cube) carrying the 7-degree-of-freedom arm of arm7.urdf (same links and joints) on its
  top face. The root joint from `world` is `floating`, so a task reads the base as free
  (base: free) unless it says base: fixed. Every number is an own design choice.
-->
<robot name="satellite_arm7">
  <link name="world"/>
  <joint name="free_flight" type="floating">
    <parent link="world"/>
    <child link="satellite"/>
  </joint>
  <!-- 400 kg uniform cube of side 1.2 m: I = m (a^2 + a^2) / 12 = 96 kg m^2 about each axis. -->
  <link name="satellite">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="400"/>
      <inertia ixx="96" iyy="96" izz="96" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="arm_mount" type="fixed">
    <parent link="satellite"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
  </joint>


  <!-- Base: a cylinder of radius 0.09 m, height 0.15 m, 6 kg (design choice). -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0.3"/>
      <mass value="6.0"/>
      <inertia ixx="0.0234" ixy="0" ixz="0" iyy="0.0234" iyz="0" izz="0.0243"/>
    </inertial>
  </link>

  <!-- 1. shoulder yaw about the vertical, 0.15 m above the base plate. -->
  <joint name="shoulder_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -170 .. 170 deg -->
    <limit lower="-2.9670597284" upper="2.9670597284" effort="180" velocity="1.5"/>
  </joint>

  <!-- Box 0.14 x 0.12 x 0.18 m, 4 kg. -->
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0.005 -0.01 0.07" rpy="0.1 -0.05 0.2"/>
      <mass value="4.0"/>
      <inertia ixx="0.0157031" ixy="-0.000451302" ixz="0.000146815" iyy="0.0171176" iyz="0.000771122" izz="0.011446"/>
    </inertial>
  </link>

  <!-- 2. shoulder pitch about the horizontal y axis, 0.12 m higher. -->
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -120 .. 120 deg -->
    <limit lower="-2.0943951024" upper="2.0943951024" effort="180" velocity="1.5"/>
  </joint>

  <!-- Box 0.11 x 0.09 x 0.40 m, 3.6 kg; link 0.38 m from shoulder pitch to elbow. -->
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.012 -0.006 0.18" rpy="0 0.05 -0.3"/>
      <mass value="3.6"/>
      <inertia ixx="0.0501537" ixy="0.000538348" ixz="-0.00376448" iyy="0.0513018" iyz="0.00353231" izz="0.00666445"/>
    </inertial>
  </link>

  <!-- 3. elbow: the frame is rolled +90 deg about x, so its z axis (the joint axis) is the
       upper arm's -y: a pitch joint parallel to, and opposite in sense to, shoulder_pitch.
       The forearm then extends along the new +y (the upper arm's +z). -->
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 0.38" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -145 .. 145 deg -->
    <limit lower="-2.5307274154" upper="2.5307274154" effort="100" velocity="2.0"/>
  </joint>

  <!-- Outer forearm tube: box 0.11 x 0.20 x 0.09 m (long along y), 2.4 kg. -->
  <link name="forearm">
    <inertial>
      <origin xyz="0.008 0.09 -0.01" rpy="-0.15 0 0.1"/>
      <mass value="2.4"/>
      <inertia ixx="0.00953583" ixy="0.000685012" ixz="-3.11907e-05" iyy="0.00417758" iyz="0.000570761" izz="0.0103666"/>
    </inertial>
  </link>

  <!-- 4. telescoping forearm: the inner tube slides out along the forearm axis (+y), 0 .. 0.25 m. -->
  <joint name="forearm_slide" type="prismatic">
    <parent link="forearm"/>
    <child link="forearm_tube"/>
    <origin xyz="0 0.18 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- metres, newtons, metres per second -->
    <limit lower="0" upper="0.25" effort="400" velocity="0.2"/>
  </joint>

  <!-- Inner tube: box 0.07 x 0.26 x 0.06 m, 1.5 kg; 0.20 m from the slide origin to the wrist,
       the remaining 0.06 m stays inside the outer tube, so its centre of mass is at y = 0.07. -->
  <link name="forearm_tube">
    <inertial>
      <origin xyz="0 0.07 0.004" rpy="0.05 0.2 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00881607" ixy="0.000807495" ixz="4.82768e-05" iyy="0.00118601" iyz="-0.000555122" izz="0.00902292"/>
    </inertial>
  </link>

  <!-- 5. wrist roll about the forearm axis. -->
  <joint name="wrist_roll" type="revolute">
    <parent link="forearm_tube"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0.20 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -175 .. 175 deg -->
    <limit lower="-3.0543261910" upper="3.0543261910" effort="40" velocity="2.5"/>
  </joint>

  <!-- Box 0.10 x 0.07 x 0.12 m, 1.0 kg. -->
  <link name="wrist_roll_link">
    <inertial>
      <origin xyz="0.004 0.045 -0.006" rpy="0.2 0 -0.1"/>
      <mass value="1.0"/>
      <inertia ixx="0.00164038" ixy="0.000127087" ixz="-1.93699e-06" iyy="0.00192041" iyz="0.000226572" izz="0.00132255"/>
    </inertial>
  </link>

  <!-- 6. wrist pitch: the frame is turned 15 deg about the roll axis (y), so the pitch axis
       (local x) is tilted 15 deg out of the parent's x-y plane. -->
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_roll_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0.08 0" rpy="0 0.2617993878 0"/>
    <axis xyz="1 0 0"/>
    <!-- -120 .. 120 deg -->
    <limit lower="-2.0943951024" upper="2.0943951024" effort="40" velocity="2.5"/>
  </joint>

  <!-- Box 0.09 x 0.06 x 0.11 m, 0.8 kg. -->
  <link name="wrist_pitch_link">
    <inertial>
      <origin xyz="-0.003 0.035 0.008" rpy="0 -0.25 0.15"/>
      <mass value="0.8"/>
      <inertia ixx="0.0010592" ixy="-8.7821e-05" ixz="-2.02272e-05" iyy="0.00127135" iyz="-0.000162262" izz="0.000842781"/>
    </inertial>
  </link>

  <!-- 7. tool roll: the frame is rolled -90 deg about x so that its z axis (the joint axis)
       is the arm's long axis (the parent's +y); z is the tool axis from here on. -->
  <joint name="tool_roll" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="flange"/>
    <origin xyz="0 0.07 0" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -175 .. 175 deg -->
    <limit lower="-3.0543261910" upper="3.0543261910" effort="20" velocity="3.0"/>
  </joint>

  <!-- Tool flange: box 0.09 x 0.07 x 0.05 m, 0.4 kg. -->
  <link name="flange">
    <inertial>
      <origin xyz="0.003 -0.002 0.025" rpy="0.1 0.1 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000270756" ixy="-2.66924e-05" ixz="-4.35648e-05" iyy="0.000348428" iyz="-3.17439e-05" izz="0.00041415"/>
    </inertial>
  </link>

  <!-- End-effector frame: the tool tip 0.10 m out along the flange axis, clocked 45 deg about it. -->
  <joint name="tool_mount" type="fixed">
    <parent link="flange"/>
    <child link="tool"/>
    <origin xyz="0 0 0.10" rpy="0 0 0.7853981634"/>
  </joint>

  <!-- A small tool (0.25 kg, box 0.05 x 0.04 x 0.10 m) whose centre of mass is 0.04 m behind the
       tip; the link frame is the tip. -->
  <link name="tool">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0.3"/>
      <mass value="0.25"/>
      <inertia ixx="0.000234841" ixy="2.96319e-06" ixz="-3.20442e-05" iyy="0.000257321" iyz="2.22547e-05" izz="9.53376e-05"/>
    </inertial>
  </link>

</robot>
