name: all-keys
clock: realtime
world:
  dt: 0.1
  duration: 30
  collision_radius: 0.5
  target_radius: 5
threats:
  - [10, 10, 3]
  - [-10, 5, 2.5]
target: [40, 0]
uavs:
  - [-20, 0]
  - [-20, 5]
  - [-25, 2]
planner:
  k: 1
  cost: paper
  clearance: 0
  length_scale: 12.5
  replan: false
  replan_motion: 0.25
behavior:
  d: 8
  r: 10
  l: 2
  v: 10
  max_speed: 12
  max_accel: 5
  threat_push_max: 4
  threat_gain: 1
  path_radius: 6
  path_predict_time: 0.2
  path_lookahead: 4
  migration_lookahead: 9
  response_time: 0.25
  separation_radius: 4
  separation_gain: 2
  separation_brake_accel: 3
  separation_stop: 1.5
  avoid_horizon: 1.5
  avoid_distance: 2
  settle_margin: 4
  settle_gain: 0.5
  weights: {neighbour: 1, threat: 2, migration: 3, path: 0, separation: 1.5, settle: 0.5}
