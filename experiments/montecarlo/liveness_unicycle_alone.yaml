# Liveness suite, unicycle, the controller alone (planner none, fed the goal): the grazing
# lines and the goal behind an obstacle, where the thesis's switch (2.4) said "safe" and the
# guard parked the robot in tracking mode; and the controller's own alpha = 0.3 as the disturbance bound
# through Fig 3.2's field. Both laws.
name: liveness_unicycle_alone
description: Liveness classes for the unicycle's controller alone (grazing lines, goal behind an obstacle, disturbance up to 0.3)
kind: unicycle_mission
master_seed: 2027
trials: 20
batch_size: 5
scenarios:
  - maps/fig3_1.yaml
  - maps/liveness/graze_000mm.yaml
  - maps/liveness/graze_005mm.yaml
  - maps/liveness/graze_030mm.yaml
  - maps/liveness/graze_100mm.yaml
  - maps/liveness/behind.yaml
laws: [saturation, sensor_noise]
planners: [none]
params:
  duration: 120.0
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: map
