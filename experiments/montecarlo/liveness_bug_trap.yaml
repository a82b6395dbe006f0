# Liveness suite, unicycle: the Bug Trap with five unplanned rocks placed at random and the
# start and goal as in bug_trap_1000.yaml, both laws, the plan-and-execute default.
name: liveness_bug_trap
description: Bug Trap, both laws, 5 random unplanned obstacles, path following and replanning
kind: unicycle_mission
master_seed: 2028
trials: 50
batch_size: 10
scenarios: [maps/bug_trap.yaml]
laws: [saturation, sensor_noise]
planners: [rrt]
params:
  duration: 120.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: {placement: random, count: 5, radius: {uniform: [0.5, 0.8]}, margin: 0.5}
