<?xml version="1.0"?>
<!-- Warning: 'left_finger' mimics 'right_finger', which mimics 'right_grip', a joint that does
     not exist (the joint is called 'right_wrist'). The warning is on 'right_finger'. -->
<robot name="bad">
  <link name="base"/>
  <link name="left"/>
  <link name="right"/>
  <link name="right_tip"/>
  <joint name="left_finger" type="revolute">
    <parent link="base"/>
    <child link="left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <mimic joint="right_finger"/>
  </joint>
  <joint name="right_wrist" type="revolute">
    <parent link="base"/>
    <child link="right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="right_finger" type="revolute">
    <parent link="right"/>
    <child link="right_tip"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <mimic joint="right_grip"/>
  </joint>
</robot>
