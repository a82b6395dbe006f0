# Both laws on the Bug Trap, RRT against the controller alone, 100 trials each, with the
# disturbance bound drawn on [0, 0.06]: about half the trials run above the thesis's
# bound 0.03 (delta-bar; a tenth of the controller's alpha = 0.3), and the report keeps those in their own rows, outside the safety claim.
# The controller alone is expected to stay trapped (the thesis's negative result).
name: bug_trap_laws
description: Bug Trap, both laws, RRT vs the controller alone, disturbance bound up to 0.06 (twice the thesis's 0.03, 0.2 of the controller's alpha)
kind: unicycle_mission
master_seed: 31
trials: 100
batch_size: 20
scenarios: [maps/bug_trap.yaml]
laws: [saturation, sensor_noise]
planners: [rrt, none]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  disturbance_bound: {uniform: [0.0, 0.06]}
  unplanned: {placement: random, count: 5, radius: {uniform: [0.5, 0.8]}}
