<?xml version="1.0"?>
<!-- Warning: 'knee' has limits -90 .. 120, degrees written where URDF wants radians. 'hip'
     (2 pi rounded up), 'spin' (continuous), 'free' (1e16, "no limit") and 'slide' (10 m,
     prismatic) get no warning. -->
<robot name="leg">
  <link name="base"/>
  <link name="thigh"/>
  <link name="shin"/>
  <link name="wheel"/>
  <link name="rail"/>
  <link name="tip"/>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="10" velocity="1"/>
  </joint>
  <joint name="knee" type="revolute">
    <parent link="thigh"/><child link="shin"/><axis xyz="0 1 0"/>
    <limit lower="-90" upper="120" effort="10" velocity="1"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="shin"/><child link="wheel"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="free" type="revolute">
    <parent link="wheel"/><child link="tip"/><axis xyz="0 1 0"/>
    <limit lower="-1e16" upper="1e16" effort="10" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="rail"/><axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="10" velocity="1"/>
  </joint>
</robot>
