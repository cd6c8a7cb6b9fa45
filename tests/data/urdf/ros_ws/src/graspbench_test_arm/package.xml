<?xml version="1.0"?>
<!-- Test package for graspbench: arm7 as a ROS description package would ship it (tests/sim/robot_model_test.cpp). -->
<package format="2">
  <name>graspbench_test_arm</name>
  <version>0.0.1</version>
  <description>arm7 with package:// meshes, zero-mass frame links and a mimic finger joint</description>
  <maintainer email="graspbench@example.invalid">graspbench</maintainer>
  <license>same as graspbench</license>
</package>
