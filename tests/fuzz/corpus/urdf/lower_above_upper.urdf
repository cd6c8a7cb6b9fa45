<?xml version="1.0"?>
<!-- Invalid on purpose: joint 'elbow' has lower (1.2) above upper (-0.3). -->
<robot name="bad_limits">
  <link name="base"/>
  <link name="forearm"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><collision><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision></link>
  <joint name="elbow" type="revolute">
    <parent link="base"/><child link="forearm"/><axis xyz="0 1 0"/>
    <limit lower="1.2" upper="-0.3" effort="10" velocity="1"/>
  </joint>
</robot>
