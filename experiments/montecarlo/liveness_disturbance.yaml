# Liveness suite, unicycle: the controller's own alpha = 0.3 (section 3.1 picks
# alpha = 0.3 in the laws' gains; the studies' assumption is 0.03) as the bound of every
# disturbance component (the CLI's `--disturbance 0.3`), behind a plan, on Fig 3.2's field and
# a grazing line, a goal behind an obstacle, the 1.0 m gap, the L-shaped and the blocked corridor
# (liveness maps). Outside the safety claim's assumptions
# (bound > 0.03): the report keeps these trials in their own rows. The controller alone is
# liveness_disturbance_alone.yaml.
# Run: navstack montecarlo experiments/montecarlo/liveness_disturbance.yaml --workers 2
name: liveness_disturbance
description: Disturbance bound 0.3 (the laws' alpha), behind a plan, Fig 3.2's field and the liveness maps, both laws
kind: unicycle_mission
master_seed: 2031
trials: 10
batch_size: 5
scenarios:
  - maps/obstacle_field.yaml
  - maps/liveness/graze_000mm.yaml
  - maps/liveness/behind.yaml
  - maps/liveness/hole_10.yaml
  - maps/liveness/l_corridor.yaml
  - maps/liveness/blocked_corridor.yaml
laws: [saturation, sensor_noise]
planners: [rrt]
params:
  duration: 120.0
  extend_duration: true
  disturbance_bound: 0.3
  unplanned: map
