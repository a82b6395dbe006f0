# A quick check of the Monte Carlo engine: 2 laws x (RRT, the controller alone) on the Bug
# Trap, 5 random unplanned obstacles, disturbance bound drawn within the thesis's 0.03.
# Runs are cut at 30 s of simulated time, so most end in a timeout: this spec exercises the
# machinery (seeding, storage, resume, back ends, report), it does not measure success.
name: smoke
description: Bug Trap, short runs, both laws, RRT and the controller alone
kind: unicycle_mission
master_seed: 7
trials: 5
batch_size: 4
scenarios: [maps/bug_trap.yaml]
laws: [saturation, sensor_noise]
planners: [rrt, none]
params:
  follow: waypoints           # the study as committed: one plan, waypoint by waypoint
  replan: false
  duration: 30.0
  extend_duration: false
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: {placement: random, count: 5, radius: {uniform: [0.5, 0.8]}}
