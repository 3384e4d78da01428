<!-- A two-link arm under gravity with a 1e-6 kg finger whose inertia is 1e-19 kg m^2: forward dynamics stiff enough to name (tests/verify_stiff.rs). -->
<robot name="stiff">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 -0.25"/><mass value="2"/><inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.001"/></inertial></link>
  <link name="lower"><inertial><origin xyz="0 0 -0.2"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.0005"/></inertial></link>
  <link name="finger"><inertial><origin xyz="0 0.001 0"/><mass value="1e-6"/><inertia ixx="1e-19" ixy="0" ixz="0" iyy="1e-19" iyz="0" izz="1e-19"/></inertial></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0 0 -0.5"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="finger_roll" type="revolute"><parent link="lower"/><child link="finger"/><origin xyz="0 0 -0.4"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="tip_fixed" type="fixed"><parent link="finger"/><child link="tip"/><origin xyz="0 0.02 -0.05"/></joint>
</robot>
