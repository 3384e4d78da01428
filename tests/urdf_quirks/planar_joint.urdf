<?xml version="1.0"?>
<!-- Quirk: joint 'table' is planar: held fixed at its origin, with a warning. -->
<robot name="bad">
  <link name="base"/>
  <link name="puck"/>
  <joint name="table" type="planar">
    <parent link="base"/>
    <child link="puck"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
