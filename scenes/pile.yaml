# Pile (VGN, Breyer et al. 2020; GIGA, Jiang et al. 2021): 5 held-out objects dropped in random orientations into a
# box on the table, whose walls are then removed; a round removes them one grasp at a time (docs/trials.md).
name: pile
physics:
  timestep: 0.004166666666666667   # s (1/240)
  solver_iterations: 50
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
  noise:                           # the Kinect-like sensor model with its defaults (docs/rendering.md)
    enabled: true
objects:
  pool: [../assets/objects/test/*.yaml]
  # Dropped, an object comes to rest on any side: only those with a top-down grasp in every resting pose
  # (docs/objects.md; box_04 lying flat offers none within the 80 mm stroke).
  require_tags: [fits_every_pose]
  count: 5
placement:
  mode: pile
  region: {min: [0.42, -0.13], max: [0.68, 0.13]}   # the box's inner footprint, 26 cm square
  pile_wall_height: 0.25
  drop_height: 0.01
  settle_time: 3.0                 # s at most before the walls go, and again after (it ends once all rest)
seed: 1
