# Issue 6, item 3: the avoidance layers side by side in a field with moving obstacles: the
# moving_field map's three static rocks (planned round by RRT) and, per trial, eight circles
# (radius 0.3-0.6 m, unknown to the planner) placed at random, each crossing the start-goal
# line at a constant speed drawn on [0, 0.5] m/s. The sensor reports each detection's
# velocity: the shared controller uses it (closing-speed horizon T = 2 s and the guard's
# closing-speed term, navstack/robots/unicycle/closing.py) and so does the CBF filter (its rows ask for
# the closing speed); the potential field and the dynamic window, as published, do not.
# dt = 0.02 s and the commands of the whole study (one database, one report): see
# compare_unicycle.yaml; add this file to the --run list.
name: compare_moving
description: Avoidance layers (shared, apf, dwa, cbf) among eight obstacles crossing the path at up to 0.5 m/s; RRT, saturation law, disturbance within the thesis's bound 0.03, dt 0.02 s
kind: unicycle_mission
master_seed: 2028
trials: 500
batch_size: 16
scenarios: [maps/moving_field.yaml]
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
  unplanned:
    placement: random
    count: 8
    radius: {uniform: [0.3, 0.6]}
    speed: {uniform: [0.0, 0.5]}
    heading: crossing
