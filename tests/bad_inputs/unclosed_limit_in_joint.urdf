<?xml version="1.0"?>
<!-- Mistake: the <limit> of 'elbow' ends with ">" instead of "/>", so it is left open and
     the parser notices only at </joint>. -->
<robot name="bad">
  <link name="base"/>
  <link name="arm"/>
  <joint name="elbow" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1">
  </joint>
</robot>
