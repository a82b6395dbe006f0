# Liveness suite, unicycle: the disturbance bound 0.3 (the controller's alpha) (`--disturbance 0.3`) with the
# controller alone (planner none, fed the goal) on Fig 3.2's field (the issue: every run
# stalled, 3 of 3 seeds, both laws), Fig 3.1, a grazing line (0 mm) and the goal behind an
# obstacle. Outside the safety claim's assumptions (bound > 0.03), reported in own rows.
# Run: navstack montecarlo experiments/montecarlo/liveness_disturbance_alone.yaml --workers 2
name: liveness_disturbance_alone
description: Disturbance bound 0.3, the controller alone, Fig 3.2's field, Fig 3.1, a grazing line, goal behind an obstacle, both laws
kind: unicycle_mission
master_seed: 2032
trials: 10
batch_size: 5
scenarios:
  - maps/obstacle_field.yaml
  - maps/fig3_1.yaml
  - maps/liveness/graze_000mm.yaml
  - maps/liveness/behind.yaml
laws: [saturation, sensor_noise]
planners: [none]
params:
  duration: 120.0
  disturbance_bound: 0.3
  unplanned: map
