# train_single.yaml with perfect depth (the sensor model off): with CLEAN=1 scripts/train-shipped-model.sh draws half
# its training images here, the clean-depth experiment of docs/training.md.
name: train_single_clean
physics:
  timestep: 0.004166666666666667   # s (1/240)
  solver_iterations: 35             # single objects: Coulomb's law holds as at 50, at 0.7× the cost (docs/trials.md)
  gravity: [0, 0, -9.81]
robot:
  urdf: ../assets/robots/arm7/arm7.urdf
  base_pose: {position: [0.0, 0.0, 0.4], rpy: [0, 0, 0]}   # on the table's near edge
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  arm_base_link: base
  tcp_link: tcp
  finger_joints: [finger_joint_left, finger_joint_right]
table:
  size: [0.8, 1.0, 0.05]
  position: [0.55, 0.0, 0.375]    # top surface at z = 0.4 m
  friction: 0.8
  color: [0.55, 0.42, 0.30]
workspace:                         # an object carried outside this box has been removed
  min: [0.25, -0.35, 0.35]
  max: [0.85, 0.35, 1.2]
camera:
  width: 640
  height: 480
  fx: 570.3
  fy: 570.3
  cx: 319.5
  cy: 239.5
  near: 0.1
  far: 3.0
  position: [0.55, 0.0, 1.25]
  look_at: [0.55, 0.0, 0.4]
  up: [1, 0, 0]                    # image top points away from the robot
  noise:
    enabled: false
objects:
  pool: [../assets/objects/train/*.yaml]
  require_tags: [fits]             # leaves out the two deliberately ungraspable (too_wide) training objects
  count: 1
placement:
  region: {min: [0.45, -0.12], max: [0.65, 0.12]}
  yaw: [-3.14159265, 3.14159265]
  drop_height: 0.01
  settle_time: 1.0
seed: 1
