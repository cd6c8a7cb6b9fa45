<?xml version="1.0"?>
<!-- A soap bar (70 x 45 x 25 mm, 0.12 kg) with pybullet's contact coefficients. Its mesh is in millimetres and
     stands on its end; the scale and the origin lay it flat, bottom face on the link origin. -->
<robot name="soap_bar">
  <link name="soap">
    <contact>
      <lateral_friction value="0.9"/>
      <rolling_friction value="0.001"/>
      <spinning_friction value="0.002"/>
      <restitution value="0.05"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.0125"/>
      <mass value="0.12"/>
      <inertia ixx="2.65e-05" ixy="0" ixz="0" iyy="5.525e-05" iyz="0" izz="6.925e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0125" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <mesh filename="soap_bar.obj" scale="0.001 0.001 0.001"/>
      </geometry>
      <material name="soap">
        <color rgba="0.85 0.88 0.95 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <mesh filename="soap_bar.obj" scale="0.001 0.001 0.001"/>
      </geometry>
    </collision>
  </link>
</robot>
