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
