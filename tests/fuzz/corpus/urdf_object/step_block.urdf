<?xml version="1.0"?>
<!-- A step block (80 x 40 x 50 mm, 0.1 kg): a visual mesh, and a collision mesh with one convex part per OBJ
     group, as convex decomposition tools write them. Its tags are in step_block.tags.yaml. -->
<robot name="step_block">
  <link name="base_link">
    <inertial>
      <!-- Uniform density over the 80 x 40 x 20 mm base and the 40 x 40 x 30 mm step on its +x half. -->
      <origin xyz="0.008571429 0 0.02071429" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.375850e-05" ixy="0" ixz="-1.224490e-05" iyy="6.641156e-05" iyz="0" izz="5.931973e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="step_block.obj"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="step_block_collision.obj"/>
      </geometry>
    </collision>
  </link>
</robot>
