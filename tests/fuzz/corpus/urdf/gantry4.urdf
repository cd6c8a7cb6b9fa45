<?xml version="1.0"?>
<!-- A 4-DoF gantry (x, y, lift, wrist yaw) with a parallel-jaw hand: the "bring your own robot" example of
     docs/robots.md. Masses in kg, lengths in m; each box's inertia is m/12 (b^2 + c^2) about its centre. -->
<robot name="gantry4">
  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 1.05"/><geometry><box size="1.2 1.2 0.02"/></geometry><material name="grey"/></visual>
  </link>
  <link name="carriage_x">
    <inertial><mass value="2"/><inertia ixx="0.00208333" ixy="0" ixz="0" iyy="0.00208333" iyz="0" izz="0.00333333"/></inertial>
    <visual><geometry><box size="0.1 0.1 0.05"/></geometry><material name="grey"/></visual>
    <collision><geometry><box size="0.1 0.1 0.05"/></geometry></collision>
  </link>
  <link name="carriage_y">
    <inertial><origin xyz="0 0 -0.05"/><mass value="2"/><inertia ixx="0.00208333" ixy="0" ixz="0" iyy="0.00208333" iyz="0" izz="0.00333333"/></inertial>
    <visual><origin xyz="0 0 -0.05"/><geometry><box size="0.1 0.1 0.05"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 -0.05"/><geometry><box size="0.1 0.1 0.05"/></geometry></collision>
  </link>
  <link name="lift">
    <!-- a 0.04 x 0.04 x 0.3 column hanging below the carriage -->
    <inertial><origin xyz="0 0 -0.15"/><mass value="1"/><inertia ixx="0.00763333" ixy="0" ixz="0" iyy="0.00763333" iyz="0" izz="0.000266667"/></inertial>
    <visual><origin xyz="0 0 -0.15"/><geometry><box size="0.04 0.04 0.3"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 -0.15"/><geometry><box size="0.04 0.04 0.3"/></geometry></collision>
  </link>
  <link name="wrist">
    <inertial><mass value="0.5"/><inertia ixx="0.000104167" ixy="0" ixz="0" iyy="0.000104167" iyz="0" izz="0.000133333"/></inertial>
    <visual><geometry><box size="0.04 0.04 0.03"/></geometry><material name="grey"/></visual>
    <collision><geometry><box size="0.04 0.04 0.03"/></geometry></collision>
  </link>
  <link name="hand">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.5"/><inertia ixx="0.00173333" ixy="0" ixz="0" iyy="0.000170833" iyz="0" izz="0.00177083"/></inertial>
    <visual><origin xyz="0 0 0.02"/><geometry><box size="0.05 0.2 0.04"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.05 0.2 0.04"/></geometry></collision>
  </link>
  <link name="finger_left">
    <inertial><origin xyz="0 0.004 0.07"/><mass value="0.05"/><inertia ixx="1.52667e-05" ixy="0" ixz="0" iyy="1.66667e-05" iyz="0" izz="1.93333e-06"/></inertial>
    <visual><origin xyz="0 0.004 0.07"/><geometry><box size="0.02 0.008 0.06"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0.004 0.07"/><geometry><box size="0.02 0.008 0.06"/></geometry></collision>
  </link>
  <link name="finger_right">
    <inertial><origin xyz="0 -0.004 0.07"/><mass value="0.05"/><inertia ixx="1.52667e-05" ixy="0" ixz="0" iyy="1.66667e-05" iyz="0" izz="1.93333e-06"/></inertial>
    <visual><origin xyz="0 -0.004 0.07"/><geometry><box size="0.02 0.008 0.06"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 -0.004 0.07"/><geometry><box size="0.02 0.008 0.06"/></geometry></collision>
  </link>
  <link name="tcp"/>

  <joint name="x" type="prismatic">
    <parent link="base"/><child link="carriage_x"/><origin xyz="0 0 1.0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="200" velocity="0.5"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="carriage_x"/><child link="carriage_y"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="200" velocity="0.5"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="carriage_y"/><child link="lift"/><origin xyz="0 0 -0.075"/><axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.6" effort="200" velocity="0.5"/>
  </joint>
  <joint name="yaw" type="revolute">
    <parent link="lift"/><child link="wrist"/><origin xyz="0 0 -0.315"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="2"/>
  </joint>
  <!-- The hand's z must point out of the hand toward the object: turn it upside down (π about x). -->
  <joint name="hand_mount" type="fixed">
    <parent link="wrist"/><child link="hand"/><origin xyz="0 0 -0.015" rpy="3.141592653589793 0 0"/>
  </joint>
  <joint name="finger_joint_left" type="prismatic">
    <parent link="hand"/><child link="finger_left"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="40" velocity="0.1"/>
  </joint>
  <joint name="finger_joint_right" type="prismatic">
    <parent link="hand"/><child link="finger_right"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="40" velocity="0.1"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/><child link="tcp"/><origin xyz="0 0 0.07"/>
  </joint>
</robot>
