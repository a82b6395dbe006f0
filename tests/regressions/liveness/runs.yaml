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
l_corridor_060_trial19:
  disturbance_bound: 0.0035878674502684703
  duration: 120.0
  law: sensor_noise
  planner: rrt
  planner_seed: 103999756
  seed: 4059187516
  trial: liveness_corridors trial 19 (spec hash c59cf03ce66b02b0)
  why: 'L-shaped corridor 0.60 m behind a plan (sensor-noise law): a wall abeam toggled
    active across the robot''s normal every tick (primary east, then west): the robot
    turned left and right in turn and stood still 2 mm from r; stalled'
