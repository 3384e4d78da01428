<?xml version="1.0"?>
<!-- Warning: joint 'finger' mimics 'gripper', but the joint is called 'grip'. -->
<robot name="bad">
  <link name="base"/>
  <link name="palm"/>
  <link name="finger_link"/>
  <joint name="grip" type="revolute">
    <parent link="base"/>
    <child link="palm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="finger" type="revolute">
    <parent link="palm"/>
    <child link="finger_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <mimic joint="gripper" multiplier="0.5" offset="0"/>
  </joint>
</robot>
