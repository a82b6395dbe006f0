# Thesis Fig 3.5/3.6 as a Monte Carlo study: 1,000 Bug Trap missions (RRT over the static
# walls, path following along the plan with replanning round the sensed obstacles, the
# input-disturbance-and-saturation law (2.25)), each with
# its own five unplanned obstacles placed at random (valid: clear of the walls and of each
# other, not within r + 0.5 m of the start or the goal), its own disturbance bound drawn
# within the thesis's realised bound 0.03 (delta-bar; the controller's alpha is 0.3) and its own disturbance realisation and planner seed.
# The claim checked: no trial enters an avoidance region (min clearance - r >= 0).
name: bug_trap_1000
description: Bug Trap, RRT + saturation law, 5 random unplanned obstacles, disturbance within the thesis's bound 0.03
kind: unicycle_mission
master_seed: 2020
trials: 1000
batch_size: 25
scenarios: [maps/bug_trap.yaml]
laws: [saturation]
planners: [rrt]
params:
  duration: 120.0             # s, lengthened for long plans (length / 0.3 m/s)
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  sensor_noise: 0.0
  unplanned: {placement: random, count: 5, radius: {uniform: [0.5, 0.8]}, margin: 0.5}
