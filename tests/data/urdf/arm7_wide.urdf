<?xml version="1.0"?>
<!-- Test copy of assets/robots/arm7/arm7.urdf with a wider stroke: each finger travels 60 mm (120 mm in all). -->
<!-- arm7: the published kinematics of a common 7-DoF research arm with a parallel-jaw hand,
     geometry from primitives. Units: m, kg, rad, N, N*m. -->
<robot name="arm7">
  <material name="arm_white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="joint_dark"><color rgba="0.22 0.22 0.24 1"/></material>
  <material name="pad_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.0531261101448" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0101403418744" ixy="0" ixz="0" iyy="0.0101403418744" iyz="0" izz="0.0107253429006"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.14"/></geometry>
      <material name="arm_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.22 0.22 0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.22 0.22 0.02"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.1265" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.00712225" ixy="0" ixz="0" iyy="0.00712225" iyz="0" izz="0.0054"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1265" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.133"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1265" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.133"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 -0.04 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0127" ixy="0" ixz="0" iyy="0.00594" iyz="0" izz="0.01216"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0 -0.1 0" rpy="0 1.57079632679 -1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.1 0" rpy="0 1.57079632679 -1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 -0.088" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.00870333333333" ixy="0" ixz="0" iyy="0.00870333333333" iyz="0" izz="0.0045"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.088" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.176"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.088" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.176"/></geometry>
    </collision>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="-0.0391149743185 0.0284472540498 0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.00672704279443" ixy="0.0030854621188" ixz="0" iyy="0.0080440319628" iyz="0" izz="0.0106381398172"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.11"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="-0.0825 0.06 0" rpy="0 1.57079632679 1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.11"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0825 0.06 0" rpy="0 1.57079632679 1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 -0.1545" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.009006" ixy="0" ixz="0" iyy="0.009006" iyz="0" izz="0.002025"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1545" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.219"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1545" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.219"/></geometry>
    </collision>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="0.0283015075377 0.00964824120603 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00199537030315" ixy="-0.000863978182369" ixz="0" iyy="0.00428340949408" iyz="0" izz="0.00419687024949"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0.088 0.03 0" rpy="0 1.57079632679 -1.57079632679"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.088 0.03 0" rpy="0 1.57079632679 -1.57079632679"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
    </collision>
  </link>
  <link name="link7">
    <inertial>
      <origin xyz="0 0 0.0535" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00108326666667" ixy="0" ixz="0" iyy="0.00108326666667" iyz="0" izz="0.00064"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.107"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.107"/></geometry>
    </collision>
  </link>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.00247916666667" ixy="0" ixz="0" iyy="0.000355833333333" iyz="0" izz="0.00254333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.2 0.05"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.2 0.05"/></geometry>
    </collision>
  </link>
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0.00858989424207 0.0791500587544" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.62738521693e-05" ixy="0" ixz="0" iyy="1.70952462298e-05" iyz="1.709749089e-06" izz="2.51193927284e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01 0.0717" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.0434"/></geometry>
      <material name="arm_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.004 0.1034" rpy="0 0 0"/>
      <geometry><box size="0.02 0.008 0.02"/></geometry>
      <material name="pad_black"/>
    </visual>
    <collision>
      <origin xyz="0 0.01 0.0717" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.0434"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.004 0.1034" rpy="0 0 0"/>
      <geometry><box size="0.02 0.008 0.02"/></geometry>
    </collision>
  </link>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 -0.00858989424207 0.0791500587544" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.62738521693e-05" ixy="0" ixz="0" iyy="1.70952462298e-05" iyz="-1.709749089e-06" izz="2.51193927284e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01 0.0717" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.0434"/></geometry>
      <material name="arm_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.004 0.1034" rpy="0 0 0"/>
      <geometry><box size="0.02 0.008 0.02"/></geometry>
      <material name="pad_black"/>
    </visual>
    <collision>
      <origin xyz="0 -0.01 0.0717" rpy="0 0 0"/>
      <geometry><box size="0.02 0.012 0.0434"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.004 0.1034" rpy="0 0 0"/>
      <geometry><box size="0.02 0.008 0.02"/></geometry>
    </collision>
  </link>
  <link name="tcp">
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.316 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="hand_joint" type="fixed">
    <parent link="link7"/>
    <child link="hand"/>
    <origin xyz="0 0 0.107" rpy="0 0 -0.785398163397"/>
  </joint>
  <joint name="finger_joint_left" type="prismatic">
    <parent link="hand"/>
    <child link="finger_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.06" effort="70" velocity="0.2"/>
  </joint>
  <joint name="finger_joint_right" type="prismatic">
    <parent link="hand"/>
    <child link="finger_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.06" effort="70" velocity="0.2"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
</robot>
