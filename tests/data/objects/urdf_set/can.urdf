<?xml version="1.0"?>
<!-- A can: URDF cylinders (radius 30 mm, length 100 mm, centred on the link origin), 0.25 kg. No sidecar: the
     scene that uses it gives its tags. -->
<robot name="can">
  <material name="red">
    <color rgba="0.8 0.15 0.1 1"/>
  </material>
  <link name="can">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="2.6458333e-04" ixy="0" ixz="0" iyy="2.6458333e-04" iyz="0" izz="1.125e-04"/>
    </inertial>
    <visual>
      <geometry>
        <cylinder radius="0.03" length="0.1"/>
      </geometry>
      <material name="red"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.03" length="0.1"/>
      </geometry>
    </collision>
  </link>
</robot>
