<?xml version="1.0"?>
<!-- Warning: 'finger' mimics 'mount', a fixed joint: the mimic is ignored, finger moves alone. -->
<robot name="bad">
  <link name="base"/>
  <link name="palm"/>
  <link name="finger_link"/>
  <joint name="mount" type="fixed">
    <parent link="base"/>
    <child link="palm"/>
  </joint>
  <joint name="finger" type="revolute">
    <parent link="palm"/>
    <child link="finger_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <mimic joint="mount"/>
  </joint>
</robot>
