# Liveness suite, unicycle: fast crossing obstacles (issue 14: 2.5 m/s, faster than the robot),
# reported apart as moving obstacles (outside the proof's static-obstacle assumption). Twenty
# unplanned circles (radii uniform on [0.3, 0.6] m) placed at random over the 34 m x 100 m
# arena, each moving at 2.5 m/s across the start-goal line, either way; the robot (r = 0.35 m)
# crosses 30 m. Both laws, behind a plan (over the empty static map; replanning on) and alone.
# Run: navstack montecarlo experiments/montecarlo/liveness_crossers.yaml --workers 2
name: liveness_crossers
description: Twenty circles crossing the start-goal line at 2.5 m/s, both laws, behind a plan and alone
kind: unicycle_mission
master_seed: 2033
trials: 10
batch_size: 5
scenarios: [maps/liveness/crossing.yaml]
laws: [saturation, sensor_noise]
planners: [rrt, none]
params:
  duration: 120.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned:
    placement: random
    count: 20
    radius: {uniform: [0.3, 0.6]}
    margin: 1.0
    speed: 2.5
    heading: crossing
