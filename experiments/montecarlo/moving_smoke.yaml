# Moving unplanned obstacles in a Monte Carlo study (issue 6, item 2), small enough to run in
# under a minute: the moving_field map's static rocks, its own moving obstacles replaced per
# trial by eight circles placed at random, each moving across the start-goal line at a speed
# drawn on [0, 0.5] m/s. RRT plans over the static rocks; the shared controller with the
# moving-obstacle extension (closing-speed horizon, guard with the closing speed) drives.
name: moving_smoke
description: moving_field, eight random circles crossing the path at up to 0.5 m/s
kind: unicycle_mission
master_seed: 11
trials: 20
batch_size: 4
scenarios: [maps/moving_field.yaml]
laws: [saturation]
planners: [rrt]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  unplanned:
    placement: random
    count: 8
    radius: {uniform: [0.3, 0.6]}
    speed: {uniform: [0.0, 0.5]}
    heading: crossing
