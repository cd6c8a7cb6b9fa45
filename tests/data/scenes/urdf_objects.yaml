# Three single-link URDF objects (tests/data/objects/urdf_set, docs/objects.md) on the table of the cube scene,
# one per trial. Tags come from a sidecar (step block, soap bar) or from the pool entry (can).
name: urdf_objects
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
  pool:
    - ../objects/urdf_set/step_block.urdf           # tags [block, fits] from step_block.tags.yaml
    - ../objects/urdf_set/soap_bar.urdf             # tags [soap, fits] from soap_bar.tags.yaml
    - {urdf: ../objects/urdf_set/can.urdf, tags: [can, fits]}
  require_tags: [fits]
  count: 1
placement:
  region: {min: [0.5, -0.05], max: [0.6, 0.05]}
  yaw: [-3.14159265, 3.14159265]
  drop_height: 0.005
  settle_time: 1.0
seed: 5
