# Liveness suite, unicycle: L-shaped corridors as narrow as the avoidance band, 0.70 m =
# 2 (r + hysteresis), and 0.60 m (r = 0.25 m: 5 cm from each wall on the centre line), the
# geometry of l_corridor.yaml (1.2 m). Both laws behind a plan (path following, replanning,
# adaptive margin down to 0). The waypoint-following case is
# tests/robots/unicycle/test_liveness.py::test_l_shaped_corridor_as_wide_as_the_avoidance_band.
# Run: navstack montecarlo experiments/montecarlo/liveness_corridors.yaml --workers 2
name: liveness_corridors
description: L-shaped corridors 0.70 m (2 (r + hysteresis)) and 0.60 m wide, both laws behind a plan
kind: unicycle_mission
master_seed: 2035
trials: 10
batch_size: 5
scenarios: [maps/liveness/l_corridor_070.yaml, maps/liveness/l_corridor_060.yaml]
laws: [saturation, sensor_noise]
planners: [rrt]
params:
  duration: 120.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: map
