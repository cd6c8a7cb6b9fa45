<?xml version="1.0"?>
<!-- Invalid on purpose: link 'upper_arm' has a negative mass. -->
<robot name="bad_negative_mass">
  <link name="base"/>
  <link name="upper_arm">
    <inertial><mass value="-1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.3"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper_arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
