<?xml version="1.0"?>
<!-- Mistake: <robot> has no name attribute (URDF requires one). -->
<robot>
  <link name="base"/>
</robot>
