# Liveness suite, unicycle: random circle fields (issue 14: "2,000 random circles in 200 m x
# 200 m with every gap >= 2r + 0.1 m, start and goal at far corners"), at the same density
# in a 40 m x 40 m arena: 80 circles (0.05 per m²), radii uniform on [0.3, 1.0] m, every gap
# (circle to circle, to the bounds) >= 0.6 m = 2r + 0.1 m for r = 0.25 m, none within 1 m of
# the start or the goal. The field is drawn per trial from the trial's generator (the `field`
# parameter) and is static: the planner sees it. Both laws, behind a plan and alone.
# The issue's own scale is liveness_field_2000.yaml.
# Run: navstack montecarlo experiments/montecarlo/liveness_field.yaml --workers 2
name: liveness_field
description: Random circle fields at 0.05 circles per m² (80 in 40 m x 40 m, gaps >= 2r + 0.1 m), both laws, behind a plan and alone
kind: unicycle_mission
master_seed: 2029
trials: 20
batch_size: 5
scenarios: [maps/liveness/field_40.yaml]
laws: [saturation, sensor_noise]
planners: [rrt, none]
params:
  duration: 300.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: none
  field: {count: 80, radius: {uniform: [0.3, 1.0]}, gap: 0.6, margin: 1.0}
