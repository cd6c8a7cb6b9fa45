# A 90 mm box, too wide for arm7, in front of arm7 (80 mm stroke) (tests only).
name: wide_box_scene
physics:
  timestep: 0.004166666666666667
  solver_iterations: 50
  gravity: [0, 0, -9.81]
robot:
  urdf: ../../../assets/robots/arm7/arm7.urdf
  base_pose: {position: [0.0, 0.0, 0.4], rpy: [0, 0, 0]}
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
table:
  size: [0.8, 1.0, 0.05]
  position: [0.55, 0.0, 0.375]
  friction: 0.8
workspace:
  min: [0.25, -0.35, 0.35]
  max: [0.85, 0.35, 1.2]
objects:
  pool: [../objects/box_90mm.yaml]
  count: 1
placement:
  region: {min: [0.5, -0.05], max: [0.6, 0.05]}
  yaw: [-0.5, 0.5]
  drop_height: 0.0
  settle_time: 0.5
seed: 3
