# An urban canyon on the paper's benchmark map (section VI.B): the direct line from start to goal
# runs between two 21 m high buildings whose facing walls are only 12 m apart.
#
# What it shows: in the canyon the sky-view angle at the flight altitude is about 67 deg, below
# the 90 deg GPS threshold, so GPS is shadowed on that part of the line; and the canyon is too
# narrow for the 8 m lateral safety distance anyway. A planner therefore has to go around the
# buildings (where GPS is available) or over them (above about 30 m), and with the wall-following
# and landmark modes it may find cheaper ways than INS-only dead reckoning. A low row of trees
# (label other: occupied, but no walls to follow) sits beside the start.
#
# Units: metres, seconds; angles in degrees. Frame: x east, y north, z up.

name: example-canyon
description: >-
  Two 21 m buildings leave a 12 m canyon on the direct line from start to goal: GPS is shadowed
  there and the canyon is too narrow to fly, so the plan goes around or over.

map:
  origin: [-100, -50, 0]        # position of node (0, 0, 0), m
  resolution: [2, 2, 3]         # node spacing along x, y, z, m
  size: [101, 101, 14]          # nodes per axis: x in [-100, 100], y in [-50, 150], z in [0, 39]

terrain:
  elevation: 0                  # flat ground at z = 0 m: the k = 0 layer is ground

obstacles:                      # boxes in file order; a node on a box face is inside it
  - box: {min: [-40, 40, 0], max: [-6, 64, 21]}   # west building, its east wall at x = -6
    label: building                               # walls usable for wall following
  - box: {min: [6, 40, 0], max: [40, 64, 21]}     # east building, its west wall at x = 6
    label: building
  - box: {min: [-70, -10, 0], max: [-50, 20, 9]}  # a row of trees west of the start
    label: other                                  # occupied, no wall following

landmarks:                      # known ground points the downward camera can recognise, m
  - [0, 25, 0]                  # before the canyon
  - [-20, 85, 0]                # after the canyon, west of the line

start: [0, 0, 12]               # m, snapped to the nearest node
goal: [0, 100, 12]              # m, snapped to the nearest node

vehicle:
  speed: 3.5                    # cruise speed V0, m/s
  safety_distance: [8, 8, 6]    # semi-axes of the safety ellipsoid S along x, y, z, m
  initial_std:                  # 1-sigma of the localization error at the start
    position: [2, 2, 2]         # m
    velocity: [0.4, 0.4, 0.4]   # m/s

modes:                          # the modes the vehicle has (a --modes flag may narrow them)
  navigation: [ins, gps, optical_flow, landmark]
  guidance: [waypoint, wall_following]

availability:
  gps_sky_view_deg: 90          # GPS needs a sky-view angle above this, deg
  camera_fov_deg: [60, 60]      # full field of view of the downward camera, deg
  optical_flow_max_elevation_variance: 0   # m^2; 0: only flat ground in view
  wall_range: 15                # reach of the wall range sensor, m
  wall_angle_deg: 30            # wall following needs |u . n| <= sin(this), deg

noise:                          # 1-sigma sensor noises
  accel_std: 1.0                # INS acceleration noise, m/s^2
  gps_std: [0.2, 0.2, 0.5, 0.1, 0.1, 0.2]   # position x, y, z (m), velocity x, y, z (m/s)
  optical_flow_std: [0.02, 0.02, 0.04]      # flow along x, y and divergence, 1/s
  landmark_std: 0.03            # image coordinates at focal length 1
  range_std: 0.1                # wall range sensor, m
  bias_walk_std: 0.6            # acceleration-bias random walk, m/s^2/sqrt(s) (bias state only)

guidance:
  kp: 0.1                       # proportional gain, 1/s^2
  kd: 0.4427188724235731        # derivative gain, 1/s (the default is 1.4 sqrt(kp))
  execution_model: joint        # joint (exact closed loop) or paper (the paper's equations)
  process_std: 0                # guidance process noise, m/s^2

filter:
  bias_state: false             # true: estimate the acceleration bias (9 states)
  initial_bias_std: 0           # prior 1-sigma of the bias, m/s^2 (bias state only)
  substep_s: 0.1                # longest integration sub-step, s
  gps_period_substeps: 5        # GPS corrects every 5 sub-steps (0.5 s)
