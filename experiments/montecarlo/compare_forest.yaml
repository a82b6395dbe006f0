# Issue 6, item 3: the avoidance layers side by side in a random forest: an empty 28 x 14 m
# arena (maps/forest_arena.yaml) with 20 trees (circles of radius 0.3-0.8 m, unknown to the
# planner) placed at random per trial, at least 0.75 m (> 2r = 0.7 m) apart and more than
# r + 0.5 m from the start and the goal. RRT over the (empty) static map gives the straight
# line; the layer does all the avoiding. dt = 0.02 s and the commands of the whole study (one
# database, one report): see compare_unicycle.yaml.
name: compare_forest
description: Avoidance layers (shared, apf, dwa, cbf) in a random forest of 20 trees; RRT, saturation law, disturbance within the thesis's bound 0.03, dt 0.02 s
kind: unicycle_mission
master_seed: 2027
trials: 500
batch_size: 16
scenarios: [maps/forest_arena.yaml]
laws: [saturation]
planners: [rrt]
layers: [shared, apf, dwa, cbf]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  dt: 0.02
  duration: 120.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: {placement: random, count: 20, radius: {uniform: [0.3, 0.8]}, margin: 0.5, gap: 0.75}
