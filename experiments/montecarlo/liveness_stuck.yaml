# Liveness suite, unicycle: the stuck-finder. Random maps as a new user might draw them: 60
# obstacles per trial in a 30 m x 30 m arena, circles, boxes (random aspect and yaw) and convex
# polygons (3-7 vertices), "radii" uniform on [0.3, 1.5] m, only 0.1 m between their bounding
# circles (passages may be narrower than 2r: the planner decides whether a path with
# clearance >= r exists), a random start (random heading) and goal at least 15 m apart, kept
# 1 m beyond r from every obstacle, and five unplanned rocks (only the sensor sees them, at
# least 0.1 m from the rest). Both laws behind an RRT plan (path following, replanning,
# adaptive margin). A trial whose plan is found but which does not reach becomes a map under
# tests/regressions/liveness/ (tests/robots/unicycle/test_liveness_regressions.py).
# Run: navstack montecarlo experiments/montecarlo/liveness_stuck.yaml --workers 2
name: liveness_stuck
description: Random maps (60 circles, boxes, polygons in 30 m x 30 m, 5 unplanned rocks), random start and goal, both laws behind a plan
kind: unicycle_mission
master_seed: 2034
trials: 50
batch_size: 5
scenarios: [maps/liveness/arena_30.yaml]
laws: [saturation, sensor_noise]
planners: [rrt]
params:
  duration: 120.0
  extend_duration: true
  disturbance_bound: {uniform: [0.0, 0.03]}
  unplanned: {placement: random, count: 5, radius: {uniform: [0.3, 0.8]}, margin: 0.5, gap: 0.1}
  start: random
  goal: random
  min_start_goal_distance: 15.0
  field:
    count: 60
    radius: {uniform: [0.3, 1.5]}
    gap: 0.1
    margin: 1.0
    shapes: [circle, box, polygon]
