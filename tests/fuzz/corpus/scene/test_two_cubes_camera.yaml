# Two 1 kg cubes on the table in front of the arm, seen by an overhead camera (clutter-round tests).
name: two_cubes
physics:
  timestep: 0.004166666666666667
  solver_iterations: 150
  gravity: [0, 0, -9.81]
robot:
  urdf: ../assets/robots/arm7/arm7.urdf
  base_pose: {position: [0.0, 0.0, 0.4], rpy: [0, 0, 0]}
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
table:
  size: [0.8, 1.0, 0.05]
  position: [0.55, 0.0, 0.375]
  friction: 0.8
workspace:
  min: [0.25, -0.35, 0.35]
  max: [0.85, 0.35, 1.2]
camera:
  width: 320
  height: 240
  fx: 285.15
  fy: 285.15
  cx: 159.5
  cy: 119.5
  near: 0.1
  far: 3.0
  position: [0.55, 0.0, 1.25]
  look_at: [0.55, 0.0, 0.4]
  up: [1, 0, 0]
  noise:
    enabled: false
objects:
  pool: [../tests/data/objects/cube_1kg.yaml]
  count: [2, 2]
placement:
  region: {min: [0.48, -0.12], max: [0.62, 0.12]}
  min_separation: 0.04
  yaw: [-0.5, 0.5]
  drop_height: 0.0
  settle_time: 0.5
seed: 3
