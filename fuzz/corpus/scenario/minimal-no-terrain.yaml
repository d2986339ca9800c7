name: tiny
terrain: none
map: {origin: [0, 0, 0], resolution: [1, 1, 1], size: [4, 4, 3]}
obstacles:
  - box: {min: [1, 1, 0], max: [2, 2, 1]}
    label: other
start: [0, 0, 1]
goal: [3, 3, 1]
modes: {navigation: [ins, gps], guidance: [waypoint]}
filter: {bias_state: true, initial_bias_std: 0.1, gps_period_substeps: 2}
noise: {bias_walk_std: 0.01}
guidance: {execution_model: paper, process_std: 0.05}
