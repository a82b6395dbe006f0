field_40_trial25:
  disturbance_bound: 0.0029146328183224457
  duration: 300.0
  law: saturation
  planner: none
  planner_seed: 1088367611
  seed: 2789480460
  trial: liveness_field trial 25 (spec hash 5327d19b6a26603d)
  why: 'controller alone (saturation) in a random circle field: a piece nearest for
    one tick flipped the side taken round a circle 3 m ahead; stalled turning back
    and forth'
field_40_trial43:
  disturbance_bound: 0.0029732054231157734
  duration: 300.0
  law: sensor_noise
  planner: none
  planner_seed: 3243370568
  seed: 744318479
  trial: liveness_field trial 43 (spec hash 5327d19b6a26603d)
  why: 'controller alone (sensor-noise) in a random circle field: the heading swinging
    across the r + hysteresis line of a circle toggled the primary piece every tick
    (a 2-tick limit cycle); stalled'
field_2000_trial11:
  disturbance_bound: 0.0001
  duration: 60.0
  law: sensor_noise
  planner: none
  planner_seed: 0
  seed: 0
  trial: liveness_field_2000 trial 11 (spec hash c7e4d3ea84832210), cut to the 11 circles
    within 14 m of its start and a goal at (15, 15)
  why: 'controller alone (sensor-noise) in a random circle field: two circles 2.55 m ahead
    at equal distance (to 5 mm) took turns as the primary piece tick by tick, each with its
    remembered side, so the robot drove forward and back between the two tangents; stalled.
    Fixed by a hysteresis on the primary piece (shared_kernel._keep_primary)'
