<?xml version="1.0"?>
<!-- Mistake (for evasolve, and for urdfdom): joint 'ball' is spherical, a type URDF lists but
     neither reads. -->
<robot name="bad">
  <link name="base"/>
  <link name="arm"/>
  <joint name="ball" type="spherical">
    <parent link="base"/>
    <child link="arm"/>
  </joint>
</robot>
