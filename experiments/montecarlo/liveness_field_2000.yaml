# Liveness suite, unicycle: the issue's random circle field at its own scale: 2,000 circles
# in 200 m x 200 m (0.05 per m²), radii uniform on [0.3, 1.0] m, every gap >= 0.6 m =
# 2r + 0.1 m (r = 0.25 m), start and goal at far corners (283 m apart). Drawn per trial from
# the trial's generator; static (the planner sees it). Both laws, behind a plan and alone;
# 3 trials per cell (about 25 CPU-s each behind a plan, more alone). The same density in 40 m x 40 m is
# liveness_field.yaml.
# Run: navstack montecarlo experiments/montecarlo/liveness_field_2000.yaml --workers 2
name: liveness_field_2000
description: 2,000 random circles in 200 m x 200 m (gaps >= 2r + 0.1 m), start and goal at far corners, both laws, behind a plan and alone
kind: unicycle_mission
master_seed: 2030
trials: 3
batch_size: 1
scenarios: [maps/liveness/field_200.yaml]
laws: [saturation, sensor_noise]
planners: [rrt, none]
params:
  duration: 1200.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: none
  field: {count: 2000, radius: {uniform: [0.3, 1.0]}, gap: 0.6, margin: 1.0}
