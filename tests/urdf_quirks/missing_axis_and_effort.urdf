<?xml version="1.0"?>
<!-- Quirk: a revolute joint without <axis> turns about x (1 0 0), as in urdfdom; a <limit>
     without effort means no effort limit; a continuous joint needs no <limit>. -->
<robot name="wrist">
  <link name="base"/>
  <link name="hand"><inertial><origin xyz="0 0.1 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="roller"/>
  <joint name="roll" type="revolute">
    <parent link="base"/><child link="hand"/>
    <limit lower="-1" upper="1" velocity="2"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="hand"/><child link="roller"/><axis xyz="0 0 1"/>
  </joint>
</robot>
