# canyon_vio: the canyon of canyon.yaml, flown by a vehicle that also carries a visual-inertial
# odometry camera (navigation mode vio, docs/extending.md).
#
# What it shows: the canyon's 39 m facades and its kiosks are texture within the VIO camera's
# 30 m, so VIO is available through the whole GPS-denied passage, where TEST4 must follow a wall
# (or fly INS-only) to cross it. With 1 % drift per 100 m flown, TEST5 crosses on VIO with a
# smaller corridor. TEST1..TEST4 plan exactly what they plan on canyon.yaml: the vehicle has the
# camera, but those sets do not use it.
name: canyon_vio
description: >-
  The canyon with a VIO camera on board: TEST5 flies the GPS-denied passage on visual-inertial
  odometry, where TEST4 follows a wall.

map:
  origin: [-100, -50, 0]
  resolution: [2, 2, 3]
  size: [101, 101, 14]
terrain: {elevation: 0}
obstacles:
  - {box: {min: [-60, 20, 0], max: [-12, 80, 39]}, label: building}
  - {box: {min: [12, 20, 0], max: [60, 80, 39]}, label: building}
  - {box: {min: [-4, 22, 0], max: [-4, 78, 3]}, label: other}
  - {box: {min: [4, 22, 0], max: [4, 78, 3]}, label: other}
start: [0, 0, 12]
goal: [0, 100, 12]
modes:
  navigation: [ins, gps, optical_flow, landmark, vio]
noise:
  vio_drift_percent: 1.0          # % of vio_drift_distance, horizontal
  vio_vertical_drift_percent: 1.0
  vio_drift_distance: 100         # m
availability:
  vio_texture_range: 30           # m
  vio_min_textured_area: 200      # m^2
