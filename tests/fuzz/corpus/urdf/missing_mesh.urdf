<?xml version="1.0"?>
<!-- Invalid on purpose: link 'shell' refers to a mesh file that does not exist. -->
<robot name="bad_missing_mesh">
  <link name="base"/>
  <link name="shell"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><mesh filename="meshes/no_such_shell.stl"/></geometry></collision>
  </link>
  <joint name="mount" type="fixed"><parent link="base"/><child link="shell"/></joint>
</robot>
